"""Shape-preserving cubic in-betweening (monotone piecewise cubic Hermite, Fritsch and Carlson
1980, with the derivatives of Fritsch and Butland 1984 as SciPy's ``PchipInterpolator`` takes
them), compiled for many columns at once: an animation in-betweens every coordinate of every
point (hundreds of thousands of columns), where SciPy's general version spends seconds."""

from __future__ import annotations

import numpy as np
from numba import njit, prange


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


@njit(cache=True, parallel=True)
def pchip(times, values, at):
    """(K,) increasing knot times, (K, M) values, (F,) times inside [times[0], times[-1]] ->
    (F, M): each column through its knots, never overshooting them."""
    k, columns = values.shape
    frames = at.shape[0]
    out = np.empty((frames, columns))
    h = times[1:] - times[:-1]
    segment = np.empty(frames, dtype=np.int64)
    for f in range(frames):
        i = np.searchsorted(times, at[f], side="right") - 1
        segment[f] = min(max(i, 0), k - 2)
    for c in prange(columns):
        m = np.empty(k - 1)
        d = np.empty(k)
        for i in range(k - 1):
            m[i] = (values[i + 1, c] - values[i, c]) / h[i]
        if k == 2:
            d[0] = d[1] = m[0]
        else:
            for i in range(1, k - 1):
                if _sign(m[i - 1]) != _sign(m[i]) or m[i - 1] == 0.0 or m[i] == 0.0:
                    d[i] = 0.0
                else:
                    w1, w2 = 2.0 * h[i] + h[i - 1], h[i] + 2.0 * h[i - 1]
                    d[i] = (w1 + w2) / (w1 / m[i - 1] + w2 / m[i])
            d[0] = _end_slope(h[0], h[1], m[0], m[1])
            d[k - 1] = _end_slope(h[k - 2], h[k - 3], m[k - 2], m[k - 3])
        for f in range(frames):
            i = segment[f]
            dt = at[f] - times[i]
            c2 = (3.0 * m[i] - 2.0 * d[i] - d[i + 1]) / h[i]
            c3 = (d[i] + d[i + 1] - 2.0 * m[i]) / (h[i] * h[i])
            out[f, c] = values[i, c] + dt * (d[i] + dt * (c2 + dt * c3))
    return out
