"""Smoothing and region dynamics (animate.timeline)."""

import numpy as np

from structface.animate.script import AUEvent, AUScript
from structface.animate.timeline import (
    smooth_points,
    smoothing_weights,
    solve_keyframes,
)


def _follow_step_by_step(times, targets, rise_tau, fall_tau, step):
    """The region dynamics written plainly: one first-order step at a time toward the linearly
    interpolated keyframe targets, sampled when a keyframe time is reached."""
    fine = np.arange(times[0], times[-1] + step / 2, step)
    current, out, k = targets[0].copy(), [targets[0].copy()], 1
    for t in fine[1:]:
        goal = np.array([np.interp(t, times, targets[:, c]) for c in range(targets.shape[1])])
        tau = np.where(np.abs(goal) > np.abs(current), rise_tau, fall_tau)
        current = current + (goal - current) * (1.0 - np.exp(-step / tau))
        while k < len(times) and t >= times[k] - 1e-9:
            out.append(current.copy())
            k += 1
    while k < len(times):
        out.append(current.copy())
        k += 1
    return np.array(out)


def test_muscles_do_not_jump(model):
    from structface.api import face_frame
    homes, pivots = face_frame(model)
    step = AUScript((AUEvent(12, None, "t", 1.0, 1.0, 1.0, 2.0, 2.0),), 3.0)
    keys = solve_keyframes(step, model, homes, pivots, step=0.05)
    corner = keys.states[0].index("left-lip-corner")
    up = np.array([s.displacement[corner][1] for s in keys.states])
    target = up.max()
    at = lambda t: up[np.argmin(np.abs(keys.times - t))]
    # the commanded step is sampled by keyframes 50 ms apart; the muscle lags behind it
    assert at(1.0) < 0.5 * target
    assert at(1.5) > 0.95 * target         # but it has after many time constants
    region = model.regions.regions["left-lip-corner"]
    assert region.relax_ms > region.contract_ms
    rise = at(1.05) / target
    fall = 1 - at(2.05) / target
    assert fall < rise                     # relaxing is slower than contracting


def test_smoothing_keeps_points_in_their_keyframe_hull():
    rng = np.random.default_rng(5)
    k, n, r = 12, 40, 6
    times = np.linspace(0, 2, k)
    centroids = rng.normal(size=(k, r, 3)).cumsum(axis=0)
    weights = smoothing_weights(times, centroids, np.array([0, 0, 1, 1, 2, 2]))
    assert np.all(weights >= 0) and np.all(weights <= 0.5)
    assert np.all(weights[0] == 0) and np.all(weights[-1] == 0)
    points = rng.normal(size=(k, n, 3))
    smoothed = smooth_points(points, weights, rng.integers(0, 3, n))
    assert np.allclose(smoothed[[0, -1]], points[[0, -1]])
    # each smoothed point is a convex combination of three consecutive keyframe positions
    for i in range(1, k - 1):
        lo = np.minimum(np.minimum(points[i - 1], points[i]), points[i + 1])
        hi = np.maximum(np.maximum(points[i - 1], points[i]), points[i + 1])
        assert np.all(smoothed[i] >= lo - 1e-12) and np.all(smoothed[i] <= hi + 1e-12)


def test_smoothing_reads_point_major_memory_to_the_same_result():
    rng = np.random.default_rng(6)
    k, n = 9, 150          # more points than one block of the point-major kernel
    weights = rng.uniform(0, 0.5, size=(k, 3))
    point_class = rng.integers(0, 3, n)
    point_major = rng.normal(size=(n, k, 3))
    view = point_major.transpose(1, 0, 2)
    smoothed = smooth_points(view, weights, point_class)
    assert smoothed.flags.c_contiguous and smoothed.shape == (k, n, 3)
    assert np.array_equal(smoothed, smooth_points(np.ascontiguousarray(view), weights,
                                                  point_class))


def test_region_dynamics_follow_their_time_constants(model):
    from structface.animate.timeline import DYNAMICS_STEP, LAGGED, apply_dynamics
    names = model.regions.names
    rng = np.random.default_rng(8)
    times = np.concatenate([[0.0], np.sort(rng.uniform(0.05, 1.2, 12)), [1.3]])
    arrays = {name: rng.normal(size=(len(times), len(names), 3)) for name in
              ("displacement", "rotation", "translation", "own", "carried")}
    arrays.update({name: rng.normal(size=(len(times), len(names))) for name in
                   ("wrinkle", "line", "furrow", "wrinkle_angle", "line_angle")})
    lagged = apply_dynamics(times, arrays, model, names)
    contract = np.array([model.regions.regions[n].contract_ms for n in names]) / 1000
    relax = np.array([model.regions.regions[n].relax_ms for n in names]) / 1000
    for name in LAGGED:
        width = int(np.prod(arrays[name].shape[2:]))
        expected = _follow_step_by_step(times, arrays[name].reshape(len(times), -1),
                                        np.repeat(contract, width), np.repeat(relax, width),
                                        DYNAMICS_STEP)
        assert np.allclose(lagged[name].reshape(len(times), -1), expected, atol=1e-12), name
    assert lagged["own"] is arrays["own"]              # not lagged: passed through
