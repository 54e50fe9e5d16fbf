"""Skin stretching (paper 7.4) for any point set bound to regions.

A point i of region k moves as a blend of the displacement of k's centroid and that of the
nearest other centroid j, weighted by closeness: ``d_i = w D_k + (1 - w) D_j`` with
``w = |p - C_j| / (|p - C_k| + |p - C_j|)``. Candidates for j are k's skin neighbours, so a point
never blends across a furrow. Points of rigid figures (eyeballs, jaw, skull) move rigidly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from structface.model.regions import RegionDB
from structface.solve.ual import RegionState, rigid_transform


@dataclass(frozen=True)
class SkinBinding:
    """Which centroids each point blends (indices into the region database's names)."""

    own: np.ndarray          # (m,) region index
    other: np.ndarray        # (m,) nearest neighbouring centroid, or -1
    weight: np.ndarray       # (m,) weight of the own centroid
    rigid: np.ndarray        # (m,) bool: the point belongs to a rigid figure


def skin_neighbours(regions: RegionDB) -> dict[str, set[str]]:
    """For each region, the regions its skin may blend with: skin connections either way; a
    furrow's strip blends with the regions bordering it. Rigid figures blend with nothing."""
    out: dict[str, set[str]] = {name: set() for name in regions.names}
    for conn in regions.connections:
        if conn.kind in ("skin", "blend"):
            out[conn.source].add(conn.target)
            out[conn.target].add(conn.source)
        elif conn.kind == "furrow":
            out[conn.target].add(conn.source)
    for name in regions.names:
        if regions.regions[name].is_rigid:
            out[name] = set()
        else:
            out[name] = {n for n in out[name] if not regions.regions[n].is_rigid}
    return out


def bind_points(points: np.ndarray, point_regions, regions: RegionDB, homes: dict) -> SkinBinding:
    """Bind points (m, 3) whose regions are given by name to the centroids they blend."""
    points = np.asarray(points, dtype=float)
    names = regions.names
    index = {n: i for i, n in enumerate(names)}
    centroids = np.array([homes[n] for n in names])
    neighbours = skin_neighbours(regions)
    own = np.array([index[r] for r in point_regions], dtype=int)
    other = np.full(len(points), -1, dtype=int)
    weight = np.ones(len(points))
    rigid = np.array([regions.regions[r].is_rigid for r in point_regions], dtype=bool)
    for i, (point, region) in enumerate(zip(points, point_regions)):
        candidates = sorted(neighbours[region])
        if rigid[i] or not candidates:
            continue
        cand = np.array([index[c] for c in candidates])
        dist = np.linalg.norm(centroids[cand] - point, axis=1)
        j = int(cand[np.argmin(dist)])
        d_own = float(np.linalg.norm(centroids[own[i]] - point))
        d_other = float(dist.min())
        other[i] = j
        weight[i] = d_other / (d_own + d_other) if d_own + d_other > 0 else 1.0
    return SkinBinding(own, other, weight, rigid)


def skin(points: np.ndarray, binding: SkinBinding, state: RegionState, regions: RegionDB,
         pivots: dict) -> np.ndarray:
    """Deformed positions (m, 3) of the bound points for a resolved face state."""
    points = np.asarray(points, dtype=float)
    disp = np.asarray(state.displacement)
    other = np.where(binding.other >= 0, binding.other, binding.own)
    moved = points + (binding.weight[:, None] * disp[binding.own]
                      + (1.0 - binding.weight[:, None]) * disp[other])
    for k in np.unique(binding.own[binding.rigid]):
        name = state.names[k]
        mask = binding.rigid & (binding.own == k)
        moved[mask] = rigid_transform(regions.regions[name], pivots[name], state.rotation[k],
                                      state.translation[k], points[mask])
    return moved
