"""Binding a mesh to the regions (geometry.binding): coverage, furrows, weights, partings."""

import numpy as np
import pytest

from structface import api
from structface.geometry.builtin import get_face

SMALL = ("head-400", "head-1200", "head-5000")


def test_region_displacements_agree_across_resolutions(model):
    reference = None
    for name in SMALL:
        face = get_face(name, model)
        p = api.pose("1+2+5B+12+26", model=model, face=face)
        if reference is None:
            reference = p.state.displacement
        assert np.allclose(p.state.displacement, reference)


def test_regions_cover_each_resolution(model):
    for name in SMALL:
        face = get_face(name, model)
        labels = face.binding.labels
        assert (labels >= 0).all()
        covered = {model.regions.names[i] for i in np.unique(labels)}
        skin_regions = [n for n, r in model.regions.regions.items()
                        if not r.is_rigid and not r.is_furrow and n != "tongue"]
        share = np.mean([n in covered for n in skin_regions])
        assert share > (0.9 if name == "head-400" else 0.99), (name, share)
        for region in ("left-brow-medial", "left-lip-corner", "chin-boss", "nose-tip",
                       "left-upper-lid"):
            assert region in covered, (name, region)
        # each lip's red has both its bands, but on head-400, whose lips are a few vertices
        for lip in ("upper-lip-red-central", "lower-lip-red-central"):
            bands = model.regions.members(lip)
            present = [band in covered for band in bands]
            assert any(present) if name == "head-400" else all(present), (name, lip)


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_regions_never_grow_across_a_furrow(model, name):
    """No lip region reaches the cheek's side of the nasolabial furrow, nor a cheek region
    the lip's: an edge that crosses a furrow's path is no path for a region's growth (nor for
    the skin weights' blur). On head-5000 the 3-mm strip alone let the lip corner's edges
    step over it (5-mm columns) onto the cheek."""
    face = get_face(name, model)
    names, v, labels = model.regions.names, face.mesh.vertices, face.binding.labels
    path = np.array([face.landmark_positions[f"left-{n}"] for n in
                     ("alare", "nasolabial-top", "nasolabial-mid", "nasolabial-end")])
    along = (v[:, 1] > path[-1, 1]) & (v[:, 1] < path[0, 1]) & (v[:, 2] > 0)
    furrow_x = np.interp(v[:, 1], path[::-1, 1], path[::-1, 0])
    cheek_side = along & (v[:, 0] > furrow_x + 1.5)
    lip_side = along & (v[:, 0] < furrow_x - 1.5) & (v[:, 0] > 0)
    of = lambda *regions: np.isin(labels, [names.index(f"left-{r}") for r in regions])
    assert cheek_side.sum() > 20 and lip_side.sum() > 20
    assert not np.any(cheek_side & of("upper-lip-lateral", "upper-lip-medial", "lip-corner",
                                      "upper-lip-red-lateral-outer",
                                      "upper-lip-red-lateral-inner"))
    assert not np.any(lip_side & of("infraorbital", "malar", "buccal", "lateral-cheek"))


def test_weights_are_a_partition_of_unity(model):
    face = get_face("head-1200", model)
    soft = face.binding.soft
    rigid = np.zeros(face.mesh.points)
    for _, verts, w in face.binding.rigid:
        rigid[verts] += w
    total = np.asarray(soft.sum(axis=1)).ravel() + rigid
    assert np.allclose(total, 1.0)


def test_parted_regions_never_blend_where_a_mesh_joins_them(model):
    """A scan with closed eyes joins the lids with edges; `upper-lid // lower-lid` keeps the
    weights' blur from crossing there (without it the upper lids of a 40,962-point sphere head
    took up to a third of the lower lids' motion). On a small strip of two regions joined by
    edges, the blur mixes them unless they are parted."""
    import dataclasses

    import scipy.sparse as sp

    from structface.geometry.binding import _smooth, mesh_edges
    from structface.geometry.mesh import Mesh
    names = model.regions.names
    upper, lower = names.index("left-upper-lid"), names.index("left-lower-lid")
    columns = 8
    grid = np.array([[x, y, 0.0] for y in range(4) for x in range(columns)], dtype=float)
    triangles = np.array([t for y in range(3) for x in range(columns - 1) for t in (
        (y * columns + x, y * columns + x + 1, (y + 1) * columns + x + 1),
        (y * columns + x, (y + 1) * columns + x + 1, (y + 1) * columns + x))])
    mesh = Mesh("strip", grid * 0.5, triangles, np.ones((len(grid), 3)),
                np.zeros(len(grid), dtype=np.int64), np.zeros(len(grid), dtype=np.int64),
                ("skin",), {})
    labels = np.where(grid[:, 1] >= 2, upper, lower)
    own = sp.csr_matrix((np.ones(len(grid)), (np.arange(len(grid)), labels)),
                        shape=(len(grid), len(names)))
    rigid = np.array([model.regions.regions[n].is_rigid for n in names])
    edges = mesh_edges(triangles)
    crossing = np.zeros(len(edges), dtype=bool)
    unparted = dataclasses.replace(model.regions, connections=tuple(
        c for c in model.regions.connections if c.kind != "part"))
    (mixed,) = _smooth((own,), mesh, labels, unparted, rigid, edges, crossing)
    (kept,) = _smooth((own,), mesh, labels, model.regions, rigid, edges, crossing)
    assert mixed[labels == upper][:, lower].sum() > 0
    assert kept[labels == upper][:, lower].sum() == 0.0
