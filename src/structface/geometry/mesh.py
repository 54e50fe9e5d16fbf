"""Meshes: vertices, triangles and per-vertex attributes, as an immutable value."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

import numpy as np

MATERIAL_SKIN, MATERIAL_EYE, MATERIAL_TEETH, MATERIAL_MOUTH, MATERIAL_HAIR = 0, 1, 2, 3, 4
MATERIAL_NAMES = ("skin", "eye", "teeth", "mouth", "hair")


def triangle_materials(materials, triangles) -> np.ndarray:
    """Each triangle's material: its first vertex's (how the renderer shades a triangle, and
    how the exports group it)."""
    return np.asarray(materials)[np.asarray(triangles)[:, 0]]
# how a triangle's back face is drawn: as its front (two-sided), as the closed skin's dark
# inside, or not at all (a lining seen only from within, such as the mouth's cavity)
CULL_NONE, CULL_SKIN, CULL_LINING = 0, 1, 2


def _ro(array, dtype):
    array = np.ascontiguousarray(array, dtype=dtype)
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class Mesh:
    """A face mesh. ``part`` names each vertex's part (skin, left-eyeball, upper-teeth, ...);
    ``landmarks`` maps landmark names to vertex indices."""

    name: str
    vertices: np.ndarray          # (n, 3) mm, head frame
    triangles: np.ndarray         # (m, 3)
    colors: np.ndarray            # (n, 3) linear RGB
    material: np.ndarray          # (n,)
    part: np.ndarray              # (n,) index into part_names
    part_names: tuple[str, ...]
    landmarks: Mapping[str, int] = field(default_factory=dict)

    def __post_init__(self):
        n = len(self.vertices)
        object.__setattr__(self, "vertices", _ro(self.vertices, float))
        object.__setattr__(self, "triangles", _ro(self.triangles, np.int64))
        object.__setattr__(self, "colors", _ro(self.colors, float))
        object.__setattr__(self, "material", _ro(self.material, np.int64))
        object.__setattr__(self, "part", _ro(self.part, np.int64))
        object.__setattr__(self, "landmarks", MappingProxyType(dict(self.landmarks)))
        assert self.colors.shape == (n, 3) and self.part.shape == (n,)

    @property
    def points(self) -> int:
        return len(self.vertices)

    def __repr__(self) -> str:
        return f"<Mesh {self.name}: {self.points} points, {len(self.triangles)} triangles>"

    def cull_mask(self) -> np.ndarray:
        """Per triangle, how its back face is drawn (CULL_*): the default
        head's closed, outward skin shows its inside, dark, where an opening lets one see it
        (CULL_SKIN); the mouth's cavity, a lining seen only from within, is skipped from
        behind (CULL_LINING), or its near wall hid the teeth behind the lips; the rest, and
        user meshes of unknown orientation, are drawn two-sided (CULL_NONE)."""
        cached = getattr(self, "_cull", None)
        if cached is None:
            cached = np.full(len(self.triangles), CULL_NONE, dtype=np.int8)
            if "skin" in self.part_names and "left-eyeball" in self.part_names:
                part = self.part[self.triangles[:, 0]]
                skin = part == self.part_names.index("skin")
                v = self.vertices[self.triangles]
                normal = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
                centre = self.vertices[self.part == self.part_names.index("skin")].mean(axis=0)
                away = ((v.mean(axis=1) - centre) * normal).sum(axis=1) > 0
                cached[skin & away] = CULL_SKIN    # the rims turned inward stay two-sided
                if "mouth" in self.part_names:
                    cached[part == self.part_names.index("mouth")] = CULL_LINING
            cached.setflags(write=False)
            object.__setattr__(self, "_cull", cached)
        return cached

    def part_mask(self, name: str) -> np.ndarray:
        return self.part == self.part_names.index(name) if name in self.part_names else \
            np.zeros(self.points, dtype=bool)


class MeshBuilder:
    """Accumulates parts into one mesh."""

    def __init__(self):
        self.vertices, self.triangles, self.colors, self.material, self.part = [], [], [], [], []
        self.part_names: list[str] = []
        self.count = 0

    def add(self, part: str, vertices, triangles, colors, material: int) -> np.ndarray:
        """Add a part; return the global indices of its vertices."""
        vertices = np.asarray(vertices, dtype=float)
        if part not in self.part_names:
            self.part_names.append(part)
        index = self.part_names.index(part)
        colors = np.broadcast_to(np.asarray(colors, dtype=float), vertices.shape)
        self.vertices.append(vertices)
        self.triangles.append(np.asarray(triangles, dtype=np.int64) + self.count)
        self.colors.append(colors)
        self.material.append(np.full(len(vertices), material))
        self.part.append(np.full(len(vertices), index))
        ids = np.arange(self.count, self.count + len(vertices))
        self.count += len(vertices)
        return ids

    def build(self, name: str, landmarks: Mapping[str, int]) -> Mesh:
        return Mesh(name, np.concatenate(self.vertices), np.concatenate(self.triangles),
                    np.concatenate(self.colors), np.concatenate(self.material),
                    np.concatenate(self.part), tuple(self.part_names), landmarks)


def grid_triangles(rows: int, cols: int, *, wrap: bool = False, offset: int = 0,
                   mirror_from: int | None = None) -> np.ndarray:
    """Two triangles per cell of a rows x cols vertex grid (row-major), counter-clockwise when
    rows go up and columns go right as seen from outside. Cells are split along the diagonal
    from their first corner to the opposite one, except those from column ``mirror_from`` on
    (but a wrapping grid's last, which closes the ring), split along the other: the mirror
    image of the cells before that column (a face's midline), so that a grid whose columns are
    symmetric about it is triangulated symmetrically too."""
    r, c = np.meshgrid(np.arange(rows - 1), np.arange(cols if wrap else cols - 1), indexing="ij")
    a = r * cols + c
    b = r * cols + (c + 1) % cols
    d = (r + 1) * cols + c
    e = (r + 1) * cols + (c + 1) % cols
    mirrored = np.zeros(c.shape, dtype=bool) if mirror_from is None else \
        (c >= mirror_from) & (c < cols - 1)
    mirrored = mirrored[..., None]
    first = np.where(mirrored, np.stack([a, b, d], -1), np.stack([a, b, e], -1))
    second = np.where(mirrored, np.stack([b, e, d], -1), np.stack([a, e, d], -1))
    tris = np.concatenate([first.reshape(-1, 3), second.reshape(-1, 3)])
    return tris + offset


def uv_sphere(centre, radius, rows: int, cols: int, polar: np.ndarray | None = None):
    """A latitude-longitude sphere with its poles on the z axis (its rows at ``polar`` angles
    from +z, radians, if given); returns vertices, triangles and each vertex's angle from +z."""
    polar = np.linspace(0.0, np.pi, rows) if polar is None else np.asarray(polar, dtype=float)
    rows = len(polar)
    azimuth = np.linspace(0.0, 2 * np.pi, cols, endpoint=False)
    p, a = np.meshgrid(polar, azimuth, indexing="ij")
    local = np.stack([np.sin(p) * np.cos(a), np.sin(p) * np.sin(a), np.cos(p)], -1).reshape(-1, 3)
    tris = grid_triangles(rows, cols, wrap=True)
    # orient outward: the grid runs from +z (polar 0) toward -z
    tris = tris[:, ::-1]
    return np.asarray(centre) + radius * local, tris, p.reshape(-1)
