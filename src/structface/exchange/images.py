"""PNG images, written whole or not at all."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from structface.exchange import Format
from structface.atomic import atomic_output


def write_png(path: Path, image: np.ndarray) -> None:
    from PIL import Image

    with atomic_output(Path(path)) as handle:
        Image.fromarray(np.ascontiguousarray(image, dtype=np.uint8)).save(handle, format="PNG",
                                                                          optimize=False)


def _write_still(path: Path, image: np.ndarray, **_options) -> None:
    write_png(path, image)


FORMATS = (Format("png", (".png",), "still", "a PNG image", write=_write_still,
                  renders=True),)
