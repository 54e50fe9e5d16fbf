"""People drawn from the scan head (geometry.person): `--face person:SEED?skin=&eyes=&hair=`."""

import numpy as np
import pytest

from structface import api
from structface.cli import main
from structface.errors import StructfaceError
from structface.geometry import builtin, person
from structface.render import RenderSettings
from structface.render.base import project


def test_a_spec_names_one_person_in_canonical_form_and_a_range_names_many():
    assert person.parse("person") == person.Person()
    assert person.parse("person:7?eyes=blue&skin=3").name == "person:7?skin=3&eyes=blue"
    assert person.parse("person?skin=C68642").name == "person?skin=c68642"
    assert person.expand("person:1-3?hair=red") == ["person:1?hair=red", "person:2?hair=red",
                                                    "person:3?hair=red"]
    assert person.expand("head-5000") == ["head-5000"]


@pytest.mark.parametrize("spec, says", [
    ("person:", "seed is a whole number"),
    ("person:x", "seed is a whole number"),
    ("person:1-2-3", "seed is a whole number"),
    ("person:5-2", "from the lower seed to the higher"),
    ("person:2147483648", "at most 2147483647"),
    ("person:1-20000", "at most 10000"),
    ("person:7?skin=0", r"Monk scale, 1 \(lightest\) to 10"),
    ("person:7?skin=brown", "six hex digits"),
    ("person:7?eye=blue", "options are skin, eyes, hair"),
    ("person:7?eyes=purple", "eyes colours are brown"),
    ("person:7?skin=3&skin=4", "given twice"),
])
def test_a_malformed_person_is_refused_naming_what_is_wrong(spec, says):
    with pytest.raises(StructfaceError, match=says):
        person.expand(spec)


def test_a_range_is_refused_where_one_face_is_wanted():
    with pytest.raises(StructfaceError, match="range is for batch specs"):
        person.parse("person:1-3")


def test_the_seed_draws_weights_within_two_sd_the_same_every_time():
    weights = person.coefficients(7)
    assert len(weights) == 40 and np.abs(weights).max() <= 2.0
    assert np.array_equal(weights, person.coefficients(7))
    assert not np.allclose(weights, person.coefficients(8))
    # over many seeds: about unit spread (a normal truncated at 2 sd has sd 0.88)
    many = np.array([person.coefficients(seed) for seed in range(200)])
    assert 0.8 < many.std() < 0.95 and abs(many.mean()) < 0.05


def test_colours_drawn_or_set_never_change_the_shape(model):
    from structface.geometry.scanhead import _person_scan
    shape = _person_scan(3)[0]
    assert np.array_equal(shape, _person_scan(3)[0])
    other = _person_scan(4)[0]
    assert np.sqrt(((shape - other) ** 2).sum(axis=1).mean()) > 1.0     # mm, RMS
    set_colours = builtin.get_face("person:3?skin=9&eyes=blue&hair=blonde", model)
    drawn = builtin.get_face("person:3", model)
    assert np.array_equal(set_colours.mesh.vertices, drawn.mesh.vertices)
    assert not np.array_equal(set_colours.mesh.colors, drawn.mesh.colors)


def test_the_same_spec_renders_the_same_bytes_in_a_fresh_process(tmp_path):
    import os
    import subprocess
    import sys
    spec, size = "person:11?eyes=green", "160x160"
    first, second = tmp_path / "first.png", tmp_path / "second.png"
    assert main(["pose", "6+12+25", "--face", spec, "--size", size, "-q", "-o", str(first)]) == 0
    env = {**os.environ, "STRUCTFACE_CACHE": str(tmp_path / "empty-cache")}
    done = subprocess.run([sys.executable, "-m", "structface", "pose", "6+12+25", "--face", spec,
                           "--size", size, "-q", "-o", str(second)], env=env,
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert first.read_bytes() == second.read_bytes()


def _lit_skin(face, model):
    """The median sRGB of the cheeks in a front render of ``face`` at neutral."""
    settings = RenderSettings(width=200, height=200)
    pose = api.pose("0", model=model, face=face)
    image = np.asarray(api.render(pose, settings))[..., :3].astype(float)
    points = [face.mesh.vertices[face.mesh.landmarks[f"{side}-infraorbital"]]
              for side in ("left", "right")]
    xy = project(np.array(points), settings)
    return np.median([image[int(y) - 2:int(y) + 3, int(x) - 2:int(x) + 3].reshape(-1, 3)
                      for x, y in xy[:, :2]], axis=(0, 1))


def test_skin_darkens_along_the_monk_scale_and_a_hex_colour_is_shown_where_lit(model):
    lightness = [_lit_skin(builtin.get_face(f"person:5?skin={tone}", model), model).mean()
                 for tone in (1, 4, 7, 10)]
    assert lightness == sorted(lightness, reverse=True) and lightness[0] - lightness[-1] > 120
    # Monk 6 (#a07e56) is seen on the lit cheek within a few levels of its swatch
    cheek = _lit_skin(builtin.get_face("person:5?skin=a07e56", model), model)
    assert np.abs(cheek - np.array([0xa0, 0x7e, 0x56])).max() < 30


def test_the_darkest_tones_are_dark_brown_skin_not_charcoal(model):
    """The scale's own 9 and 10 are near neutral swatches (CIELAB chroma 6.6 and 3.8): the
    darkest people rendered charcoal grey (a cheek of 57, 53, 50). Both are a dark, warm brown
    now, darker than 8 and 10 darker than 9."""
    cheeks = {tone: _lit_skin(builtin.get_face(f"person:5?skin={tone}", model), model)
              for tone in (8, 9, 10)}
    for tone in (9, 10):
        red, green, blue = cheeks[tone]
        assert red - blue > 20 and red > green > blue, (tone, cheeks[tone])
    assert cheeks[8].mean() > cheeks[9].mean() > cheeks[10].mean()


def test_eye_colour_paints_the_iris(model):
    blue = builtin.get_face("person:2?eyes=blue", model)
    brown = builtin.get_face("person:2?eyes=brown", model)
    iris = blue.mesh.colors - brown.mesh.colors
    changed = np.flatnonzero(np.abs(iris).max(axis=1) > 1e-9)
    assert len(changed) > 100
    assert set(np.array(blue.mesh.part_names)[blue.mesh.part[changed]]) == \
        {"left-eyeball", "right-eyeball"}
    assert (blue.mesh.colors[changed, 2] > blue.mesh.colors[changed, 0]).mean() > 0.9


def test_a_smile_moves_every_person_s_face_alike(model):
    """6+12+25 on six people: each region's mean skin displacement, in units of the face's
    width between the outer eye corners, within 0.25 of the people's mean plus 0.5 mm (the
    regions' extents differ with the face), and the typical region within 10%."""
    names = model.regions.names
    moves = []
    for seed in range(1, 7):
        face = builtin.get_face(f"person:{seed}", model)
        rest = api.pose("0", model=model, face=face).deformed.vertices
        smile = api.pose("6+12+25", model=model, face=face).deformed.vertices
        marks = face.landmark_positions
        width = np.linalg.norm(marks["left-eye-outer-corner"] - marks["right-eye-outer-corner"])
        skin, labels = face.mesh.part_mask("skin"), face.binding.labels
        moves.append({names[r]: (smile - rest)[skin & (labels == r)].mean(axis=0) / width
                      for r in np.unique(labels[skin])})
    unit = 82.4                        # mm: the head frame's outer-corner width
    relative = []
    for region in set.intersection(*(set(m) for m in moves)):
        values = np.array([m[region] for m in moves]) * unit
        mean = values.mean(axis=0)
        if np.linalg.norm(mean) < 0.5:
            continue
        spread = np.linalg.norm(values - mean, axis=1).max()
        assert spread < 0.25 * np.linalg.norm(mean) + 0.5, region
        relative.append(spread / np.linalg.norm(mean))
    assert len(relative) > 30 and np.median(relative) < 0.10


def test_pose_takes_a_person_and_faces_says_how(tmp_path, capsys):
    out = tmp_path / "p.png"
    assert main(["pose", "6+12", "--face", "person:4?skin=6&hair=auburn", "--size", "128x128",
                 "-q", "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    capsys.readouterr()
    assert main(["faces"]) == 0
    listing = capsys.readouterr().out
    assert "person:SEED" in listing and "skin=1-10" in listing and "person:1-40" in listing
    assert "structface fit PHOTO" in listing and "--face-landmarks" in listing
    assert main(["pose", "6+12", "--face", "person:4?skin=11", "-o",
                 str(tmp_path / "x.png")]) == 1
    error = capsys.readouterr().err
    assert "Monk scale" in error and "'11'" in error and error.count("\n") == 1
    assert not (tmp_path / "x.png").exists()
