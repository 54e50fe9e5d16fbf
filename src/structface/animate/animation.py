"""An animation: an AU script resolved into frames of a face.

The region states of every keyframe are solved at once (they are small). The points are not:
a frame of head-5000 is 140 KB and a 10-minute narration has 18,000 frames, so frames are made
in blocks (``Animation.span``, ``Animation.blocks``) from just the keyframes they depend on,
and video and frame files are written block by block in bounded memory. ``vertices`` and the
other whole-sequence properties make every frame at once, for the exports that need them."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from structface.animate.script import AUScript
from structface.animate.timeline import (Keyframes, frame_times, inbetween, region_classes,
                                         smooth_points, smoothing_weights, solve_keyframes)
from structface.model.load import Model

ANIMATION_KEY_STEP = 0.05       # seconds between regular keyframes for animation
# frames made together when they are streamed (about 2 s at 30 fps: 9 MB of head-5000 points)
FRAME_BLOCK = 64


@dataclass(frozen=True)
class Frames:
    """Frames ``first`` onward of an animation, one row per frame."""

    first: int
    vertices: np.ndarray               # (B, n, 3)
    wrinkle: np.ndarray                # (B, n)
    wrinkle_angle: np.ndarray          # (B, n)
    shade: np.ndarray                  # (B, n)

    def __len__(self) -> int:
        return len(self.vertices)


def _whole_sequence(name: str, doc: str) -> property:
    """A property of an Animation: ``Frames.<name>`` of every frame (None without a face)."""
    def whole(self):
        return getattr(self._whole, name) if self._whole is not None else None
    return property(whole, doc=doc + " (None without a face).")


@dataclass(frozen=True)
class Animation:
    script: AUScript
    fps: float
    times: np.ndarray                  # (F,) seconds
    keyframes: Keyframes
    face: object                       # the Face, or None (region states only)
    model: Model
    smoothing: bool = True

    @property
    def frames(self) -> int:
        return len(self.times)

    def __repr__(self) -> str:
        on = f" on {self.face.name}" if self.face is not None else " (region states)"
        return (f"<Animation {self.script.duration:.2f} s: {self.frames} frames at "
                f"{self.fps:g} fps{on}>")

    def span(self, first: int, last: int) -> Frames:
        """Frames first..last-1, made from the keyframes they depend on (the same values as
        the whole sequence's: each step below reads only a keyframe's neighbours)."""
        if self.face is None:
            raise ValueError("an animation of region states alone has no frames")
        if not 0 <= first < last <= self.frames:
            raise IndexError(f"frames {first}..{last - 1} of {self.frames}")
        times = self.times[first:last]
        knots, deformed_keys = self._keys_for(times)
        keyed, deformed = self._smoothed(deformed_keys)
        inner = slice(knots.start - deformed_keys.start, knots.stop - deformed_keys.start)
        key_times = self.keyframes.times[knots]
        vertices = inbetween(key_times, keyed[inner], times)
        if self._lids_apart_from_the_head:
            from structface.geometry.face import keep_lids_outside
            vertices = keep_lids_outside(self.face, vertices)
        attrs = {}
        for name in ("wrinkle", "shade"):
            values = inbetween(key_times, getattr(deformed, name)[inner], times)
            attrs[name] = np.clip(values, 0, 1, out=values)      # a new array: clipped in place
        nearest = np.clip(np.searchsorted(self.keyframes.times, times), 0,
                          len(self.keyframes.times) - 1)
        return Frames(first, vertices, attrs["wrinkle"],
                      deformed.wrinkle_angle[nearest - deformed_keys.start], attrs["shade"])

    def blocks(self, size: int = FRAME_BLOCK):
        """The frames in order, ``size`` at a time."""
        for first in range(0, self.frames, size):
            yield self.span(first, min(self.frames, first + size))

    @cached_property
    def _whole(self) -> Frames | None:
        return self.span(0, self.frames) if self.face is not None else None

    vertices = _whole_sequence("vertices", "(F, n, 3): every frame's points")
    wrinkle = _whole_sequence("wrinkle", "(F, n): every frame's wrinkle strength")
    wrinkle_angle = _whole_sequence("wrinkle_angle", "(F, n): every frame's wrinkle angle")
    shade = _whole_sequence("shade", "(F, n): every frame's darkening")

    @cached_property
    def keyed_vertices(self) -> np.ndarray | None:
        """(K, n, 3): the smoothed keyframe points (None without a face)."""
        if self.face is None:
            return None
        return self._smoothed(slice(0, len(self.keyframes.times)))[0]

    def _keys_for(self, times: np.ndarray) -> tuple[slice, slice]:
        """The keyframes whose in-betweening covers ``times`` exactly as the whole sequence's
        would, and the wider range to deform for them. A cubic piece between two keyframes
        takes its slopes from one more on each side (the ends' from the two next to them), and
        smoothing moves a keyframe toward its two neighbours."""
        count = len(self.keyframes.times)
        if count < 4:
            return slice(0, count), slice(0, count)
        pieces = np.clip(np.searchsorted(self.keyframes.times, times[[0, -1]], side="right") - 1,
                         0, count - 2)
        first, last = max(int(pieces[0]) - 1, 0), min(int(pieces[1]) + 2, count - 1)
        return slice(first, last + 1), slice(max(first - 1, 0), min(last + 1, count - 1) + 1)

    def _smoothed(self, keys: slice):
        """The keyframes ``keys`` deformed, and their points smoothed (where the animation
        smooths; the first and last of a range that is not the whole have no neighbours
        there, so only the inner ones are smoothed as in the whole)."""
        from structface.geometry.face import deform_sequence

        arrays = {name: array[keys] for name, array in self.keyframes.arrays.items()}
        deformed = deform_sequence(self.face, arrays, self.model)
        points = deformed.vertices
        if self.smoothing:
            weights, point_class = self._smoothing_terms
            points = smooth_points(points, weights[keys], point_class)
        return points, deformed

    @cached_property
    def _smoothing_terms(self) -> tuple[np.ndarray, np.ndarray]:
        """Each keyframe's smoothing weight per movement class and each point's class."""
        keys = self.keyframes
        homes = dict(self.face.homes)
        home = np.array([homes[n] for n in keys.names])
        centroids = home + np.asarray(keys.arrays["displacement"])
        classes = region_classes(self.model, keys.names)
        return smoothing_weights(keys.times, centroids, classes), \
            classes[self.face.binding.labels]

    @cached_property
    def _lids_apart_from_the_head(self) -> bool:
        """Whether the lids are kept outside the eyeballs frame by frame (not where the head
        turns: the points are then no longer in the head frame)."""
        from structface.geometry.face import HEAD_FIGURE

        keys = self.keyframes
        return HEAD_FIGURE not in keys.names or \
            not np.any(keys.arrays["rotation"][:, keys.names.index(HEAD_FIGURE)])


def animate(script: AUScript, *, model: Model, face=None, fps: float = 30.0,
            smoothing: bool = True) -> Animation:
    """Resolve every keyframe; the face's frames (deformed, smoothed across the sequence and
    in-betweened at fps) are made when they are asked for."""
    from structface.model.load import face_frame

    homes, pivots = (dict(face.homes), dict(face.pivots)) if face is not None else face_frame(model)
    keys = solve_keyframes(script, model, homes, pivots, step=ANIMATION_KEY_STEP)
    return Animation(script, fps, frame_times(script.duration, fps), keys, face, model, smoothing)
