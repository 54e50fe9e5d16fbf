"""Signed-distance primitives and smooth blends (vectorised over points (n, 3))."""

from __future__ import annotations

import numpy as np


def length(v):
    """The Euclidean length of each vector along the last axis (2 or 3 long): the same sums
    in the same order as ``np.linalg.norm``, so bit for bit its value, at a third of its cost
    (its reduction over an axis three long was most of generating a head)."""
    total = v[..., 0] * v[..., 0]
    for axis in range(1, v.shape[-1]):
        total = total + v[..., axis] * v[..., axis]
    return np.sqrt(total)


def ellipsoid(p, centre, radii):
    """Approximate signed distance to an ellipsoid (exact on the surface, good near it)."""
    centre, radii = np.asarray(centre, dtype=float), np.asarray(radii, dtype=float)
    k0 = k1 = 0.0                # per axis, as ``length`` sums them: no (n, 3) temporaries
    for axis in range(3):
        q = (p[..., axis] - centre[axis]) / radii[axis]
        scaled = q / radii[axis]
        k0, k1 = k0 + q * q, k1 + scaled * scaled
    k0, k1 = np.sqrt(k0), np.sqrt(k1)
    return np.where(k1 > 1e-12, k0 * (k0 - 1.0) / np.maximum(k1, 1e-12), -min(radii))


def capsule(p, a, b, ra, rb=None):
    """Distance to a segment a-b with radius tapering from ra to rb."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    rb = ra if rb is None else rb
    ab = b - a
    t = np.clip(((p - a) @ ab) / (ab @ ab), 0.0, 1.0)
    closest = a + t[..., None] * ab
    return length(p - closest) - (ra + (rb - ra) * t)


def capped_cylinder_y(p, centre_xz, radii_xz, y_low, y_high):
    """An elliptic cylinder along y, cut flat at y_low and y_high."""
    q = np.stack([(p[..., 0] - centre_xz[0]) / radii_xz[0],
                  (p[..., 2] - centre_xz[1]) / radii_xz[1]], axis=-1)
    radial = (length(q) - 1.0) * min(radii_xz)
    vertical = np.maximum(y_low - p[..., 1], p[..., 1] - y_high)
    return np.maximum(radial, vertical)


def smin(a, b, k):
    """Polynomial smooth union with blend radius k (mm)."""
    h = np.clip(0.5 + 0.5 * (b - a) / k, 0.0, 1.0)
    return b * (1 - h) + a * h - k * h * (1 - h)


def smax(a, b, k):
    """Smooth intersection; ``smax(a, -b, k)`` carves b out of a."""
    return -smin(-a, -b, k)
