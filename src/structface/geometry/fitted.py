"""A face fitted to a photo (``structface fit``, fit/photofit.py): its folder, NAME.face/,
holds face.json (the identity modes' weights, the skin and hair colours the photo shows, the
fit's report), colours.npz (each vertex's colour as photographed, and how well it was seen)
and texture.jpg (the photo laid on the skin in the scan's texture layout, which exports
carry); ``--face NAME.face/`` takes it everywhere a face is taken, as a person of the scan
head (geometry/person.py) in those colours."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from structface.errors import StructfaceError

FORMAT = "structface-face/1"


def is_fitted(spec: str) -> bool:
    return Path(spec).is_dir() and (Path(spec) / "face.json").is_file()


def read_face(folder: Path) -> tuple[dict, np.ndarray]:
    """A fitted face's description and its vertices' colours; a damaged folder is named."""
    folder = Path(folder)
    source = str(folder / "face.json")
    try:
        data = json.loads((folder / "face.json").read_text())
        with np.load(folder / "colours.npz") as arrays:
            colours = arrays["colours"].astype(float)
    except (OSError, ValueError, KeyError) as exc:
        raise StructfaceError(f"not a fitted face this can read ({exc})", source=source) from None
    if not isinstance(data, dict) or data.get("format") != FORMAT or \
            not isinstance(data.get("identity"), list) or \
            not all(isinstance(w, (int, float)) for w in data["identity"]):
        raise StructfaceError(f"expected `format: {FORMAT}` and an identity (numbers)",
                              source=source)
    from structface.geometry.scanhead import scan_points
    if colours.shape != (scan_points(), 3):
        raise StructfaceError(f"its colours are for another mesh ({colours.shape[0]} points, "
                              f"the scan head has {scan_points()})",
                              source=str(folder / "colours.npz"))
    return data, colours


TEXTURE = "texture.jpg"


def texture_path(folder) -> Path | None:
    """A fitted face's skin texture, or None where its folder has none (fitted before
    textures were written)."""
    path = Path(folder) / TEXTURE
    return path if path.is_file() else None
