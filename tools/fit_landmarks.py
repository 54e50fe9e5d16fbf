"""Put the canonical landmarks of data/landmarks.yaml onto the generated default head.

Run after changing the head's shape: it rewrites each `at:` so that the point lies on the surface
(lid and lip landmarks on their margins, pupils on the cornea), keeping the file's comments.
tests/geometry/test_head.py checks that the file and the surface agree.
"""

import re
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from structface.geometry import head, headshape  # noqa: E402
from structface.model.landmarks import default_path  # noqa: E402

EYE_TS = {"eye-inner-corner": (0.0, "upper"), "upper-lid-inner": (0.28, "upper"),
          "upper-lid-mid": (0.517, "upper"), "upper-lid-outer": (0.73, "upper"),
          "eye-outer-corner": (1.0, "upper"), "lower-lid-inner": (0.28, "lower"),
          "lower-lid-mid": (0.517, "lower"), "lower-lid-outer": (0.73, "lower")}
MOUTH = {"mouth-corner", "inner-mouth-corner", "inner-upper-lip", "inner-lower-lip", "stomion",
         "inner-upper-lip-mid", "inner-lower-lip-mid"}
FRONTAL_MIN_Z = -25.0


def fitted(name: str, at: np.ndarray) -> np.ndarray:
    if name in EYE_TS:
        t, which = EYE_TS[name]
        upper, lower = head.eye_margins(np.array([t]), 1)
        xy = upper if which == "upper" else lower
        return headshape.surface_point(xy)[0]
    if name in ("pupil",):
        return np.array([31.5, 0.0, headshape.EYE_RADIUS + 0.7 - 12.0])
    if name in ("eyeball-centre",):
        return at
    if name in MOUTH:
        x = at[0] if name != "mouth-corner" else head.MOUTH_CORNER_X
        if name == "inner-mouth-corner":
            x = head.MOUTH_CORNER_X - 3.0
        t = np.clip(x / head.MOUTH_CORNER_X, -1, 1)
        y = head.STOMION_Y - 0.8 * t ** 2
        return headshape.surface_point(np.array([[x, y]]))[0]
    if name in ("tongue-tip", "jaw-joint", "head-pivot"):
        return at
    if at[2] > FRONTAL_MIN_Z and name not in ("temple", "zygion", "masseter", "gonion"):
        return headshape.surface_point(at[None, :2])[0]
    return headshape.project(at[None])[0]


def main() -> None:
    path = default_path("landmarks.yaml")
    lines = path.read_text().splitlines()
    pattern = re.compile(r"^(\s+)([a-z0-9-]+):(\s+)\{at: \[([^\]]+)\], region: ([a-z-]+)\}(.*)$")
    out = []
    for line in lines:
        m = pattern.match(line)
        if not m:
            out.append(line)
            continue
        at = np.array([float(v) for v in m.group(4).split(",")])
        new = fitted(m.group(2), at)
        coords = ", ".join(f"{v:6.1f}" for v in new)
        out.append(f"{m.group(1)}{m.group(2)}:{m.group(3)}{{at: [{coords}], region: {m.group(5)}}}"
                   f"{m.group(6)}")
    path.write_text("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
