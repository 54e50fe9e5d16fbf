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
    from structface.geometry.face import HEAD_FIGURE, deform_sequence, keep_lids_outside

    homes, pivots = (dict(face.homes), dict(face.pivots)) if face is not None else face_frame(model)
    keys = solve_keyframes(script, model, homes, pivots, step=ANIMATION_KEY_STEP)
    times = frame_times(script.duration, fps)
    if face is None:
        return Animation(script, fps, times, keys, None, None, None, None, None, None)
    deformed = deform_sequence(face, keys.arrays, model)
    points = deformed.vertices
    if smoothing:
        home = np.array([homes[n] for n in keys.names])
        centroids = home + np.asarray(keys.arrays["displacement"])
        classes = region_classes(model, keys.names)
        weights = smoothing_weights(keys.times, centroids, classes)
        points = smooth_points(points, weights, classes[face.binding.labels])
    vertices = inbetween(keys.times, points, times)
    if HEAD_FIGURE not in keys.names or \
            not np.any(keys.arrays["rotation"][:, keys.names.index(HEAD_FIGURE)]):
        vertices = keep_lids_outside(face, vertices)
    attrs = {}
    for name in ("wrinkle", "shade"):
        values = inbetween(keys.times, getattr(deformed, name), times)
        attrs[name] = np.clip(values, 0, 1, out=values)      # a new array: clipped in place
    nearest = np.clip(np.searchsorted(keys.times, times), 0, len(keys.times) - 1)
    return Animation(script, fps, times, keys, face, points, vertices, attrs["wrinkle"],
                     deformed.wrinkle_angle[nearest], attrs["shade"])


def frame_scene(animation: Animation, index: int):
    from structface.render.base import Scene

    mesh = animation.face.mesh
    return Scene(animation.vertices[index], mesh.triangles, mesh.colors, mesh.material,
                 animation.wrinkle[index], animation.wrinkle_angle[index], animation.shade[index],
                 mesh.cull_mask())


def rendered_frames(animation: Animation, settings):
    """The animation's frames as sRGB images, in order (``render.base.render_sequence``)."""
    from structface.render.base import render_sequence

    return render_sequence(lambda i: frame_scene(animation, i), animation.frames, settings)
