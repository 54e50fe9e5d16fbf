"""The animate command (cli.motion)."""

import wave

import numpy as np
import pytest

from structface import exchange
from structface.cli import EXIT_INPUT, main
from structface.geometry.builtin import get_face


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


def test_an_odd_video_size_is_refused_before_any_work(tmp_path, capsys, script_file):
    out = tmp_path / "odd.mp4"
    code, _, err = _run(capsys, "animate", str(script_file), "-o", str(out), "--size", "97x96",
                        "--face", "head-400", "-q")
    assert code != 0 and "even width and height" in err and "97x96" in err
    assert not out.exists() and not list(tmp_path.glob(".odd*"))
