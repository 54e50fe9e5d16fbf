"""OpenFace CSVs (exchange.openface)."""

import json

import numpy as np
import pytest

from structface import exchange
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
