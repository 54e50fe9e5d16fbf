"""OpenFace CSVs (exchange.openface)."""

import json

import numpy as np
import pytest

from structface import exchange
from structface.errors import StructfaceError
from structface.animate.script import parse_script
from structface.animate.timeline import frame_times

from conftest import SCRIPT, growth


def test_openface_csv_round_trip(tmp_path, model):
    from structface.exchange.openface import write_openface
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    times = frame_times(script.duration, 30)
    write_openface(tmp_path / "au.csv", times, script.values(times), model.aus)
    header = (tmp_path / "au.csv").read_text().splitlines()[0].split(",")
    assert header[:5] == ["frame", "face_id", "timestamp", "confidence", "success"]
    assert "AU12_r" in header and "AU45_c" in header
    back = exchange.read(tmp_path / "au.csv", "script", catalog=model.aus)
    curves = back.values(times)
    assert np.allclose(curves[(12, None)], script.values(times)[(12, None)], atol=0.01)


@pytest.mark.parametrize("written,au", [("51C", 51), ("52B", 52), ("53B", 53), ("54C", 54),
                                        ("55B", 55), ("56C", 56), ("57B", 57), ("61C", 61),
                                        ("62B", 62), ("63C", 63), ("64B", 64)])
def test_openface_round_trip_keeps_head_pose_and_gaze_and_every_frame(tmp_path, capsys, model,
                                                                      written, au):
    """90 frames out, 90 frames back, and the head and eye positions with them (the writer
    once dropped pose_R* and gaze_angle_*, and the reader lost the last frame)."""
    from structface.cli import main
    intensity = {"B": 0.25, "C": 0.5}[written[-1]]
    source = tmp_path / "s.json"
    source.write_text(json.dumps({"format": "structface-script/1", "duration": 3.0, "events": [
        {"au": 12, "intensity": 0.6, "start": 0.2, "apex": 0.6, "release": 2.0, "end": 2.6},
        {"au": au, "intensity": intensity, "start": 0.3, "apex": 0.9, "release": 1.6,
         "end": 2.2}]}))
    assert main(["animate", str(source), "-o", str(tmp_path / "au.csv"), "-q"]) == 0
    rows = (tmp_path / "au.csv").read_text().splitlines()
    assert len(rows) == 91
    header = rows[0].split(",")
    assert {"pose_Rx", "pose_Ry", "pose_Rz", "pose_Tz", "gaze_angle_x",
            "gaze_angle_y"} <= set(header)
    back = exchange.read(tmp_path / "au.csv", "script", catalog=model.aus)
    times = frame_times(back.duration, 30)
    assert len(times) == 90
    original = parse_script(source.read_text(), model.aus, source="s").values(times)
    curves = back.values(times)
    assert np.allclose(curves[(au, None)], original[(au, None)], atol=0.01)
    assert np.allclose(curves[(12, None)], original[(12, None)], atol=0.01)
    assert {k for k, v in curves.items() if v.max() > 0.01} == {(au, None), (12, None)}


def test_openface_pose_columns_follow_openfaces_camera_frame(tmp_path, model):
    """A positive yaw (pose_Ry) turns the head toward the subject's right; positive pitch
    (pose_Rx) lowers it; positive gaze_angle_x looks to the subject's left."""
    lines = ["frame,face_id,timestamp,confidence,success,gaze_angle_x,gaze_angle_y,"
             "pose_Tx,pose_Ty,pose_Tz,pose_Rx,pose_Ry,pose_Rz,AU12_r"]
    for i in range(10):
        lines.append(f"{i + 1},0,{i / 10:.1f},0.98,1,0.349,0,0,0,500,0.349,0.4363,0,1.0")
    (tmp_path / "p.csv").write_text("\n".join(lines) + "\n")
    script = exchange.read(tmp_path / "p.csv", "script", catalog=model.aus)
    peaks = {e.au: max(v for _, v in e.keyframes) for e in script.events}
    assert set(peaks) == {12, 52, 54, 61}
    assert peaks[54] == pytest.approx(0.5, abs=0.01)          # 20 deg: 54C
    assert peaks[52] == pytest.approx(0.5, abs=0.01)          # 25 deg: 52C
    assert peaks[61] == pytest.approx(0.5, abs=0.01)          # 20 deg: 61C
    assert script.duration == pytest.approx(1.0)


def test_reading_an_openface_csv_is_linear_in_its_rows(tmp_path, model):
    def made(rows):
        body = "\n".join(f"{i + 1},0,{i * 0.033:.3f},0.98,1,0.5,{(i % 50) / 10:.1f}"
                         for i in range(rows))
        path = tmp_path / f"o{rows}.csv"
        path.write_text("frame,face_id,timestamp,confidence,success,AU01_r,AU12_r\n" + body
                        + "\n")
        return path
    assert growth(lambda p: exchange.read(p, "script", catalog=model.aus), made, 6000) < 8


# --- tracker output as OpenFace writes it (a real file: tests/fixtures/SOURCES.md) ----------

import csv as _csv
import io as _io
import warnings as _warnings
from pathlib import Path as _Path

PYFEAT = _Path(__file__).resolve().parents[1] / "fixtures" / "openface" / \
    "pyfeat_OpenFace_Test.csv"


def _table():
    rows = list(_csv.reader(PYFEAT.open()))
    return [h.strip() for h in rows[0]], rows[1:]


def _written(tmp_path, header, rows, name="x.csv"):
    out = _io.StringIO()
    writer = _csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    path = tmp_path / name
    path.write_text(out.getvalue())
    return path


def _letters(x):
    """An intensity on OpenFace's 0-5 scale as ours: 1-5 the letters A-E (0.1, 0.25, 0.5,
    0.75, 1), straight between them."""
    return float(np.interp(x, range(6), [0.0, 0.10, 0.25, 0.50, 0.75, 1.00]))


def _curve(script, au, times):
    return script.values(np.asarray(times)).get((au, None), np.zeros(len(times)))


def test_openface_s_whole_numbers_read_as_the_facs_letters(tmp_path, model):
    """OpenFace learnt its 0-5 from DISFA's and BP4D's codes, where 1 is A ... 5 is E: its
    1-5 read as a FACS string's `12:1` ... `12:5` do (read as x / 5, its 1 was 0.2 where A is
    0.1, its 3 0.6 where C is 0.5); and our CSVs write the letters back as those numbers."""
    from structface.model.facs import parse_facs
    header = ["frame", "timestamp", "success", "AU12_r"]
    rows = [[i + 1, f"{i * 0.1:.1f}", 1, v] for i, v in enumerate([0, 1, 2, 3, 4, 5])]
    script = exchange.read(_written(tmp_path, header, rows), "script", catalog=model.aus)
    read = _curve(script, 12, [0.1, 0.2, 0.3, 0.4, 0.5])
    coded = [parse_facs(f"12:{n}", model.aus)[0].intensity(model.aus) for n in range(1, 6)]
    assert np.allclose(read, coded, atol=1e-9) and np.allclose(read, [0.1, 0.25, 0.5, 0.75, 1])
    out = tmp_path / "back.csv"
    from structface.exchange.openface import write_openface
    times = np.array([0.1, 0.2, 0.3, 0.4, 0.5])
    write_openface(out, times, script.values(times), model.aus)
    header, *written = [line.split(",") for line in out.read_text().splitlines()]
    column = header.index("AU12_r")
    assert [float(r[column]) for r in written] == pytest.approx([1, 2, 3, 4, 5], abs=1e-3)


def test_py_feat_s_openface_file_reads_at_its_own_values(model):
    header, rows = _table()
    script = exchange.read(PYFEAT, "script", catalog=model.aus)
    col = header.index("AU01_r")
    first = _letters(float(rows[0][col]))
    assert _curve(script, 1, [0.0])[0] == pytest.approx(first, abs=1e-6)
    assert script.duration == pytest.approx(0.1, abs=1e-6)        # 100 frames, 1 ms apart


def test_lost_frames_are_held_or_eased_to_neutral_not_played(tmp_path, model):
    """The same file with the tracker losing the face in frames 40-59 (success 0, and their
    AU values garbage, as a lost tracker's are)."""
    header, rows = _table()
    success, au12 = header.index("success"), header.index("AU12_r")
    lost = [list(r) for r in rows]
    for r in lost[40:60]:
        r[success], r[au12] = "0", "5"
    path = _written(tmp_path, header, lost)
    times = [float(r[header.index("timestamp")]) for r in rows]
    with _warnings.catch_warnings(record=True) as caught:
        _warnings.simplefilter("always")
        held = exchange.read(path, "script", catalog=model.aus)
    assert any("lost the face in 20 of 100 frames" in str(w.message) for w in caught)
    at = _curve(held, 12, times[40:60])
    assert np.allclose(at, _letters(float(rows[39][au12])), atol=1e-6)   # frame 39's, held
    neutral = exchange.read(path, "script", catalog=model.aus, on_lost="neutral")
    assert np.allclose(_curve(neutral, 12, times[40:60]), 0.0)


def test_several_faces_pick_the_longest_or_the_one_named(tmp_path, model):
    """FaceLandmarkVidMulti's layout: rows of face 0 and face 1 at the same timestamps (face 1
    in the first 30 frames only, smiling fully)."""
    header, rows = _table()
    header = header[:1] + ["face_id"] + header[1:]
    au12 = header.index("AU12_r")
    both = []
    for i, r in enumerate(rows):
        both.append(r[:1] + ["0"] + r[1:])
        if i < 30:
            other = r[:1] + ["1"] + r[1:]
            other[au12] = "5"
            both.append(other)
    path = _written(tmp_path, header, both)
    longest = exchange.read(path, "script", catalog=model.aus)
    assert longest.duration == pytest.approx(0.1, abs=1e-6)
    assert _curve(longest, 12, [0.01])[0] < 0.5
    second = exchange.read(path, "script", catalog=model.aus, face_id=1)
    assert _curve(second, 12, [0.01])[0] == pytest.approx(1.0)
    with pytest.raises(StructfaceError, match="no face 7 in the file \\(its faces: 0, 1\\)"):
        exchange.read(path, "script", catalog=model.aus, face_id=7)


def test_a_late_clip_starts_at_its_first_frame_and_the_lids_ignore_the_noise_floor(
        tmp_path, model):
    header, rows = _table()
    stamp, blink = header.index("timestamp"), header.index("AU45_r")
    late = [list(r) for r in rows]
    for i, r in enumerate(late):
        r[stamp] = f"{12.0 + i * 0.001:.3f}"
        r[blink] = "4.0" if 50 <= i < 55 else "0.6"          # a blink over a 0.6 noise floor
    path = _written(tmp_path, header, late)
    script = exchange.read(path, "script", catalog=model.aus)
    assert script.duration == pytest.approx(0.1, abs=1e-6)
    assert _curve(script, 45, [0.01])[0] == pytest.approx(0.0)
    assert _curve(script, 45, [0.052])[0] == pytest.approx(_letters(5 * (4.0 - 0.6) / (5 - 0.6)),
                                                         abs=1e-6)
    kept = exchange.read(path, "script", catalog=model.aus, keep_time=True)
    assert kept.duration == pytest.approx(12.1, abs=1e-3)
    scaled = exchange.read(path, "script", catalog=model.aus, au_scale=10)
    col = header.index("AU01_r")
    assert _curve(scaled, 1, [0.0])[0] == pytest.approx(_letters(float(rows[0][col]) / 2),
                                                       abs=1e-6)


FIXTURES = PYFEAT.parent


def _animated_curves(tmp_path, model, name, *options):
    """The CSV through `structface animate` to a script file, read back at 100 Hz."""
    from structface.cli import main
    out = tmp_path / "out.csv"
    assert main(["animate", str(FIXTURES / name), "-o", str(out), "-q", "--fps", "100",
                 *options]) == 0
    return exchange.read(out, "script", catalog=model.aus)


def test_facsvatar_s_head_test_turns_nods_and_tilts_the_head_when_the_file_does(tmp_path, model):
    """FACSvatar's head_test.csv (OpenFace rows cleaned to 0-1 intensities, pose and gaze
    kept): the head at each extreme the file reaches, read through the CLI."""
    script = _animated_curves(tmp_path, model, "facsvatar_head_test.csv", "--au-scale", "1")
    extremes = {52: 14.20, 51: 17.20, 54: 9.37, 53: 11.47, 55: 6.67, 56: 3.57,
                61: 16.50, 62: 14.80}
    for au, t in extremes.items():
        opposite = {52: 51, 51: 52, 54: 53, 53: 54, 55: 56, 56: 55, 61: 62, 62: 61}[au]
        assert _curve(script, au, [t])[0] > 0.3, au
        assert _curve(script, opposite, [t])[0] == 0.0, au
    assert _curve(script, 25, [21.20])[0] == pytest.approx(1.0, abs=0.02)   # 1.0 on 0-1: E


def test_a_file_rescaled_to_0_1_read_on_openface_s_scale_says_how_to_read_it(tmp_path,
                                                                            capsys):
    from structface.cli import main
    out = tmp_path / "out.csv"
    assert main(["animate", str(FIXTURES / "facsvatar_head_test.csv"), "-o", str(out)]) == 0
    assert "give --au-scale 1" in capsys.readouterr().err
    assert main(["animate", str(PYFEAT), "-o", str(tmp_path / "p.csv")]) == 0
    assert "--au-scale" not in capsys.readouterr().err


def test_greta_s_auparser_example_without_frame_or_success_columns(tmp_path, model):
    """Greta's AUParser example (OpenFace columns from `timestamp` on, 15 fps): the lids open
    to 0.9 s, lowered from 0.93 to 2.2 s (deepest at 1.53 s), the smile at 2.4 s, the head
    turned right throughout."""
    header = [h.strip() for h in (FIXTURES / "greta_AUParser_example.csv").read_text()
              .splitlines()[0].split(",")]
    assert "frame" not in header and "success" not in header
    script = _animated_curves(tmp_path, model, "greta_AUParser_example.csv")
    assert _curve(script, 45, [1.533])[0] == pytest.approx(_letters(2.32), abs=0.06)
    assert _curve(script, 45, [0.4, 0.8]).max() < 0.01
    assert _curve(script, 45, [1.2])[0] == pytest.approx(_letters(2.03), abs=0.06)
    assert _curve(script, 12, [2.4])[0] == pytest.approx(_letters(1.48), abs=0.02)
    assert min(_curve(script, 52, [0.8, 1.8, 2.8])) > 0.0
    assert _curve(script, 51, [0.8, 1.8, 2.8]).max() == 0.0
