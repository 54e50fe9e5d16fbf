"""The faces and export-data commands and user data files (cli.tools)."""

import json
from pathlib import Path

from structface.cli import EXIT_INPUT, main


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_export_then_edit_then_use(tmp_path, capsys):
    folder = tmp_path / "model"
    code, out, _ = run(capsys, "export-data", str(folder))
    assert code == 0
    assert (folder / "regions.yaml").exists() and (folder / "actions.macros").exists()
    code, _, err = run(capsys, "export-data", str(folder))
    assert code == EXIT_INPUT and "--force" in err
    # tighten the brows: halve their maximal upward motion, and see the same AU move them less
    regions = folder / "regions.yaml"
    old = "max_motion: {up: 12, down: 6, med: 3, lat: 2, fwd: 2, back: 2}"
    text = regions.read_text()
    assert old in text
    regions.write_text(text.replace(old, old.replace("up: 12", "up: 5")))
    _, out, _ = run(capsys, "pose", "2E", "--json")
    before = json.loads(out)["regions"]["left-brow-central"][1]
    code, out, err = run(capsys, "pose", "2E", "--json", "--regions", str(regions),
                         "--actions", str(folder / "actions.macros"))
    assert code == 0, err
    after = json.loads(out)["regions"]["left-brow-central"][1]
    assert after <= 5.0 + 1e-9 < before


def test_bad_user_region_file_names_its_line(tmp_path, capsys):
    run(capsys, "export-data", str(tmp_path))
    regions = tmp_path / "regions.yaml"
    lines = regions.read_text().splitlines()
    number = next(i for i, l in enumerate(lines) if l.split()[:3] == ["brow-medial", "--", "brow-central"])
    lines[number] = lines[number].replace("0.5", "half")
    regions.write_text("\n".join(lines) + "\n")
    code, _, err = run(capsys, "pose", "1", "--regions", str(regions))
    assert code == EXIT_INPUT
    assert f"regions.yaml, line {number + 1}" in err and "'half'" in err


def test_faces_lists_the_faces_and_with_all_the_point_sets(capsys):
    """head-400 and head-1200 are the paper's point sets, not faces to look at (issue 23)."""
    code, out, _ = run(capsys, "faces", "--json")
    listing = json.loads(out)
    assert code == 0
    assert [f["name"] for f in listing] == ["head-5000", "head-30000", "head-100000", "person"]
    assert all(set(f) == {"name", "points", "triangles", "point_set", "default"} for f in listing)
    assert listing[-1]["points"] == 29957 and listing[-1]["triangles"] == 53296
    code, out, _ = run(capsys, "faces", "--json", "--all")
    listing = json.loads(out)
    assert [f["name"] for f in listing][:2] == ["head-400", "head-1200"]
    assert [f["point_set"] for f in listing] == [True, True, False, False, False, False]


def test_faces_answers_from_the_stored_counts_without_building_a_head(capsys, monkeypatch):
    import structface.geometry.builtin as faces

    def refuse(name):
        raise AssertionError(f"built {name}")
    monkeypatch.setattr(faces, "build_head", refuse)
    code, out, err = run(capsys, "faces", "--json", "--all")
    assert code == 0, err
    listed = {f["name"]: f for f in json.loads(out)}
    assert set(listed) == {"head-400", "head-1200", "head-5000", "head-30000", "head-100000",
                           "person"}
    assert listed["head-100000"]["points"] > 90000


def test_the_scan_head_is_the_default_face_for_stills_meshes_and_videos(tmp_path, capsys):
    """Named nowhere, a face is the scan-derived head: `faces` marks it, and a pose written as
    a mesh or an image, like an animation, is of its 29,957 points (the scan's 24,591 and its
    lashes, brows' hairs, iris caps and lacrimal fluid)."""
    from structface import api
    from structface.geometry.builtin import DEFAULT_FACE

    code, out, _ = run(capsys, "faces", "--json", "--all")
    assert [f["name"] for f in json.loads(out) if f["default"]] == ["person"] == [DEFAULT_FACE]
    from structface.cli.options import FaceOpt
    assert f"default {DEFAULT_FACE}," in FaceOpt.help
    assert run(capsys, "pose", "6+12", "-o", str(tmp_path / "smile.obj"), "-q")[0] == 0
    text = (tmp_path / "smile.obj").read_text()
    assert sum(line.startswith("v ") for line in text.splitlines()) == 29957
    for name, face in (("smile.png", ()), ("person.png", ("--face", "person"))):
        assert run(capsys, "pose", "6+12", *face, "-o", str(tmp_path / name), "-q")[0] == 0
    assert (tmp_path / "smile.png").read_bytes() == (tmp_path / "person.png").read_bytes()
    example = Path(__file__).resolve().parents[2] / "examples" / "smile-and-blink.json"
    assert api.animate(example).face.mesh.points == 29957


def test_export_data_writes_every_data_file_and_each_loads_back(tmp_path, capsys):
    """All seven data files, the viseme and behaviour tables too; loaded from the copies the
    model is the built-in one, and `say` from them writes the same script."""
    from structface.model.landmarks import default_path
    from structface.model.load import DATA_FILES, load_model

    folder = tmp_path / "model"
    assert run(capsys, "export-data", str(folder))[0] == 0
    assert sorted(p.name for p in folder.iterdir()) == sorted(DATA_FILES)
    assert {"visemes.yaml", "behaviour.yaml"} <= set(DATA_FILES)
    for name in DATA_FILES:
        assert (folder / name).read_bytes() == default_path(name).read_bytes()
    keys = ("regions", "actions", "descriptions", "aus", "landmarks", "visemes", "behaviour")
    copy = load_model(**dict(zip(keys, (folder / n for n in DATA_FILES))))
    built_in = load_model()
    assert copy is not built_in
    assert list(copy.regions.regions) == list(built_in.regions.regions)
    assert copy.tables.clusters == built_in.tables.clusters
    assert copy.tables.emotions == built_in.tables.emotions
    assert dict(copy.tables.emotion("happiness")["aus"]) == \
        dict(built_in.tables.emotion("happiness")["aus"])
    scripts = []
    for extra in ([], ["--visemes", str(folder / "visemes.yaml"),
                       "--behaviour", str(folder / "behaviour.yaml")]):
        out = tmp_path / f"s{len(scripts)}.json"
        code, _, err = run(capsys, "say", "Hello there.", "-o", str(out), *extra)
        assert code == 0, err
        scripts.append(out.read_text())
    assert scripts[0] == scripts[1]
