"""Compiled inner loops of the batch region solve (``solve.batch``), frames-major.

Each wave of the resolution is a scatter of the moving pairs' motion along the region graph
(skipping pairs that do not move: a frame usually engages a small part of the face) and a clip
of the summed motion at every region's limits. The operators are plain arrays built once by
``BatchSolver``; these loops only read them.
"""

from __future__ import annotations

import numpy as np
from numba import njit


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
