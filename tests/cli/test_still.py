"""The pose command (cli.still)."""

import json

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


def test_the_summary_shows_the_regions_that_moved_most_and_counts_the_rest(capsys):
    """A whole expression moves about a hundred regions: the table showed every one (97 rows
    for 1+4+15B+54+64). It shows the farthest moved and says how many more moved how far."""
    from structface.cli.still import TABLE_ROWS
    code, out, _ = run(capsys, "pose", "1+4+15B+54+64")
    assert code == 0
    rows = [line for line in out.splitlines() if line.startswith("│")]
    assert len(rows) == TABLE_ROWS
    assert "above-brow-medial" in rows[0]
    more = next(line for line in out.splitlines() if line.startswith("and "))
    assert more.startswith("and 73 more regions moved") and "--json" in more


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
