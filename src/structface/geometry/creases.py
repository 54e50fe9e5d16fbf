"""Where a face's wrinkles, lines and pores lie: per vertex, a crease coordinate whose whole
numbers plus a half are the creases, the direction across them, and a gain that limits how many
show, from each region's `crease` (regions.yaml) and the rest mesh; and the rest position and
pore depth (each region's `pores`) that fix the renderer's pores to the skin. The renderer draws
a narrow groove at each crease, so that a wrinkled region shows a few curved lines where FACS
puts them (forehead lines parallel to the brows, crow's feet fanning from the eye's corner)
rather than evenly spaced stripes; creases and pores stay on the skin as it moves."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from structface.model.regions import CreaseSpec

NO_FIELD = -1.0
COLUMNS = 9      # crease coordinate, direction (2), gain, texture, rest position (3), pores
# a texture (hair's strands) shows where the colour is darker than this linear luminance,
# fully from the second
DARK = (0.12, 0.06)


def dark(colours: np.ndarray) -> np.ndarray:
    """How dark each colour is, 0 (skin) to 1 (hair)."""
    luminance = np.asarray(colours) @ np.array([0.2126, 0.7152, 0.0722])
    return np.clip((DARK[0] - luminance) / (DARK[0] - DARK[1]), 0.0, 1.0)


def crease_field(points: np.ndarray, weights, regions, landmarks,
                 colours: np.ndarray | None = None) -> np.ndarray:
    """(n, COLUMNS) per point: crease coordinate (in spacings), direction across the creases
    (x, y in the head frame), gain (0-1; ``NO_FIELD`` where no region gives the point a crease,
    and the renderer falls back on the solve's wrinkle angle), the strength the creases always
    have there (the region's ``texture``; a hair texture only where ``colours`` are dark); the
    point's rest position, and its pores' depth (its regions' ``pores``, blended as their
    wrinkles are; none where the colour is hair's).
    Each point takes the creases of the region that shows the most of its wrinkles there
    (``weights``, the binding's (n, R) crease weights): a furrow's strip beside the glabella
    shows the glabella's lines."""
    specs = [region.crease for region in regions.values()]
    has = np.array([spec is not None for spec in specs], dtype=float)
    weights = sp.csr_matrix(weights)
    masked = weights @ sp.diags(has)
    owner = np.asarray(masked.argmax(axis=1)).ravel()
    shown = np.asarray(masked.max(axis=1).todense()).ravel() > 0
    out = np.zeros((len(points), COLUMNS))
    out[:, 3] = NO_FIELD
    for index in np.unique(owner[shown]):
        mine = shown & (owner == index)
        out[mine, :5] = _field(points[mine], specs[index], landmarks)
        if specs[index].hair:
            out[mine, 4] *= 0.0 if colours is None else dark(colours[mine])
    out[:, 5:8] = points
    out[:, 8] = _pores(weights, regions, colours)
    return out


def _pores(weights: sp.csr_matrix, regions, colours: np.ndarray | None) -> np.ndarray:
    """Each point's pore depth: its regions' ``pores`` weighted as their wrinkles blend there."""
    depth = np.array([region.pores for region in regions.values()])
    total = np.asarray(weights.sum(axis=1)).ravel()
    pores = (weights @ depth) / np.maximum(total, 1e-12)
    if colours is not None:
        pores *= 1.0 - dark(colours)
    return np.where(total > 0, pores, 0.0)


def _field(points: np.ndarray, spec: CreaseSpec, landmarks) -> np.ndarray:
    # the layout's plane: the front's (x, y), or the side's (z, y); directions across the
    # creases are the front's (x, y): a side layout's lie partly in depth, and tilt the normal
    # up and down only
    axes = [2, 1] if spec.plane == "side" else [0, 1]
    xy = points[:, axes]
    at = np.array([landmarks[name] for name in spec.landmarks], dtype=float).reshape(-1, 3)
    gain = np.ones(len(xy))
    if spec.mode in ("along", "rings"):          # creases parallel to a path, or about a point
        if spec.mode == "along":
            distance, across = _from_polyline(xy, at[:, axes])
        else:
            offset = (xy - at.mean(axis=0)[axes]) * np.array([1.0, 1.0 / spec.aspect])
            distance = np.linalg.norm(offset, axis=1)
            across = offset / np.maximum(distance, 1e-9)[:, None]
        coordinate = distance / spec.spacing - spec.offset + 0.5
        if spec.count:
            gain = np.clip(spec.offset + spec.count - distance / spec.spacing, 0.0, 1.0)
    elif spec.mode in ("meridians", "around"):   # creases fanning out by an angle
        if spec.mode == "meridians":             # down the head from the landmark's vertical
            offset = points - at[0]
            angle = np.arctan2(offset[:, 0], offset[:, 2])
            across = np.column_stack([np.cos(angle), np.zeros(len(xy))])
        else:
            offset = xy - at[0][axes]
            angle = np.arctan2(offset[:, 1], offset[:, 0])
            across = np.column_stack([-np.sin(angle), np.cos(angle)])
        coordinate = angle * spec.radius / spec.spacing
    else:
        radians = np.radians(spec.angle)
        across = np.tile([-np.sin(radians), np.cos(radians)], (len(xy), 1))
        coordinate = xy @ across[0] / spec.spacing
    if spec.plane == "side":
        across = np.tile([0.0, 1.0], (len(xy), 1))
    return np.column_stack([coordinate, across, gain, np.full(len(xy), spec.texture)])


def _from_polyline(xy: np.ndarray, path: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each point's distance from the polyline and the unit direction away from it."""
    best = np.full(len(xy), np.inf)
    away = np.zeros((len(xy), 2))
    for a, b in zip(path[:-1], path[1:]):
        segment = b - a
        t = np.clip((xy - a) @ segment / max(segment @ segment, 1e-12), 0.0, 1.0)
        offset = xy - (a + t[:, None] * segment)
        distance = np.linalg.norm(offset, axis=1)
        closer = distance < best
        best[closer] = distance[closer]
        away[closer] = offset[closer]
    length = np.linalg.norm(away, axis=1, keepdims=True)
    normal = np.array([-(path[-1] - path[0])[1], (path[-1] - path[0])[0]])
    normal = normal / max(np.linalg.norm(normal), 1e-12)
    away = np.where(length > 1e-9, away / np.maximum(length, 1e-9), normal)
    return best, away
