"""docs/astronaut-fit.jpg: scikit-image's astronaut (public domain; tests/fixtures/photos)
fitted by `structface fit`, then the fitted face at neutral, at 6+12+25 and three-quarter, and
four frames of `say "Hello, I am glad to see you again." --emotion happiness` on it. Needs the
fit extra (pip install 'structface[fit]'):

    python tools/astronaut_sheet.py
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
PHOTO = ROOT / "tests" / "fixtures" / "photos" / "astronaut-face.png"
OUT = ROOT / "docs" / "astronaut-fit.jpg"
SAID = "Hello, I am glad to see you again."
SIZE = 256
FRAMES = (0.9, 1.4, 1.9, 2.4)              # seconds into the speech: talking, smiling, a blink


def _structface(*args: str) -> None:
    subprocess.run([sys.executable, "-m", "structface", *args, "-q"], check=True)


def main() -> None:
    from structface import api
    from structface.model.load import load_model
    from structface.render import RenderSettings
    from structface.render.frames import frame_scene
    from structface.render.base import get_renderer

    with tempfile.TemporaryDirectory() as folder:
        face = Path(folder) / "astronaut.face"
        _structface("fit", str(PHOTO), "-o", str(face))
        stills = []
        for facs, view in (("0", "front"), ("6+12+25", "front"), ("6+12+25", "three-quarter")):
            out = Path(folder) / f"{len(stills)}.png"
            _structface("pose", facs, "--face", str(face), "--view", view, "--size",
                        f"{SIZE}x{SIZE}", "-o", str(out))
            stills.append(Image.open(out).convert("RGB"))
        model = load_model()
        _, script = api.say(SAID, emotion="happiness", model=model)
        animation = api.animate(script, face=str(face), model=model)
        renderer, settings = get_renderer(), RenderSettings(width=SIZE, height=SIZE)
        talking = [Image.fromarray(renderer.render(frame_scene(
            animation, int(round(t * animation.fps))), settings)) for t in FRAMES]
    photo = Image.open(PHOTO).convert("RGB").resize((SIZE, SIZE))
    tiles = [photo, *stills, *talking]
    sheet = Image.new("RGB", (4 * SIZE, 2 * SIZE), (255, 255, 255))
    for i, tile in enumerate(tiles):
        sheet.paste(tile, ((i % 4) * SIZE, (i // 4) * SIZE))
    sheet.save(OUT, quality=88)
    print(f"{len(tiles)} tiles -> {OUT.relative_to(ROOT)} "
          f"({np.asarray(sheet).shape[1]}x{np.asarray(sheet).shape[0]})")


if __name__ == "__main__":
    main()
