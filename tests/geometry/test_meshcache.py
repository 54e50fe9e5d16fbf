"""The cached skin binding (geometry.meshcache)."""

import numpy as np
import pytest

from structface.geometry import meshcache
from structface.geometry.head import build_head


def test_a_cached_binding_is_the_binding_and_follows_the_regions(tmp_path, monkeypatch, model):
    import dataclasses

    from structface.geometry import meshcache
    from structface.geometry.binding import bind_mesh

    monkeypatch.setenv("STRUCTFACE_CACHE", str(tmp_path))
    monkeypatch.setattr(meshcache, "SHIPPED", tmp_path / "none shipped")
    mesh = build_head("head-400")
    positions = {n: np.array(lm.position) for n, lm in model.landmarks.landmarks.items()}
    homes = model.regions.homes(positions)
    calls = []

    def bind(*args, **kwargs):
        calls.append(1)
        return bind_mesh(*args, **kwargs)

    fresh = meshcache.cached_binding(mesh, model.regions, positions, homes, True, bind)
    stored = meshcache.cached_binding(mesh, model.regions, positions, homes, True, bind)
    assert len(calls) == 1
    for name in ("labels", "furrow_region", "furrow_profile", "centroids"):
        assert np.array_equal(getattr(fresh, name), getattr(stored, name), equal_nan=True)
    for name in ("soft", "crease"):
        a, b = getattr(fresh, name), getattr(stored, name)
        assert (a != b).nnz == 0 and a.shape == b.shape
    assert [(r, v.tolist(), w.tolist()) for r, v, w in fresh.rigid] == \
        [(r, v.tolist(), w.tolist()) for r, v, w in stored.rigid]
    # other regions, or the sharp (unsmoothed) weights, are bound afresh
    meshcache.cached_binding(mesh, model.regions, positions, homes, False, bind)
    regions = dataclasses.replace(model.regions, max_hops=model.regions.max_hops + 1)
    meshcache.cached_binding(mesh, regions, positions, homes, True, bind)
    assert len(calls) == 3
    # a damaged entry is bound again
    for entry in tmp_path.glob("binding-*.npz"):
        entry.write_bytes(b"not an npz")
    again = meshcache.cached_binding(mesh, model.regions, positions, homes, True, bind)
    assert len(calls) == 4 and np.array_equal(again.labels, fresh.labels)


@pytest.mark.parametrize("name", ["head-400", "head-1200", "head-5000", "head-30000"])
def test_the_shipped_heads_and_bindings_are_current(name, tmp_path, monkeypatch, model):
    """A fresh install finds these heads and their bindings to the default model shipped
    (tools/count_faces.py writes them): nothing is built, nothing written to the cache."""
    from structface.geometry import meshcache
    from structface.geometry.head import _generate

    def stale(*args, **kwargs):
        raise AssertionError(f"{name}: run python tools/count_faces.py")

    monkeypatch.setenv("STRUCTFACE_CACHE", str(tmp_path))
    mesh = meshcache.cached(name, stale)
    positions = {n: np.array(lm.position) for n, lm in model.landmarks.landmarks.items()}
    homes = model.regions.homes(positions)
    meshcache.cached_binding(mesh, model.regions, positions, homes, True, stale)
    assert meshcache.mesh_stored(name) and not any(tmp_path.iterdir())
    if name == "head-400":            # the very mesh the generator makes
        made = _generate(name)
        assert np.array_equal(made.vertices, mesh.vertices)
        assert np.array_equal(made.triangles, mesh.triangles)


def test_a_binding_is_found_wherever_the_region_file_lies(tmp_path, model):
    """The key holds the regions' content, not the file's path: an installed package (its
    data files under site-packages) finds the bindings shipped from a source checkout."""
    import shutil

    from structface.geometry import meshcache
    from structface.model.load import load_model

    copy = tmp_path / "elsewhere" / "regions.yaml"
    copy.parent.mkdir()
    shutil.copy(model.regions.source, copy)
    moved = load_model(regions=copy)
    assert moved.regions.source != model.regions.source
    mesh = build_head("head-400")
    positions = {n: np.array(lm.position) for n, lm in model.landmarks.landmarks.items()}
    homes = model.regions.homes(positions)
    assert meshcache._binding_key(mesh, model.regions, positions, homes, True) == \
        meshcache._binding_key(mesh, moved.regions, positions, homes, True)


def test_the_cache_lives_in_the_users_cache_folder(monkeypatch, tmp_path):
    """STRUCTFACE_CACHE where it is set (and not empty), else structface in XDG_CACHE_HOME,
    else in ~/.cache: the folder ignored XDG_CACHE_HOME, and a cluster's users who point it
    at scratch space found their home's quota filled by generated heads."""
    monkeypatch.setenv("STRUCTFACE_CACHE", str(tmp_path / "chosen"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert meshcache.folder() == tmp_path / "chosen"
    monkeypatch.setenv("STRUCTFACE_CACHE", "")
    assert meshcache.folder() == tmp_path / "xdg" / "structface"
    monkeypatch.delenv("STRUCTFACE_CACHE")
    assert meshcache.folder() == tmp_path / "xdg" / "structface"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert meshcache.folder() == tmp_path / "home" / ".cache" / "structface"
