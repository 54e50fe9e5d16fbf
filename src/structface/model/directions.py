"""Directions in the head frame, relative to a region's side.

The head frame is right-handed, in millimetres: +x toward the subject's left, +y up, +z out of the
face. A region's side is +1 (left), -1 (right) or 0 (midline); it fixes which way is "lat" (out,
away from the midline) and "med" (in). Midline regions use the absolute `left`/`right` instead.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

MOVE_DIRECTIONS = ("up", "down", "med", "lat", "fwd", "back", "left", "right")
ROTATE_DIRECTIONS = ("up", "down", "med", "lat", "left", "right", "tilt-left", "tilt-right")

SYNONYMS = {
    "upward": "up", "raise": "up", "downward": "down", "lower": "down",
    "in": "med", "medial": "med", "central": "med", "inward": "med",
    "out": "lat", "lateral": "lat", "outward": "lat",
    "forward": "fwd", "front": "fwd", "backward": "back", "into": "back",
}

SIDE_NAMES = {1: "left", -1: "right", 0: "midline"}


def canonical_direction(word: str) -> str | None:
    """The canonical name of a direction word (``UP``, ``central``, ``out``), or None."""
    word = word.strip().lower()
    word = SYNONYMS.get(word, word)
    if word in MOVE_DIRECTIONS or word in ROTATE_DIRECTIONS:
        return word
    return None


def unit(direction: str, side: int) -> np.ndarray | None:
    """Unit vector of a move direction for a region on ``side``; None where it is undefined
    (``med``/``lat`` on a midline region)."""
    if direction in ("med", "lat"):
        if side == 0:
            return None
        sign = side if direction == "lat" else -side
        return np.array([float(sign), 0.0, 0.0])
    return {
        "up": np.array([0.0, 1.0, 0.0]), "down": np.array([0.0, -1.0, 0.0]),
        "fwd": np.array([0.0, 0.0, 1.0]), "back": np.array([0.0, 0.0, -1.0]),
        "left": np.array([1.0, 0.0, 0.0]), "right": np.array([-1.0, 0.0, 0.0]),
    }[direction]


def _x_keys(side: int) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Keys naming the +x and -x directions for a side, most specific first."""
    if side > 0:
        return ("lat", "left"), ("med", "right")
    if side < 0:
        return ("med", "left"), ("lat", "right")
    return ("left", "lat", "med"), ("right", "lat", "med")


def _pick(spec: Mapping[str, float], keys: tuple[str, ...], default: float) -> float:
    for key in keys:
        if key in spec:
            return float(spec[key])
    return default


def axis_limits(max_motion: Mapping[str, float], side: int) -> tuple[np.ndarray, np.ndarray]:
    """The (low, high) corners of the clipping box of a region, per axis (mm)."""
    pos_x, neg_x = _x_keys(side)
    high = np.array([_pick(max_motion, pos_x, 0.0), _pick(max_motion, ("up",), 0.0),
                     _pick(max_motion, ("fwd",), 0.0)])
    low = -np.array([_pick(max_motion, neg_x, 0.0), _pick(max_motion, ("down",), 0.0),
                     _pick(max_motion, ("back",), 0.0)])
    return low, high


def signed_factors(spec: Mapping[str, float], side: int, default: float = 0.0
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Per-axis factors for positive and negative components of a vector (a direction-keyed spec)."""
    pos_x, neg_x = _x_keys(side)
    positive = np.array([_pick(spec, pos_x, default), _pick(spec, ("up",), default),
                         _pick(spec, ("fwd",), default)])
    negative = np.array([_pick(spec, neg_x, default), _pick(spec, ("down",), default),
                         _pick(spec, ("back",), default)])
    return positive, negative


def rotation_axis(direction: str, side: int) -> tuple[int, float] | None:
    """(axis index, sign) of a ROTATE direction: pitch ``down`` is +x, yaw ``left`` is +y,
    ``tilt-left`` (toward the left shoulder) is -z. ``med``/``lat`` yaw toward/away from the midline."""
    if direction in ("med", "lat"):
        if side == 0:
            return None
        toward_left = (direction == "lat") == (side > 0)
        return 1, 1.0 if toward_left else -1.0
    return {"down": (0, 1.0), "up": (0, -1.0), "left": (1, 1.0), "right": (1, -1.0),
            "tilt-left": (2, -1.0), "tilt-right": (2, 1.0)}.get(direction)


def rotation_limits(max_rotation: Mapping[str, float], side: int) -> tuple[np.ndarray, np.ndarray]:
    """The (low, high) rotation angles (degrees) about x, y, z."""
    if side > 0:
        yaw_pos, yaw_neg = ("lat", "left"), ("med", "right")
    elif side < 0:
        yaw_pos, yaw_neg = ("med", "left"), ("lat", "right")
    else:
        yaw_pos, yaw_neg = ("left",), ("right",)
    high = np.array([_pick(max_rotation, ("down",), 0.0), _pick(max_rotation, yaw_pos, 0.0),
                     _pick(max_rotation, ("tilt-right",), 0.0)])
    low = -np.array([_pick(max_rotation, ("up",), 0.0), _pick(max_rotation, yaw_neg, 0.0),
                     _pick(max_rotation, ("tilt-left",), 0.0)])
    return low, high


def rotation_matrix(angles_deg: np.ndarray) -> np.ndarray:
    """Rotation for angles about x, y, z (degrees, right-handed), applied roll, then pitch, then yaw:
    ``R = Ry @ Rx @ Rz`` (+x turns the front, +z, down). Angles (..., 3) give matrices
    (..., 3, 3), written out in closed form."""
    a = np.radians(np.asarray(angles_deg, dtype=float))
    cx, sx = np.cos(a[..., 0]), np.sin(a[..., 0])
    cy, sy = np.cos(a[..., 1]), np.sin(a[..., 1])
    cz, sz = np.cos(a[..., 2]), np.sin(a[..., 2])
    out = np.empty(a.shape[:-1] + (3, 3))
    out[..., 0, 0] = cy * cz + sy * sx * sz
    out[..., 0, 1] = sy * sx * cz - cy * sz
    out[..., 0, 2] = sy * cx
    out[..., 1, 0] = cx * sz
    out[..., 1, 1] = cx * cz
    out[..., 1, 2] = -sx
    out[..., 2, 0] = cy * sx * sz - sy * cz
    out[..., 2, 1] = sy * sz + cy * sx * cz
    out[..., 2, 2] = cy * cx
    return out


def mirror(vector) -> np.ndarray:
    """Mirror a head-frame vector across the midline plane (x -> -x)."""
    out = np.array(vector, dtype=float)
    out[..., 0] *= -1.0
    return out
