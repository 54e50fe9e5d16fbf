"""A mesh's own look as its file gives it (exchange/materials.py reads and writes it): its
materials and the corners' texture coordinates, which exports carry back out."""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np


class Material(NamedTuple):
    diffuse: np.ndarray              # Kd, linear RGB 0-1 (MTL colours are stored linear)
    texture: Path | None             # map_Kd, resolved beside the library
    line: int
    image: object = None             # the texture itself where the file embeds it (a glTF's,
                                     # a PIL image)


class Appearance(NamedTuple):
    """A mesh file's own look, written back when the face is exported (OBJ, glTF): each
    triangle's corners' texture coordinates (v up, as OBJ has them; NaN where none), its
    material (an index into ``names``, -1 for none) and the materials its file gives (name:
    Material)."""

    corner_uv: np.ndarray
    triangle_material: np.ndarray
    names: tuple[str, ...]
    library: dict

    def kept(self, rows: np.ndarray) -> "Appearance":
        """The look of the triangles ``rows`` (a mask or indices) alone, in their order."""
        return self._replace(corner_uv=self.corner_uv[rows],
                             triangle_material=self.triangle_material[rows])
