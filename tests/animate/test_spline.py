"""In-betweening (animate.spline)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from structface.animate.timeline import inbetween


def test_in_betweening_passes_through_keyframes_and_stays_in_their_hull():
    rng = np.random.default_rng(3)
    times = np.sort(rng.uniform(0, 3, 9))
    times[0], times[-1] = 0.0, 3.0
    keyed = rng.normal(size=(9, 50, 3)).cumsum(axis=0)
    frames = inbetween(times, keyed, times)
    assert np.allclose(frames, keyed)
    dense = inbetween(times, keyed, np.linspace(0, 3, 301))
    low, high = keyed.min(axis=0), keyed.max(axis=0)
    assert np.all(dense >= low - 1e-9) and np.all(dense <= high + 1e-9)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-5, 5, allow_nan=False), min_size=2, max_size=12),
       st.lists(st.floats(0.01, 2.0), min_size=11, max_size=11))
def test_pchip_equals_scipy_and_never_overshoots(ys, gaps):
    from scipy.interpolate import PchipInterpolator

    from structface.animate.spline import pchip
    times = np.concatenate([[0.0], np.cumsum(gaps[:len(ys) - 1])])
    values = np.array(ys)[:, None] * np.array([[1.0, -2.0, 0.0]])
    at = np.linspace(0.0, times[-1], 57)
    ours = pchip(times, values, at)
    assert np.allclose(ours, PchipInterpolator(times, values, axis=0)(at), atol=1e-9)
    for i in range(len(times) - 1):
        inside = (at >= times[i]) & (at <= times[i + 1])
        low = np.minimum(values[i], values[i + 1]) - 1e-9
        high = np.maximum(values[i], values[i + 1]) + 1e-9
        assert np.all((ours[inside] >= low) & (ours[inside] <= high))
