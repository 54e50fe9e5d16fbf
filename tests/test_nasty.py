"""The corpus of nasty inputs (tests/fixtures/nasty, made by tools/make_nasty.py) through the
command line: each mistake exits 1 with one `error:` line naming the file and what is wrong, and
leaves no output; the odd-but-valid files (a byte-order mark, CRLF lines, degenerate or
non-manifold triangles) work."""

from __future__ import annotations

import pytest

from conftest import FIXTURES
from structface.cli import main

NASTY = FIXTURES / "nasty"

# fixture -> (what reads it, a fragment of the message; None: it must work)
CASES = {
    "script-truncated.json": ("script", "malformed JSON"),
    "script-latin1.json": ("script", "not UTF-8"),
    "script-utf16.json": ("script", "UTF-16"),
    "script-with-bom.json": ("script", None),
    "script-huge-intensity.json": ("script", "intensity from 0 to 1"),
    "script-nan-intensity.json": ("script", "intensity from 0 to 1"),
    "script-negative-time.json": ("script", "start must be a time"),
    "script-unsorted-keyframes.json": ("script", "keyframe times must increase"),
    "script-overlapping-keyframes.json": ("script", "keyframe times must increase"),
    "script-unknown-au.json": ("script", "AU99 is not in the AU catalogue"),
    "script-apex-before-start.json": ("script", "start <= apex"),
    "script-huge-duration.json": ("script", "from 0 to 3600"),
    "script-string-duration.json": ("script", "duration must be a time"),
    "script-huge-integer.json": ("script", "over 4,300 digits"),
    "script-deeply-nested.json": ("script", "nested too deep"),
    "openface-billion-seconds.csv": ("script", "timestamps run to at most 3600 s"),
    "openface-huge-field.csv": ("script", "field larger than field limit"),
    "regions-aliases.yaml": ("--regions", "anchors and aliases"),
    "regions-nested.yaml": ("--regions", "nested over 64 deep"),
    "actions-options-only.macros": ("--actions", "before the options"),
    "aus-exclusive-not-a-list.yaml": ("--aus", "exclusive (a list of pairs) must be a list"),
    "speech-100hz.wav": ("wav", "a sample rate of 100 Hz"),
    "mesh-negative-index.ply": ("mesh", "names a vertex that is not there"),
    "mesh-huge-vertex.ply": ("mesh", "is not a finite number"),
    "openface-unsorted.csv": ("script", "timestamps must be finite and increase"),
    "openface-negative-time.csv": ("script", "timestamps must be finite and increase"),
    "openface-nan.csv": ("script", "AU intensities must be from 0 to 5"),
    "openface-over-five.csv": ("script", "AU intensities must be from 0 to 5"),
    "openface-ragged.csv": ("script", "row has 4 cells"),
    "bml-truncated.bml": ("script", "malformed XML"),
    "bml-negative-time.bml": ("script", "start must be a time"),
    "bml-unknown-au.bml": ("script", "AU99"),
    "bml-entity-bomb.bml": ("script", "entity and DTD declarations are not allowed"),
    "regions-duplicate-name.yaml": ("--regions", "duplicate region name"),
    "regions-inheritance-cycle.yaml": ("--regions", "inheritance has a cycle"),
    "regions-nan-motion.yaml": ("--regions", "must be finite"),
    "regions-huge-motion.yaml": ("--regions", "must be a number"),
    "regions-negative-motion.yaml": ("--regions", "must be at least 0"),
    "regions-unknown-landmark.yaml": ("--regions", "unknown landmark"),
    "regions-truncated.yaml": ("--regions", "missing `hierarchy`"),
    "regions-crlf.yaml": ("--regions", None),
    "actions-unknown-region.macros": ("--actions", "line"),
    "actions-truncated.macros": ("--actions", "line"),
    "aus-bad-letter.yaml": ("--aus", "letter B must be at most 1"),
    "aus-empty-curves.yaml": ("--aus", "curves must be a mapping"),
    "descriptions-truncated.txt": ("--descriptions", "line"),
    "speech-nan.wav": ("wav", "not numbers"),
    "speech-truncated.wav": ("wav", "shorter than 0.1 s"),
    "speech-not-audio.wav": ("wav", "structface reads WAV"),
    "speech-truncated.TextGrid": ("textgrid", "cannot read the TextGrid"),
    "speech-no-phones.TextGrid": ("textgrid", "`phones` tier"),
    "speech-longer-than-audio.TextGrid": ("textgrid", "the audio lasts 1.00 s"),
    "mesh-empty.obj": ("mesh", "too few vertices"),
    "mesh-junk.ply": ("mesh", "cannot read the mesh"),
    "mesh-index-out-of-range.obj": ("mesh", "line 1924: a face names a vertex that is not there"),
    "mesh-nan-vertex.obj": ("mesh", "is not a finite number"),
    "mesh-landmarks-off-the-mesh.obj": ("mesh", "do not fit the mesh"),
    "mesh-landmarks-reversed.obj": ("mesh", "do not fit a face"),
    "mesh-landmarks-short.obj": ("mesh", "exactly 68 points"),
    "mesh-degenerate-triangles.obj": ("mesh", None),
    "mesh-non-manifold.obj": ("mesh", None),
}


def _command(kind: str, path, output):
    if kind == "script":
        return ["animate", str(path), "-o", str(output.with_suffix(".json"))]
    if kind.startswith("--"):
        return ["pose", "1+2+12", kind, str(path), "-o", str(output.with_suffix(".obj"))]
    if kind == "wav":
        return ["say", "--audio", str(path), "--textgrid", str(NASTY / "speech.TextGrid"),
                "-o", str(output.with_suffix(".json"))]
    if kind == "textgrid":
        return ["say", "--audio", str(NASTY / "speech.wav"), "--textgrid", str(path),
                "-o", str(output.with_suffix(".json"))]
    return ["pose", "12", "--face", str(path), "-o", str(output.with_suffix(".obj"))]


def test_every_fixture_has_a_case():
    files = {p.name for p in NASTY.iterdir() if not p.name.endswith(".landmarks.json")}
    assert files - {"speech.wav", "speech.TextGrid"} == set(CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_nasty_input(name, tmp_path, capsys):
    kind, fragment = CASES[name]
    output = tmp_path / "out"
    code = main(_command(kind, NASTY / name, output))
    err = capsys.readouterr().err
    written = list(tmp_path.iterdir())
    if fragment is None:
        assert code == 0, err
        beside = [p for p in written if p.suffix == ".mtl"]     # an OBJ's materials
        assert all(p.with_suffix(".obj").exists() and p.stat().st_size > 0 for p in beside)
        written = [p for p in written if p not in beside]
        assert len(written) == 1 and written[0].stat().st_size > 0
        return
    assert code == 1, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert name.split(".")[0] in lines[0] and fragment in lines[0], lines[0]
    assert "Traceback" not in err
    assert written == [], written
