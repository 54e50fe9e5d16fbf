"""The default head's shape: an implicit surface sculpted from anthropometric landmarks.

The skin is the zero set of a signed distance built from ellipsoids and capsules blended smoothly
(cranium, face mass, cheekbones, brow ridge, nose, lips, chin, jaw, neck), with eye sockets carved
and the lids laid over the eyeballs. Its proportions follow landmarks.yaml (Farkas's adult
averages). The surface is star-shaped about CENTRE, so it can be sampled along rays at any density.
"""

from __future__ import annotations

import numpy as np

from structface.geometry.sdf import capped_cylinder_y, capsule, ellipsoid, length, smax, smin

CENTRE = np.array([0.0, 8.0, -86.0])
EYE_CENTRES = np.array([[31.5, 0.0, -12.0], [-31.5, 0.0, -12.0]])
EYE_RADIUS = 12.0
LID_THICKNESS = 1.1
NECK_BOTTOM = -175.0
ALAR_GROOVE = 1.2                 # mm deep
ALAR_GROOVE_WIDTH = 1.0


def skin_sdf(p: np.ndarray) -> np.ndarray:
    """Signed distance (mm, negative inside) of the default head's skin."""
    x = np.abs(p[..., 0])
    q = np.stack([x, p[..., 1], p[..., 2]], axis=-1)          # bilateral features use |x|
    cranium = ellipsoid(p, (0.0, 16.0, -86.0), (75.0, 90.0, 96.0))
    forehead = ellipsoid(p, (0.0, 30.0, -40.0), (62.0, 58.0, 46.0))
    d = smin(cranium, forehead, 18.0)
    face = ellipsoid(p, (0.0, -40.0, -44.0), (57.0, 66.0, 52.0))
    d = smin(d, face, 24.0)
    cheekbone = ellipsoid(q, (44.0, -16.0, -15.0), (22.0, 15.0, 16.0))
    d = smin(d, cheekbone, 16.0)
    cheek = ellipsoid(q, (35.0, -46.0, -17.0), (21.0, 24.0, 18.0))
    d = smin(d, cheek, 18.0)
    jaw = capsule(q, (50.0, -72.0, -54.0), (17.0, -100.0, -12.0), 9.0, 11.0)
    d = smin(d, jaw, 18.0)
    chin = ellipsoid(p, (0.0, -97.0, -9.0), (21.0, 16.0, 19.0))
    d = smin(d, chin, 10.0)
    muzzle = ellipsoid(p, (0.0, -60.0, -10.0), (31.0, 25.0, 21.0))
    d = smin(d, muzzle, 10.0)
    brow = capsule(q, (12.0, 19.0, 2.5), (50.0, 20.0, -13.0), 6.5, 5.0)
    d = smin(d, brow, 9.0)
    # eye sockets, then the lids laid over the eyeballs
    socket = ellipsoid(q, (31.0, 1.0, -2.0), (19.0, 12.5, 11.0))
    d = smax(d, -socket, 8.0)
    lids = length(q - np.array([31.5, 0.0, -12.0])) - (EYE_RADIUS + LID_THICKNESS)
    d = smin(d, lids, 4.5)
    # the inner corner: skin sloping from the nose's side down to the lids, where the socket
    # alone left a pit 16 mm deep between the nose and the eyeball
    canthus = ellipsoid(q, (16.5, -0.5, -4.0), (4.5, 4.0, 8.0))
    d = smin(d, canthus, 3.0)
    # nose: bridge, tip, alae, columella
    bridge = capsule(p, (0.0, 9.0, 2.5), (0.0, -29.0, 20.5), 6.0, 7.5)
    tip = ellipsoid(p, (0.0, -33.5, 20.5), (8.5, 8.0, 8.5))
    columella = capsule(p, (0.0, -38.0, 20.0), (0.0, -45.0, 11.0), 3.2, 3.5)
    # the nose widens from the bridge to its base: side walls sloping down to the wings, and a
    # tip of two domes rather than one ball
    walls = ellipsoid(p, (0.0, -30.0, 7.0), (11.5, 11.5, 10.5))
    domes = ellipsoid(q, (3.2, -33.5, 20.0), (6.5, 7.5, 8.5))
    lobule = smin(smin(smin(bridge, walls, 6.0), smin(tip, domes, 3.0), 5.0), columella, 4.0)
    cheeks = d
    d = smin(d, lobule, 4.5)
    # the wings flow into the tip but meet the cheek in a sharp blend with a groove along it
    # (the alar crease); the nostrils open under them, between the wing and the columella
    alae = ellipsoid(q, (12.0, -40.0, 6.5), (6.2, 5.2, 8.5))
    groove = ALAR_GROOVE * np.exp(-((alae - cheeks) / ALAR_GROOVE_WIDTH) ** 2
                                  - (np.minimum(alae, cheeks) / 2.0) ** 2)
    d = smin(d, smin(alae, lobule, 3.5), 1.2) + groove
    nostrils = ellipsoid(q, (6.8, -45.3, 12.0), (2.4, 2.6, 4.6))
    d = smax(d, -nostrils, 1.0)
    # lips
    upper = ellipsoid(p, (0.0, -61.0, 2.5), (24.0, 5.8, 11.5))
    lower = ellipsoid(p, (0.0, -71.5, 1.5), (21.0, 6.2, 11.0))
    d = smin(d, smin(upper, lower, 2.0), 4.5)
    # ears: a simple form, tilted back, with a hollow (concha)
    ear_p = q - np.array([72.0, -10.0, -88.0])
    tilt = np.radians(14.0)
    ear_local = np.stack([ear_p[..., 0], np.cos(tilt) * ear_p[..., 1] - np.sin(tilt) * ear_p[..., 2],
                          np.sin(tilt) * ear_p[..., 1] + np.cos(tilt) * ear_p[..., 2]], axis=-1)
    ear = ellipsoid(ear_local, (0.0, 0.0, 0.0), (10.0, 31.0, 17.0)) - _ear_relief(ear_local)
    concha = ellipsoid(ear_local, (10.0, -6.0, 3.0), (7.0, 12.5, 8.0))
    d = smin(d, smax(ear, -concha, 1.5), 5.0)
    # neck
    neck = capped_cylinder_y(p, (0.0, -80.0), (53.0, 56.0), NECK_BOTTOM, 0.0)
    d = smin(d, neck, 22.0)
    return d


EAR_FOLDS = (          # (mm raised, radius, half-width, from angle, to angle) on the ear's face
    (3.0, 0.86, 0.10, -1.3, 2.5),      # the helix: the rim, from the lobule round to the crus
    (-2.2, 0.69, 0.09, -0.9, 2.1),     # the scapha: the groove inside it
    (2.0, 0.52, 0.10, -0.8, 1.9),      # the antihelix: the ridge about the concha
)


def _ear_relief(e: np.ndarray) -> np.ndarray:
    """How far the ear's outer face stands out of its ellipsoid (mm): rings about the concha
    by the ellipse's radius r and the angle a (0 at the back, up positive), faded on the
    ear's inner face. The ear's frame: x out of the head, y up it, z toward the face."""
    u, v = e[..., 1] / 31.0, e[..., 2] / 17.0
    r = np.sqrt(u * u + v * v)
    a = np.arctan2(u, -v)
    relief = np.zeros_like(r)
    for height, radius, width, start, end in EAR_FOLDS:
        along = np.clip(np.minimum(a - start, end - a) / 0.35, 0.0, 1.0)
        relief += height * along * np.exp(-((r - radius) / width) ** 2)
    tragus = 1.6 * np.exp(-((u + 0.12) / 0.10) ** 2 - ((v - 0.66) / 0.10) ** 2)
    return (relief + tragus) * np.clip(e[..., 0] / 6.0, 0.0, 1.0)


def raycast(directions: np.ndarray, *, offset: float = 0.0, r_max: float = 260.0,
            tolerance: float = 0.002, max_steps: int = 500) -> np.ndarray:
    """Distances along unit ``directions`` from CENTRE to the outermost crossing of the skin
    grown outward by ``offset`` mm (sphere tracing inward; the blends are not exact distances,
    so steps are damped)."""
    directions = np.asarray(directions, dtype=float)
    r = np.full(len(directions), r_max)
    active = np.arange(len(directions))
    for _ in range(max_steps):
        d = skin_sdf(CENTRE + r[active, None] * directions[active]) - offset
        done = np.abs(d) < tolerance
        step = np.where(d > 0, np.maximum(0.6 * d, tolerance * 0.5), 0.6 * d)
        r[active] -= step
        active = active[~done]
        if not len(active):
            break
    return r


def gradient(p: np.ndarray, h: float = 0.05) -> np.ndarray:
    g = np.empty_like(p)
    for axis in range(3):
        e = np.zeros(3)
        e[axis] = h
        g[:, axis] = (skin_sdf(p + e) - skin_sdf(p - e)) / (2 * h)
    return g


def project(points: np.ndarray, iterations: int = 8) -> np.ndarray:
    """Move points onto the skin along the distance gradient (Newton steps)."""
    p = np.array(points, dtype=float)
    for _ in range(iterations):
        d = skin_sdf(p)
        g = gradient(p)
        p -= (d / np.maximum((g * g).sum(axis=1), 1e-9))[:, None] * g
    return p


def sample_skin(directions: np.ndarray, rows: int, columns: int, relax: int = 6) -> np.ndarray:
    """Skin points for a rows x columns grid of unit directions from CENTRE (row-major, columns
    wrapping around): hit the skin along each ray, then relax the grid over the surface (move
    each point toward its neighbours' mean, settle it back onto the skin) so that points spread
    into the folds that rays graze (lips, nostrils, lids)."""
    grid = (CENTRE + raycast(directions)[:, None] * directions).reshape(rows, columns, 3)
    for _ in range(relax):
        mean = 0.25 * (np.roll(grid, 1, axis=1) + np.roll(grid, -1, axis=1)
                       + np.concatenate([grid[:1], grid[:-1]]) + np.concatenate([grid[1:], grid[-1:]]))
        moved = grid + 0.5 * (mean - grid)
        moved[0], moved[-1] = grid[0], grid[-1]
        grid = project(moved.reshape(-1, 3), iterations=3).reshape(rows, columns, 3)
    return grid.reshape(-1, 3)


def surface_point(xy: np.ndarray, z_guess: np.ndarray | None = None) -> np.ndarray:
    """Skin points whose frontal (x, y) are given, met by rays along -z from in front."""
    xy = np.asarray(xy, dtype=float)
    z = np.full(len(xy), 60.0)
    for _ in range(400):
        d = skin_sdf(np.column_stack([xy, z]))
        if np.all(np.abs(d) < 0.002):
            break
        z -= np.where(d > 0, np.maximum(0.6 * d, 0.001), 0.6 * d)
    return np.column_stack([xy, z])
