"""Landmark files for user meshes.

JSON, any of these keys (coordinates in the mesh's own units and frame, or vertex indices)::

    {
      "ibug68": [[x, y, z], ...]            # the 68 iBUG/300-W points, in order
                 or [index, ...],           # ... or their vertex indices
      "named":  {"nose-tip": [x, y, z], "left-mouth-corner": 1234, ...}
    }

At least the 68 iBUG points, or the named landmarks that cover them, are needed: from them the
face is aligned to the canonical head and every other named landmark is carried over by a smooth
(thin-plate) warp and settled onto the mesh.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from structface.errors import StructfaceError
from structface.yamlio import load_json, read_text


def _point(value, vertices, source, what):
    if isinstance(value, bool):
        raise StructfaceError(f"{what}: expected [x, y, z] or a vertex index", source=source,
                              value=value)
    if isinstance(value, int):
        if not 0 <= value < len(vertices):
            raise StructfaceError(f"{what}: vertex index outside the mesh (0..{len(vertices) - 1})",
                                  source=source, value=value)
        return np.asarray(vertices[value], dtype=float)
    if (isinstance(value, list) and len(value) == 3
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
            and all(math.isfinite(v) for v in value)):
        return np.asarray(value, dtype=float)
    raise StructfaceError(f"{what}: expected [x, y, z] (finite numbers) or a vertex index",
                          source=source, value=value)


def read_landmark_file(path: Path, vertices: np.ndarray, catalogue) -> dict[str, np.ndarray]:
    """Named landmark positions given by a file (ibug68 entries become their catalogue names)."""
    path = Path(path)
    source = str(path)
    if not path.is_file():
        raise StructfaceError("landmark file not found (name the face's landmark file, or put "
                              f"{path.name} beside the mesh)", source=source)
    data = load_json(read_text(path), source=source)
    if not isinstance(data, dict) or not ({"ibug68", "named"} & set(data)):
        raise StructfaceError("a landmark file is a JSON object with `ibug68` and/or `named`",
                              source=source)
    found: dict[str, np.ndarray] = {}
    if "ibug68" in data:
        points = data["ibug68"]
        if not isinstance(points, list) or len(points) != 68:
            raise StructfaceError("`ibug68` must list exactly 68 points", source=source,
                                  value=len(points) if isinstance(points, list) else points)
        for i, value in enumerate(points):
            found[catalogue.ibug68[i]] = _point(value, vertices, source, f"ibug68 point {i}")
    named = data.get("named", {})
    if not isinstance(named, dict):
        raise StructfaceError("`named` must map landmark names to points", source=source)
    for name, value in named.items():
        if name not in catalogue.landmarks:
            raise StructfaceError("unknown landmark name", source=source, value=name)
        found[name] = _point(value, vertices, source, f"landmark {name}")
    missing = [n for n in catalogue.ibug68 if n not in found]
    if missing:
        raise StructfaceError(f"{len(missing)} of the 68 iBUG landmarks are missing, e.g. "
                              f"{missing[0]}", source=source)
    return found
