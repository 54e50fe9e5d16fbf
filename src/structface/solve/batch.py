"""The region solve for many frames at once, as array code (same semantics as ``ual.resolve``).

Everything that does not change per frame is precomputed once: every primitive action of every
AU channel as a unit vector per macro line; each origin's breadth-first layers over the region
graph; and, per wave, sparse operators that sum moves into regions and pass the clipped motion on
(split by sign, since factors are per direction). A frame batch then costs a few sparse products
per wave. ``tests/test_batch.py`` checks it against the reference resolver on random events.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from structface.model.directions import axis_limits, rotation_axis, rotation_limits, \
    signed_factors, unit
from structface.model.facs import AUTerm
from structface.model.macros import expand, reach, refusal
from structface.solve.ual import FaceState, macro_names, rigid_transform_batch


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


class BatchSolver:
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
        self._build_graph()
        self._build_waves()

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
        self.channel_au = np.array([au for au, _ in self.channels])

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
            if conn.kind == "blend":
                continue
            s, t = self.index[conn.source], self.index[conn.target]
            spec = conn.deepen if conn.kind == "furrow" else conn.factors
            pos, neg = signed_factors(spec, conn.side, 0.0)
            self.out[s].append((t, conn.kind, pos, neg))

    def _build_waves(self):
        """Per wave: the (origin, region) pairs reached and the operators between waves."""
        rigid = set(self.rigid)
        moves = defaultdict(set)                    # origin -> wave-0 regions
        for line in self.lines:
            if line.kind == "move" and line.region not in rigid:
                moves[line.origin].add(line.region)
        origins = sorted(moves)
        carry_sources = sorted({line.region for line in self.lines
                                if line.region in rigid and line.kind in ("move", "rotate")})
        pairs0 = [(o, r) for o in origins for r in sorted(moves[o])]
        self.pairs = [pairs0]
        self.pair_index = [{p: k for k, p in enumerate(pairs0)}]
        reached = {o: set(moves[o]) for o in origins}
        # wave-0 request operator: lines -> pairs, per axis
        rows, cols, vals = [], [], []
        for l, line in enumerate(self.lines):
            if line.kind == "move" and line.region not in rigid:
                k = self.pair_index[0][(line.origin, line.region)]
                for axis in range(3):
                    if line.vector[axis]:
                        rows.append(l)
                        cols.append(3 * k + axis)
                        vals.append(line.vector[axis])
        self.request0 = sp.csr_matrix((vals, (cols, rows)), shape=(3 * len(pairs0), len(self.lines)))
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
        self.waves = []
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
            self.waves.append({
                "frontier": len(frontier_all),
                "pairs": new_pairs,
                "move": self._pass_operator(arrivals, new_pairs, len(frontier_all), flex=True),
                "deepen": self._pass_operator(deepen, furrow_pairs, len(frontier_all), flex=False),
                "furrow_regions": np.array([t for _, t in furrow_pairs], dtype=np.int64),
                "regions": np.array([t for _, t in new_pairs], dtype=np.int64),
            })
            frontier = new_pairs
            if not new_pairs and not (hop == 1 and carry_pairs):
                break
        self.pair0_regions = np.array([r for _, r in pairs0], dtype=np.int64)
        n = len(self.names)
        self.wave0 = self._clip_plan(self.pair0_regions, n)
        for wave in self.waves:
            wave["clip"] = self._clip_plan(wave["regions"], n)
            wave["furrow_sum"] = self._sum_operator(wave["furrow_regions"], n)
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
        self.carry_pair_count = len(carry_pairs)
        furrow_src = defaultdict(list)
        for s, links in self.out.items():
            for t, kind, _, _ in links:
                if kind == "furrow":
                    furrow_src[t].append(s)
        self.furrow_follow = furrow_src

    def _clip_plan(self, pair_regions, n):
        """Static index work for one wave's clipping: which rows, which pairs."""
        regions = np.unique(pair_regions)
        rows = 3 * np.repeat(regions, 3) + np.tile(np.arange(3), len(regions))
        pair_rows = 3 * np.repeat(pair_regions, 3) + np.tile(np.arange(3), len(pair_regions))
        return {"sum": self._sum_operator(pair_regions, n), "regions": regions, "rows": rows,
                "pair_rows": pair_rows, "low": self.low.reshape(-1, 1)[rows],
                "high": self.high.reshape(-1, 1)[rows], "empty": not len(pair_regions)}

    @staticmethod
    def _sum_operator(pair_regions, n):
        """(3n x 3P): the sum of the pairs' vectors in each region, per axis."""
        p = len(pair_regions)
        rows = (3 * np.repeat(pair_regions, 3) + np.tile(np.arange(3), p))
        cols = np.arange(3 * p)
        return sp.csr_matrix((np.ones(3 * p), (rows, cols)), shape=(3 * n, 3 * p))

    def _pass_operator(self, groups, targets, n_from, *, flex):
        """Sparse (3*n_from) x (3*len(targets)) operators for positive and negative parts."""
        pos_r, pos_c, pos_v, neg_r, neg_c, neg_v = [], [], [], [], [], []
        for j, key in enumerate(targets):
            items = groups[key]
            weight = 1.0 / len(items) * (self.flex[key[1]] if flex else 1.0)
            for k, pos, neg in items:
                for axis in range(3):
                    if pos[axis]:
                        pos_r.append(3 * k + axis)
                        pos_c.append(3 * j + axis)
                        pos_v.append(pos[axis] * weight)
                    if neg[axis]:
                        neg_r.append(3 * k + axis)
                        neg_c.append(3 * j + axis)
                        neg_v.append(neg[axis] * weight)
        shape = (3 * len(targets), 3 * n_from)          # applied as operator @ (3*n_from, F)
        return (sp.csr_matrix((pos_v, (pos_c, pos_r)), shape=shape),
                sp.csr_matrix((neg_v, (neg_c, neg_r)), shape=shape))

    # ------------------------------------------------------------------------------ solve
    def intensities(self, frames, catalog) -> np.ndarray:
        """(F, C) channel intensities from frames given as lists of AUTerm."""
        out = np.zeros((len(frames), len(self.channels)))
        for f, terms in enumerate(frames):
            for term in terms:
                side = term.side if term.side in ("L", "R", "T", "B") else None
                out[f, self.channel_index[(term.au, side)]] += term.intensity(catalog)
        return np.minimum(out, 1.0)

    def line_amounts(self, intensity: np.ndarray, catalog) -> np.ndarray:
        """(F, L) amount of every line: amount x the AU's curve x the line's gate."""
        f = intensity.shape[0]
        gains = np.empty_like(intensity)
        for c, (au, _) in enumerate(self.channels):
            curve = catalog.aus[au].curve
            s = intensity[:, c]
            if curve:
                xs = [0.0] + [x for x, _ in curve]
                ys = [0.0] + [y for _, y in curve]
                gains[:, c] = np.interp(s, xs, ys)
            else:
                gains[:, c] = s
        ch, amount, above = self.line_channel, self.line_amount, self.line_above
        s = intensity[:, ch]
        ramp = np.where(above[None] <= 0, 1.0,
                        np.clip((s - above[None]) / np.maximum(1 - above[None], 1e-12), 0, 1))
        values = amount[None] * gains[:, ch] * ramp
        return np.where(s > 0, values, 0.0).reshape(f, -1)

    def solve(self, intensity: np.ndarray, catalog) -> dict:
        """Region state arrays for frames of channel intensities (F, C).

        Frames that no limit can touch and that move no rigid figure take the linear fast path
        (exact there: the resolution is linear until something clips); the others take the full
        wave-by-wave path."""
        L = self.line_amounts(np.asarray(intensity, dtype=float), catalog)
        fast, rigid = self._linear_frames(L)
        if not fast.any():
            return self.solve_lines(L)
        out = self._solve_linear(L[fast], *(a[fast] if a.shape[0] == L.shape[0] else a[:, fast]
                                            for a in rigid))
        if not fast.all():
            slow = self.solve_lines(L[~fast])
            merged = {}
            for key, value in out.items():
                full = np.empty((L.shape[0],) + value.shape[1:], dtype=value.dtype)
                full[fast] = value
                full[~fast] = slow[key]
                merged[key] = full
            out = merged
        return out

    # the linear fast path ----------------------------------------------------------------
    def _linear_setup(self):
        """Responses to each line alone and to each carried vector alone, at amounts too small
        to clip anything: below every limit the resolution is linear in both."""
        epsilon = 1e-3
        count, carries = len(self.lines), 3 * len(self.carry_targets)
        probe = np.eye(count) * epsilon
        probe[self.rigid_lines] = 0.0                  # rigid motion enters as exact carries
        lines = self.solve_lines(probe, record=True, inject=np.zeros((carries, count)))
        carry = self.solve_lines(np.zeros((carries, count)), record=True,
                                 inject=np.eye(carries) * epsilon)

        def responses(result, columns):
            steps = result["_waves"]
            deltas = [steps[0]] + [b - a for a, b in zip(steps, steps[1:])]
            own = result["own"].reshape(columns, -1).T / epsilon
            pos = sum(np.maximum(d, 0.0) for d in deltas) / epsilon
            neg = sum(np.minimum(d, 0.0) for d in deltas) / epsilon
            fronts = [f / epsilon for f in result["_frontiers"]]
            return own, pos, neg, fronts

        own_l, pos_l, neg_l, fronts_l = responses(lines, count)
        own_c, pos_c, neg_c, fronts_c = responses(carry, carries)
        self.lin_own, self.lin_pos, self.lin_neg = (sp.csr_matrix(own_l), sp.csr_matrix(pos_l),
                                                    sp.csr_matrix(neg_l))
        self.carry_own, self.carry_pos, self.carry_neg = own_c, pos_c, neg_c
        self.lin_frontiers = [sp.csr_matrix(f) for f in fronts_l]
        self.carry_frontiers = fronts_c
        self.lin_high = self.high.reshape(-1, 1)
        self.lin_low = self.low.reshape(-1, 1)

    def _rigid(self, L: np.ndarray):
        """Rotations and translations of the rigid figures (clipped), and (F, regions) flags of
        which figures clipped."""
        F, n = L.shape[0], len(self.names)
        rotation = np.zeros((F, n, 3))
        translation = np.zeros((F, n, 3))
        for l in self.rigid_lines:
            target = rotation if self.lines[l].kind == "rotate" else translation
            target[:, self.lines[l].region] += L[:, l, None] * self.lines[l].vector[None]
        hit = np.zeros((F, n), dtype=bool)
        for i in self.rigid:
            turn, shift = rotation[:, i].copy(), translation[:, i].copy()
            rotation[:, i] = np.clip(turn, self.rot_low[i], self.rot_high[i])
            translation[:, i] = np.clip(shift, self.low[i], self.high[i])
            hit[:, i] = np.any(rotation[:, i] != turn, axis=1) | \
                np.any(translation[:, i] != shift, axis=1)
        return rotation, translation, hit

    def _linear_frames(self, L: np.ndarray):
        """Which frames the linear path computes exactly, with their rigid motion and carries."""
        if not hasattr(self, "lin_own"):
            self._linear_setup()
        rotation, translation, hit = self._rigid(L)
        carried = np.zeros((L.shape[0], len(self.names), 3))
        c = self._carries(rotation, translation, carried).reshape(L.shape[0], -1).T
        sparse = sp.csr_matrix(L.T)
        plus, minus = np.maximum(c, 0.0), np.minimum(c, 0.0)
        up = np.asarray((self.lin_pos @ sparse).todense()) + self.carry_pos @ plus \
            + self.carry_neg @ minus
        down = np.asarray((self.lin_neg @ sparse).todense()) + self.carry_pos @ minus \
            + self.carry_neg @ plus
        ok = ~hit.any(axis=1) & np.all((up <= self.lin_high + 1e-12) & (down >= self.lin_low - 1e-12), axis=0)
        return ok, (rotation, translation, carried, c)

    def _solve_linear(self, L, rotation, translation, carried, c) -> dict:
        F, n = L.shape[0], len(self.names)
        sparse = sp.csr_matrix(L.T)
        own = (np.asarray((self.lin_own @ sparse).todense()) + self.carry_own @ c).T.reshape(F, n, 3)
        scalars = self._scalars(L)
        # furrows deepen by the absolute motion at each edge: exact, from the linear frontiers
        furrow = np.zeros((F, n))
        np.add.at(furrow, (slice(None), self.deepen_regions), L[:, self.deepen_lines])
        for wave, lin, car in zip(self.waves, self.lin_frontiers, self.carry_frontiers):
            dpos, dneg = wave["deepen"]
            if not dpos.shape[0]:
                continue
            frontier = np.asarray((lin @ sparse).todense()) + car @ c
            deep = wave["furrow_sum"] @ (dpos @ np.maximum(frontier, 0.0)
                                         - dneg @ np.minimum(frontier, 0.0))
            furrow += deep.reshape(n, 3, F).sum(axis=1).T
        clipped = scalars.pop("clipped")
        return self._finish(own, carried, rotation, translation, furrow, clipped, scalars)

    def _finish(self, own, carried, rotation, translation, furrow, clipped, scalars) -> dict:
        """Clip furrow depths, place the rigid figures' homes, let furrow strips follow."""
        for i, name in enumerate(self.names):
            spec = self.db.regions[name].furrow
            if spec is not None:
                clipped[:, i] |= (furrow[:, i] < -spec.max_flatten) | (furrow[:, i] > spec.max_depth)
                furrow[:, i] = np.clip(furrow[:, i], -spec.max_flatten, spec.max_depth)
        displacement = own + carried
        for i in self.rigid:
            home = self.homes[i]
            displacement[:, i] = self._transform(i, rotation[:, i], translation[:, i], home) - home
        for t, sources in self.furrow_follow.items():
            displacement[:, t] = displacement[:, sources].mean(axis=1)
        return {"displacement": displacement, "own": own, "carried": carried,
                "rotation": rotation, "translation": translation, "furrow": furrow,
                "clipped": clipped, **scalars}

    def _scalars(self, L: np.ndarray) -> dict:
        F, n = L.shape[0], len(self.names)
        clipped = np.zeros((F, n), dtype=bool)
        wrinkle, line_s = np.zeros((F, n)), np.zeros((F, n))
        w_angle, l_angle = np.zeros((F, n)), np.zeros((F, n))
        for kind, values, angles in (("wrinkle", wrinkle, w_angle), ("line", line_s, l_angle)):
            for r, mine, line_angles in self.scalar_groups[kind]:
                amounts = L[:, mine]
                total = amounts.sum(axis=1)
                clipped[:, r] |= total > 1.0
                values[:, r] = np.minimum(1.0, total)
                angles[:, r] = np.where(total > 0, line_angles[np.argmax(amounts, axis=1)], 0.0)
        return {"wrinkle": wrinkle, "wrinkle_angle": w_angle, "line": line_s,
                "line_angle": l_angle, "clipped": clipped}

    def solve_lines(self, L: np.ndarray, *, record: bool = False,
                    inject: np.ndarray | None = None) -> dict:
        """The full wave-by-wave resolution for (F, lines) line amounts. ``inject`` (3C, F)
        replaces the carried motion (for probing the linear responses)."""
        F, n = L.shape[0], len(self.names)
        carried = np.zeros((F, n, 3))
        furrow = np.zeros((F, n))
        scalars = self._scalars(L)
        clipped = scalars.pop("clipped")
        recorded, frontiers = [], []
        np.add.at(furrow, (slice(None), self.deepen_regions), L[:, self.deepen_lines])
        rotation, translation, rigid_hit = self._rigid(L)
        clipped |= rigid_hit
        # waves, in (3 x pairs, frames) layout: sparse operators on the left
        own_t = np.zeros((3 * n, F))
        clipped_t = np.zeros((n, F), dtype=bool)
        values = self.request0 @ L.T if self.request0.shape[0] else np.zeros((0, F))
        actual = self._clip_wave(values, self.wave0, own_t, clipped_t)
        if record:
            recorded.append(own_t.copy())
        carries = self._carries(rotation, translation, carried).reshape(F, -1).T \
            if inject is None else inject
        furrow_t = np.zeros((n, F))
        for w, wave in enumerate(self.waves):
            frontier = np.concatenate([actual, carries], axis=0) if w == 1 else actual
            if record:
                frontiers.append(frontier.copy())
            pos_op, neg_op = wave["move"]
            plus, minus = np.maximum(frontier, 0.0), np.minimum(frontier, 0.0)
            arriving = pos_op @ plus + neg_op @ minus
            dpos, dneg = wave["deepen"]
            if dpos.shape[0]:
                deep = wave["furrow_sum"] @ (dpos @ plus - dneg @ minus)
                furrow_t += deep.reshape(n, 3, F).sum(axis=1)
            actual = self._clip_wave(arriving, wave["clip"], own_t, clipped_t)
            if record:
                recorded.append(own_t.copy())
        own = own_t.reshape(n, 3, F).transpose(2, 0, 1).copy()
        clipped |= clipped_t.T
        furrow += furrow_t.T
        out = self._finish(own, carried, rotation, translation, furrow, clipped, scalars)
        if record:
            out["_waves"] = recorded
            out["_frontiers"] = frontiers
        return out

    @staticmethod
    def _clip_wave(values, plan, own, clipped):
        """Sum the pairs' moves per region, clip, and share the actual motion back.

        ``values`` is (3P, F); ``own`` (3n, F) is updated in place."""
        if plan["empty"]:
            return values
        rows = plan["rows"]
        total = (plan["sum"] @ values)[rows]
        wanted = own[rows] + total
        new = np.clip(wanted, plan["low"], plan["high"])
        clipped[plan["regions"]] |= np.any((new != wanted).reshape(-1, 3, values.shape[1]),
                                           axis=1)
        actual_total = new - own[rows]
        own[rows] = new
        ratio = np.ones_like(total)
        np.divide(actual_total, total, out=ratio, where=np.abs(total) > 1e-12)
        full = np.ones((own.shape[0], values.shape[1]))
        full[rows] = ratio
        return values * full[plan["pair_rows"]]

    def _transform(self, i, rotation, translation, points):
        return rigid_transform_batch(self.db.regions[self.names[i]], self.pivot[i], rotation,
                                     translation, points)

    def _carries(self, rotation, translation, carried):
        F = rotation.shape[0]
        out = np.zeros((F, len(self.carry_targets), 3))
        for k, (i, t, pos, neg) in enumerate(self.carry_targets):
            home = self.homes[t]
            delta = self._transform(i, rotation[:, i], translation[:, i], home) - home
            passed = np.where(delta > 0, delta * pos, delta * neg)
            carried[:, t] += passed
            out[:, k] = passed
        return out

    def states(self, arrays: dict) -> list[FaceState]:
        out = []
        for f in range(arrays["displacement"].shape[0]):
            values = {}
            for key, array in arrays.items():
                a = np.ascontiguousarray(array[f])
                a.setflags(write=False)
                values[key] = a
            out.append(FaceState(self.names, **values))
        return out


_SOLVERS: dict = {}


def solver_for(model, homes, pivots) -> BatchSolver:
    """A BatchSolver for a model and a face's homes (kept for reuse)."""
    key = (id(model), tuple(np.round(np.array([homes[n] for n in model.regions.names]), 6).ravel()))
    solver = _SOLVERS.get(key)
    if solver is None or solver.db is not model.regions:
        solver = BatchSolver(model.regions, model.macros, model.aus, homes, pivots)
        if len(_SOLVERS) > 8:
            _SOLVERS.clear()
        _SOLVERS[key] = solver
    return solver
