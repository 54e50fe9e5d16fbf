"""The library as a notebook user calls it: faces by name, results with short reprs, one write
for every result and format."""

from __future__ import annotations

import numpy as np
import pytest

from structface import api
from structface.errors import StructfaceError
from structface.render import RenderSettings

from conftest import EXAMPLE

SMALL = RenderSettings(width=64, height=64)


def test_every_name_in_all_is_there():
    assert all(hasattr(api, name) for name in api.__all__)


def test_a_face_by_name_poses_and_writes_as_an_image_and_a_mesh(tmp_path):
    smile = api.pose("6+12+25", face="head-1200")
    assert smile.face is api.face("head-1200") and api.face(smile.face) is smile.face
    api.write(tmp_path / "smile.png", smile, settings=SMALL)
    api.write(tmp_path / "smile.obj", smile)
    from PIL import Image
    assert Image.open(tmp_path / "smile.png").size == (64, 64)
    from structface.exchange.meshes import read_mesh
    vertices, _ = read_mesh(tmp_path / "smile.obj")      # (trimesh regroups by material)
    assert np.allclose(np.sort(vertices, axis=0), np.sort(smile.deformed.vertices, axis=0),
                       atol=1e-4)
    assert (tmp_path / "smile.mtl").is_file()


def test_an_unknown_face_is_refused_by_name():
    with pytest.raises(StructfaceError) as err:
        api.pose("12", face="head-7")
    assert "head-7" in str(err.value) and "head-5000" in str(err.value)


def test_a_script_file_animates_and_writes_its_mouth_cues(tmp_path):
    animation = api.animate(EXAMPLE, face="head-1200", fps=10)
    assert animation.frames == 30
    api.write(tmp_path / "x.tsv", animation)
    assert (tmp_path / "x.tsv").read_text().startswith("0.00\tX\n")


def test_say_then_a_video_with_the_speech(tmp_path):
    from structface.exchange.video import probe
    speech, script = api.say("Hello.", pad=0.2)
    animation = api.animate(script, face="head-1200", fps=10)
    api.write(tmp_path / "hello.mp4", animation, settings=SMALL, audio=speech)
    video = probe(tmp_path / "hello.mp4")
    assert video["audio"] and video["frames"] == animation.frames


def test_results_print_in_a_line():
    pose = api.pose("6+12", face="head-1200")
    speech, script = api.say("Hi.", pad=0.1)
    animation = api.animate(script, face="head-1200", fps=10)
    for value, start in ((pose, "<Pose 6+12 on head-1200"), (pose.face, "<Face head-1200"),
                         (pose.face.mesh, "<Mesh head-1200"), (speech, "<Utterance"),
                         (script, "<AUScript"), (animation, "<Animation")):
        text = repr(value)
        assert text.startswith(start) and len(text) < 200 and "\n" not in text, text


def test_a_script_alone_writes_in_every_script_format(tmp_path):
    from structface import exchange
    script = exchange.read(EXAMPLE, "script", catalog=api.load_model().aus)
    for suffix in exchange.suffixes("script"):
        api.write(tmp_path / f"x{suffix}", script)
        assert (tmp_path / f"x{suffix}").stat().st_size > 20, suffix


def test_rendering_a_pose_without_a_face_says_how_to_give_one():
    with pytest.raises(StructfaceError, match='face="head-5000"'):
        api.render(api.pose("12"))


@pytest.mark.parametrize("facs", ["0", "1+2+5B+26", "6+12E+25", "R12A+L14", "U12E", "4+7+9E",
                                  "51C+12", "54E+26", "43E", "9+10+17+55C"])
def test_a_pose_is_the_reference_resolution_and_deformation(facs):
    """``pose`` runs as one frame of the frames solver; the reference resolver and ``deform``
    give the same region state, mesh and surface, and the same UAL and checks."""
    from structface.geometry.face import deform

    model = api.load_model()
    face = api.face("head-1200")
    fast = api.pose(facs, face=face)
    state, actions, rejected, terms = api.solve(facs, model=model)
    for field in ("displacement", "own", "carried", "rotation", "translation", "wrinkle",
                  "line", "furrow", "clipped"):
        assert np.allclose(getattr(fast.state, field), getattr(state, field), atol=1e-9), field
    slow = deform(face, state)
    for field in ("vertices", "wrinkle", "wrinkle_angle", "shade"):
        assert np.allclose(getattr(fast.deformed, field), getattr(slow, field), atol=1e-9), field
    assert (fast.actions, fast.rejected, fast.terms) == (actions, rejected, terms)
    exact = api.pose(facs, face=face, solver="reference")
    assert np.array_equal(exact.state.displacement, state.displacement)
    assert np.array_equal(exact.deformed.vertices, slow.vertices)
    assert fast.checks == tuple(api._check(terms, state, model))
    for name, vertex in face.mesh.landmarks.items():
        assert np.array_equal(fast.landmarks[name], fast.deformed.vertices[vertex]), name


def test_a_side_left_unspecified_moves_nothing():
    assert not np.any(api.pose("U12E", face="head-1200").state.displacement)


def test_an_unknown_solver_is_named():
    with pytest.raises(StructfaceError, match="frames or reference"):
        api.pose("12", solver="fast")
