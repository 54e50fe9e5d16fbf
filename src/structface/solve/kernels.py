"""Compiled inner loops of the batch region solve (``solve.frames``), frames-major.

Each wave of the resolution is a scatter of the moving pairs' motion along the region graph
(skipping pairs that do not move: a frame usually engages a small part of the face) and a clip
of the summed motion at every region's limits. The operators are plain arrays built once by
``FrameSolver``; these loops only read them.
"""

from __future__ import annotations

import numpy as np
from structface.compiled import njit


@njit(cache=True, nogil=True)
def resolve_waves(L, carries, carry_wave, request, moves, move_base, deepens, deepen_base,
                  stage_rows, stage_offsets, low, high, own, clipped, furrow):
    """The propagation of every frame, wave by wave, touching only what moves.

    ``request`` scatters line amounts into the first stage's pair entries; ``moves`` and
    ``deepens`` scatter wave w's frontier (stage w's actual motion, and at ``carry_wave`` the
    carried motion after it; source entries from ``move_base[w]``, ``deepen_base[w]``) into
    stage w + 1's entries and into furrow depths. Each operator is (start, target, positive,
    negative) over its source entries; ``stage_rows`` gives each
    stage entry its region row (3 x region + axis). ``own`` (F, 3n), ``clipped`` (F, n) and
    ``furrow`` (F, n) are updated in place."""
    frames = L.shape[0]
    size = 0
    for s in range(len(stage_offsets) - 1):
        size = max(size, stage_offsets[s + 1] - stage_offsets[s])
    size = max(size, carries.shape[1]) + size
    values = np.zeros(size)
    touched = np.zeros(size, dtype=np.bool_)
    active = np.empty(size, dtype=np.int64)
    front_index = np.empty(size, dtype=np.int64)
    front_value = np.empty(size)
    rows = own.shape[1]
    total = np.zeros(rows)
    ratio = np.ones(rows)
    row_touched = np.zeros(rows, dtype=np.bool_)
    row_list = np.empty(rows, dtype=np.int64)
    for f in range(frames):
        count = 0
        start, target, positive, _ = request
        for l in range(L.shape[1]):
            v = L[f, l]
            if v != 0.0:
                count = _spread(v, l, start, target, positive, positive, values, touched,
                                active, count)
        width = _clip(f, count, active, values, touched, stage_rows, stage_offsets[0], low,
                      high, own, clipped, total, ratio, row_touched, row_list, front_index,
                      front_value)
        for w in range(len(move_base)):
            if w == carry_wave:
                base = stage_offsets[w + 1] - stage_offsets[w]
                for j in range(carries.shape[1]):
                    if carries[f, j] != 0.0:
                        front_index[width] = base + j
                        front_value[width] = carries[f, j]
                        width += 1
            start, target, positive, negative = deepens
            for k in range(width):
                v = front_value[k]
                source = deepen_base[w] + front_index[k]
                for e in range(start[source], start[source + 1]):
                    furrow[f, target[e]] += (positive[e] if v > 0.0 else negative[e]) * v
            count = 0
            start, target, positive, negative = moves
            for k in range(width):
                count = _spread(front_value[k], move_base[w] + front_index[k], start, target,
                                positive, negative, values, touched, active, count)
            width = _clip(f, count, active, values, touched, stage_rows, stage_offsets[w + 1],
                          low, high, own, clipped, total, ratio, row_touched, row_list,
                          front_index, front_value)


@njit(cache=True, nogil=True, inline="always")
def _spread(v, source, start, target, positive, negative, values, touched, active, count):
    for e in range(start[source], start[source + 1]):
        t = target[e]
        if not touched[t]:
            touched[t] = True
            active[count] = t
            count += 1
        values[t] += (positive[e] if v > 0.0 else negative[e]) * v
    return count


@njit(cache=True, nogil=True, inline="always")
def _clip(f, count, active, values, touched, stage_rows, offset, low, high, own, clipped, total,
          ratio, row_touched, row_list, front_index, front_value):
    """Sum the touched pair entries per region row, clip each row at its limits, and give
    every entry its share of the actual motion as the next frontier; clears the buffers."""
    nrows = 0
    for k in range(count):
        row = stage_rows[offset + active[k]]
        total[row] += values[active[k]]
        if not row_touched[row]:
            row_touched[row] = True
            row_list[nrows] = row
            nrows += 1
    for k in range(nrows):
        row = row_list[k]
        wanted = own[f, row] + total[row]
        new = min(max(wanted, low[row]), high[row])
        if new != wanted:
            clipped[f, row // 3] = True
        if abs(total[row]) > 1e-12:
            ratio[row] = (new - own[f, row]) / total[row]
        own[f, row] = new
    width = 0
    for k in range(count):
        e = active[k]
        share = values[e] * ratio[stage_rows[offset + e]]
        if share != 0.0:
            front_index[width] = e
            front_value[width] = share
            width += 1
        values[e] = 0.0
        touched[e] = False
    for k in range(nrows):
        row = row_list[k]
        total[row] = 0.0
        ratio[row] = 1.0
        row_touched[row] = False
    return width


@njit(cache=True, nogil=True)
def line_amounts(intensity, knots_x, knots_y, counts, line_channel, line_amount, line_above):
    """(F, lines) amounts: each line's amount x its channel's intensity through the AU's
    piecewise-linear curve (from (0, 0) through ``counts[c]`` knots; none: the identity) x the
    line's gate (0 below ``above``, ramping to 1 at full intensity)."""
    frames, channels = intensity.shape
    gains = np.empty(channels)
    out = np.zeros((frames, len(line_channel)))
    for f in range(frames):
        for c in range(channels):
            gains[c] = _curve(intensity[f, c], knots_x[c], knots_y[c], counts[c])
        for l in range(len(line_channel)):
            s = intensity[f, line_channel[l]]
            if s <= 0.0:
                continue
            gate = 1.0
            if line_above[l] > 0.0:
                gate = min(max((s - line_above[l]) / max(1.0 - line_above[l], 1e-12), 0.0), 1.0)
            out[f, l] = line_amount[l] * gains[line_channel[l]] * gate
    return out


@njit(cache=True, nogil=True, inline="always")
def _curve(s, xs, ys, count):
    if count == 0:
        return s
    x0, y0 = 0.0, 0.0
    for j in range(count):
        if s <= xs[j]:
            return y0 if xs[j] == x0 else y0 + (ys[j] - y0) * (s - x0) / (xs[j] - x0)
        x0, y0 = xs[j], ys[j]
    return ys[count - 1]


@njit(cache=True, nogil=True, inline="always")
def _affine(rx, ry, rz, tx, ty, tz, pivot, glide, lo, hi, m, o):
    """One frame of a rigid figure's motion as ``m`` (3, 3) and ``o`` (3,), so that a point p
    goes to m @ p + o: rotation (degrees about x, y, z, R = Ry Rx Rz, as
    ``directions.rotation_matrix``) about ``pivot``, the translation, and the glide its type
    couples to rotation (``ual.rigid_glide``: ``glide`` rows lo..hi are axis, sign and the
    vector per degree, as ``ual.glide_table`` lays them out)."""
    degree = np.pi / 180.0
    cx, sx = np.cos(rx * degree), np.sin(rx * degree)
    cy, sy = np.cos(ry * degree), np.sin(ry * degree)
    cz, sz = np.cos(rz * degree), np.sin(rz * degree)
    m[0, 0], m[0, 1], m[0, 2] = cy * cz + sy * sx * sz, sy * sx * cz - cy * sz, sy * cx
    m[1, 0], m[1, 1], m[1, 2] = cx * sz, cx * cz, -sx
    m[2, 0], m[2, 1], m[2, 2] = cy * sx * sz - sy * cz, sy * sz + cy * sx * cz, cy * cx
    for a in range(3):
        o[a] = pivot[a] - (m[a, 0] * pivot[0] + m[a, 1] * pivot[1] + m[a, 2] * pivot[2])
    o[0], o[1], o[2] = o[0] + tx, o[1] + ty, o[2] + tz
    angles = (rx, ry, rz)
    for g in range(lo, hi):
        turn = max(angles[int(glide[g, 0])] * glide[g, 1], 0.0)
        for a in range(3):
            o[a] += turn * glide[g, 2 + a]


@njit(cache=True, nogil=True, inline="always")
def _moves(r, t):
    """Whether a rotation and translation (3,) each move a figure at all."""
    return (r[0] != 0.0) | (r[1] != 0.0) | (r[2] != 0.0) | (t[0] != 0.0) | (t[1] != 0.0) | \
        (t[2] != 0.0)


@njit(cache=True, nogil=True, inline="always")
def motion_offset(m, o, p, a):
    """Axis a of how far point p (3,) goes under the motion m @ p + o."""
    return m[a, 0] * p[0] + m[a, 1] * p[1] + m[a, 2] * p[2] + o[a] - p[a]


@njit(cache=True, nogil=True)
def figure_motions(rotation, translation, ids, shares, pivots, glide_start, glide):
    """(F, G, 3, 3) matrices, (F, G, 3) offsets and (F, G) moving flags of the rigid figures
    ``ids`` at ``shares`` of their (F, regions, 3) rotation and translation (figure i pivots on
    ``pivots[i]``, its glide rows are ``glide_start[i]:glide_start[i + 1]``)."""
    frames, count = rotation.shape[0], len(ids)
    matrices, offsets = np.empty((frames, count, 3, 3)), np.empty((frames, count, 3))
    moving = np.zeros((frames, count), dtype=np.bool_)
    for f in range(frames):
        for g in range(count):
            i, k = ids[g], shares[g]
            r, t = rotation[f, i], translation[f, i]
            _affine(r[0] * k, r[1] * k, r[2] * k, t[0] * k, t[1] * k, t[2] * k, pivots[i],
                    glide, glide_start[i], glide_start[i + 1], matrices[f, g], offsets[f, g])
            moving[f, g] = _moves(r, t)
    return matrices, offsets, moving


@njit(cache=True, nogil=True)
def frame_scalars(L, groups, clipped, values, angles):
    """Wrinkle or line depth per region and frame: the sum of its lines' amounts (at most 1,
    clipped above), at the angle of its largest line. ``groups`` (region, start, lines,
    line angles): region k's lines are ``lines[start[k]:start[k + 1]]``."""
    region, start, lines, line_angles = groups
    for f in range(L.shape[0]):
        for k in range(len(region)):
            r = region[k]
            total, best, at = 0.0, -np.inf, 0
            for e in range(start[k], start[k + 1]):
                v = L[f, lines[e]]
                total += v
                if v > best:
                    best, at = v, e
            clipped[f, r] |= total > 1.0
            values[f, r] = min(1.0, total)
            angles[f, r] = line_angles[at] if total > 0.0 else 0.0


@njit(cache=True, nogil=True)
def rigid_frames(L, lines, rigid, rot_low, rot_high, low, high, rotation, translation, clipped):
    """Each rigid figure's rotation and translation per frame (into (F, regions, 3) zeros):
    its lines' amounts times their vectors (``lines``: line, region, is-rotation, vector),
    clipped at its limits, flagged in ``clipped`` where they clip."""
    line_ids, regions, turns, vectors = lines
    for f in range(L.shape[0]):
        for k in range(len(line_ids)):
            a = L[f, line_ids[k]]
            if a == 0.0:
                continue
            target = rotation if turns[k] else translation
            for axis in range(3):
                target[f, regions[k], axis] += a * vectors[k, axis]
        for i in rigid:
            for axis in range(3):
                turn, shift = rotation[f, i, axis], translation[f, i, axis]
                rotation[f, i, axis] = min(max(turn, rot_low[i, axis]), rot_high[i, axis])
                translation[f, i, axis] = min(max(shift, low[i, axis]), high[i, axis])
                if rotation[f, i, axis] != turn or translation[f, i, axis] != shift:
                    clipped[f, i] = True


@njit(cache=True, nogil=True)
def carry_frames(rotation, translation, groups, homes, pivots, glide_start, glide, carried,
                 out):
    """What the rigid figures carry where they move: each carried region's home moved with its
    figure, the motion passed on at the carry's factor per sign, added to ``carried`` (F,
    regions, 3) and set as the second wave's extra frontier ``out`` (F, 3 x slots).
    ``groups`` (figure, start, slots, targets, positive, negative): figure g carries entries
    ``start[g]:start[g + 1]``."""
    figure, start, slots, targets, positive, negative = groups
    m, o = np.empty((3, 3)), np.empty(3)
    for g in range(len(figure)):
        i = figure[g]
        for f in range(rotation.shape[0]):
            r, t = rotation[f, i], translation[f, i]
            if not _moves(r, t):
                continue
            _affine(r[0], r[1], r[2], t[0], t[1], t[2], pivots[i], glide, glide_start[i],
                    glide_start[i + 1], m, o)
            for e in range(start[g], start[g + 1]):
                for a in range(3):
                    d = motion_offset(m, o, homes[targets[e]], a)
                    passed = d * positive[e, a] if d > 0.0 else d * negative[e, a]
                    out[f, 3 * slots[e] + a] = passed
                    carried[f, targets[e], a] += passed


@njit(cache=True, nogil=True)
def finish_frames(own, carried, rotation, translation, furrow, clipped, furrows, rigid, homes,
                  pivots, glide_start, glide, follow):
    """(F, regions, 3) displacements: own plus carried motion; the rigid figures' homes moved
    with them; each furrow strip at the mean of the regions that deepen it (``follow``:
    target, start, sources, in order). Furrow depths are clipped in place (``furrows``: ids,
    low, high), flagged in ``clipped``."""
    ids, deepest_flat, deepest = furrows
    targets, start, sources = follow
    displacement = np.empty(own.shape)
    for f in range(own.shape[0]):    # loops, not ``own + carried``: an array expression
        for i in range(own.shape[1]):    # costs a second more to compile on a first run
            for a in range(3):
                displacement[f, i, a] = own[f, i, a] + carried[f, i, a]
    m, o = np.empty((3, 3)), np.empty(3)
    for f in range(own.shape[0]):
        for k in range(len(ids)):
            depth = furrow[f, ids[k]]
            limited = min(max(depth, deepest_flat[k]), deepest[k])
            if limited != depth:
                clipped[f, ids[k]] = True
            furrow[f, ids[k]] = limited
        for i in rigid:
            r, t = rotation[f, i], translation[f, i]
            _affine(r[0], r[1], r[2], t[0], t[1], t[2], pivots[i], glide, glide_start[i],
                    glide_start[i + 1], m, o)
            for a in range(3):
                displacement[f, i, a] = motion_offset(m, o, homes[i], a)
        for k in range(len(targets)):
            count = start[k + 1] - start[k]
            for a in range(3):
                total = 0.0
                for e in range(start[k], start[k + 1]):
                    total += displacement[f, sources[e], a]
                displacement[f, targets[k], a] = total / count
    return displacement
