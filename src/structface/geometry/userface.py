"""Faces users bring: a mesh file plus a landmark file, aligned to the canonical head.

The mesh is moved into the head frame by the similarity (scale, rotation, translation) that best
maps its 68 iBUG landmarks onto the canonical ones (Umeyama 1991); the remaining named landmarks are
carried over by a thin-plate warp and settled onto the nearest vertex. Deformed vertices go back
to the mesh's own frame on export.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.interpolate import RBFInterpolator

from structface.errors import StructfaceError
from structface.geometry.face import Face, make_face
from structface.geometry.head import INTERIOR, SKIN
from structface.geometry.mesh import MATERIAL_SKIN, Mesh
from structface.model.load import Model


@dataclass(frozen=True)
class Similarity:
    """x_head = scale * rotation @ x_mesh + translation."""

    scale: float
    rotation: np.ndarray
    translation: np.ndarray

    def to_head(self, points):
        return self.scale * np.asarray(points) @ self.rotation.T + self.translation

    def to_mesh(self, points):
        return (np.asarray(points) - self.translation) @ self.rotation / self.scale


def umeyama(source: np.ndarray, target: np.ndarray) -> Similarity:
    """The similarity that maps source points onto target points in the least-squares sense."""
    mu_s, mu_t = source.mean(axis=0), target.mean(axis=0)
    a, b = source - mu_s, target - mu_t
    cov = b.T @ a / len(source)
    u, d, vt = np.linalg.svd(cov)
    sign = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        sign[2, 2] = -1
    rotation = u @ sign @ vt
    variance = (a ** 2).sum() / len(source)
    if variance <= 1e-12:
        raise StructfaceError("the landmarks are all at one point")
    scale = float(np.trace(np.diag(d) @ sign) / variance)
    return Similarity(scale, rotation, mu_t - scale * rotation @ mu_s)


OFF_SURFACE_MM = 8.0


def _check_on_surface(vertices, triangles, points, source: str) -> None:
    """Refuse landmarks that fit a face's shape but float off this mesh (another scan's file, or
    the wrong units for some of them): the median landmark must lie within a few millimetres, or
    within one and a half edges on a coarse mesh, of a vertex."""
    from scipy.spatial import cKDTree

    edges = vertices[triangles[:, [1, 2, 0]]] - vertices[triangles]
    spacing = float(np.median(np.linalg.norm(edges, axis=2)))
    distance = float(np.median(cKDTree(vertices).query(np.asarray(points))[0]))
    if distance > max(OFF_SURFACE_MM, 1.5 * spacing):
        raise StructfaceError(f"the landmarks do not fit the mesh: after alignment they lie "
                              f"{distance:.0f} mm (median) from its surface", source=source)


def default_landmark_path(mesh_path: Path) -> Path:
    return Path(mesh_path).with_suffix(".landmarks.json")


def coloured_skin(colours: np.ndarray):
    """A ``dress`` for a mesh whose file gives its colours: all skin, in those colours."""
    def dress(head_vertices: np.ndarray) -> tuple:
        n = len(head_vertices)
        return (np.asarray(colours, dtype=float), np.full(n, MATERIAL_SKIN),
                np.zeros(n, dtype=np.int64), ("skin",))
    return dress


def _interior(landmark: str, catalogue) -> bool:
    base = landmark.split("-", 1)[1] if catalogue.landmarks[landmark].side else landmark
    return base in INTERIOR


def _skin_of(part: np.ndarray, part_names: tuple) -> np.ndarray:
    """Which points are skin (all of them on a mesh without parts)."""
    if "skin" not in part_names:
        return np.ones(len(part), bool)
    return np.asarray(part) == part_names.index("skin")


def _nearest_on(vertices: np.ndarray, triangles: np.ndarray, skin: np.ndarray, catalogue):
    """``nearest(landmark, point)``: the vertex nearest ``point``, among the skin's for a
    landmark of the skin, and among those whose normal points the landmark's way for one that
    ``faces`` up or down (the closed lips' two sides: nearest alone, the upper and lower lips'
    lateral landmarks fell on one vertex of the scan head). A scan's lids lie a millimetre over
    its eyeballs: the warped lid landmarks fell on the eyeball, and the lower lids did not rise
    in a smile."""
    from structface.geometry.kernels import vertex_normals

    skin_indices = np.flatnonzero(skin)
    upward = vertex_normals(vertices, triangles)[:, 1]
    facing = {"up": skin_indices[upward[skin_indices] > FACING],
              "down": skin_indices[upward[skin_indices] < -FACING]}

    def nearest(landmark: str, point: np.ndarray) -> int:
        entry = catalogue.landmarks[landmark]
        if entry.region in OFF_SKIN or not len(skin_indices):
            return int(np.argmin(np.linalg.norm(vertices - point, axis=1)))
        among = facing.get(entry.faces, ())
        if len(among):
            gap = np.linalg.norm(vertices[among] - point, axis=1)
            if gap.min() <= FACING_REACH:
                return int(among[np.argmin(gap)])
        return int(skin_indices[np.argmin(np.linalg.norm(vertices[skin_indices] - point,
                                                         axis=1))])
    return nearest


# a vertex faces up (or down) for a landmark that `faces` so where its unit normal's upward
# part is above FACING (the lips' contact surfaces are near level, their fronts near upright),
# and is taken where one lies within FACING_REACH mm of the landmark: a mesh whose lips are
# one smooth surface (no contact faces) keeps its nearest vertex, not one under the chin
FACING, FACING_REACH = 0.3, 2.0


OFF_SKIN = ("eyeball",)          # landmarks.yaml regions whose landmarks are not on the skin


def _with_grown(vertices, triangles, colours, material, part, part_names, grown=()):
    """The mesh's arrays with the parts ``dress`` grew on it appended (``grown``: name, head-
    frame points, triangles over them, colours and material, each; a name the mesh has
    already, such as an eyeball's, adds to that part)."""
    part_names = tuple(part_names)
    for name, points, faces, tint, kind in grown:
        if not len(points):
            continue
        if name not in part_names:
            part_names += (name,)
        triangles = np.concatenate([triangles, np.asarray(faces) + len(vertices)])
        vertices = np.concatenate([vertices, points])
        colours = np.concatenate([colours, tint])
        material = np.concatenate([material, np.full(len(points), kind)])
        part = np.concatenate([part, np.full(len(points), part_names.index(name))])
    return vertices, triangles, colours, material, part, part_names


def user_face(name: str, vertices: np.ndarray, triangles: np.ndarray,
              given: dict[str, np.ndarray], model: Model, *, source: str,
              dress=None) -> Face:
    """A user's mesh (``vertices`` and ``triangles`` in its own frame and units) bound to the
    regions in the head frame, from the landmarks ``given`` on it (their file is ``source``,
    for messages); ``Face.frame`` maps it back. ``dress(head_vertices)`` gives its colours,
    materials, parts and part names (default: all skin), and optionally the parts it grows on
    the skin (``_with_grown``: the scan head's lashes, brows' hairs, iris caps and lacrimal
    fluid)."""
    catalogue = model.landmarks
    canonical = {n: np.array(lm.position) for n, lm in catalogue.landmarks.items()}
    names = list(given)
    frame = umeyama(np.array([given[n] for n in names]), np.array([canonical[n] for n in names]))
    head_vertices = frame.to_head(vertices)
    given_head = {n: frame.to_head(p[None])[0] for n, p in given.items()}
    residual = np.sqrt(np.mean([np.sum((given_head[n] - canonical[n]) ** 2) for n in names]))
    if residual > 25.0:
        raise StructfaceError(f"the landmarks do not fit a face: after alignment they lie "
                              f"{residual:.0f} mm (RMS) from the canonical head; check their order",
                              source=source)
    _check_on_surface(head_vertices, triangles, [given_head[n] for n in names], source)
    warp = RBFInterpolator(np.array([canonical[n] for n in names]),
                           np.array([given_head[n] - canonical[n] for n in names]),
                           kernel="thin_plate_spline", smoothing=1.0)
    n = len(head_vertices)
    dressed = (np.tile(SKIN, (n, 1)), np.full(n, MATERIAL_SKIN), np.zeros(n, dtype=np.int64),
               ("skin",)) if dress is None else dress(head_vertices)
    head_vertices, triangles, colours, material, part, part_names = \
        _with_grown(head_vertices, triangles, *dressed)
    positions: dict[str, np.ndarray] = {}
    indices: dict[str, int] = {}
    others = [n for n in canonical if n not in given_head]
    warped = canonical_array = np.array([canonical[n] for n in others])
    if others:
        warped = canonical_array + warp(canonical_array)
    nearest = _nearest_on(head_vertices, triangles, _skin_of(part, part_names), catalogue)
    for landmark, point in zip(others, warped):
        if _interior(landmark, catalogue):
            positions[landmark] = point
            continue
        indices[landmark] = nearest(landmark, point)
        positions[landmark] = head_vertices[indices[landmark]]
    for landmark, point in given_head.items():
        positions[landmark] = point
        if not _interior(landmark, catalogue):     # an eyeball's centre is no vertex's
            indices[landmark] = nearest(landmark, point)
    mesh = Mesh(name, head_vertices, triangles, colours, material, part, part_names, indices)
    return dataclasses.replace(make_face(mesh, model, positions), frame=frame)
