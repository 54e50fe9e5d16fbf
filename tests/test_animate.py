"""Animation: AU scripts and their formats, dynamics, smoothing, in-betweening, video, glTF."""

import json
import wave

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from structface.animate.animation import animate
from structface import exchange
from structface.animate.script import AUEvent, AUScript, parse_script
from structface.animate.timeline import (frame_times, inbetween, smooth_points, smoothing_weights,
                                         solve_keyframes)
from structface.cli import EXIT_INPUT, main
from structface.errors import StructfaceError
from structface.geometry.builtin import get_face

SCRIPT = {
    "format": "structface-script/1", "duration": 3.0, "seed": 7,
    "events": [
        {"au": 12, "side": None, "intensity": 0.8, "start": 0.3, "apex": 0.8, "release": 2.0,
         "end": 2.6, "source": "user"},
        {"au": 6, "side": None, "intensity": 0.5, "start": 0.4, "apex": 0.9, "release": 1.9,
         "end": 2.5, "source": "user"},
        {"au": 1, "side": "L", "keyframes": [[0.0, 0.0], [1.2, 0.6], [1.6, 0.0]], "source": "rule"},
        {"au": 45, "side": None, "intensity": 1.0, "start": 1.0, "apex": 1.08, "release": 1.12,
         "end": 1.3, "source": "user"},
        {"au": 26, "side": None, "intensity": 0.6, "start": 2.0, "apex": 2.3, "release": 2.6,
         "end": 2.9, "source": "user"},
    ],
}


@pytest.fixture
def script_file(tmp_path):
    path = tmp_path / "script.json"
    path.write_text(json.dumps(SCRIPT, indent=1))
    return path


@pytest.fixture(scope="module")
def small_face(model):
    return get_face("head-1200", model)


def test_envelopes_and_channels(model):
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    values = script.values(np.array([0.0, 0.3, 0.8, 1.5, 2.6, 3.0]))
    assert np.allclose(values[(12, None)], [0, 0, 0.8, 0.8, 0, 0])
    assert values[(1, "L")][4] == 0 and 0 < values[(1, "L")][3] < 0.6
    terms = script.terms_at(1.5)
    assert {(t.au, t.side) for t in terms} >= {(12, None), (6, None), (1, "L")}


def test_script_json_round_trip(model):
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    again = parse_script(json.dumps(script.to_json()), model.aus, source="again")
    assert again == script
    assert again.seed == 7 and again.events[2].source == "rule"


@pytest.mark.parametrize("change,fragment", [
    (lambda e: e.update(au=99), "AU99"),
    (lambda e: e.update(start=float("nan")), "time in seconds"),
    (lambda e: e.update(apex=0.1), "start <= apex"),
    (lambda e: e.update(intensity=1.5), "from 0 to 1"),
    (lambda e: e.update(side="X"), "side"),
    (lambda e: e.update(colour="red"), "unknown key"),
    (lambda e: e.pop("end"), "needs end"),
])
def test_bad_events_name_their_line(model, change, fragment):
    data = json.loads(json.dumps(SCRIPT))
    change(data["events"][1])
    text = json.dumps(data, indent=1)
    with pytest.raises(StructfaceError) as info:
        parse_script(text, model.aus, source="s.json")
    assert fragment in str(info.value)
    line = info.value.line
    assert line is not None and '"au": ' in "\n".join(text.splitlines()[line - 1:line + 1])


def test_unsorted_keyframes_are_refused(model):
    data = json.loads(json.dumps(SCRIPT))
    data["events"][2]["keyframes"] = [[1.0, 0.2], [0.5, 0.3]]
    with pytest.raises(StructfaceError, match="must increase"):
        parse_script(json.dumps(data), model.aus, source="s")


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


def test_bml_face_facs(tmp_path, model):
    (tmp_path / "b.xml").write_text(
        '<bml id="b1" xmlns="http://www.bml-initiative.org/bml/bml-1.0">'
        '<faceFacs id="f1" au="12" side="LEFT" amount="0.6" start="0.2" attackPeak="0.6" '
        'relax="1.8" end="2.4"/><faceFacs id="f2" au="1" start="0" end="1"/></bml>')
    script = exchange.read(tmp_path / "b.xml", "script", catalog=model.aus)
    assert [(e.au, e.side, e.intensity) for e in script.events] == [(12, "L", 0.6), (1, None, 1.0)]
    assert script.events[0].apex == 0.6 and script.events[0].source == "bml:f1"
    (tmp_path / "bad.xml").write_text("<bml><faceFacs au='12' end='x'/></bml>")
    with pytest.raises(StructfaceError, match="must be a number"):
        exchange.read(tmp_path / "bad.xml", "script", catalog=model.aus)


def test_muscles_do_not_jump(model):
    from structface.api import face_frame
    homes, pivots = face_frame(model)
    step = AUScript((AUEvent(12, None, "t", 1.0, 1.0, 1.0, 2.0, 2.0),), 3.0)
    keys = solve_keyframes(step, model, homes, pivots, step=0.05)
    corner = keys.states[0].index("left-lip-corner")
    up = np.array([s.displacement[corner][1] for s in keys.states])
    target = up.max()
    at = lambda t: up[np.argmin(np.abs(keys.times - t))]
    # the commanded step is sampled by keyframes 50 ms apart; the muscle lags behind it
    assert at(1.0) < 0.5 * target
    assert at(1.5) > 0.95 * target         # but it has after many time constants
    region = model.regions.regions["left-lip-corner"]
    assert region.relax_ms > region.contract_ms
    rise = at(1.05) / target
    fall = 1 - at(2.05) / target
    assert fall < rise                     # relaxing is slower than contracting


def test_in_betweening_passes_through_keyframes_and_stays_in_their_hull():
    rng = np.random.default_rng(3)
    times = np.sort(rng.uniform(0, 3, 9))
    times[0], times[-1] = 0.0, 3.0
    keyed = rng.normal(size=(9, 50, 3)).cumsum(axis=0)
    frames = inbetween(times, keyed, times)
    assert np.allclose(frames, keyed)
    dense = inbetween(times, keyed, np.linspace(0, 3, 301))
    low, high = keyed.min(axis=0), keyed.max(axis=0)
    assert np.all(dense >= low - 1e-9) and np.all(dense <= high + 1e-9)


def test_smoothing_keeps_points_in_their_keyframe_hull():
    rng = np.random.default_rng(5)
    k, n, r = 12, 40, 6
    times = np.linspace(0, 2, k)
    centroids = rng.normal(size=(k, r, 3)).cumsum(axis=0)
    weights = smoothing_weights(times, centroids, np.array([0, 0, 1, 1, 2, 2]))
    assert np.all(weights >= 0) and np.all(weights <= 0.5)
    assert np.all(weights[0] == 0) and np.all(weights[-1] == 0)
    points = rng.normal(size=(k, n, 3))
    smoothed = smooth_points(points, weights, rng.integers(0, 3, n))
    assert np.allclose(smoothed[[0, -1]], points[[0, -1]])
    # each smoothed point is a convex combination of three consecutive keyframe positions
    for i in range(1, k - 1):
        lo = np.minimum(np.minimum(points[i - 1], points[i]), points[i + 1])
        hi = np.maximum(np.maximum(points[i - 1], points[i]), points[i + 1])
        assert np.all(smoothed[i] >= lo - 1e-12) and np.all(smoothed[i] <= hi + 1e-12)


def test_smoothing_reads_point_major_memory_to_the_same_result():
    rng = np.random.default_rng(6)
    k, n = 9, 150          # more points than one block of the point-major kernel
    weights = rng.uniform(0, 0.5, size=(k, 3))
    point_class = rng.integers(0, 3, n)
    point_major = rng.normal(size=(n, k, 3))
    view = point_major.transpose(1, 0, 2)
    smoothed = smooth_points(view, weights, point_class)
    assert smoothed.flags.c_contiguous and smoothed.shape == (k, n, 3)
    assert np.array_equal(smoothed, smooth_points(np.ascontiguousarray(view), weights,
                                                  point_class))


def test_an_animation_has_duration_times_fps_frames(model, small_face):
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    for fps in (10, 24):
        anim = animate(script, model=model, face=small_face, fps=fps)
        assert anim.frames == 3 * fps
        assert anim.vertices.shape == (3 * fps, small_face.mesh.points, 3)
        assert np.all(np.isfinite(anim.vertices))
    # frames at keyframe times are the (smoothed) keyframes
    keys = anim.keyframes.times
    assert np.allclose(animate(script, model=model, face=small_face, fps=20).vertices[0],
                       anim.keyed_vertices[0])
    assert len(keys) > 20


@settings(max_examples=12, deadline=None)
@given(block=st.integers(1, 40), first=st.integers(0, 71), length=st.integers(1, 72))
def test_frames_made_in_blocks_equal_the_whole_sequence(model, small_face, block, first, length):
    """Streamed frames (a block reads only the keyframes it depends on) are the whole
    sequence's, bit for bit, whatever the block size or span."""
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    anim = _streamed(model, small_face, script)
    whole = anim.vertices
    blocks = list(anim.blocks(block))
    assert [b.first for b in blocks] == list(range(0, anim.frames, block))
    for name in ("vertices", "wrinkle", "wrinkle_angle", "shade"):
        assert np.array_equal(np.concatenate([getattr(b, name) for b in blocks]),
                              getattr(anim, name)), name
    last = min(first + length, anim.frames)
    assert np.array_equal(anim.span(first, last).vertices, whole[first:last])


_ANIMATIONS = {}


def _streamed(model, face, script):
    if face.mesh.name not in _ANIMATIONS:
        _ANIMATIONS[face.mesh.name] = animate(script, model=model, face=face, fps=24)
    return _ANIMATIONS[face.mesh.name]


def test_video_frames_are_streamed_not_made_whole(model, small_face):
    """Rendering an animation's frames never holds the whole sequence's points (a long
    narration's would not fit in memory)."""
    from structface.render.frames import rendered_frames
    from structface.render.base import RenderSettings
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    anim = animate(script, model=model, face=small_face, fps=10)
    images = list(rendered_frames(anim, RenderSettings(width=32, height=32)))
    assert len(images) == anim.frames
    assert "_whole" not in vars(anim)
    with pytest.raises(IndexError):
        anim.span(0, anim.frames + 1)


def _run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def _wav(path, seconds=3.0, rate=16000):
    t = np.arange(int(seconds * rate)) / rate
    samples = (0.3 * np.sin(2 * np.pi * 220 * t) * 32767).astype("<i2")
    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(rate)
        out.writeframes(samples.tobytes())


def test_animate_to_mp4_with_sound(tmp_path, capsys, script_file):
    from structface.exchange.video import probe
    _wav(tmp_path / "tone.wav")
    out = tmp_path / "a.mp4"
    code, _, err = _run(capsys, "animate", str(script_file), "-o", str(out), "--fps", "10",
                        "--face", "head-400", "--size", "96x96", "--audio",
                        str(tmp_path / "tone.wav"), "-q")
    assert code == 0, err
    info = probe(out)
    assert info["frames"] == 30 and info["size"] == (96, 96) and info["audio"]


def test_animate_to_glb_with_its_animation(tmp_path, capsys, script_file, model):
    import pygltflib
    out = tmp_path / "a.glb"
    code, _, err = _run(capsys, "animate", str(script_file), "-o", str(out), "--fps", "8",
                        "--face", "head-400", "-q")
    assert code == 0, err
    gltf = pygltflib.GLTF2().load(str(out))
    [mesh] = gltf.meshes
    assert len(mesh.primitives[0].targets) == 24
    [animation] = gltf.animations
    assert animation.channels[0].target.path == "weights"
    times = gltf.accessors[animation.samplers[0].input]
    assert times.count == 24 and times.max[0] == pytest.approx(23 / 8)
    import trimesh
    scene = trimesh.load(str(out))
    assert len(next(iter(scene.geometry.values())).vertices) == get_face("head-400", model).mesh.points


def test_animate_to_an_obj_sequence(tmp_path, capsys, script_file):
    from structface.exchange.meshes import read_mesh
    out = tmp_path / "frames"
    code, _, err = _run(capsys, "animate", str(script_file), "-o", str(out), "--fps", "5",
                        "--face", "head-400", "-q")
    assert code == 0, err
    files = sorted(out.glob("*.obj"))
    assert len(files) == 15 and files[0].name == "frame_00000.obj"
    assert {p.name for p in out.iterdir()} - {p.name for p in files} == {"materials.mtl"}
    first, _ = read_mesh(files[0])
    middle, _ = read_mesh(files[7])
    assert first.shape == middle.shape and not np.allclose(first, middle)


def test_animate_csv_and_json(tmp_path, capsys, script_file, model):
    code, _, _ = _run(capsys, "animate", str(script_file), "-o", str(tmp_path / "c.csv"), "-q")
    assert code == 0 and len((tmp_path / "c.csv").read_text().splitlines()) == 91
    code, _, _ = _run(capsys, "animate", str(script_file), "-o", str(tmp_path / "s.json"), "-q")
    again = exchange.read(tmp_path / "s.json", "script", catalog=model.aus)
    assert again == exchange.read(script_file, "script", catalog=model.aus)


@pytest.mark.parametrize("args,fragment", [
    (["-o", "x.avi"], "must end in"),
    (["-o", "frames"], "new or empty"),
    (["-o", "x.mp4", "--fps", "0"], "--fps"),
    (["-o", "x.mp4", "--audio", "missing.wav"], "audio file not found"),
])
def test_animate_refuses_bad_options(tmp_path, capsys, monkeypatch, script_file, args, fragment):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "frames").write_text("not a folder")
    code, _, err = _run(capsys, "animate", str(script_file), *args, "--face", "head-400", "-q")
    assert code == EXIT_INPUT and fragment in err and "Traceback" not in err
    assert not (tmp_path / "x.mp4").exists()


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-5, 5, allow_nan=False), min_size=2, max_size=12),
       st.lists(st.floats(0.01, 2.0), min_size=11, max_size=11))
def test_pchip_equals_scipy_and_never_overshoots(ys, gaps):
    from scipy.interpolate import PchipInterpolator

    from structface.animate.spline import pchip
    times = np.concatenate([[0.0], np.cumsum(gaps[:len(ys) - 1])])
    values = np.array(ys)[:, None] * np.array([[1.0, -2.0, 0.0]])
    at = np.linspace(0.0, times[-1], 57)
    ours = pchip(times, values, at)
    assert np.allclose(ours, PchipInterpolator(times, values, axis=0)(at), atol=1e-9)
    for i in range(len(times) - 1):
        inside = (at >= times[i]) & (at <= times[i + 1])
        low = np.minimum(values[i], values[i + 1]) - 1e-9
        high = np.maximum(values[i], values[i + 1]) + 1e-9
        assert np.all((ours[inside] >= low) & (ours[inside] <= high))


def _follow_step_by_step(times, targets, rise_tau, fall_tau, step):
    """The region dynamics written plainly: one first-order step at a time toward the linearly
    interpolated keyframe targets, sampled when a keyframe time is reached."""
    fine = np.arange(times[0], times[-1] + step / 2, step)
    current, out, k = targets[0].copy(), [targets[0].copy()], 1
    for t in fine[1:]:
        goal = np.array([np.interp(t, times, targets[:, c]) for c in range(targets.shape[1])])
        tau = np.where(np.abs(goal) > np.abs(current), rise_tau, fall_tau)
        current = current + (goal - current) * (1.0 - np.exp(-step / tau))
        while k < len(times) and t >= times[k] - 1e-9:
            out.append(current.copy())
            k += 1
    while k < len(times):
        out.append(current.copy())
        k += 1
    return np.array(out)


def test_region_dynamics_follow_their_time_constants(model):
    from structface.animate.timeline import DYNAMICS_STEP, LAGGED, apply_dynamics
    names = model.regions.names
    rng = np.random.default_rng(8)
    times = np.concatenate([[0.0], np.sort(rng.uniform(0.05, 1.2, 12)), [1.3]])
    arrays = {name: rng.normal(size=(len(times), len(names), 3)) for name in
              ("displacement", "rotation", "translation", "own", "carried")}
    arrays.update({name: rng.normal(size=(len(times), len(names))) for name in
                   ("wrinkle", "line", "furrow", "wrinkle_angle", "line_angle")})
    lagged = apply_dynamics(times, arrays, model, names)
    contract = np.array([model.regions.regions[n].contract_ms for n in names]) / 1000
    relax = np.array([model.regions.regions[n].relax_ms for n in names]) / 1000
    for name in LAGGED:
        width = int(np.prod(arrays[name].shape[2:]))
        expected = _follow_step_by_step(times, arrays[name].reshape(len(times), -1),
                                        np.repeat(contract, width), np.repeat(relax, width),
                                        DYNAMICS_STEP)
        assert np.allclose(lagged[name].reshape(len(times), -1), expected, atol=1e-12), name
    assert lagged["own"] is arrays["own"]              # not lagged: passed through


def test_video_colours_survive_encoding(tmp_path):
    """Our 4:2:0 conversion (BT.601, limited range): flat colours land on their standard codes
    and decode back within a few levels; a rendered face decodes at high PSNR."""
    import imageio_ffmpeg

    from structface.exchange._yuv import yuv420
    from structface.exchange.video import write_mp4
    planes = np.empty(4 * 4 * 3 // 2, dtype=np.uint8)
    for rgb, yuv in (((255, 255, 255), (235, 128, 128)), ((0, 0, 0), (16, 128, 128)),
                     ((255, 0, 0), (81, 90, 240))):
        yuv420(np.full((4, 4, 3), rgb, dtype=np.uint8), planes)
        assert (planes[0], planes[16], planes[20]) == yuv
    frames = np.zeros((6, 64, 96, 3), dtype=np.uint8)
    frames[:, :, :, 0] = np.linspace(20, 230, 96).astype(np.uint8)
    frames[:, :, :, 1] = np.linspace(200, 40, 64).astype(np.uint8)[:, None]
    frames[:, 20:40, 30:60] = (180, 120, 100)
    out = tmp_path / "c.mp4"
    assert write_mp4(out, iter(frames), (96, 64), 30.0) == 6
    reader = imageio_ffmpeg.read_frames(str(out))
    next(reader)
    decoded = np.stack([np.frombuffer(f, np.uint8).reshape(64, 96, 3) for f in reader])
    error = np.abs(decoded.astype(float) - frames)
    assert decoded.shape == frames.shape and error.mean() < 2.5 and error.max() < 24


def test_an_odd_video_size_is_refused_before_any_work(tmp_path, capsys, script_file):
    out = tmp_path / "odd.mp4"
    code, _, err = _run(capsys, "animate", str(script_file), "-o", str(out), "--size", "97x96",
                        "--face", "head-400", "-q")
    assert code != 0 and "even width and height" in err and "97x96" in err
    assert not out.exists() and not list(tmp_path.glob(".odd*"))
