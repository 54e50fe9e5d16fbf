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
    """Skin, eyes, teeth, the mouth's inside and hair (the lashes, the brows) each get their
    finish, in an MTL beside the OBJ
    and as glTF materials (one primitive each), as the renderer shades them."""
    import json
    import struct
    out = tmp_path / "smile.obj"
    assert main(["pose", "6E+12E+25", "-o", str(out), "-q"]) == 0
    mtl = (tmp_path / "smile.mtl").read_text()
    names = [line.split()[1] for line in mtl.splitlines() if line.startswith("newmtl")]
    assert names == ["skin", "eye", "teeth", "mouth", "hair"]
    text = out.read_text()
    assert "mtllib smile.mtl" in text and text.count("usemtl ") == 5
    glb = tmp_path / "smile.glb"
    assert main(["animate", str(EXAMPLE), "-o", str(glb), "--fps", "2", "-q"]) == 0
    raw = glb.read_bytes()
    document = json.loads(raw[20:20 + struct.unpack("<I", raw[12:16])[0]])
    materials = {m["name"]: m["pbrMetallicRoughness"]["roughnessFactor"]
                 for m in document["materials"]}
    assert set(materials) == {"skin", "eye", "teeth", "mouth", "hair"}
    assert materials["eye"] < materials["teeth"] < materials["hair"] < materials["skin"] < \
        materials["mouth"]
    primitives = document["meshes"][0]["primitives"]
    assert len(primitives) == 5 and len({p["indices"] for p in primitives}) == 5
    assert sum(document["accessors"][p["indices"]]["count"] for p in primitives) == \
        3 * sum(1 for line in text.splitlines() if line.startswith("f "))


def _seamed_obj(path, vertices, triangles):
    """An OBJ as modelling tools write one with a UV layout: every face corner its own texture
    coordinate (a seam everywhere), normals, some corners counted back from the end."""
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in vertices.tolist()]
    lines += [f"vt {k / len(triangles) / 3:.6f} 0.5" for k in range(3 * len(triangles))]
    lines += ["vn 0 0 1"] * len(vertices)
    for k, (a, b, c) in enumerate(triangles):
        if k % 7 == 0:
            a = a - len(vertices)              # -1 is the last vertex read
            lines.append(f"f {a}/{3 * k + 1}/1 {b + 1}/{3 * k + 2}/{b + 1} "
                         f"{c + 1}/{3 * k + 3}/{c + 1}")
        else:
            lines.append(f"f {a + 1}/{3 * k + 1}/{a + 1} {b + 1}/{3 * k + 2}/{b + 1} "
                         f"{c + 1}/{3 * k + 3}/{c + 1}")
    path.write_text("\n".join(lines) + "\n")


def test_an_obj_with_uv_seams_and_normals_keeps_its_vertex_order(tmp_path):
    """ICT-FaceKit's OBJ gave 28,911 vertices for its 26,719 through trimesh (split at the UV
    seams), so a landmark file's vertex indices named other points."""
    import trimesh
    mesh = build_head("head-400")
    path = tmp_path / "seamed.obj"
    _seamed_obj(path, mesh.vertices, mesh.triangles)
    vertices, triangles = read_mesh(path)
    assert np.allclose(vertices, mesh.vertices, atol=1e-5)
    assert np.array_equal(triangles, mesh.triangles)
    assert len(trimesh.load(str(path), process=False, force="mesh").vertices) > len(vertices)


def test_an_obj_polygon_is_fanned_into_triangles(tmp_path):
    path = tmp_path / "quads.obj"
    grid = [f"v {x} {y} 0" for y in range(6) for x in range(6)]
    quads = [f"f {y * 6 + x + 1} {y * 6 + x + 2} {y * 6 + x + 8} {y * 6 + x + 7}"
             for y in range(5) for x in range(5)]
    path.write_text("\n".join(["# a grid", "o grid", *grid, "usemtl skin", *quads]) + "\n")
    vertices, triangles = read_mesh(path)
    assert vertices.shape == (36, 3) and triangles.shape == (50, 3)
    assert triangles[:2].tolist() == [[0, 1, 7], [0, 7, 6]]


def test_a_landmark_file_of_vertex_indices_names_an_obj_s_own_vertices(tmp_path, scan):
    """The scan as a seamed OBJ with a landmark file of vertex indices poses as the scan does
    with those vertices' coordinates as its landmarks."""
    import json
    import shutil
    path, vertices = scan
    _, triangles = read_mesh(path)
    given = json.loads(path.with_suffix(".landmarks.json").read_text())["ibug68"]
    nearest = [int(np.argmin(np.linalg.norm(vertices - p, axis=1))) for p in given]
    obj = tmp_path / "by-index" / "scan.obj"
    obj.parent.mkdir()
    _seamed_obj(obj, vertices, triangles)
    (obj.parent / "scan.landmarks.json").write_text(json.dumps({"ibug68": nearest}))
    ply = tmp_path / "by-point" / "scan.ply"
    ply.parent.mkdir()
    shutil.copy(path, ply)
    (ply.parent / "scan.landmarks.json").write_text(
        json.dumps({"ibug68": vertices[nearest].tolist()}))
    posed = []
    for mesh in (obj, ply):
        out = mesh.parent / "posed.ply"
        assert main(["pose", "12E", "--face", str(mesh), "-o", str(out), "-q"]) == 0
        posed.append(read_mesh(out)[0])
    assert len(posed[0]) == len(vertices)
    assert np.allclose(posed[0], posed[1], rtol=0, atol=1e-9)
    assert np.abs(posed[0] - vertices).max() > 0.001           # it moved (metres)


@pytest.mark.parametrize("line,expected", [
    ("f 1 2 99", "line 4: a face names a vertex that is not there (3 so far) (got '99')"),
    ("f 1 0 2", "line 4: a face names a vertex that is not there (3 so far) (got '0')"),
    ("f 1/1 x/2 3/3", "line 4: a face's vertex must be a whole number (got 'x/2')"),
    ("f 1 2", "line 4: a face needs three vertices (got 'f 1 2')"),
    ("v 1.0 nan-ish 2", "line 4: a vertex needs three numbers (got 'v 1.0 nan-ish 2')")])
def test_a_bad_obj_line_is_named(tmp_path, capsys, line, expected):
    path = tmp_path / "bad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n" + line + "\n")
    assert main(["pose", "12", "--face", str(path), "-o", str(tmp_path / "x.png"), "-q"]) == 1
    assert f"{path}, {expected}" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()
