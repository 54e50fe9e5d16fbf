"""Print what each AU does on a head against the measured targets (data/measured.yaml):

    python tools/check_magnitudes.py [--face head-5000]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from structface import api  # noqa: E402
from structface.geometry.builtin import get_face  # noqa: E402
from structface.model.load import load_model  # noqa: E402
from structface.model.measured import load_targets, measure  # noqa: E402


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--face", default="head-5000")
    args = parser.parse_args(argv)
    model = load_model()
    face = get_face(args.face, model)
    rest = api.pose("0", model=model, face=face).deformed.vertices
    failed = 0
    for t in load_targets():
        got = measure(t, rest, api.pose(t.pose, model=model, face=face).deformed.vertices, face)
        ok = t.holds(got)
        failed += not ok
        what = f"{t.measure} {t.direction or t.to or ''}".strip()
        print(f"{'ok ' if ok else 'NO '} {t.pose:8s} {t.landmark:20s} {what:26s} "
              f"{got:7.2f}  want {t.wanted():16s} {t.source}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
