"""The region solve for many frames at once, as array code (same semantics as ``ual.resolve``).

Everything that does not change per frame is precomputed once: every primitive action of every
AU channel as a unit vector per macro line; each origin's breadth-first layers over the region
graph; and, per wave, scatter operators (flat CSR arrays) that pass each pair's clipped motion on
to the next pairs, with a factor per sign since factors are per direction. The compiled loop
(``solve.kernels.resolve_waves``) then touches only the pairs that move in each frame; the rigid
figures, their carries, the scalars and the furrow strips are compiled loops over frames too
(``kernels.rigid_frames``, ``carry_frames``, ``frame_scalars``, ``finish_frames``), so that a
batch of frames costs a few kernel calls however few it has. ``tests/solve/test_frames.py``
checks it against the reference resolver on random events.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

import numpy as np

from structface.model.directions import axis_limits, rotation_axis, rotation_limits, \
    signed_factors, unit
from structface.model.facs import AUTerm
from structface.model.macros import expand, reach, refusal
from structface.solve.kernels import carry_frames, finish_frames, frame_scalars, line_amounts, \
    resolve_waves, rigid_frames
from structface.solve.ual import RegionState, frame_states, glide_table, macro_names


@dataclass(frozen=True)
class Line:
    channel: int
    origin: str
    region: int
    kind: str                      # move, rotate, deepen, wrinkle, line
    vector: np.ndarray             # (3,) per unit amount
    amount: float
    above: float
    angle: float


class FrameSolver:
    """Resolve frames of AU channel intensities into region states."""

    def __init__(self, regions, macros, catalog, homes, pivots):
        self.db = regions
        self.names = regions.names
        n = len(self.names)
        self.index = {name: i for i, name in enumerate(self.names)}
        self.homes = np.array([homes[name] for name in self.names], dtype=float)
        self.channels: list[tuple[int, str | None]] = []
        self.lines: list[Line] = []
        self._build_channels(macros, catalog)
        self.low, self.high = np.zeros((n, 3)), np.zeros((n, 3))
        self.rot_low, self.rot_high = np.zeros((n, 3)), np.zeros((n, 3))
        self.flex = np.array([regions.regions[m].flexibility for m in self.names])
        for i, name in enumerate(self.names):
            region = regions.regions[name]
            self.low[i], self.high[i] = axis_limits(region.max_motion, region.side)
            if region.rigid is not None:
                self.rot_low[i], self.rot_high[i] = rotation_limits(region.rigid.max_rotation,
                                                                    region.side)
        self.rigid = [i for i, m in enumerate(self.names) if regions.regions[m].is_rigid]
        self.pivot = {i: np.asarray(pivots[self.names[i]], dtype=float) for i in self.rigid}
        kinds = np.array([l.kind for l in self.lines])
        on_rigid = np.isin([l.region for l in self.lines], self.rigid)
        self.rigid_lines = np.flatnonzero((kinds == "rotate") | ((kinds == "move") & on_rigid))
        self.deepen_lines = np.flatnonzero(kinds == "deepen")
        self.deepen_regions = np.array([self.lines[l].region for l in self.deepen_lines],
                                       dtype=np.int64)
        self.curves = self._curve_tables(catalog)
        self._build_graph()
        self._build_waves()
        self._build_kernel_tables()

    # ------------------------------------------------------------------------------ set-up
    def _build_channels(self, macros, catalog):
        for code, info in sorted(catalog.aus.items()):
            sides = ([None] if info.bilateral else []) + (["L", "R"] if info.unilateral else []) \
                + (["T", "B"] if info.lips else [])
            for side in sides:
                term = AUTerm(code, side)
                try:
                    names = macro_names(term, macros)
                except Exception:
                    continue
                c = len(self.channels)
                self.channels.append((code, side))
                for name in names:
                    for prim in expand(macros, name, self.db):
                        region = self.db.regions[prim.region]
                        if refusal(region, prim.primitive, prim.direction) is not None:
                            continue
                        origin = name if prim.above <= 0 else f"{name}>{prim.above:g}"
                        self.lines.extend(self._lines_for(c, origin, prim, region))
        self.channel_index = {ch: i for i, ch in enumerate(self.channels)}

    def _curve_tables(self, catalog):
        """Each channel's intensity curve as padded knot arrays for ``kernels.line_amounts``."""
        curves = [catalog.aus[au].curve or [] for au, _ in self.channels]
        width = max([len(c) for c in curves] + [1])
        xs, ys = np.zeros((len(curves), width)), np.zeros((len(curves), width))
        for c, curve in enumerate(curves):
            for j, (x, y) in enumerate(curve):
                xs[c, j], ys[c, j] = x, y
        return xs, ys, np.array([len(c) for c in curves], dtype=np.int64)

    def _lines_for(self, c, origin, prim, region):
        i = self.index[region.name]
        zero = np.zeros(3)
        angle = prim.angle if prim.angle is not None else 0.0
        if prim.primitive in ("wrinkle", "line"):
            capacity = region.wrinkle_capacity if prim.primitive == "wrinkle" else region.line_capacity
            return [Line(c, origin, i, prim.primitive, zero, prim.amount * capacity, prim.above,
                         angle)]
        if prim.primitive == "furrow" and region.furrow is not None:
            return [Line(c, origin, i, "deepen", zero, prim.amount * region.furrow.max_depth,
                         prim.above, angle)]
        if prim.primitive == "rotate":
            axis, sign = rotation_axis(prim.direction, region.side)
            low, high = rotation_limits(region.rigid.max_rotation, region.side)
            limit = high[axis] if sign > 0 else -low[axis]
            vector = np.zeros(3)
            vector[axis] = sign * limit
            return [Line(c, origin, i, "rotate", vector, prim.amount, prim.above, angle)]
        directions = (prim.direction,) if prim.primitive == "move" else region.primitives[prim.primitive]
        low, high = axis_limits(region.max_motion, region.side)
        out = []
        for direction in directions:
            u = unit(direction, region.side)
            out.append(Line(c, origin, i, "move", u * reach(u, low, high), prim.amount,
                            prim.above, angle))
        return out

    def _build_graph(self):
        self.out = defaultdict(list)
        for conn in self.db.connections:
            if not conn.passes_motion:
                continue
            s, t = self.index[conn.source], self.index[conn.target]
            spec = conn.deepen if conn.kind == "furrow" else conn.factors
            pos, neg = signed_factors(spec, conn.side, 0.0)
            self.out[s].append((t, conn.kind, pos, neg))

    def _build_waves(self):
        """Per wave: the (origin, region) pairs reached and the operators between waves."""
        rigid = set(self.rigid)
        first = defaultdict(set)                    # origin -> wave-0 regions
        for line in self.lines:
            if line.kind == "move" and line.region not in rigid:
                first[line.origin].add(line.region)
        origins = sorted(first)
        carry_sources = sorted({line.region for line in self.lines
                                if line.region in rigid and line.kind in ("move", "rotate")})
        pairs0 = [(o, r) for o in origins for r in sorted(first[o])]
        pair_index0 = {p: k for k, p in enumerate(pairs0)}
        reached = {o: set(first[o]) for o in origins}
        requests = []                                # wave 0: each line's vector into its pair
        for l, line in enumerate(self.lines):
            if line.kind == "move" and line.region not in rigid:
                k = pair_index0[(line.origin, line.region)]
                requests += [(l, 3 * k + axis, line.vector[axis], line.vector[axis])
                             for axis in range(3) if line.vector[axis]]
        self.request0 = _scatter(requests, len(self.lines))
        stages = [np.array([r for _, r in pairs0], dtype=np.int64)]
        moves, deepens = [], []                      # per wave: (entries, source count)
        # carries from rigid figures (hop 1)
        self.carry_targets = []                      # (rigid index, target, pos, neg)
        carry_pairs = []
        for i in carry_sources:
            origin = "carry:" + self.names[i]
            reached[origin] = {i}
            for t, kind, pos, neg in self.out[i]:
                if kind == "carry":
                    self.carry_targets.append((i, t, pos, neg))
                    carry_pairs.append((origin, t))
                    reached[origin].add(t)
        self._group_carries()
        frontier = pairs0
        for hop in range(1, self.db.max_hops + 1):
            arrivals = defaultdict(list)             # (origin, target) -> [(from pair, pos, neg)]
            deepen = defaultdict(list)
            extra = carry_pairs if hop == 2 else []     # carried at hop 1, passing on from hop 2
            frontier_all = list(frontier) + extra
            for k, (o, r) in enumerate(frontier_all):
                for t, kind, pos, neg in self.out[r]:
                    if kind == "carry" or t in reached[o]:
                        continue
                    (deepen if kind == "furrow" else arrivals)[(o, t)].append((k, pos, neg))
            new_pairs = sorted(arrivals)
            furrow_pairs = sorted(deepen)
            for o, t in new_pairs + furrow_pairs:
                reached[o].add(t)
            moves.append((self._pass_entries(arrivals, new_pairs), 3 * len(frontier_all)))
            deepens.append((self._deepen_entries(deepen, furrow_pairs), 3 * len(frontier_all)))
            stages.append(np.array([t for _, t in new_pairs], dtype=np.int64))
            frontier = new_pairs
            if not new_pairs and not (hop == 1 and carry_pairs):
                break
        self.moves, self.move_base = _concatenated(moves)
        self.deepens, self.deepen_base = _concatenated(deepens)
        self.stage_rows = np.concatenate([3 * np.repeat(r, 3) + np.tile(np.arange(3), len(r))
                                          for r in stages]).astype(np.int64)
        self.stage_offsets = np.cumsum([0] + [3 * len(r) for r in stages]).astype(np.int64)
        # scalar (wrinkle, line) lines grouped per region, once
        self.scalar_groups = {}
        for kind in ("wrinkle", "line"):
            groups = defaultdict(list)
            for l, line in enumerate(self.lines):
                if line.kind == kind:
                    groups[line.region].append(l)
            self.scalar_groups[kind] = [(r, np.array(ids), np.array([self.lines[i].angle
                                                                     for i in ids]))
                                        for r, ids in sorted(groups.items())]
        self.line_channel = np.array([l.channel for l in self.lines], dtype=np.int64)
        self.line_amount = np.array([l.amount for l in self.lines])
        self.line_above = np.array([l.above for l in self.lines])
        furrow_src = defaultdict(list)
        for s, links in self.out.items():
            for t, kind, _, _ in links:
                if kind == "furrow":
                    furrow_src[t].append(s)
        self.furrow_follow = furrow_src
        furrows = [(i, self.db.regions[m].furrow) for i, m in enumerate(self.names)
                   if self.db.regions[m].furrow is not None]
        self.furrow_ids = np.array([i for i, _ in furrows], dtype=np.int64)
        self.furrow_low = np.array([-spec.max_flatten for _, spec in furrows])
        self.furrow_high = np.array([spec.max_depth for _, spec in furrows])

    def _build_kernel_tables(self):
        """The rigid figures, scalars, carries and furrow strips as flat arrays for the
        compiled per-frame steps (``solve.kernels``)."""
        n = len(self.names)
        self.pivots = np.zeros((n, 3))
        for i, pivot in self.pivot.items():
            self.pivots[i] = pivot
        self.glide_start, self.glide = glide_table(self.db, self.names)
        self.motion_table = (self.pivots, self.glide_start, self.glide)
        self.rigid_ids = np.array(self.rigid, dtype=np.int64)
        rigid_lines = [self.lines[l] for l in self.rigid_lines]
        self.rigid_line_table = (np.asarray(self.rigid_lines, dtype=np.int64),
                                 np.array([l.region for l in rigid_lines], dtype=np.int64),
                                 np.array([l.kind == "rotate" for l in rigid_lines], dtype=bool),
                                 np.array([l.vector for l in rigid_lines]).reshape(-1, 3))
        self.scalar_tables = {kind: _groups_table(groups)
                              for kind, groups in self.scalar_groups.items()}
        groups = self.carry_groups
        self.carry_table = (
            np.array([i for i, *_ in groups], dtype=np.int64),
            np.cumsum([0] + [len(t) for _, _, t, _, _ in groups]).astype(np.int64),
            np.concatenate([s for _, s, _, _, _ in groups] + [np.zeros(0, np.int64)]),
            np.concatenate([t for _, _, t, _, _ in groups] + [np.zeros(0, np.int64)]),
            np.concatenate([p for *_, p, _ in groups] + [np.zeros((0, 3))]).reshape(-1, 3),
            np.concatenate([q for *_, q in groups] + [np.zeros((0, 3))]).reshape(-1, 3))
        follow = list(self.furrow_follow.items())
        self.follow_table = (np.array([t for t, _ in follow], dtype=np.int64),
                             np.cumsum([0] + [len(s) for _, s in follow]).astype(np.int64),
                             np.array([x for _, s in follow for x in s], dtype=np.int64))
        self.furrow_table = (self.furrow_ids, self.furrow_low, self.furrow_high)

    def _group_carries(self):
        """Carry targets grouped by the rigid figure they ride on, with their frontier slots."""
        groups = defaultdict(list)
        for k, (i, t, pos, neg) in enumerate(self.carry_targets):
            groups[i].append((k, t, pos, neg))
        self.carry_groups = []
        for i, items in sorted(groups.items()):
            targets = np.array([t for _, t, _, _ in items], dtype=np.int64)
            if len(set(targets.tolist())) != len(targets):
                raise ValueError(f"region {self.names[i]!r} carries a region twice")
            self.carry_groups.append((i, np.array([k for k, _, _, _ in items], dtype=np.int64),
                                      targets, np.array([p for _, _, p, _ in items]),
                                      np.array([q for _, _, _, q in items])))

    def _pass_entries(self, groups, targets):
        """Scatter entries from a wave's frontier entries (3 per pair) to its new pairs' entries:
        positive and negative factors, each arrival's share of its parallel paths, and the
        target's flexibility."""
        entries = []
        for j, key in enumerate(targets):
            items = groups[key]
            weight = self.flex[key[1]] / len(items)
            for k, pos, neg in items:
                entries += [(3 * k + axis, 3 * j + axis, pos[axis] * weight, neg[axis] * weight)
                            for axis in range(3) if pos[axis] or neg[axis]]
        return entries

    @staticmethod
    def _deepen_entries(groups, targets):
        """Scatter entries from a wave's frontier entries to furrow depths: each furrow deepens
        by the absolute motion arriving at it (the factors' signs say which way is deeper)."""
        entries = []
        for key in targets:
            items = groups[key]
            for k, pos, neg in items:
                entries += [(3 * k + axis, key[1], pos[axis] / len(items), -neg[axis] / len(items))
                            for axis in range(3) if pos[axis] or neg[axis]]
        return entries

    # ------------------------------------------------------------------------------ solve
    def intensities(self, frames, catalog) -> np.ndarray:
        """(F, C) channel intensities from frames given as lists of AUTerm (a U term, a side
        left unspecified, moves nothing: ``ual.macro_names``)."""
        out = np.zeros((len(frames), len(self.channels)))
        for f, terms in enumerate(frames):
            for term in terms:
                if term.side == "U":
                    continue
                side = term.side if term.side in ("L", "R", "T", "B") else None
                out[f, self.channel_index[(term.au, side)]] += term.intensity(catalog)
        return np.minimum(out, 1.0)

    def line_amounts(self, intensity: np.ndarray) -> np.ndarray:
        """(F, L) amount of every line: amount x the AU's curve x the line's gate."""
        return line_amounts(np.ascontiguousarray(intensity, dtype=float), *self.curves,
                            self.line_channel, self.line_amount, self.line_above)

    def solve(self, intensity: np.ndarray) -> dict:
        """Region state arrays for frames of channel intensities (F, C)."""
        return self.solve_lines(self.line_amounts(intensity))

    def solve_lines(self, L: np.ndarray) -> dict:
        """The wave-by-wave resolution for (F, lines) line amounts."""
        L = np.ascontiguousarray(L, dtype=float)
        F, n = L.shape[0], len(self.names)
        clipped = np.zeros((F, n), dtype=bool)
        scalars = {}
        for kind, angle in (("wrinkle", "wrinkle_angle"), ("line", "line_angle")):
            scalars[kind], scalars[angle] = np.zeros((F, n)), np.zeros((F, n))
            frame_scalars(L, self.scalar_tables[kind], clipped, scalars[kind], scalars[angle])
        furrow = np.zeros((F, n))
        np.add.at(furrow, (slice(None), self.deepen_regions), L[:, self.deepen_lines])
        rotation, translation = np.zeros((F, n, 3)), np.zeros((F, n, 3))
        rigid_frames(L, self.rigid_line_table, self.rigid_ids, self.rot_low, self.rot_high,
                     self.low, self.high, rotation, translation, clipped)
        carried, carries = self._carries(rotation, translation)
        own = np.zeros((F, 3 * n))
        resolve_waves(L, carries, 1, self.request0, self.moves, self.move_base, self.deepens,
                      self.deepen_base, self.stage_rows, self.stage_offsets, self.low.ravel(),
                      self.high.ravel(), own, clipped, furrow)
        own = own.reshape(F, n, 3)
        displacement = finish_frames(own, carried, rotation, translation, furrow, clipped,
                                     self.furrow_table, self.rigid_ids, self.homes, self.pivots,
                                     self.glide_start, self.glide, self.follow_table)
        return {"displacement": displacement, "own": own, "carried": carried,
                "rotation": rotation, "translation": translation, "furrow": furrow,
                "clipped": clipped, **scalars}

    def carried(self, rotation, translation) -> np.ndarray:
        """(F, R, 3): the motion the rigid figures, turned and moved so, carry to each region
        (the second part of ``solve``'s displacement), as it is at the region's home."""
        return self._carries(np.asarray(rotation, dtype=float),
                             np.asarray(translation, dtype=float))[0]

    def recarried(self, arrays: dict) -> dict:
        """``arrays`` whose displacement, rotation and translation were changed together (the
        animation's lag), with ``carried`` and ``own`` made to fit them again: the carried
        part from the figures' new pose, and the rest of the displacement as the own part."""
        out = dict(arrays)
        out["carried"] = self.carried(arrays["rotation"], arrays["translation"])
        out["own"] = np.asarray(arrays["displacement"], dtype=float) - out["carried"]
        return out

    def _carries(self, rotation, translation):
        """What the rigid figures carry: (F, n, 3) per region and (F, 3 x carry pairs) as the
        second wave's extra frontier. Only frames where a figure moves are transformed."""
        F = rotation.shape[0]
        carried = np.zeros((F, len(self.names), 3))
        out = np.zeros((F, 3 * len(self.carry_targets)))
        carry_frames(np.ascontiguousarray(rotation), np.ascontiguousarray(translation),
                     self.carry_table, self.homes, self.pivots, self.glide_start, self.glide,
                     carried, out)
        return carried, out

    def states(self, arrays: dict) -> list[RegionState]:
        return frame_states(self.names, arrays)


_SOLVERS: dict = {}


def homes_key(model, homes) -> tuple:
    """What keeps a face's derived tables apart: the model and the face's region homes."""
    return (id(model), tuple(np.round(np.array([homes[n] for n in model.regions.names]), 6)
                             .ravel()))


def solver_for(model, homes, pivots) -> FrameSolver:
    """A FrameSolver for a model and a face's homes (kept for reuse)."""
    key = homes_key(model, homes)
    solver = _SOLVERS.get(key)
    if solver is None or solver.db is not model.regions:
        solver = FrameSolver(model.regions, model.macros, model.aus, homes, pivots)
        if len(_SOLVERS) > 8:
            _SOLVERS.clear()
        _SOLVERS[key] = solver
    return solver


def _scatter(entries, sources):
    """(start, target, positive, negative) arrays for ``kernels.resolve_waves`` from
    (source, target, positive factor, negative factor) entries, grouped by source."""
    entries = sorted(entries, key=lambda e: e[0])
    source = np.array([e[0] for e in entries], dtype=np.int64)
    start = np.searchsorted(source, np.arange(sources + 1)).astype(np.int64)
    return (start, np.array([e[1] for e in entries], dtype=np.int64),
            np.array([e[2] for e in entries], dtype=float),
            np.array([e[3] for e in entries], dtype=float))


def _groups_table(groups):
    """(region, start, lines, line angles) arrays for ``kernels.frame_scalars`` from
    (region, line ids, line angles) groups."""
    return (np.array([r for r, _, _ in groups], dtype=np.int64),
            np.cumsum([0] + [len(ids) for _, ids, _ in groups]).astype(np.int64),
            np.concatenate([ids for _, ids, _ in groups] + [np.zeros(0)]).astype(np.int64),
            np.concatenate([a for _, _, a in groups] + [np.zeros(0)]).astype(float))


def _concatenated(operators):
    """One scatter operator over the source entries of several, with each one's first source."""
    entries, bases, base = [], [], 0
    for items, sources in operators:
        bases.append(base)
        entries += [(base + source, t, p, q) for source, t, p, q in items]
        base += sources
    return _scatter(entries, base), np.array(bases, dtype=np.int64)
