"""The landmark catalogue: named anatomical points and the 68-point iBUG scheme.

Every face exposes these points; the canonical file holds the default head's positions, the region
each landmark rides on, and the iBUG/300-W order.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import numpy as np

from structface.errors import StructfaceError
from structface import validate
from structface.model.directions import SIDE_NAMES
from structface.yamlio import load_data_file


@dataclass(frozen=True)
class Landmark:
    name: str
    position: tuple[float, float, float]
    region: str          # as written, without side; resolved against the region database
    side: int
    line: int
    # which way the surface under it faces ("up", "down"), where the closed lips put two
    # landmarks at one point: a mesh's vertex for it is one whose normal points that way
    faces: str | None = None


@dataclass(frozen=True)
class LandmarkSet:
    """Named landmarks in file order, and the iBUG 68 order as names."""

    source: str
    landmarks: Mapping[str, Landmark]
    ibug68: tuple[str, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.landmarks)

    def positions(self) -> np.ndarray:
        """Canonical positions, shape (n, 3), in ``names`` order."""
        return np.array([lm.position for lm in self.landmarks.values()], dtype=float)


def default_path(filename: str) -> Path:
    return Path(str(resources.files("structface") / "data" / filename))


def load_landmarks(path: Path | None = None) -> LandmarkSet:
    source, data = load_data_file(path, default_path("landmarks.yaml"), format_tag="structface-landmarks/1",
                                  keys={"units", "bilateral", "midline", "ibug68"}, what="the landmark file")
    found: dict[str, Landmark] = {}
    for section, sides in (("bilateral", (1, -1)), ("midline", (0,))):
        entries = validate.mapping(data.get(section, {}), what=section, source=source,
                                   line=data.line_of(section))
        for raw_name, entry in entries.items():
            line = entries.line_of(raw_name)
            base = validate.name(raw_name, what="a landmark name", source=source, line=line)
            entry = validate.mapping(entry, what=f"landmark {base}", source=source, line=line)
            validate.known_keys(entry, {"at", "region", "faces"}, what=f"landmark {base}",
                                source=source)
            if "at" not in entry or "region" not in entry:
                raise StructfaceError(f"landmark {base} needs `at` and `region`", source=source,
                                      line=line)
            at = validate.vector3(entry["at"], what=f"landmark {base} position", source=source,
                                  line=line)
            region = validate.name(entry["region"], what="a region name", source=source, line=line)
            faces = entry.get("faces")
            if faces not in (None, "up", "down"):
                raise StructfaceError(f"landmark {base}: faces is up or down", source=source,
                                      line=line, value=faces)
            for side in sides:
                full = base if side == 0 else f"{SIDE_NAMES[side]}-{base}"
                pos = at if side >= 0 else (-at[0], at[1], at[2])
                if full in found:
                    raise StructfaceError("duplicate landmark", source=source, line=line, value=full)
                found[full] = Landmark(full, pos, region, side, line, faces)
    ibug = data.get("ibug68")
    if not isinstance(ibug, list) or len(ibug) != 68:
        raise StructfaceError("`ibug68` must list exactly 68 landmark names", source=source,
                              line=data.line_of("ibug68"),
                              value=len(ibug) if isinstance(ibug, list) else ibug)
    for i, item in enumerate(ibug):
        if item not in found:
            raise StructfaceError(f"ibug68 point {i} names an unknown landmark", source=source,
                                  line=ibug.line_of(i), value=item)
    return LandmarkSet(source, MappingProxyType(found), tuple(ibug))
