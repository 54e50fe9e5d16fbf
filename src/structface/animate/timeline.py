"""From an AU script to frames (paper 7.4-7.5).

1. Keyframes: the script's breakpoints plus a regular grid. Each is resolved by the region solve
   (pre-animate, resolve) from its AU intensities.
2. Region dynamics: muscles do not contract or relax instantly. Every region follows its solved
   state as a first-order system with the database's time constants: ``contract_ms`` while moving
   away from rest, ``relax_ms`` while returning.
3. Post-animation: each keyframe's points by skin stretching (``geometry.face.deform``).
4. Smoothing across the sequence: regions fall in three movement classes (high: lips, brows, lids;
   regular: forehead, cheeks; low: the outer face). For each inner keyframe, each region's weight
   comes from the rate of change of its centroid's travel between consecutive keyframes; weights
   are averaged per class, and each point moves toward the mean of its neighbouring keyframes by its
   class weight: a convex combination, so it stays inside the hull of its keyframe positions.
5. In-betweening: a cubic spline through each point's keyframe positions at any frame rate. It is
   shape-preserving (piecewise cubic Hermite, Fritsch-Carlson): it passes through every keyframe
   and never overshoots, each coordinate staying between the values of the keyframes around it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from types import MappingProxyType
from typing import Mapping

import numpy as np
from structface.compiled import njit

from structface.animate.script import AUScript
from structface import sharing
from structface.animate.spline import after, pchip
from structface.model.load import Model
from structface.solve.ual import RegionState, frame_states

KEY_STEP = 0.1              # seconds between regular keyframes
DYNAMICS_STEP = 0.004       # seconds, the dynamics integration step
CLASS_STRENGTH = {"high": 0.35, "regular": 0.25, "low": 0.15}
RATE_REFERENCE = 600.0      # mm/s^2: a change of centroid speed at which a region's weight is 1/2
LAGGED = ("displacement", "rotation", "translation", "wrinkle", "line", "furrow")


@dataclass(frozen=True)
class Keyframes:
    times: np.ndarray                    # (K,)
    names: tuple[str, ...]               # the regions
    arrays: Mapping[str, np.ndarray]     # (K, regions, ...) region state arrays, after dynamics

    @cached_property
    def states(self) -> tuple[RegionState, ...]:
        return tuple(frame_states(self.names, self.arrays))


def keyframe_times(script: AUScript, step: float = KEY_STEP) -> np.ndarray:
    grid = np.arange(0.0, script.duration + 1e-9, step)
    times = np.unique(np.round(np.concatenate([grid, script.breakpoints()]), 6))
    return times[(times >= 0) & (times <= script.duration + 1e-9)]


def solve_keyframes(script: AUScript, model: Model, homes, pivots, *, step: float = KEY_STEP,
                    dynamics: bool = True) -> Keyframes:
    from structface.solve.frames import solver_for

    times = keyframe_times(script, step)
    solver = solver_for(model, homes, pivots)
    intensity = np.zeros((len(times), len(solver.channels)))
    for channel, curve in script.values(times).items():
        intensity[:, solver.channel_index[channel]] += curve
    arrays = solver.solve(np.minimum(intensity, 1.0))
    if dynamics:
        arrays = solver.recarried(apply_dynamics(times, arrays, model, solver.names))
    for array in arrays.values():
        array.setflags(write=False)
    return Keyframes(times, tuple(solver.names), MappingProxyType(arrays))


def apply_dynamics(times: np.ndarray, arrays: dict, model: Model, names) -> dict:
    """Each region follows its target state with its contraction and relaxation time constants:
    a first-order lag integrated in DYNAMICS_STEP steps toward the keyframes' states
    (interpolated linearly between them), sampled back at the keyframe times."""
    regions = [model.regions.regions[n] for n in names]
    contract = np.array([r.contract_ms for r in regions]) / 1000.0
    relax = np.array([r.relax_ms for r in regions]) / 1000.0
    fine = np.arange(times[0], times[-1] + DYNAMICS_STEP / 2, DYNAMICS_STEP)
    targets, rise, fall = [], [], []
    for name in LAGGED:
        target = np.asarray(arrays[name], dtype=float)
        width = int(np.prod(target.shape[2:]))
        targets.append(target.reshape(len(times), -1))
        rise.append(1.0 - np.exp(-DYNAMICS_STEP / np.repeat(contract, width)))
        fall.append(1.0 - np.exp(-DYNAMICS_STEP / np.repeat(relax, width)))
    lagged = _follow(np.asarray(times, dtype=float), np.ascontiguousarray(np.hstack(targets)),
                     np.concatenate(rise), np.concatenate(fall), fine)
    out = dict(arrays)
    column = 0
    for name, target in zip(LAGGED, targets):
        out[name] = lagged[:, column:column + target.shape[1]].reshape(np.shape(arrays[name]))
        column += target.shape[1]
    return out


@njit(cache=True, nogil=True)
def _follow(times, targets, rise, fall, fine):
    """(K, C) targets at the keyframe times followed by first-order lags stepped at the ``fine``
    times: each column moves the fraction ``rise`` (away from rest) or ``fall`` (back toward
    it) of its distance to the linearly interpolated goal per step."""
    k_count, columns = targets.shape
    out = np.empty((k_count, columns))
    current = np.empty(columns)
    for c in range(columns):        # element by element: a row assignment costs a second
        current[c] = out[0, c] = targets[0, c]     # of compiling on a first run
    k = 1
    for step in range(1, fine.shape[0]):
        t = fine[step]
        i = min(max(after(times, t) - 1, 0), k_count - 2)
        span = times[i + 1] - times[i]
        s = 0.0 if span <= 0 else min(max((t - times[i]) / span, 0.0), 1.0)
        for c in range(columns):
            goal = targets[i, c] * (1.0 - s) + targets[i + 1, c] * s
            factor = rise[c] if abs(goal) > abs(current[c]) else fall[c]
            current[c] = current[c] + (goal - current[c]) * factor
        while k < k_count and t >= times[k] - 1e-9:
            for c in range(columns):
                out[k, c] = current[c]
            k += 1
    while k < k_count:
        for c in range(columns):
            out[k, c] = current[c]
        k += 1
    return out


def smoothing_weights(times: np.ndarray, centroids: np.ndarray, region_class: np.ndarray
                      ) -> np.ndarray:
    """(K, 3) weights per keyframe and movement class (0 high, 1 regular, 2 low), paper 7.5:
    at each inner keyframe, the change of each region's centroid speed between the intervals
    before and after it, per unit time, mapped to 0-1 and averaged over the class."""
    k = len(times)
    weights = np.zeros((k, 3))
    if k < 3:
        return weights
    strengths = np.array([CLASS_STRENGTH[c] for c in ("high", "regular", "low")])
    speed = np.linalg.norm(np.diff(centroids, axis=0), axis=2) / np.diff(times)[:, None]
    rate = np.abs(speed[1:] - speed[:-1]) / (0.5 * (times[2:] - times[:-2]))[:, None]
    level = rate / (rate + RATE_REFERENCE)
    for c in range(3):
        members = region_class == c
        if members.any():
            weights[1:-1, c] = strengths[c] * level[:, members].mean(axis=1)
    return weights


def smooth_points(points: np.ndarray, weights: np.ndarray, point_class: np.ndarray) -> np.ndarray:
    """Move each point of each inner keyframe toward the mean of its neighbouring keyframes by
    its class weight; the result is a convex combination of that point's keyframe positions.
    ``points`` is (K, n, 3); where it is a view of point-major memory (``deform_sequence``'s),
    it is read in that order, and the (K, n, 3) result is written without a transposed copy."""
    weights = np.ascontiguousarray(weights, dtype=float)
    point_class = np.ascontiguousarray(point_class, dtype=np.int64)
    point_major = np.asarray(points).transpose(1, 0, 2)
    if point_major.flags.c_contiguous and point_major.dtype == np.float64:
        out = np.empty(np.shape(points))
        blocks = (len(point_major) + SMOOTH_BLOCK - 1) // SMOOTH_BLOCK
        sharing.in_ranges(blocks, lambda first, last: _smooth_point_major(
            point_major, weights, point_class, out, first, last))
        return out
    return _smooth(np.ascontiguousarray(points, dtype=float), weights, point_class)


@njit(cache=True, nogil=True)
def _smooth(points, weights, point_class):
    out = points.copy()
    for i in range(1, points.shape[0] - 1):
        for p in range(points.shape[1]):
            w = weights[i, point_class[p]]
            for a in range(points.shape[2]):
                out[i, p, a] = (1.0 - w) * points[i, p, a] + \
                    w * 0.5 * (points[i - 1, p, a] + points[i + 1, p, a])
    return out


SMOOTH_BLOCK = 64       # points


@njit(cache=True, nogil=True, error_model="numpy")
def _smooth_point_major(points, weights, point_class, out, first_block, last_block):
    """``_smooth`` from (n, K, 3) into (K, n, 3), in blocks of points (those from first_block
    to last_block - 1: threads share them out): a block's keyframes stay in cache while each
    keyframe's rows of the block are written in order."""
    n, keys = points.shape[0], points.shape[1]
    for b in range(first_block, last_block):
        first, last = b * SMOOTH_BLOCK, min(n, (b + 1) * SMOOTH_BLOCK)
        for i in range(keys):
            inner = 0 < i < keys - 1
            for p in range(first, last):
                w = weights[i, point_class[p]] if inner else 0.0
                for a in range(points.shape[2]):
                    if inner:
                        out[i, p, a] = (1.0 - w) * points[p, i, a] + \
                            w * 0.5 * (points[p, i - 1, a] + points[p, i + 1, a])
                    else:
                        out[i, p, a] = points[p, i, a]


def inbetween(times: np.ndarray, keyed: np.ndarray, frame_times: np.ndarray) -> np.ndarray:
    """Shape-preserving cubic in-betweening of (K, ...) keyframe values at frame times."""
    if len(times) < 2:
        return np.repeat(keyed[:1], len(frame_times), axis=0)
    values = pchip(np.ascontiguousarray(times, dtype=float),
                   np.ascontiguousarray(keyed.reshape(len(times), -1), dtype=float),
                   np.clip(np.asarray(frame_times, dtype=float), times[0], times[-1]))
    return values.reshape((len(frame_times),) + keyed.shape[1:])


def frame_times(duration: float, fps: float) -> np.ndarray:
    """Exactly round(duration x fps) frames, at i / fps."""
    count = max(1, int(round(duration * fps)))
    return np.arange(count) / float(fps)


CLASS_INDEX = {"high": 0, "regular": 1, "low": 2}


def region_classes(model: Model, names) -> np.ndarray:
    return np.array([CLASS_INDEX[model.regions.regions[n].movement_class] for n in names])
