"""The command line: JSON output, user data files, errors without tracebacks, exit codes."""

import json
import shutil
import subprocess
import sys

import pytest

from structface.cli import EXIT_INPUT, EXIT_STRICT, main


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_pose_json_has_regions_and_landmarks(capsys):
    code, out, err = run(capsys, "pose", "1+2+5B+26", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["expression"] == "1+2+5B+26"
    assert data["regions"]["left-brow-medial"][1] > 2.0
    assert len(data["regions"]["left-brow-medial"]) == 3
    assert len(data["landmarks"]["ibug68"]) == 68
    assert all(len(p) == 3 for p in data["landmarks"]["ibug68"])
    assert data["landmarks"]["nose-tip"][2] > 20
    assert "between-brow" in data["wrinkles"] and "left-nasolabial-furrow-upper" in data["furrows"]
    assert data["units"] == "mm"


def test_neutral_face_moves_nothing(capsys):
    code, out, _ = run(capsys, "pose", "0", "--json")
    data = json.loads(out)
    assert code == 0
    assert all(v == [0.0, 0.0, 0.0] for v in data["regions"].values())


def test_the_mouth_opens_for_26_in_landmarks(capsys):
    _, out, _ = run(capsys, "pose", "26E", "--json")
    lm = json.loads(out)["landmarks"]["ibug68"]
    _, out, _ = run(capsys, "pose", "0", "--json")
    rest = json.loads(out)["landmarks"]["ibug68"]
    gap_open = lm[62][1] - lm[66][1]           # inner upper lip above inner lower lip
    gap_rest = rest[62][1] - rest[66][1]
    assert gap_open > gap_rest + 8


def test_human_readable_summary(capsys):
    code, out, _ = run(capsys, "pose", "R12A+L14")
    assert code == 0
    assert "right-lip-corner" in out and "left-lip-corner" in out


@pytest.mark.parametrize("args,fragment", [
    (["pose", "26+27"], "mutually exclusive"),
    (["pose", "1+2+99"], "AU99"),
    (["pose", "12@nan"], "from 0 to 1"),
    (["pose", "1", "--regions", "/nonexistent/regions.yaml"], "file not found"),
])
def test_bad_input_prints_one_line_and_exits_non_zero(capsys, args, fragment):
    code, out, err = run(capsys, *args)
    assert code == EXIT_INPUT
    assert fragment in err
    assert "Traceback" not in err
    assert err.startswith("error: ") and err.count("\n") == 1
    assert out == ""


def test_strict_exit_code(capsys):
    code, _, err = run(capsys, "pose", "12@0.001", "--strict")
    assert code == EXIT_STRICT
    assert "mandatory" in err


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


@pytest.mark.skipif(shutil.which("structface") is None, reason="the package is not installed")
def test_installed_command():
    done = subprocess.run(["structface", "pose", "1+2+5B+26", "--json"], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "ibug68" in json.loads(done.stdout)["landmarks"]
    bad = subprocess.run(["structface", "pose", "26+27"], capture_output=True, text=True,
                         timeout=120)
    assert bad.returncode == EXIT_INPUT and "Traceback" not in bad.stderr
    version = subprocess.run([sys.executable, "-m", "structface", "--version"],
                             capture_output=True, text=True, timeout=120)
    assert version.returncode == 0 and version.stdout.startswith("structface ")


def test_faces_lists_the_faces_and_with_all_the_point_sets(capsys):
    """head-400 and head-1200 are the paper's point sets, not faces to look at (issue 23)."""
    code, out, _ = run(capsys, "faces", "--json")
    listing = json.loads(out)
    assert code == 0
    assert [f["name"] for f in listing] == ["head-5000", "head-30000", "head-100000"]
    assert all(set(f) == {"name", "points", "triangles", "point_set"} for f in listing)
    code, out, _ = run(capsys, "faces", "--json", "--all")
    listing = json.loads(out)
    assert [f["name"] for f in listing][:2] == ["head-400", "head-1200"]
    assert [f["point_set"] for f in listing] == [True, True, False, False, False]


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".png"])
def test_pose_writes_meshes_and_images(tmp_path, capsys, suffix):
    target = tmp_path / f"face{suffix}"
    code, out, err = run(capsys, "pose", "6+12", "--face", "head-1200", "-o", str(target),
                         "--view", "three-quarter", "--size", "200x160")
    assert code == 0, err
    assert target.is_file() and target.stat().st_size > 1000
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]      # no leftovers
    if suffix == ".png":
        from PIL import Image
        assert Image.open(target).size == (200, 160)


@pytest.mark.parametrize("args,fragment", [
    (["-o", "x.stl"], "must end in"),
    (["-o", "/nonexistent-folder/x.png"], "does not exist"),
    (["-o", "x.png", "--view", "top"], "unknown view"),
    (["-o", "x.png", "--size", "big"], "--size"),
    (["--face", "head-7"], "built-in faces"),
    (["--face", "missing.obj"], "file not found"),
])
def test_bad_output_options_fail_before_work(tmp_path, capsys, monkeypatch, args, fragment):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, "pose", "12", *args)
    assert code == EXIT_INPUT and fragment in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_pose_json_on_a_face_reads_landmarks_from_its_mesh(capsys):
    code, out, _ = run(capsys, "pose", "26E", "--face", "head-1200", "--json")
    data = json.loads(out)
    assert code == 0
    lm = data["landmarks"]
    assert lm["inner-upper-lip-mid"][1] - lm["inner-lower-lip-mid"][1] > 10


def test_usage_errors_print_no_traceback(capsys):
    code, out, err = run(capsys, "pose")
    assert code == 2 and "Missing" in err and "Traceback" not in err
    code, out, err = run(capsys, "pose", "12", "--no-such-option")
    assert code == 2 and "Traceback" not in err


def test_help_lists_each_command_with_its_whole_summary(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")
    code, out, err = run(capsys, "--help")
    assert code == 0
    say_line = next(line for line in out.splitlines() if " say " in line)
    assert "behaviour rules, and the talking face with the sound in sync" in say_line


@pytest.mark.parametrize("written,canonical", [
    ("AU12", "12"), ("AU1+AU2", "1+2"), ("AU 1+4+15", "1+4+15"), ("1 + 2 + 5B", "1+2+5B"),
    ("au12c", "12C"), ("AU12 + L14", "12+L14"), ("U12", "U12")])
def test_common_notation_is_accepted_and_printed_canonically(capsys, written, canonical):
    code, out, err = run(capsys, "pose", written, "--json")
    assert code == 0, err
    assert json.loads(out)["expression"] == canonical


def test_a_u_term_is_parsed_printed_and_not_applied(capsys):
    code, out, err = run(capsys, "pose", "U12", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["aus"][0]["side"] == "U"
    assert all(v == [0.0, 0.0, 0.0] for v in data["regions"].values())
    assert "U12" in err and "not applied" in err


def test_a_letter_beyond_e_says_letters_run_a_to_e(capsys):
    code, _, err = run(capsys, "pose", "12F")
    assert code == EXIT_INPUT
    assert "A (trace) to E (maximum)" in err and "12F" in err


def test_faces_answers_from_the_stored_counts_without_building_a_head(capsys, monkeypatch):
    import structface.geometry.builtin as faces

    def refuse(name):
        raise AssertionError(f"built {name}")
    monkeypatch.setattr(faces, "build_head", refuse)
    code, out, err = run(capsys, "faces", "--json", "--all")
    assert code == 0, err
    listed = {f["name"]: f for f in json.loads(out)}
    assert set(listed) == {"head-400", "head-1200", "head-5000", "head-30000", "head-100000"}
    assert listed["head-100000"]["points"] > 90000


@pytest.mark.parametrize("name", ["head-400", "head-1200", "head-5000", "head-30000"])
def test_the_stored_face_counts_are_the_heads_counts(name):
    from structface.geometry.builtin import stored_faces
    from structface.geometry.head import build_head
    mesh = build_head(name)
    stored = stored_faces()[name]
    assert (stored["points"], stored["triangles"]) == (mesh.points, len(mesh.triangles))


@pytest.mark.slow
def test_a_first_run_says_what_it_prepares_and_a_second_says_nothing(tmp_path):
    import os
    env = dict(os.environ, STRUCTFACE_CACHE=str(tmp_path / "cache"))
    command = [sys.executable, "-m", "structface", "pose", "12", "--face", "head-400",
               "-o", str(tmp_path / "a.obj")]
    first = subprocess.run(command, capture_output=True, text=True, env=env, timeout=600)
    assert first.returncode == 0, first.stderr
    assert "preparing head-400 once (about" in first.stderr
    assert "later runs start in seconds" in first.stderr
    second = subprocess.run(command, capture_output=True, text=True, env=env, timeout=600)
    assert second.returncode == 0 and "preparing" not in second.stderr


def test_the_notice_names_the_kernels_while_they_are_not_compiled(monkeypatch):
    from structface import firstrun
    monkeypatch.setattr(firstrun, "_compiled", lambda name: False)
    line = firstrun.notice("head-5000", firstrun.POSE, firstrun.ANIMATE, firstrun.RENDER,
                           head=False)
    assert line.startswith("preparing the face kernels once (about 51 s)")
    monkeypatch.setattr(firstrun, "_compiled", lambda name: True)
    assert firstrun.notice("head-5000", firstrun.POSE, head=False) is None


def test_export_data_writes_every_data_file_and_each_loads_back(tmp_path, capsys):
    """All seven data files, the viseme and behaviour tables too; loaded from the copies the
    model is the built-in one, and `say` from them writes the same script."""
    from structface.model.load import DATA_FILES, load_model
    from structface.model.landmarks import default_path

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


@pytest.mark.parametrize("file,old,new,fragment", [
    ("visemes.yaml", "    vowel: true\n", "    vowel: maybe\n", "vowel is true or false"),
    ("visemes.yaml", "unknown: velar", "unknown: nasal", "must be one of the clusters"),
    ("visemes.yaml", "aus: {24: 0.45}", "aus: {24: 4.5}", "at most 1"),
    ("behaviour.yaml", "aus: {6: 0.45, 12: 0.6}", "aus: {6: 0.45, 99: 0.6}", "AU99"),
    ("behaviour.yaml", "voice: {pitch: 60,", "voice: {pitch: loud,", "must be a number"),
])
def test_a_bad_viseme_or_behaviour_table_names_its_line(tmp_path, capsys, file, old, new,
                                                        fragment):
    run(capsys, "export-data", str(tmp_path))
    path = tmp_path / file
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    flag = "--visemes" if file == "visemes.yaml" else "--behaviour"
    code, _, err = run(capsys, "say", "Hi.", "-o", str(tmp_path / "x.json"), flag, str(path))
    assert code == EXIT_INPUT and fragment in err and f"{file}, line " in err, err
    assert "Traceback" not in err and not (tmp_path / "x.json").exists()
