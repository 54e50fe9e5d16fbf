"""glTF (exchange.gltf): units, frames, memory, morph weights."""

import json
import tracemalloc

import numpy as np

from structface.cli import main

from conftest import EXAMPLE, assert_same_box


def _glb_positions(path):
    """The base positions and every morph target's positions (base + delta) of a GLB."""
    import pygltflib
    gltf = pygltflib.GLTF2().load(str(path))
    blob = gltf.binary_blob()

    def read(index):
        accessor = gltf.accessors[index]
        view = gltf.bufferViews[accessor.bufferView]
        data = np.frombuffer(blob, np.float32, accessor.count * 3, view.byteOffset)
        return data.reshape(-1, 3)

    primitive = gltf.meshes[0].primitives[0]
    base = read(primitive.attributes.POSITION)
    return base, [base + read(t["POSITION"] if isinstance(t, dict) else t.POSITION)
                  for t in primitive.targets]


TURNING_M = 0.015


def _glb_peak(tmp_path, frames: int, points: int = 60) -> int:
    from structface.exchange.gltf import write_glb
    rng = np.random.default_rng(0)
    base = rng.normal(size=(points, 3))
    triangles = np.arange(points - points % 3).reshape(-1, 3)
    colors = np.ones((points, 3)) * 0.5
    blocks = (base + rng.normal(scale=0.1, size=(min(64, frames - i), points, 3))
              for i in range(0, frames, 64))
    tracemalloc.start()
    write_glb(tmp_path / f"m{frames}.glb", base, triangles, colors, blocks,
              np.arange(frames) / 30.0)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak


def test_an_animated_scan_as_gltf_is_in_its_own_units_and_frame(tmp_path, scan):
    path, vertices = scan
    out = tmp_path / "a.glb"
    assert main(["animate", str(EXAMPLE), "--face", str(path), "-o", str(out), "--fps", "5",
                 "-q"]) == 0
    base, frames = _glb_positions(out)
    assert len(frames) == 15
    assert_same_box(base, vertices, 1e-4)
    for frame in frames:
        assert_same_box(frame, vertices, TURNING_M)


def test_a_spoken_scan_as_gltf_is_in_its_own_units_with_its_sound_beside(tmp_path, scan,
                                                                          capsys):
    path, vertices = scan
    out = tmp_path / "s.glb"
    assert main(["say", "Hello.", "--face", str(path), "-o", str(out), "--fps", "10"]) == 0
    said = capsys.readouterr().out
    base, frames = _glb_positions(out)
    assert_same_box(base, vertices, 1e-4)
    assert_same_box(frames[len(frames) // 2], vertices, TURNING_M)
    sound = tmp_path / "s.wav"
    assert sound.is_file() and sound.read_bytes()[:4] == b"RIFF"
    assert "s.wav" in said


def test_a_built_in_head_as_gltf_is_in_metres(tmp_path, model):
    from structface.geometry.builtin import get_face
    out = tmp_path / "a.glb"
    assert main(["animate", str(EXAMPLE), "--face", "head-400", "-o", str(out), "--fps", "4",
                 "-q"]) == 0
    base, _ = _glb_positions(out)
    head = get_face("head-400", model).mesh.vertices
    assert np.allclose(base, head / 1000.0, atol=1e-6)


def test_gltf_memory_grows_linearly_with_the_frames(tmp_path):
    small, large = _glb_peak(tmp_path, 300), _glb_peak(tmp_path, 1200)
    # four times the frames: about four times the memory (the weights once took frames^2)
    assert large < 5 * small, (small, large)
    size = (tmp_path / "m1200.glb").stat().st_size
    assert size < 1200 * (60 * 12 + 400) + 100_000     # the targets and their accessors


def test_the_sparse_weights_key_one_target_per_frame(tmp_path):
    import pygltflib

    from structface.exchange.gltf import write_glb
    base = np.zeros((3, 3))
    write_glb(tmp_path / "w.glb", base, np.array([[0, 1, 2]]), np.ones((3, 3)),
              np.stack([base + i for i in range(4)]), np.arange(4) / 2.0)
    gltf = pygltflib.GLTF2().load(str(tmp_path / "w.glb"))
    output = gltf.accessors[gltf.animations[0].samplers[0].output]
    blob = gltf.binary_blob()
    where = np.frombuffer(blob, np.uint32, output.sparse.count,
                          gltf.bufferViews[output.sparse.indices.bufferView].byteOffset)
    dense = np.zeros(output.count, dtype=np.float32)
    dense[where] = np.frombuffer(blob, np.float32, output.sparse.count,
                                 gltf.bufferViews[output.sparse.values.bufferView].byteOffset)
    assert np.array_equal(dense.reshape(4, 4), np.eye(4))
    assert json.loads(gltf.to_json())["asset"]["version"] == "2.0"
