"""A disk cache for generated meshes, keyed by the generator's own source and data, and for
meshes' bindings to a region database, keyed by the binding's source and everything it reads.

Set STRUCTFACE_CACHE to choose the folder (default: structface in the user's cache folder,
$XDG_CACHE_HOME or ~/.cache); delete it at will.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from pathlib import Path

import numpy as np

from structface.atomic import atomic_output
from structface.geometry.mesh import Mesh

SOURCES = ("headshape.py", "head.py", "sdf.py", "mesh.py")
BINDING_SOURCES = ("binding.py", "skin.py", "mesh.py", "meshcache.py")


def source_key(name: str) -> str:
    """What a generated mesh depends on (the generator's sources and data), as a short hash."""
    here = Path(__file__).parent
    digest = hashlib.sha256(name.encode())
    for source in SOURCES:
        digest.update((here / source).read_bytes())
    digest.update((here.parent / "data" / "landmarks.yaml").read_bytes())
    return digest.hexdigest()[:20]


# entries made by tools/count_faces.py and installed with the package: the built-in heads a
# fresh install uses most, with their bindings to the default model. Their names carry their
# keys, as the cache's do, so that one goes unused once its sources change.
SHIPPED = Path(__file__).parents[1] / "data" / "heads"


def folder() -> Path:
    from structface import user_cache_folder
    return Path(os.environ.get("STRUCTFACE_CACHE") or user_cache_folder() / "structface")


def _through(path: Path, load, make, save):
    """``load(entry)`` of the npz entry at ``path``, or of the one shipped by that name, where
    there is a sound one; otherwise ``make()``, stored at ``path`` by ``save(handle, value)``
    where the disk allows."""
    for source in (path, SHIPPED / path.name):
        if _readable(source):
            try:
                with np.load(source, allow_pickle=False) as data:
                    return load(data)
            except (OSError, ValueError, KeyError):
                pass                  # a damaged entry is made again
    value = make()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_output(path) as handle:
            save(handle, value)
    except OSError:
        pass                          # no cache where the disk is read-only
    return value


def _readable(path: Path) -> bool:
    """Whether there is an entry to read (a cache folder that cannot be read is no cache)."""
    try:
        return path.is_file()
    except OSError:
        return False


def mesh_path(name: str) -> Path:
    """Where the generated mesh ``name`` is cached."""
    return folder() / f"{name}-{source_key(name)}.npz"


def mesh_stored(name: str) -> bool:
    """Whether the generated mesh ``name`` is cached or shipped: no need to build it."""
    path = mesh_path(name)
    return _readable(path) or _readable(SHIPPED / path.name)


def cached(name: str, generate) -> Mesh:
    def load(data):
        meta = json.loads(str(data["meta"]))
        return Mesh(name, data["vertices"], data["triangles"], data["colors"], data["material"],
                    data["part"], tuple(meta["parts"]), meta["landmarks"])

    def save(handle, mesh):
        meta = json.dumps({"parts": list(mesh.part_names), "landmarks": dict(mesh.landmarks)})
        np.savez_compressed(handle, vertices=mesh.vertices, triangles=mesh.triangles,
                            colors=mesh.colors, material=mesh.material, part=mesh.part,
                            meta=np.array(meta))

    return _through(mesh_path(name), load, lambda: generate(name), save)


def cached_binding(mesh: Mesh, regions, landmark_positions, homes, smooth: bool, bind):
    """``bind(mesh, regions, landmark_positions, homes, smooth=smooth)``, from the disk when
    the same mesh was bound to the same regions before (binding a 5,000-point head takes
    0.2-0.3 s; loading it, a few milliseconds)."""
    key = _binding_key(mesh, regions, landmark_positions, homes, smooth)
    return _through(folder() / f"binding-{key}.npz", _binding_from,
                    lambda: bind(mesh, regions, landmark_positions, homes, smooth=smooth),
                    lambda handle, binding: np.savez(handle, **_binding_arrays(binding)))


def _binding_key(mesh: Mesh, regions, landmark_positions, homes, smooth: bool) -> str:
    here = Path(__file__).parent
    digest = hashlib.sha256(b"smooth" if smooth else b"sharp")
    for source in BINDING_SOURCES:
        digest.update((here / source).read_bytes())
    for array in (mesh.vertices, mesh.triangles, mesh.part):
        digest.update(np.ascontiguousarray(array).tobytes())
    digest.update(json.dumps([list(mesh.part_names), sorted(mesh.landmarks.items())]).encode())
    # frozen dataclasses: a full, stable repr; without the file's path, so that a binding
    # made here is the one an install elsewhere finds (the shipped ones)
    digest.update(repr(dataclasses.replace(regions, source="")).encode())
    for points in (landmark_positions, homes):
        for name in sorted(points):
            digest.update(name.encode())
            digest.update(np.asarray(points[name], dtype=float).tobytes())
    return digest.hexdigest()[:24]


def _binding_arrays(binding) -> dict:
    rigid = binding.rigid
    return {"labels": binding.labels, "furrow_region": binding.furrow_region,
            "furrow_profile": binding.furrow_profile, "centroids": binding.centroids,
            **_sparse_arrays("soft", binding.soft), **_sparse_arrays("crease", binding.crease),
            "rigid_regions": np.array([r for r, _, _ in rigid], dtype=np.int64),
            "rigid_sizes": np.array([len(v) for _, v, _ in rigid], dtype=np.int64),
            "rigid_vertices": np.concatenate([v for _, v, _ in rigid] or [np.zeros(0, int)]),
            "rigid_weights": np.concatenate([w for _, _, w in rigid] or [np.zeros(0)])}


def _binding_from(data):
    import scipy.sparse as sp

    from structface.geometry.binding import MeshBinding

    soft, crease = (sp.csr_matrix((data[f"{name}_data"], data[f"{name}_indices"],
                                   data[f"{name}_indptr"]), shape=tuple(data[f"{name}_shape"]))
                    for name in ("soft", "crease"))
    ends = np.cumsum(data["rigid_sizes"])
    rigid = tuple((int(r), data["rigid_vertices"][end - size:end],
                   data["rigid_weights"][end - size:end])
                  for r, size, end in zip(data["rigid_regions"], data["rigid_sizes"], ends))
    return MeshBinding(data["labels"], data["furrow_region"], data["furrow_profile"], soft,
                       rigid, data["centroids"], crease)


def _sparse_arrays(name: str, matrix) -> dict:
    matrix = matrix.tocsr()
    return {f"{name}_data": matrix.data, f"{name}_indices": matrix.indices,
            f"{name}_indptr": matrix.indptr, f"{name}_shape": np.array(matrix.shape)}
