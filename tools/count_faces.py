"""Write data/faces.yaml: each built-in head's point and triangle counts, the generator sources
they come from, and how long preparing it took here the first time (build and bind), so that
`structface faces` answers without building the heads and a first run can say how long it will
take. Run after changing the head generator: python tools/count_faces.py"""

import os
import tempfile
import time
from pathlib import Path

import yaml

from structface.geometry import meshcache
from structface.geometry.face import default_face
from structface.geometry.head import DEFAULT_FACE, RESOLUTIONS, build_head
from structface.model.load import load_model

TARGET = Path(__file__).parents[1] / "src" / "structface" / "data" / "faces.yaml"


def main() -> None:
    model = load_model()
    rows = {}
    with tempfile.TemporaryDirectory() as cache:
        os.environ["STRUCTFACE_CACHE"] = cache           # a first run: nothing cached
        for name in RESOLUTIONS:
            start = time.perf_counter()
            mesh = build_head(name)
            default_face(name, model)
            rows[name] = {"points": int(mesh.points), "triangles": int(len(mesh.triangles)),
                          "source_key": meshcache.source_key(name),
                          "prepare_s": round(time.perf_counter() - start)}
            print(name, rows[name])
    header = ("# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to\n"
              "# build and bind each the first time, on the 2-core development machine).\n")
    body = {"format": "structface-faces/1", "default": DEFAULT_FACE, "faces": rows}
    TARGET.write_text(header + yaml.safe_dump(body, sort_keys=False), encoding="utf-8")


if __name__ == "__main__":
    main()
