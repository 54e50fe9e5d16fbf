"""Count the skin triangles that turn over in a pose: their deformed normal points against
their rest normal, so the skin has folded and shows its (dark) inside. Use it while reworking
how a part bends; the neck folds at the head's tilts and turns (issue 23, item 2):

    python tools/count_folds.py [--face head-30000] [--below -90] 51E 55E 56E

``--below`` counts only triangles whose rest centre lies below this height (mm; the neck
starts about 90 mm below the eyes).
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from structface import api  # noqa: E402
from structface.geometry.builtin import get_face  # noqa: E402
from structface.model.load import load_model  # noqa: E402


def unit_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    a, b, c = (points[triangles[:, k]] for k in range(3))
    n = np.cross(b - a, c - a)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("poses", nargs="+")
    parser.add_argument("--face", default="head-30000")
    parser.add_argument("--below", type=float, default=None)
    args = parser.parse_args(argv)
    model = load_model()
    face = get_face(args.face, model)
    mesh = face.mesh
    skin = mesh.part_mask("skin")
    triangles = mesh.triangles[skin[mesh.triangles].all(axis=1)]
    rest = unit_normals(mesh.vertices, triangles)
    centres = mesh.vertices[triangles].mean(axis=1)
    counted = np.ones(len(triangles), bool) if args.below is None else centres[:, 1] < args.below
    names = model.regions.names
    for expression in args.poses:
        deformed = api.pose(expression, model=model, face=face).deformed.vertices
        turned = counted & (np.einsum("ij,ij->i", rest, unit_normals(deformed, triangles)) < 0)
        regions = Counter(names[face.binding.labels[t[0]]] for t in triangles[turned])
        print(f"{expression:>8}: {int(turned.sum()):5d} turned over",
              ", ".join(f"{r} {n}" for r, n in regions.most_common(4)))


if __name__ == "__main__":
    main()
