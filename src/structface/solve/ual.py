"""The Unapplied Action List: initialisation from AU macros, and resolution over the region graph.

Initialisation (paper 7.1) turns every AU of an event into (region, action, parameters) tuples,
rejecting the actions a region cannot take. Resolution (7.2, 7.3) applies them as one concurrent
step, then propagates the *actual* motion outward, wave by wave, until the list is empty:

* MOVE: all moves arriving at a region in a wave are summed, added to its displacement and clipped
  to its maximal motion; the clipped (actual) amount is what propagates, shared back among the moves
  in proportion, each attenuated by its connection and the target's flexibility.
* Each macro (an AU half such as AU12L) is an *origin*: the regions it drives directly are its
  primary changes; their actual motion spreads outward along connections as secondary changes,
  reaching each other region at most once (the first wave that gets there; parallel paths of equal
  length are averaged), never back into the origin's own regions, and never across a furrow: motion
  arriving at a furrow deepens or flattens it instead. Motion from different origins superposes.
* ROTATE turns a rigid figure (jaw, eyeball, skull) about its pivot, within its limits; the regions
  it carries ride along (unclipped), and that motion then propagates as ordinary MOVEs (the lips,
  chin and cheeks follow the jaw).
* WRINKLE and LINE are surface scalars, summed and clipped to the region's capacity.

The result is a pure function of the region database, the action list and the face's region homes.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

import numpy as np

from structface.errors import StructfaceError
from structface.model.aus import AUCatalog
from structface.model.directions import (axis_limits, mirror, rotation_axis, rotation_limits,
                                         rotation_matrix, signed_factors,
                                         unit)
from structface.model.facs import AUTerm
from structface.model.macros import MacroSet, Primitive, expand, reach, refusal
from structface.model.regions import RegionDB

SCALAR_ACTIONS = ("wrinkle", "line")


@dataclass(frozen=True)
class Action:
    """One UAL tuple: an action on a minimal region with its resolved parameters."""

    region: str
    action: str                  # "move", "rotate", "deepen", "wrinkle" or "line"
    vector: tuple[float, float, float]  # mm (move) or degrees about x, y, z (rotate)
    amount: float                # mm of depth (deepen) or capacity fraction (wrinkle, line)
    angle: float | None
    source: str                  # the macro that asked for it, e.g. "AU12L"
    origin: str = ""             # the propagation origin (the macro; its gated lines apart)


@dataclass(frozen=True)
class Rejection:
    region: str
    action: str
    source: str
    reason: str


@dataclass(frozen=True)
class RegionState:
    """Region state after resolution, indexed like ``names``. Arrays are read-only.

    ``displacement`` is each region's total centroid displacement in the head frame (mm): its own
    (clipped) motion plus what a bone carries. For rigid figures it is the displacement of the home
    under the figure's rotation and translation.
    """

    names: tuple[str, ...]
    displacement: np.ndarray      # (n, 3) mm
    own: np.ndarray               # (n, 3) mm, clipped tissue motion
    carried: np.ndarray           # (n, 3) mm, carried by a bone
    rotation: np.ndarray          # (n, 3) degrees about x, y, z (rigid figures)
    translation: np.ndarray       # (n, 3) mm (rigid figures)
    wrinkle: np.ndarray           # (n,) fraction of the region's full wrinkle depth
    wrinkle_angle: np.ndarray     # (n,) degrees from horizontal
    line: np.ndarray              # (n,)
    line_angle: np.ndarray        # (n,)
    furrow: np.ndarray            # (n,) mm; positive deepens, negative flattens
    clipped: np.ndarray           # (n,) bool: the region hit a limit during resolution

    def index(self, name: str) -> int:
        return self.names.index(name)


def frame_states(names, arrays) -> list[RegionState]:
    """One read-only RegionState per frame of (F, regions, ...) state arrays (``solve.frames``)."""
    out = []
    for f in range(np.shape(arrays["displacement"])[0]):
        values = {}
        for key, array in arrays.items():
            a = np.ascontiguousarray(array[f])
            a.setflags(write=False)
            values[key] = a
        out.append(RegionState(tuple(names), **values))
    return out


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.ascontiguousarray(array, dtype=float)
    array.setflags(write=False)
    return array


# --------------------------------------------------------------------------------------------------
# initialisation


def macro_names(term: AUTerm, macros: MacroSet) -> list[str]:
    """The macros one AU term applies: AUn for a bilateral term if defined, else AUnL + AUnR;
    none for a U term (one side, unspecified: a coder's score that says no side to move)."""
    code = f"AU{term.au}"
    if term.side == "U":
        return []
    if term.side in ("L", "R", "T", "B"):
        names = [code + term.side]
    elif code in macros:
        names = [code]
    else:
        names = [code + "L", code + "R"]
    missing = [n for n in names if n not in macros]
    if missing:
        raise StructfaceError(f"no macro {' or '.join(missing)} in the action file {macros.source}",
                              source="FACS string", value=term.label())
    return names


def ramp(intensity: float, above: float) -> float:
    if above <= 0.0:
        return 1.0
    return min(1.0, max(0.0, (intensity - above) / (1.0 - above)))


def initialise(terms, *, regions: RegionDB, macros: MacroSet, catalog: AUCatalog
               ) -> tuple[tuple[Action, ...], tuple[Rejection, ...]]:
    """The UAL for an event: every primitive action of every AU, scaled by its intensity."""
    actions: list[Action] = []
    rejected: list[Rejection] = []
    for term in terms:
        intensity = term.intensity(catalog)
        gain = catalog.gain(term.au, intensity)
        for name in macro_names(term, macros):
            for prim in expand(macros, name, regions):
                amount = prim.amount * gain * ramp(intensity, prim.above)
                if amount <= 0.0:
                    continue
                region = regions.regions[prim.region]
                reason = refusal(region, prim.primitive, prim.direction)
                if reason is not None:
                    rejected.append(Rejection(prim.region, prim.primitive, name, reason))
                    continue
                # Lines that engage only above an intensity spread as an origin of their own, so
                # that engaging them cannot cut off what the rest of the macro propagates.
                origin = name if prim.above <= 0 else f"{name}>{prim.above:g}"
                actions.extend(_actions_for(prim, region, amount, name, origin))
    return tuple(actions), tuple(rejected)


def _actions_for(prim: Primitive, region, amount: float, source: str, origin: str
                 ) -> list[Action]:
    zero = (0.0, 0.0, 0.0)
    if prim.primitive in SCALAR_ACTIONS:
        capacity = region.wrinkle_capacity if prim.primitive == "wrinkle" else region.line_capacity
        return [Action(region.name, prim.primitive, zero, min(amount, 1.5) * capacity,
                       prim.angle, source, origin)]
    if prim.primitive == "furrow" and region.furrow is not None:
        return [Action(region.name, "deepen", zero, amount * region.furrow.max_depth, None,
                       source, origin)]
    if prim.primitive == "rotate":
        axis, sign = rotation_axis(prim.direction, region.side)
        low, high = rotation_limits(region.rigid.max_rotation, region.side)
        limit = high[axis] if sign > 0 else -low[axis]
        vector = [0.0, 0.0, 0.0]
        vector[axis] = sign * amount * limit
        return [Action(region.name, "rotate", tuple(vector), 0.0, None, source, origin)]
    directions = (prim.direction,) if prim.primitive == "move" else region.primitives[prim.primitive]
    low, high = axis_limits(region.max_motion, region.side)
    out = []
    for direction in directions:
        axis_vector = unit(direction, region.side)
        out.append(Action(region.name, "move",
                          tuple(axis_vector * amount * reach(axis_vector, low, high)), 0.0, None,
                          source, origin))
    return out


# --------------------------------------------------------------------------------------------------
# resolution


class _Graph:
    """Arrays derived once from a region database and a face's homes."""

    def __init__(self, regions: RegionDB, homes: dict, pivots: dict):
        self.db = regions
        self.names = regions.names
        self.index = {n: i for i, n in enumerate(self.names)}
        n = len(self.names)
        self.low = np.zeros((n, 3))
        self.high = np.zeros((n, 3))
        self.rot_low = np.zeros((n, 3))
        self.rot_high = np.zeros((n, 3))
        self.flex = np.zeros(n)
        self.homes = np.array([homes[name] for name in self.names], dtype=float)
        self.pivots = {}
        for i, name in enumerate(self.names):
            region = regions.regions[name]
            self.low[i], self.high[i] = axis_limits(region.max_motion, region.side)
            self.flex[i] = region.flexibility
            if region.rigid is not None:
                self.rot_low[i], self.rot_high[i] = rotation_limits(region.rigid.max_rotation,
                                                                    region.side)
                self.pivots[i] = np.asarray(pivots[name], dtype=float)
        self.out = {i: [] for i in range(n)}
        for conn in regions.connections:
            if not conn.passes_motion:
                continue
            s, t = self.index[conn.source], self.index[conn.target]
            if conn.kind == "furrow":
                pos, neg = signed_factors(conn.deepen, conn.side, 0.0)
            else:
                pos, neg = signed_factors(conn.factors, conn.side, 0.0)
            self.out[s].append((t, conn.kind, pos, neg))

    def transform(self, i: int, rotation: np.ndarray, translation: np.ndarray, points):
        return rigid_transform(self.db.regions[self.names[i]], self.pivots[i], rotation,
                               translation, points)


def rigid_glide(region, rotation: np.ndarray) -> np.ndarray:
    """The translation a rigid figure's type couples to its rotation ((3,) or (F, 3) angles):
    each coupled direction glides in proportion to the rotation toward it, never away."""
    glide = np.zeros(np.shape(rotation))
    for axis, sign, vec in _glide_terms(region):
        glide += np.maximum(rotation[..., axis] * sign, 0.0)[..., None] * vec
    return glide


def _glide_terms(region):
    """(rotation axis, sign toward the coupled direction, glide per degree (3,)) for each
    direction a rigid figure's type couples to its rotation; none for other regions."""
    for direction, per_degree in (region.rigid.glide_per_degree.items()
                                  if region.rigid is not None else ()):
        axis, sign = rotation_axis(direction, region.side)
        yield axis, sign, mirror(per_degree) if region.side < 0 else \
            np.asarray(per_degree, dtype=float)


def glide_table(regions, names) -> tuple[np.ndarray, np.ndarray]:
    """Every region's glide (``rigid_glide``) as rows of (axis, sign, vector per degree) for the
    compiled solve and skinning (``solve.kernels``): region i's rows are
    ``rows[start[i]:start[i + 1]]``."""
    rows, start = [], [0]
    for name in names:
        rows += [[axis, sign, *vec] for axis, sign, vec in _glide_terms(regions.regions[name])]
        start.append(len(rows))
    return np.array(start, dtype=np.int64), np.array(rows, dtype=float).reshape(-1, 5)


def rigid_transform(region, pivot, rotation, translation, points) -> np.ndarray:
    """Positions of ``points`` moved by a rigid figure's rotation (about its pivot, with the glide
    its type couples to rotation) and translation."""
    matrix = rotation_matrix(rotation)
    pivot = np.asarray(pivot, dtype=float)
    return (np.asarray(points, dtype=float) - pivot) @ matrix.T + pivot + translation \
        + rigid_glide(region, rotation)


_GRAPHS: dict = {}


def _graph(regions: RegionDB, homes: dict, pivots: dict) -> _Graph:
    key = (id(regions), tuple(np.round(np.array([homes[n] for n in regions.names]), 9).ravel()))
    graph = _GRAPHS.get(key)
    if graph is None or graph.db is not regions:
        graph = _Graph(regions, homes, pivots)
        if len(_GRAPHS) > 16:
            _GRAPHS.clear()
        _GRAPHS[key] = graph
    return graph


def resolve_terms(terms, model, homes: dict, pivots: dict) -> tuple:
    """(state, UAL actions, rejected actions) of FACS ``terms`` by the reference resolver,
    with ``model``'s regions, macros and AU catalogue, about ``homes`` and ``pivots``."""
    actions, rejected = initialise(terms, regions=model.regions, macros=model.macros,
                                   catalog=model.aus)
    state = resolve(actions, regions=model.regions, homes=homes, pivots=pivots)
    return state, actions, rejected


def resolve(actions, *, regions: RegionDB, homes: dict, pivots: dict) -> RegionState:
    """Apply a UAL as one concurrent step from the neutral face and propagate until it is empty."""
    g = _graph(regions, homes, pivots)
    n = len(g.names)
    own = np.zeros((n, 3))
    carried = np.zeros((n, 3))
    rotation = np.zeros((n, 3))
    translation = np.zeros((n, 3))
    furrow = np.zeros(n)
    wrinkle, wrinkle_angle = np.zeros(n), np.zeros(n)
    line, line_angle = np.zeros(n), np.zeros(n)
    clipped = np.zeros(n, dtype=bool)

    moves: dict[int, dict[str, list[np.ndarray]]] = defaultdict(lambda: defaultdict(list))
    rigid_moves: dict[int, list[np.ndarray]] = defaultdict(list)
    rigid_turns: dict[int, list[np.ndarray]] = defaultdict(list)
    scalars = {"wrinkle": defaultdict(list), "line": defaultdict(list)}
    for act in actions:
        i = g.index[act.region]
        vector = np.asarray(act.vector, dtype=float)
        if act.action == "move":
            if i in g.pivots:
                rigid_moves[i].append(vector)
            else:
                moves[i][act.origin or act.source].append(vector)
        elif act.action == "rotate":
            rigid_turns[i].append(vector)
        elif act.action == "deepen":
            furrow[i] += act.amount
        else:
            scalars[act.action][i].append((act.amount, act.angle))
    clipped |= _apply_scalars(scalars["wrinkle"], wrinkle, wrinkle_angle)
    clipped |= _apply_scalars(scalars["line"], line, line_angle)

    reached: dict[str, set[int]] = defaultdict(set)
    frontier = _apply_moves(moves, own, g, reached, clipped, averaged=False)
    for target, by_origin in moves.items():
        for origin in by_origin:
            reached[origin].add(target)
    carries = _move_rigid(rigid_turns, rigid_moves, rotation, translation, g, clipped)
    for hop in range(1, g.db.max_hops + 1):
        arriving: dict[int, dict[str, list[np.ndarray]]] = defaultdict(lambda: defaultdict(list))
        deepening: dict[int, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
        for region, origin, actual in frontier:
            for target, kind, pos, neg in g.out[region]:
                if target in reached[origin] or kind == "carry":
                    continue
                if kind == "furrow":
                    deepening[target][origin].append(float(np.abs(actual) @ np.where(
                        actual > 0, pos, neg)))
                    continue
                # Every connection passes its share, however small: which regions a macro reaches
                # must not depend on its intensity, or the face would not grow monotonely with it.
                arriving[target][origin].append(
                    np.where(actual > 0, actual * pos, actual * neg) * g.flex[target])
        for target, by_origin in deepening.items():
            for origin, amounts in by_origin.items():
                furrow[target] += sum(amounts) / len(amounts)
                reached[origin].add(target)
        next_frontier = []
        if hop == 1:
            next_frontier.extend(_apply_carries(carries, carried, g, reached))
        next_frontier.extend(_apply_moves(arriving, own, g, reached, clipped, averaged=True))
        frontier = next_frontier
        if not frontier:
            break

    for i, name in enumerate(g.names):
        spec = g.db.regions[name].furrow
        if spec is not None:
            clipped[i] = not -spec.max_flatten <= furrow[i] <= spec.max_depth
            furrow[i] = np.clip(furrow[i], -spec.max_flatten, spec.max_depth)
    displacement = own + carried
    for i in g.pivots:
        displacement[i] = g.transform(i, rotation[i], translation[i], g.homes[i]) - g.homes[i]
    _furrow_follow(displacement, g)
    clipped.setflags(write=False)
    return RegionState(g.names, *(_frozen(a) for a in (displacement, own, carried, rotation,
                                                       translation, wrinkle, wrinkle_angle, line,
                                                       line_angle, furrow)), clipped)


def _apply_scalars(requests, values, angles) -> np.ndarray:
    """Sum wrinkle or line requests and clip at 1; the strongest request gives the angle."""
    hit = np.zeros(len(values), dtype=bool)
    for i, items in requests.items():
        total = sum(a for a, _ in items)
        hit[i] = total > 1.0
        values[i] = min(1.0, total)
        strongest = max(items, key=lambda item: item[0])
        angles[i] = strongest[1] if strongest[1] is not None else 0.0
    return hit


def _apply_moves(requests, own, g: _Graph, reached, clipped, *, averaged: bool):
    """Sum the moves arriving at each region, clip, and share the actual motion back per origin."""
    frontier = []
    for target in sorted(requests):
        by_origin = requests[target]
        origins = sorted(by_origin)
        parts = [sum(by_origin[o]) / (len(by_origin[o]) if averaged else 1) for o in origins]
        total = np.sum(parts, axis=0)
        wanted = own[target] + total
        new = np.clip(wanted, g.low[target], g.high[target])
        clipped[target] |= bool(np.any(new != wanted))
        actual = new - own[target]
        own[target] = new
        ratio = np.divide(actual, total, out=np.ones(3), where=np.abs(total) > 1e-12)
        for origin, part in zip(origins, parts):
            reached[origin].add(target)
            frontier.append((target, origin, part * ratio))
    return frontier


def _move_rigid(turns, moves, rotation, translation, g: _Graph, clipped):
    """Rotate and translate rigid figures (clipped); return each one's old and new transform."""
    moved = []
    for i in sorted(set(turns) | set(moves)):
        old_rotation, old_translation = rotation[i].copy(), translation[i].copy()
        turn = rotation[i] + np.sum(turns.get(i, [np.zeros(3)]), axis=0)
        shift = translation[i] + np.sum(moves.get(i, [np.zeros(3)]), axis=0)
        rotation[i] = np.clip(turn, g.rot_low[i], g.rot_high[i])
        translation[i] = np.clip(shift, g.low[i], g.high[i])
        clipped[i] = bool(np.any(rotation[i] != turn) or np.any(translation[i] != shift))
        moved.append((i, old_rotation, old_translation, rotation[i].copy(), translation[i].copy()))
    return moved


def _apply_carries(carries, carried, g: _Graph, reached):
    frontier = []
    for i, old_rot, old_trans, new_rot, new_trans in carries:
        origin = "carry:" + g.names[i]
        reached[origin].add(i)
        for target, kind, pos, neg in g.out[i]:
            if kind != "carry":
                continue
            home = g.homes[target]
            delta = g.transform(i, new_rot, new_trans, home) - g.transform(i, old_rot, old_trans,
                                                                            home)
            passed = np.where(delta > 0, delta * pos, delta * neg)
            carried[target] += passed
            reached[origin].add(target)
            frontier.append((target, origin, passed))
    return frontier


def _furrow_follow(displacement, g: _Graph) -> None:
    """A furrow's strip of skin moves with the mean of the regions that border it (paper 7.4)."""
    sources = defaultdict(list)
    for s, links in g.out.items():
        for t, kind, _, _ in links:
            if kind == "furrow":
                sources[t].append(s)
    for t, neighbours in sources.items():
        displacement[t] = displacement[neighbours].mean(axis=0)
