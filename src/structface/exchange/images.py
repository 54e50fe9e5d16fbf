"""PNG images, written whole or not at all."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from structface.exchange.atomic import atomic_output


def write_png(path: Path, image: np.ndarray) -> None:
    from PIL import Image

    with atomic_output(Path(path)) as handle:
        Image.fromarray(np.ascontiguousarray(image, dtype=np.uint8)).save(handle, format="PNG",
                                                                          optimize=False)
