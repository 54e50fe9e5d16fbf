"""ARKit captures (exchange.arkit): a real Live Link Face CSV (tests/fixtures/SOURCES.md)."""

import csv
import warnings
from pathlib import Path

import numpy as np
import pytest

from structface import exchange
from structface.errors import StructfaceError

LIVE_LINK = Path(__file__).resolve().parents[1] / "fixtures" / "arkit" / "live_link_face.csv"


def _read(path, model):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        script = exchange.read(path, "script", catalog=model.aus)
    return script, [str(w.message) for w in caught]


def test_a_live_link_face_capture_drives_the_aus_its_curves_name(model):
    """Jason Miller's 5.5-s iPhone capture: 328 rows at 60 fps from timecode 00:32:09:07;
    the script starts at its first row, and at each curve's peak the AU it maps to has the
    curve's value (the blink, the jaw, the smile, the funnel)."""
    rows = list(csv.DictReader(LIVE_LINK.open()))
    script, notes = _read(LIVE_LINK, model)
    assert script.duration == pytest.approx(len(rows) / 60, abs=0.02)
    times = np.arange(len(rows)) / 60
    for shape, channel in (("EyeBlinkLeft", (43, "L")), ("JawOpen", (26, None)),
                           ("MouthSmileRight", (12, "R")), ("MouthFunnel", (22, None))):
        curve = np.array([float(r[shape]) for r in rows])
        peak = int(np.argmax(curve))
        at = np.array([times[peak]])
        assert script.values(at)[channel][0] == pytest.approx(curve[peak], abs=0.01), shape
    assert any("no AU, not shown" in n and "mouthclose" in n for n in notes)


def test_a_bad_timecode_names_the_line(tmp_path, model):
    lines = LIVE_LINK.read_text().splitlines()
    lines[3] = "00:32:09" + lines[3][len("00:32:09:09.868"):]
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(StructfaceError, match="timecode") as caught:
        exchange.read(bad, "script", catalog=model.aus)
    assert caught.value.line == 4


def _live_link_frames():
    """The real capture's frames: (seconds from its start, {shape: value})."""
    from structface.exchange.arkit import _shape_names
    rows = list(csv.DictReader(LIVE_LINK.open()))
    shapes = [k for k in rows[0] if k.lower() in _shape_names()]
    return [(i / 60, {k: float(r[k]) for k in shapes}) for i, r in enumerate(rows)]


@pytest.mark.parametrize("layout", ["mediapipe", "landmarker", "frames", "keyed", "parallel"])
def test_an_arkit_json_capture_animates_as_its_csv_does(tmp_path, model, layout):
    """The real Live Link Face capture written in each JSON layout recorders use (MediaPipe's
    categories, FaceLandmarker's result, frames with shape keys, {time: shapes}, key and
    value arrays): the same AU curves as the CSV, through `structface animate`."""
    import json

    from structface.cli import main
    frames = _live_link_frames()
    names = list(frames[0][1])
    data = {
        "mediapipe": [{"timestamp_ms": t * 1000, "blendshapes": [
            {"categoryName": k, "score": v} for k, v in s.items()]} for t, s in frames],
        "landmarker": [{"timestamp": t, "faceBlendshapes": [{"headIndex": 0, "categories": [
            {"index": j, "categoryName": k, "score": v} for j, (k, v) in enumerate(s.items())]}]}
            for t, s in frames],
        "frames": {"frames": [{"time": t, **s} for t, s in frames]},
        "keyed": {f"{t:.5f}": s for t, s in frames},
        "parallel": {"fps": 60, "blendShapeKeys": names,
                     "blendShapeValues": [[s[k] for k in names] for _, s in frames]},
    }[layout]
    path = tmp_path / "capture.json"
    path.write_text(json.dumps(data))
    out = tmp_path / "out.json"
    assert main(["animate", str(path), "-o", str(out), "-q", "--fps", "60"]) == 0
    times = np.arange(len(frames)) / 60
    got = exchange.read(out, "script", catalog=model.aus).values(times)
    want, _ = _read(LIVE_LINK, model)
    expected = want.values(times)
    for key in ((43, "L"), (43, "R"), (26, None), (12, "L"), (12, "R")):
        assert np.allclose(got[key], expected[key], atol=0.01), key
    assert got[(26, None)].max() > 0.5                       # the jaw opens to 0.82


def test_a_bad_value_in_an_arkit_json_capture_names_its_frame(tmp_path, capsys):
    import json

    from structface.cli import main
    frames = _live_link_frames()[:5]
    data = [{"timestamp": t, "blendShapes": dict(s)} for t, s in frames]
    data[3]["blendShapes"]["jawOpen"] = "wide"
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    assert main(["animate", str(path), "-o", str(tmp_path / "x.mp4")]) == 1
    err = capsys.readouterr().err
    assert "frame 3: jawOpen is not a number" in err and "Traceback" not in err
    assert not (tmp_path / "x.mp4").exists()
    data[3]["blendShapes"]["jawOpen"] = 1.5
    path.write_text(json.dumps(data))
    assert main(["animate", str(path), "-o", str(tmp_path / "x.mp4")]) == 1
    assert "frame 3: jawopen must be a finite number from 0 to 1" in capsys.readouterr().err
