"""A disk cache for generated meshes, keyed by the generator's own source and data.

Set STRUCTFACE_CACHE to choose the folder (default: ~/.cache/structface); delete it at will.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np

from structface.exchange.atomic import atomic_output
from structface.geometry.mesh import Mesh

SOURCES = ("headshape.py", "head.py", "sdf.py", "mesh.py")


def _key(name: str) -> str:
    here = Path(__file__).parent
    digest = hashlib.sha256(name.encode())
    for source in SOURCES:
        digest.update((here / source).read_bytes())
    digest.update((here.parent / "data" / "landmarks.yaml").read_bytes())
    return digest.hexdigest()[:20]


def folder() -> Path:
    return Path(os.environ.get("STRUCTFACE_CACHE", Path.home() / ".cache" / "structface"))


def cached(name: str, generate) -> Mesh:
    path = folder() / f"{name}-{_key(name)}.npz"
    if path.is_file():
        try:
            with np.load(path, allow_pickle=False) as data:
                meta = json.loads(str(data["meta"]))
                return Mesh(name, data["vertices"], data["triangles"], data["colors"],
                            data["material"], data["part"], tuple(meta["parts"]),
                            meta["landmarks"])
        except (OSError, ValueError, KeyError):
            pass                      # a damaged cache entry is regenerated
    mesh = generate(name)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        meta = json.dumps({"parts": list(mesh.part_names), "landmarks": dict(mesh.landmarks)})
        with atomic_output(path) as handle:
            np.savez_compressed(handle, vertices=mesh.vertices, triangles=mesh.triangles,
                                colors=mesh.colors, material=mesh.material, part=mesh.part,
                                meta=np.array(meta))
    except OSError:
        pass                          # no cache where the disk is read-only
    return mesh
