"""Mesh files (exchange.meshes): OBJ, PLY, in a scan's own units and frame."""

import numpy as np
import pytest

from structface.cli import main
from structface.exchange.meshes import read_mesh, write_mesh
from structface.geometry.head import build_head

from conftest import EXAMPLE, assert_same_box

# a scan in metres: an expression moves the skin a few millimetres, the example script's head
# turn (AU51 at 0.2) the head's sides about a centimetre
TOLERANCE_M = 0.004


TURNING_M = 0.015


def test_obj_and_ply_round_trip(tmp_path):
    mesh = build_head("head-400")
    for suffix in (".obj", ".ply"):
        path = tmp_path / f"face{suffix}"
        write_mesh(path, mesh.vertices, mesh.triangles, mesh.colors, comment="test")
        vertices, triangles = read_mesh(path)
        assert np.allclose(vertices, mesh.vertices, atol=1e-4)
        assert np.array_equal(triangles, mesh.triangles)


@pytest.mark.parametrize("suffix", [".obj", ".ply"])
def test_a_posed_scan_is_written_in_its_own_units_and_frame(tmp_path, scan, suffix):
    path, vertices = scan
    out = tmp_path / f"posed{suffix}"
    assert main(["pose", "12E", "--face", str(path), "-o", str(out), "-q"]) == 0
    posed, _ = read_mesh(out)
    assert len(posed) == len(vertices)
    assert_same_box(posed, vertices, TOLERANCE_M)
    assert 0.001 < np.abs(posed - vertices).max() < 0.02          # it moved, in metres


@pytest.mark.parametrize("fmt", ["obj", "ply"])
def test_an_animated_scan_as_frame_files_is_in_its_own_units_and_frame(tmp_path, scan, fmt):
    path, vertices = scan
    out = tmp_path / "frames"
    assert main(["animate", str(EXAMPLE), "--face", str(path), "-o", str(out), "--fps", "2",
                 "--frames", fmt, "-q"]) == 0
    files = sorted(out.glob(f"*.{fmt}"))
    assert len(files) == 6
    if fmt == "obj":         # the frames share their materials
        assert sorted(p.name for p in out.iterdir() if p.suffix != ".obj") == ["materials.mtl"]
        assert all(f.read_text().splitlines()[1] == "mtllib materials.mtl" for f in files)
    for file in files:
        assert_same_box(read_mesh(file)[0], vertices, TURNING_M)


def test_a_posed_head_as_obj_carries_its_materials(tmp_path):
    """Skin, eyes, teeth and the mouth's inside each get their finish, in an MTL beside the OBJ
    and as glTF materials (one primitive each), as the renderer shades them."""
    import json
    import struct
    out = tmp_path / "smile.obj"
    assert main(["pose", "6E+12E+25", "-o", str(out), "-q"]) == 0
    mtl = (tmp_path / "smile.mtl").read_text()
    names = [line.split()[1] for line in mtl.splitlines() if line.startswith("newmtl")]
    assert names == ["skin", "eye", "teeth", "mouth"]
    text = out.read_text()
    assert "mtllib smile.mtl" in text and text.count("usemtl ") == 4
    glb = tmp_path / "smile.glb"
    assert main(["animate", str(EXAMPLE), "-o", str(glb), "--fps", "2", "-q"]) == 0
    raw = glb.read_bytes()
    document = json.loads(raw[20:20 + struct.unpack("<I", raw[12:16])[0]])
    materials = {m["name"]: m["pbrMetallicRoughness"]["roughnessFactor"]
                 for m in document["materials"]}
    assert set(materials) == {"skin", "eye", "teeth", "mouth"}
    assert materials["eye"] < materials["teeth"] < materials["skin"] < materials["mouth"]
    primitives = document["meshes"][0]["primitives"]
    assert len(primitives) == 4 and len({p["indices"] for p in primitives}) == 4
    assert sum(document["accessors"][p["indices"]]["count"] for p in primitives) == \
        3 * sum(1 for line in text.splitlines() if line.startswith("f "))
