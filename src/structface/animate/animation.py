"""An animation: an AU script resolved into frames of a face."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from structface.animate.script import AUScript
from structface.animate.timeline import (Keyframes, frame_times, inbetween, region_classes,
                                         smooth_points, smoothing_weights, solve_keyframes)
from structface.model.bundle import Model

ANIMATION_KEY_STEP = 0.05       # seconds between regular keyframes for animation


@dataclass(frozen=True)
class Animation:
    script: AUScript
    fps: float
    times: np.ndarray                  # (F,) seconds
    keyframes: Keyframes
    face: object                       # the Face, or None (region states only)
    keyed_vertices: np.ndarray | None  # (K, n, 3) smoothed keyframe points
    vertices: np.ndarray | None        # (F, n, 3) frames
    wrinkle: np.ndarray | None         # (F, n)
    wrinkle_angle: np.ndarray | None   # (F, n)
    shade: np.ndarray | None           # (F, n)

    @property
    def frames(self) -> int:
        return len(self.times)


def animate(script: AUScript, *, model: Model, face=None, fps: float = 30.0,
            smoothing: bool = True) -> Animation:
    """Resolve every keyframe, deform the face, smooth the sequence and in-between it at fps."""
    from structface.api import face_frame
    from structface.geometry.face import deform, keep_lids_outside

    homes, pivots = (dict(face.homes), dict(face.pivots)) if face is not None else face_frame(model)
    keys = solve_keyframes(script, model, homes, pivots, step=ANIMATION_KEY_STEP)
    times = frame_times(script.duration, fps)
    if face is None:
        return Animation(script, fps, times, keys, None, None, None, None, None, None)
    deformed = [deform(face, state, model) for state in keys.states]
    points = np.stack([d.vertices for d in deformed])
    if smoothing:
        names = keys.states[0].names
        home = np.array([homes[n] for n in names])
        centroids = np.stack([home + np.asarray(s.displacement) for s in keys.states])
        classes = region_classes(model, names)
        weights = smoothing_weights(keys.times, centroids, classes)
        points = smooth_points(points, weights, classes[face.binding.labels])
    vertices = inbetween(keys.times, points, times)
    still_head = all(not np.any(s.rotation[s.index("skull")]) for s in keys.states
                     if "skull" in s.names)
    if still_head:
        for f in range(len(vertices)):
            vertices[f] = keep_lids_outside(face, vertices[f])
    attrs = {name: inbetween(keys.times, np.stack([getattr(d, name) for d in deformed]), times)
             for name in ("wrinkle", "shade")}
    nearest = np.clip(np.searchsorted(keys.times, times), 0, len(keys.times) - 1)
    angles = np.stack([deformed[i].wrinkle_angle for i in nearest])
    return Animation(script, fps, times, keys, face, points, vertices,
                     np.clip(attrs["wrinkle"], 0, 1), angles, np.clip(attrs["shade"], 0, 1))


def frame_scene(animation: Animation, index: int):
    from structface.render.base import Scene

    mesh = animation.face.mesh
    return Scene(animation.vertices[index], mesh.triangles, mesh.colors, mesh.material,
                 animation.wrinkle[index], animation.wrinkle_angle[index], animation.shade[index],
                 mesh.cull_mask())
