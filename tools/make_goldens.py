"""Regenerate the golden renders in tests/golden (after a deliberate change to the look)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from structface import api  # noqa: E402
from structface.exchange.images import write_png  # noqa: E402
from structface.geometry.builtin import get_face  # noqa: E402
from structface.model.load import load_model  # noqa: E402
from structface.render import RenderSettings  # noqa: E402

GOLDEN = Path(__file__).resolve().parents[1] / "tests" / "golden"
CASES = [("neutral-front", "0", "front"), ("26E-front", "26E", "front"),
         ("12E-three-quarter", "6+12E", "three-quarter"), ("1+2+4-profile", "1+2+4E", "profile")]


def main():
    model = load_model()
    face = get_face("head-1200", model)
    GOLDEN.mkdir(exist_ok=True)
    for name, expr, view in CASES:
        image = api.render(api.pose(expr, model=model, face=face),
                           RenderSettings(width=128, height=128, view=view))
        write_png(GOLDEN / f"{name}.png", image)


if __name__ == "__main__":
    main()
