"""The README's picture of the default face, docs/faces.png: neutral, 1+2+5B+26, 6+12+25;
4+5+7+23, 1+4+15B+54+64, the neutral profile (DEFAULT_FACE, person; 300 x 300 each):

    python tools/make_readme_images.py
"""

from __future__ import annotations

import sys
from pathlib import Path

from PIL import Image

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from structface import api  # noqa: E402
from structface.geometry.builtin import DEFAULT_FACE, get_face  # noqa: E402
from structface.model.load import load_model  # noqa: E402
from structface.render import RenderSettings  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TILES = [("0", "front"), ("1+2+5B+26", "front"), ("6+12+25", "front"),
         ("4+5+7+23", "front"), ("1+4+15B+54+64", "front"), ("0", "profile")]
SIZE = 300


def main() -> None:
    model = load_model()
    face = get_face(DEFAULT_FACE, model)
    sheet = Image.new("RGB", (3 * SIZE, 2 * SIZE))
    for i, (expr, view) in enumerate(TILES):
        image = api.render(api.pose(expr, model=model, face=face),
                           RenderSettings(width=SIZE, height=SIZE, view=view))
        sheet.paste(Image.fromarray(image), ((i % 3) * SIZE, (i // 3) * SIZE))
    sheet.save(ROOT / "docs" / "faces.png", optimize=True)
    print(ROOT / "docs" / "faces.png")


if __name__ == "__main__":
    main()
