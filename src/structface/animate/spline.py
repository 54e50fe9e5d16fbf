"""Shape-preserving cubic in-betweening (monotone piecewise cubic Hermite, Fritsch and Carlson
1980, with the derivatives of Fritsch and Butland 1984 as SciPy's ``PchipInterpolator`` takes
them), compiled for many columns at once: an animation in-betweens every coordinate of every
point (hundreds of thousands of columns), where SciPy's general version spends seconds."""

from __future__ import annotations

import numpy as np
from structface.compiled import njit

from structface import sharing


@njit(cache=True, inline="always")
def _sign(v):
    return (v > 0.0) - (v < 0.0)


@njit(cache=True, inline="always")
def _end_slope(h0, h1, m0, m1):
    """The one-sided three-point slope at an end, limited to keep the curve shape-preserving."""
    d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if _sign(d) != _sign(m0):
        return 0.0
    if _sign(m0) != _sign(m1) and abs(d) > 3.0 * abs(m0):
        return 3.0 * m0
    return d


BLOCK = 256          # columns a task takes at a time


@njit(cache=True, nogil=True)
def after(times, t):
    """How many of the sorted ``times`` are at or before t (``np.searchsorted(times, t,
    side="right")``, which takes numba a second to compile, a string argument and all)."""
    lo, hi = 0, times.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if times[mid] <= t:
            lo = mid + 1
        else:
            hi = mid
    return lo


def pchip(times, values, at):
    """(K,) increasing knot times, (K, M) values, (F,) times inside [times[0], times[-1]] ->
    (F, M): each column through its knots, never overshooting them. Columns go in blocks,
    shared out to threads (``sharing``), knot by knot and frame by frame along rows, so that
    memory is read in order."""
    k, columns = values.shape
    out = np.empty((at.shape[0], columns))
    segment = np.clip(np.searchsorted(times, at, side="right") - 1, 0, k - 2)
    blocks = (columns + BLOCK - 1) // BLOCK
    sharing.in_ranges(blocks, lambda first, last: _pchip_blocks(times, values, at, segment,
                                                                 out, first, last))
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def _pchip_blocks(times, values, at, segment, out, first, last):
    """``pchip``'s blocks of columns first..last-1 into ``out``, each frame's knot interval
    given (``segment``)."""
    k, columns = values.shape
    frames = at.shape[0]
    h = times[1:] - times[:-1]
    for b in range(first, last):
        lo = b * BLOCK
        width = min(columns, lo + BLOCK) - lo
        m = np.empty((k - 1, width))
        d = np.empty((k, width))
        for i in range(k - 1):
            for c in range(width):
                m[i, c] = (values[i + 1, lo + c] - values[i, lo + c]) / h[i]
        if k == 2:
            for c in range(width):
                d[0, c] = d[1, c] = m[0, c]
        else:
            for i in range(1, k - 1):
                w1, w2 = 2.0 * h[i] + h[i - 1], h[i] + 2.0 * h[i - 1]
                for c in range(width):
                    before, after = m[i - 1, c], m[i, c]
                    if _sign(before) != _sign(after) or before == 0.0 or after == 0.0:
                        d[i, c] = 0.0
                    else:
                        d[i, c] = (w1 + w2) / (w1 / before + w2 / after)
            for c in range(width):
                d[0, c] = _end_slope(h[0], h[1], m[0, c], m[1, c])
                d[k - 1, c] = _end_slope(h[k - 2], h[k - 3], m[k - 2, c], m[k - 3, c])
        for f in range(frames):
            i = segment[f]
            dt = at[f] - times[i]
            for c in range(width):
                c2 = (3.0 * m[i, c] - 2.0 * d[i, c] - d[i + 1, c]) / h[i]
                c3 = (d[i, c] + d[i + 1, c] - 2.0 * m[i, c]) / (h[i] * h[i])
                out[f, lo + c] = values[i, lo + c] + dt * (d[i, c] + dt * (c2 + dt * c3))
