"""A face from one photo (fit.photofit, `structface fit`), on a real portrait: scikit-image's
astronaut (public domain; tests/fixtures/SOURCES.md). The tests that need MediaPipe run where
the fit extra is installed (.ci/run makes a second environment for them)."""

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from structface import api
from structface.cli import main
from structface.fit import autolandmarks

PHOTO = Path(__file__).parents[1] / "fixtures" / "photos" / "astronaut-face.png"
mediapipe = pytest.mark.skipif(not autolandmarks.available(),
                               reason="needs the fit extra (MediaPipe 0.10.14)")


def test_without_the_fit_extra_fit_says_how(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(autolandmarks, "available", lambda: False)
    out = tmp_path / "me.face"
    assert main(["fit", str(PHOTO), "-o", str(out)]) == 1
    error = capsys.readouterr().err
    assert "structface[fit]" in error and error.count("\n") == 1 and not out.exists()


def test_what_is_not_a_photo_is_refused_before_any_work(tmp_path, capsys):
    text = tmp_path / "notes.png"
    text.write_text("not an image\n")
    assert main(["fit", str(text), "-o", str(tmp_path / "x.face")]) == 1
    error = capsys.readouterr().err
    assert "not an image" in error and str(text) in error and not (tmp_path / "x.face").exists()
    assert main(["fit", str(PHOTO), "-o", str(tmp_path / "y.face"), "--eyes", "violet"]) == 1
    assert "eyes colours are" in capsys.readouterr().err


def test_a_damaged_fitted_face_is_named(tmp_path, capsys):
    folder = tmp_path / "bad.face"
    folder.mkdir()
    (folder / "face.json").write_text(json.dumps({"format": "structface-face/1",
                                                  "identity": ["x"]}))
    assert main(["pose", "12", "--face", str(folder), "-o", str(tmp_path / "p.png")]) == 1
    error = capsys.readouterr().err
    assert str(folder / "face.json") in error and not (tmp_path / "p.png").exists()


def test_a_fitted_face_s_texture_goes_out_with_it_and_an_older_folder_still_reads(tmp_path,
                                                                                   model):
    """A fitted face's folder with texture.jpg: the face's skin triangles carry it (the
    scan's layout) into a posed OBJ's MTL; a folder fitted before textures were written
    reads as before, its colours per vertex."""
    from structface.geometry import person, scanhead
    from structface.geometry.builtin import get_face
    folder = tmp_path / "sitter.face"
    folder.mkdir()
    who = person.parse("person:5")
    (folder / "face.json").write_text(json.dumps({
        "format": "structface-face/1", "identity": [float(w) for w in person.weights_of(who)],
        "skin": "a07e56", "eyes": "green", "hair": "3b2a20"}))
    colours = scanhead.colours_for(get_face("person:5", model), who, model)
    np.savez(folder / "colours.npz", colours=colours[:scanhead.scan_points()].astype(np.float32))
    assert api.face(str(folder), model=model).appearance is None
    import shutil
    folder = Path(shutil.copytree(folder, tmp_path / "textured" / "sitter.face"))
    Image.new("RGB", (64, 32), (180, 120, 100)).save(folder / "texture.jpg")
    face = api.face(str(folder), model=model)
    skin = face.appearance.triangle_material == 0
    corners = face.appearance.corner_uv[skin]
    assert skin.sum() > 20000 and 0.0 <= corners.min() and corners.max() <= 1.0
    assert np.isnan(face.appearance.corner_uv[~skin]).all()
    out = tmp_path / "textured" / "out.obj"
    assert main(["pose", "12", "--face", str(folder), "-q", "-o", str(out)]) == 0
    assert "map_Kd sitter.face/texture.jpg" in (tmp_path / "textured" / "out.mtl").read_text()


@pytest.fixture(scope="module")
def fitted(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fit") / "astronaut.face"
    assert main(["fit", str(PHOTO), "-o", str(folder), "-q"]) == 0
    return folder


@mediapipe
def test_the_astronaut_is_fitted_her_smile_in_the_expression_not_the_face(fitted, model):
    data = json.loads((fitted / "face.json").read_text())
    report = data["fit"]
    assert report["landmark_rms_px"] < 3.0 and 128 <= report["face_px"] < 200
    weights = np.array(data["identity"])
    assert len(weights) == 40 and np.abs(weights).max() <= 3.0 and np.sqrt((weights ** 2).mean()) < 1.5
    assert data["expression_in_photo"]["12"] > 0.5                 # she smiles
    face = api.face(str(fitted), model=model)
    smiled = api.pose("12:%.2f" % (5 * data["expression_in_photo"]["12"]), model=model,
                      face=face).deformed.vertices
    for side in ("left", "right"):
        corner = face.mesh.landmarks[f"{side}-mouth-corner"]
        assert smiled[corner, 1] - face.mesh.vertices[corner, 1] > 2.0


@mediapipe
def test_the_fitted_face_wears_the_photo_s_colours_and_poses_everywhere(fitted, tmp_path,
                                                                        model):
    out = tmp_path / "smile.png"
    assert main(["pose", "6+12+25", "--face", str(fitted), "--size", "256x256", "-q", "-o",
                 str(out)]) == 0
    data = json.loads((fitted / "face.json").read_text())
    skin = np.array([int(data["skin"][i:i + 2], 16) for i in (0, 2, 4)])
    photo = np.asarray(Image.open(PHOTO).convert("RGB"))[95:110, 90:105].reshape(-1, 3)
    assert np.abs(np.median(photo, axis=0) - skin).max() < 40     # a cheek of the photo
    face = api.face(str(fitted), model=model)
    seen = np.load(fitted / "colours.npz")["seen"]
    assert seen.max() == pytest.approx(1.0, abs=0.01) and (seen > 0.9).sum() > 2000
    # the eyes, teeth and mouth are ours: as the same person's drawn without the photo
    from structface.geometry.person import Person
    from structface.geometry.scanhead import scan_face
    ours = scan_face(model, Person(weights=tuple(data["identity"]), skin=data["skin"],
                                   hair=data["hair"]))
    for part in ("left-eyeball", "right-eyeball", "upper-teeth", "mouth"):
        members = face.mesh.part_mask(part)
        assert np.allclose(face.mesh.colors[members], ours.mesh.colors[members]), part
    skin = face.mesh.part_mask("skin")
    assert not np.allclose(face.mesh.colors[skin], ours.mesh.colors[skin])
    # her open mouth (teeth) is not laid on the lips' inner edges: no white line at neutral
    # (laid on them, their 90th-percentile luminance was 0.39 against the skin's median 0.38)
    marks = np.array([p for n, p in face.landmark_positions.items()
                      if "inner" in n and "lip" in n])
    near = np.linalg.norm(face.mesh.vertices[:, None] - marks[None], axis=2).min(axis=1) < 2.0
    luminance = face.mesh.colors @ np.array([0.2126, 0.7152, 0.0722])
    assert np.percentile(luminance[near & skin], 90) < np.median(luminance[skin])


@mediapipe
def test_the_photo_is_laid_on_the_skin_in_its_texture_layout_and_exports_carry_it(
        fitted, tmp_path, model):
    """The fitted face's folder holds the photo laid on the skin in the scan's texture layout
    (texture.jpg, both of ICT's skin tiles side by side); sampled at the skin's corners it
    gives the skin's colours as photographed; a posed OBJ names it in its MTL with the
    corners' `vt`, a .glb embeds it, byte for byte."""
    from structface.exchange.materials import look_colours
    from structface.geometry.fitted import TEXTURE
    texture = fitted / TEXTURE
    assert Image.open(texture).size == (2048, 1024)
    face = api.face(str(fitted), model=model)
    look = face.appearance
    assert look.names == ("skin",) and look.library["skin"].texture == texture
    laid = look.triangle_material == 0
    assert laid.sum() > 20000 and (face.mesh.material[face.mesh.triangles[laid]] == 0).all()
    sampled = look_colours(texture, face.mesh.points, face.mesh.triangles, look)
    seen = np.zeros(face.mesh.points)
    seen[:len(np.load(fitted / "colours.npz")["seen"])] = np.load(fitted / "colours.npz")["seen"]
    well = seen > 0.9
    assert well.sum() > 2000
    assert np.median(np.abs(sampled[well] - face.mesh.colors[well])) < 0.02
    out = tmp_path / "smile.obj"
    assert main(["pose", "6+12", "--face", str(fitted), "-q", "-o", str(out)]) == 0
    import os
    library = (tmp_path / "smile.mtl").read_text()
    assert "newmtl skin" in library
    assert f"map_Kd {Path(os.path.relpath(texture, tmp_path)).as_posix()}" in library
    assert "\nvt " in out.read_text()
    glb = tmp_path / "smile.glb"
    assert main(["pose", "6+12", "--face", str(fitted), "-q", "-o", str(glb)]) == 0
    import pygltflib
    gltf = pygltflib.GLTF2().load(str(glb))
    [image] = gltf.images
    view = gltf.bufferViews[image.bufferView]
    assert image.mimeType == "image/jpeg"
    assert gltf.binary_blob()[view.byteOffset:view.byteOffset + view.byteLength] == \
        texture.read_bytes()


@mediapipe
@pytest.mark.parametrize("case, says", [("blank", "no face found"),
                                        ("small", "a fit needs at least 128")])
def test_a_photo_without_a_usable_face_is_refused(case, says, tmp_path, capsys):
    path = tmp_path / f"{case}.png"
    if case == "blank":
        Image.new("RGB", (256, 256), (128, 128, 128)).save(path)
    else:
        Image.open(PHOTO).resize((128, 128)).save(path)
    assert main(["fit", str(path), "-o", str(tmp_path / "x.face")]) == 1
    assert says in capsys.readouterr().err and not (tmp_path / "x.face").exists()


@mediapipe
def test_a_fit_in_a_fresh_process_says_only_what_is_ours(tmp_path):
    """MediaPipe's C++ and TensorFlow Lite wrote four lines to stderr as its graphs started
    (a delegate made, absl's note, its feedback manager twice): caught and dropped now."""
    import subprocess
    import sys
    done = subprocess.run([sys.executable, "-m", "structface", "fit", str(PHOTO), "-o",
                           str(tmp_path / "a.face")], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    said = [line for line in (done.stderr + done.stdout).splitlines() if line.strip()]
    assert [line.split()[0] for line in said] == ["fitted", "wrote"], said


@mediapipe
def test_of_several_faces_the_largest_is_fitted_and_said(tmp_path, capsys):
    big = Image.open(PHOTO).convert("RGB")
    pair = Image.new("RGB", (256 + 180, 256), (200, 200, 200))
    pair.paste(big, (0, 0))
    pair.paste(big.resize((180, 180)), (256, 38))
    path = tmp_path / "two.png"
    pair.save(path)
    assert main(["fit", str(path), "-o", str(tmp_path / "two.face"), "-q"]) == 0
    assert "2 faces; fitted the largest" in capsys.readouterr().err
    assert main(["fit", str(path), "-o", str(tmp_path / "x.face"), "--face-index", "5"]) == 1
    assert "--face-index is 0 (the largest) to 1" in capsys.readouterr().err


def test_the_photo_s_expression_keeps_the_stronger_of_exclusive_aus(model):
    """The solve may find both of a pair FACS scores as mutually exclusive (the astronaut's 5
    with a little 43, after the scan's lids were bound closer): the weaker goes, and the rest
    poses."""
    from structface.fit.photofit import _scorable
    kept = _scorable({5: 0.56, 43: 0.09, 12: 1.0}, model)
    assert kept == {5: 0.56, 12: 1.0}
    api.pose("+".join(f"{au}:{5 * i:.2f}" for au, i in kept.items()), model=model)


@pytest.mark.parametrize("block", [1, 700, 1 << 20])
def test_the_texture_rasteriser_draws_each_texel_from_the_last_triangle_over_it(monkeypatch,
                                                                                block):
    """Drawn a block of texels at a time, as one after another: a texel whose centre lies in
    several triangles takes the last one's corner values, interpolated; a degenerate triangle
    draws nothing; and the blocks' size changes nothing."""
    from structface.fit import photofit

    rng = np.random.default_rng(7)
    corners = rng.uniform(0, [40, 20], size=(60, 1, 2)) + rng.normal(0, 5, size=(60, 3, 2))
    corners[3] = corners[3, :1]                          # all three corners at one point
    values = rng.normal(size=(60, 3, 2))
    monkeypatch.setattr(photofit, "RASTER_BLOCK", block)
    out, filled = photofit._rasterised(corners, values, (20, 40))
    expected, covered = np.zeros((20, 40, 2)), np.zeros((20, 40), bool)
    for (a, b, c), value in zip(corners, values):
        area = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
        for y in range(20):
            for x in range(40):
                px, py = x + 0.5 - a[0], y + 0.5 - a[1]
                wb = (px * (c[1] - a[1]) - (c[0] - a[0]) * py) / area if area else -1.0
                wc = ((b[0] - a[0]) * py - px * (b[1] - a[1])) / area if area else -1.0
                if min(wb, wc, 1.0 - wb - wc) >= 0:
                    expected[y, x] = (1.0 - wb - wc) * value[0] + wb * value[1] + wc * value[2]
                    covered[y, x] = True
    assert covered.sum() > 300 and (filled == covered).all()
    assert np.abs(out - expected).max() < 1e-12
