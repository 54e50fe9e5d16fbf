"""A user's own mesh and landmark file (geometry.userface)."""

import json

import numpy as np
import pytest

from structface import api
from structface.errors import StructfaceError
from structface.exchange.meshes import write_mesh
from structface.geometry.builtin import get_face
from structface.geometry.head import build_head


def test_an_imported_mesh_of_another_topology_is_animated(model, imported):
    path, to_scan = imported
    face = api.face(path, model=model)
    assert face.frame.scale == pytest.approx(1000.0, rel=0.02)
    default = get_face("head-5000", model)
    p = api.pose("12E", model=model, face=face)
    q = api.pose("12E", model=model, face=default)
    # the same region and action files drive it: region motion matches the default head's
    assert np.allclose(p.state.displacement, q.state.displacement, atol=0.5)
    rise = p.landmarks["left-mouth-corner"][1] - face.landmark_positions["left-mouth-corner"][1]
    assert rise > 3.0
    labels = {model.regions.names[i] for i in np.unique(face.binding.labels)}
    assert {"left-lip-corner", "left-brow-medial", "chin-boss"} <= labels


def test_landmark_file_mistakes_are_clear(tmp_path, model):
    mesh = build_head("head-400")
    write_mesh(tmp_path / "m.obj", mesh.vertices, mesh.triangles)
    cases = {
        "missing": None,
        "notjson": "{",
        "short": json.dumps({"ibug68": [[0, 0, 0]] * 10}),
        "badindex": json.dumps({"ibug68": [10 ** 9] * 68}),
        "badname": json.dumps({"named": {"nose-tipp": [0, 0, 0]}}),
    }
    for name, text in cases.items():
        landmarks = tmp_path / f"{name}.json"
        if text is not None:
            landmarks.write_text(text)
        with pytest.raises(StructfaceError) as info:
            api.face(tmp_path / "m.obj", landmarks=landmarks, model=model)
        assert str(landmarks) in str(info.value) or name == "missing"


def test_a_mesh_with_twin_vertices_binds(tmp_path, model):
    """A mesh written with its slit's twin vertices (head-1200 as a PLY: the lips' and lids'
    twins sit at one position) has edges of no length; a vertex whose edges were all such
    made the blur's step infinite (OverflowError)."""
    mesh = build_head("head-1200")
    path = tmp_path / "twins.ply"
    write_mesh(path, mesh.vertices, mesh.triangles)
    ibug = [list(model.landmarks.landmarks[n].position) for n in model.landmarks.ibug68]
    (tmp_path / "twins.landmarks.json").write_text(json.dumps({"ibug68": ibug}))
    posed = api.pose("12E", model=model, face=path)
    assert np.isfinite(posed.deformed.vertices).all()
    assert np.abs(posed.deformed.vertices - mesh.vertices).max() > 1.0
