"""Write data/faces.yaml: each built-in head's point and triangle counts, the generator sources
they come from, and how long preparing it took here the first time (build and bind), so that
`structface faces` answers without building the heads and a first run can say how long it will
take; and data/heads/: the heads a fresh install uses most, each with its binding to the
default model, as cache entries installed with the package (a first `structface pose` would
otherwise spend 10 s building head-30000). Run after changing the head generator, the binding
or the default model's regions: python tools/count_faces.py"""

import os
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from structface.geometry import meshcache
from structface.geometry.face import default_face
from structface.geometry.builtin import DEFAULT_FACE
from structface.geometry.head import RESOLUTIONS, build_head
from structface.model.load import load_model

TARGET = Path(__file__).parents[1] / "src" / "structface" / "data" / "faces.yaml"
# the heads shipped: the helper's, the tests' and the default faces of `animate` and `pose`
# (about 4 MB in all; head-100000 would add 9 MB for a face few first runs use)
SHIPPED = ("head-400", "head-1200", "head-5000", "head-30000")


def main() -> None:
    model = load_model()
    rows = {}
    shipped = meshcache.SHIPPED
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as empty:
        os.environ["STRUCTFACE_CACHE"] = cache           # a first run: nothing cached
        meshcache.SHIPPED = Path(empty)                   # nor shipped
        shutil.rmtree(shipped, ignore_errors=True)
        shipped.mkdir()
        for name in RESOLUTIONS:
            before = set(Path(cache).iterdir())
            start = time.perf_counter()
            mesh = build_head(name)
            default_face(name, model)
            rows[name] = {"points": int(mesh.points), "triangles": int(len(mesh.triangles)),
                          "source_key": meshcache.source_key(name),
                          "prepare_s": round(time.perf_counter() - start)}
            print(name, rows[name])
            if name in SHIPPED:
                for entry in set(Path(cache).iterdir()) - before:
                    _ship(entry, shipped / entry.name)
    header = ("# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to\n"
              "# build and bind each the first time, on the 2-core development machine).\n")
    body = {"format": "structface-faces/1", "default": DEFAULT_FACE, "faces": rows}
    TARGET.write_text(header + yaml.safe_dump(body, sort_keys=False), encoding="utf-8")


def _ship(entry: Path, target: Path) -> None:
    """A cache entry, compressed (the cache stores bindings uncompressed: they load faster)."""
    with np.load(entry, allow_pickle=False) as data:
        arrays = {key: data[key] for key in data.files}
    np.savez_compressed(target, **arrays)
    print("  shipped", target.name, f"{target.stat().st_size / 1e6:.2f} MB")


if __name__ == "__main__":
    main()
