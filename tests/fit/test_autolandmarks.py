"""Landmarks found on a mesh without a landmark file (geometry.autolandmarks): the renders,
MediaPipe's landmarks, their casting back. The tests that need MediaPipe run where the fit extra
is installed (.ci/run makes a second environment for them); the rest run everywhere."""

import numpy as np
import pytest

from structface import api
from structface.cli import main
from structface.exchange.meshes import write_mesh
from structface.fit import autolandmarks


@pytest.fixture(scope="module")
def ict_obj(tmp_path_factory):
    """ICT-FaceKit's neutral head as a plain OBJ in its own frame and units (cm), with no
    landmark file beside it; and its documented landmark vertices."""
    from structface.geometry.scanhead import _arrays, _scan
    vertices, triangles = _scan()
    path = tmp_path_factory.mktemp("ict") / "ict.obj"
    write_mesh(path, vertices / 10.0, triangles)
    return path, _arrays()["ibug68"]


def test_without_the_fit_extra_a_mesh_without_landmarks_says_how(ict_obj, tmp_path,
                                                                 monkeypatch, capsys):
    monkeypatch.setattr(autolandmarks, "available", lambda: False)
    out = tmp_path / "x.png"
    assert main(["pose", "12", "--face", str(ict_obj[0]), "-o", str(out)]) == 1
    error = capsys.readouterr().err
    assert "structface[fit]" in error and "landmarks.json" in error and str(ict_obj[0]) in error
    assert error.count("\n") == 1 and not out.exists()


def test_a_ray_through_a_vertex_or_an_edge_hits_it():
    """Cast back exactly: each vertex of a mesh, seen at its own pixel, is found again (a ray
    through a vertex lies on its triangles' edges: rounding let it through, to the back of the
    head)."""
    from structface.geometry.scanhead import _scan
    from structface.render.base import project
    vertices, triangles = _scan()
    placed = autolandmarks._Placement.of(vertices)
    rotation = autolandmarks._rotation(0, 90.0, 0.0)
    _, settings, moved = autolandmarks._render(placed, triangles, None, rotation, 256)
    front = np.flatnonzero(moved[:, 2] > np.percentile(moved[:, 2], 97))[:40]
    cast = autolandmarks.cast(project(moved[front], settings), moved, triangles, settings)
    assert np.abs(cast - moved[front]).max(axis=1).max() < 2.0


mediapipe = pytest.mark.skipif(not autolandmarks.available(),
                               reason="needs the fit extra (MediaPipe 0.10.14)")


@mediapipe
def test_ict_s_head_without_a_landmark_file_binds_with_its_landmarks_found(ict_obj, model):
    path, documented = ict_obj
    with pytest.warns(Warning, match="51 of its landmarks were found"):
        face = api.face(path, model=model)
    names = model.landmarks.ibug68
    found = np.array([face.landmark_positions[n] for n in names[17:]])
    truth = face.mesh.vertices[np.asarray(documented)[17:]]
    error = np.linalg.norm(found - truth, axis=1)
    assert np.median(error) < 5.0 and error[[19, 22, 28, 30]].max() < 8.0   # eye corners, mouth
    # the smile lifts the found mouth corners at least half as far as it lifts the corners
    # of ICT's documented landmark vertices (3.3 mm; the found ones, a millimetre off, 1.9-2.3)
    from structface.geometry.builtin import get_face
    documented_face = get_face("person", model)
    lifted = api.pose("6+12+25", model=model, face=documented_face).deformed.vertices - \
        documented_face.mesh.vertices
    smile = api.pose("6+12+25", model=model, face=face).deformed.vertices - face.mesh.vertices
    for side in ("left", "right"):
        reference = lifted[documented_face.mesh.landmarks[f"{side}-mouth-corner"], 1]
        assert smile[face.mesh.landmarks[f"{side}-mouth-corner"], 1] > 0.5 * reference > 1.0


@mediapipe
def test_a_scan_in_another_frame_is_found_the_right_way_round(model, tmp_path):
    """head-5000 in metres, its up along +z and its face toward -x, moved off the origin."""
    own = api.face("head-5000", model=model)
    turn = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    scan = own.mesh.vertices @ turn.T / 1000.0 + np.array([0.3, 0.1, 1.2])
    write_mesh(tmp_path / "scan.ply", scan, own.mesh.triangles)
    with pytest.warns(Warning, match=r"up \+z"):
        face = api.face(tmp_path / "scan.ply", model=model)
    assert face.frame.scale == pytest.approx(1000.0, rel=0.05)
    nose = face.mesh.landmarks["nose-tip"]
    assert np.linalg.norm(face.mesh.vertices[nose] - own.landmark_positions["nose-tip"]) < 8.0


@mediapipe
def test_a_mesh_with_no_face_is_refused_pointing_to_the_landmark_file(tmp_path, capsys):
    import trimesh
    ball = trimesh.creation.icosphere(subdivisions=4, radius=0.1)
    write_mesh(tmp_path / "ball.ply", np.asarray(ball.vertices), np.asarray(ball.faces))
    out = tmp_path / "ball.png"
    assert main(["pose", "12", "--face", str(tmp_path / "ball.ply"), "-o", str(out)]) == 1
    error = capsys.readouterr().err
    assert "no face was found" in error and "landmarks.json" in error and not out.exists()


@mediapipe
def test_ict_s_obj_with_its_materials_and_no_landmarks_binds_with_its_parts(tmp_path, model):
    """Its lash card left out before the search (drawn, the search turned the head 20 degrees
    off square), its eyes and teeth parts found beside the landmarks."""
    from conftest import ict_with_materials
    ict_with_materials(tmp_path / "ict.obj")
    with pytest.warns(Warning) as said:
        face = api.face(tmp_path / "ict.obj", model=model)
    messages = " ".join(str(w.message) for w in said)
    assert "M_EyeLashes" in messages and "turned 90 degrees, tilted 0" in messages
    assert {"left-eyeball", "right-eyeball", "upper-teeth", "lower-teeth"} <= \
        set(face.mesh.part_names)
