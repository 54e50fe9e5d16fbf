"""A user mesh's colours and materials (exchange.materials): OBJ vertex colours, MTL colours
and textures, PLY vertex colours, glTF materials; rendered, and written back on export."""

import json
import warnings

import numpy as np
import pytest
from PIL import Image

from structface import api
from structface.cli import main
from structface.errors import StructfaceError, StructfaceWarning
from structface.exchange.meshes import read_coloured_mesh, write_mesh
from structface.geometry.head import build_head
from structface.render.base import project

from conftest import ICT_MATERIALS, ict_materials, ict_with_materials, write_obj

RED, BLUE = np.array([0.8, 0.05, 0.05]), np.array([0.05, 0.1, 0.8])


@pytest.fixture(scope="module")
def head():
    return build_head("head-1200")


def _uv_by_xy(v):
    """Texture coordinates 0-1 across the mesh's x and up its y."""
    return np.column_stack([(v[:, 0] - v[:, 0].min()) / np.ptp(v[:, 0]),
                            (v[:, 1] - v[:, 1].min()) / np.ptp(v[:, 1])])


def _textured_obj(folder, head, material, mtl, left, right, top=None):
    """t.obj in ``folder``: ``head`` with texture coordinates by x and y (``_uv_by_xy``), all
    of ``material`` from t.mtl (``mtl``, the material's lines), whose skin.png is ``left`` on
    its left half and ``right`` on its right (``top`` along its top rows)."""
    pixels = np.zeros((64, 64, 3), np.uint8)
    pixels[:, :32], pixels[:, 32:] = left, right
    if top is not None:
        pixels[:4] = top
    Image.fromarray(pixels).save(folder / "skin.png")
    (folder / "t.mtl").write_text(f"newmtl {material}\n{mtl}\n")
    write_obj(folder / "t.obj", head.vertices, head.triangles, header="mtllib t.mtl",
              uv=_uv_by_xy(head.vertices), material_of=[material] * len(head.triangles))


def _linear(srgb):
    srgb = np.asarray(srgb, dtype=float)
    return np.where(srgb <= 0.04045, srgb / 12.92, ((srgb + 0.055) / 1.055) ** 2.4)


def test_obj_vertex_colours_are_read_as_written(tmp_path, head):
    colours = np.tile(_linear([0.2, 0.6, 0.3]), (head.points, 1))
    write_mesh(tmp_path / "c.obj", head.vertices, head.triangles, colours)
    _, _, read = read_coloured_mesh(tmp_path / "c.obj")
    assert np.abs(read - colours).max() < 0.005


def test_mtl_colours_paint_their_faces_and_a_shared_vertex_takes_the_mean(tmp_path, head):
    left = head.vertices[head.triangles].mean(axis=1)[:, 0] > 0
    (tmp_path / "m.mtl").write_text(f"newmtl red\nKd {RED[0]} {RED[1]} {RED[2]}\n"
                                    f"newmtl blue\nKd {BLUE[0]} {BLUE[1]} {BLUE[2]}\n")
    write_obj(tmp_path / "m.obj", head.vertices, head.triangles, header="mtllib m.mtl",
               material_of=np.where(left, "red", "blue"))
    _, _, colours = read_coloured_mesh(tmp_path / "m.obj")
    x = head.vertices[:, 0]
    assert np.allclose(colours[x > 20], RED) and np.allclose(colours[x < -20], BLUE)
    seam = (np.abs(x) < 1e-6)
    shared = seam & ~np.isclose(colours, RED).all(axis=1) & ~np.isclose(colours, BLUE).all(axis=1)
    assert shared.any() and np.all(colours[shared, 0] < RED[0]) and \
        np.all(colours[shared, 0] > BLUE[0])


def test_a_texture_is_sampled_at_the_corners_texture_coordinates(tmp_path, head):
    """A texture left half red, right half green, mapped by x: the left of the face reads red,
    the right green (v up, as OBJ has it: the top row of pixels is the top of the face)."""
    uv = _uv_by_xy(head.vertices)
    _textured_obj(tmp_path, head, "skin", "Kd 1 1 1\nmap_Kd -s 1 1 1 skin.png",
                  (200, 20, 20), (20, 200, 20), top=(20, 20, 200))   # a blue band along the top
    _, _, colours = read_coloured_mesh(tmp_path / "t.obj")
    red, green = _linear(np.array([200, 20, 20]) / 255), _linear(np.array([20, 200, 20]) / 255)
    middle = (uv[:, 1] > 0.1) & (uv[:, 1] < 0.9)
    # (the texture wraps: at u = 0 its left edge blends with its right)
    assert np.abs(colours[middle & (uv[:, 0] > 0.1) & (uv[:, 0] < 0.4)] - red).max() < 0.02
    assert np.abs(colours[middle & (uv[:, 0] > 0.6) & (uv[:, 0] < 0.9)] - green).max() < 0.02
    top = uv[:, 1] > 0.99
    assert top.any() and (colours[top, 2] > colours[top, 0]).all()


def test_what_cannot_be_had_is_warned_once_and_a_bad_kd_is_named(tmp_path, head):
    write_obj(tmp_path / "n.obj", head.vertices, head.triangles, header="mtllib gone.mtl",
               material_of=["skin"] * len(head.triangles))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        read_coloured_mesh(tmp_path / "n.obj")
    said = [str(w.message) for w in caught if issubclass(w.category, StructfaceWarning)]
    assert len(said) == 2 and "gone.mtl" in said[0] and "line 1" in said[0]
    assert "skin" in said[1]
    (tmp_path / "bad.mtl").write_text("newmtl skin\nKd 1 x 1\n")
    write_obj(tmp_path / "b.obj", head.vertices, head.triangles, header="mtllib bad.mtl",
               material_of=["skin"] * len(head.triangles))
    with pytest.raises(StructfaceError, match=r"bad\.mtl, line 2: Kd is three numbers"):
        read_coloured_mesh(tmp_path / "b.obj")
    (tmp_path / "tex.mtl").write_text("newmtl skin\nKd 0.5 0.5 0.5\nmap_Kd nothing.png\n")
    write_obj(tmp_path / "x.obj", head.vertices, head.triangles, header="mtllib tex.mtl",
               material_of=["skin"] * len(head.triangles))
    with pytest.warns(StructfaceWarning, match="nothing.png cannot be read"):
        _, _, colours = read_coloured_mesh(tmp_path / "x.obj")
    assert np.allclose(colours, 0.5)


def test_ply_vertex_colours_and_gltf_materials_are_read(tmp_path, head):
    import trimesh
    colours = np.tile(_linear([0.3, 0.5, 0.7]), (head.points, 1))
    write_mesh(tmp_path / "c.ply", head.vertices, head.triangles, colours)
    _, _, read = read_coloured_mesh(tmp_path / "c.ply")
    assert np.abs(read - colours).max() < 0.005
    mesh = trimesh.Trimesh(head.vertices, head.triangles, process=False)
    mesh.visual = trimesh.visual.TextureVisuals(material=trimesh.visual.material.PBRMaterial(
        baseColorFactor=[51, 153, 204, 255]))
    mesh.export(tmp_path / "m.glb")
    vertices, _, read = read_coloured_mesh(tmp_path / "m.glb")
    assert len(vertices) == head.points
    assert np.abs(read - np.array([51, 153, 204]) / 255).max() < 0.01    # glTF's are linear


def test_a_coloured_user_mesh_renders_in_its_colours_and_exports_them(tmp_path, head, model):
    """A head written blue as a PLY with its landmark file: posed, its PNG's cheek is blue and
    its posed OBJ carries the colours back."""
    blue = np.tile(BLUE, (head.points, 1))
    write_mesh(tmp_path / "blue.ply", head.vertices, head.triangles, blue)
    ibug = [list(model.landmarks.landmarks[n].position) for n in model.landmarks.ibug68]
    (tmp_path / "blue.landmarks.json").write_text(json.dumps({"ibug68": ibug}))
    image = tmp_path / "blue.png"
    assert main(["pose", "12", "--face", str(tmp_path / "blue.ply"), "--size", "128x128", "-q",
                 "-o", str(image)]) == 0
    face = api.face(tmp_path / "blue.ply", model=model)
    from structface.render import RenderSettings
    x, y = project(face.landmark_positions["left-infraorbital"][None],
                   RenderSettings(width=128, height=128))[0]
    r, g, b = np.asarray(Image.open(image))[int(y), int(x), :3].astype(int)
    assert b > r + 60 and b > g + 40
    out = tmp_path / "posed.obj"
    assert main(["pose", "12", "--face", str(tmp_path / "blue.ply"), "-q", "-o", str(out)]) == 0
    _, _, back = read_coloured_mesh(out)
    assert np.abs(back - BLUE).max() < 0.01


def test_a_textured_obj_is_exported_with_its_own_uvs_materials_and_texture(tmp_path, head,
                                                                           model):
    """An animator's textured OBJ (per-corner texture coordinates, its own material and
    texture) posed and written as an OBJ: the posed file has its `vt` and `usemtl`, and its
    MTL names the user's texture by a path from the output's folder, so that reading it back
    gives the same corners' coordinates and the same sampled colours; the vertices moved."""
    source = tmp_path / "in"
    source.mkdir()
    v = head.vertices
    _textured_obj(source, head, "skin_mat", "Kd 0.9 0.9 0.9\nmap_Kd skin.png", (200, 60, 40),
                  (40, 60, 200))
    ibug = [list(model.landmarks.landmarks[n].position) for n in model.landmarks.ibug68]
    (source / "t.landmarks.json").write_text(json.dumps({"ibug68": ibug}))
    out = tmp_path / "out" / "posed.obj"
    out.parent.mkdir()
    assert main(["pose", "12E", "--face", str(source / "t.obj"), "-q", "-o", str(out)]) == 0
    text = out.read_text()
    assert "usemtl skin_mat" in text and "\nvt " in text and "/" in text.split("\nf ")[1]
    library = (tmp_path / "out" / "posed.mtl").read_text()
    assert "newmtl skin_mat" in library and "map_Kd ../in/skin.png" in library
    from structface.exchange.meshes import parse_obj
    given, posed = parse_obj(source / "t.obj"), parse_obj(out)
    assert np.allclose(posed.corner_uv, given.corner_uv, atol=1e-6)
    assert posed.material_names == ("skin_mat",) and (posed.triangle_material == 0).all()
    assert np.abs(posed.vertices - v).max() > 1.0          # the smile moved it
    _, _, before = read_coloured_mesh(source / "t.obj")
    _, _, after = read_coloured_mesh(out)
    assert np.abs(after - before).max() < 0.01


def test_a_mesh_s_material_names_give_its_eyes_teeth_and_mouth_their_parts(tmp_path, model):
    """ICT-FaceKit's head written as an OBJ with materials named as ICT names them, and a lash
    card, with its documented landmark vertices: the lash card is left out (said), the
    eyeballs are bound rigid left and right about centres fitted to them, the teeth upper and
    lower, each drawn with its material."""
    from structface.geometry.mesh import MATERIAL_EYE, MATERIAL_TEETH
    from structface.geometry.scanhead import _arrays
    arrays = _arrays()
    triangles = ict_with_materials(tmp_path / "ict.obj")
    (tmp_path / "ict.landmarks.json").write_text(json.dumps(
        {"ibug68": [int(i) for i in arrays["ibug68"]]}))
    with pytest.warns(StructfaceWarning, match="left out .*M_EyeLashes"):
        face = api.face(tmp_path / "ict.obj", model=model)
    assert len(face.mesh.triangles) == len(triangles)
    parts = set(face.mesh.part_names)
    assert {"left-eyeball", "right-eyeball", "upper-teeth", "lower-teeth",
            "gums-and-tongue"} <= parts
    left = face.mesh.part_mask("left-eyeball")
    assert face.mesh.vertices[left, 0].mean() > 20 and (face.mesh.material[left] == MATERIAL_EYE).all()
    assert (face.mesh.material[face.mesh.part_mask("upper-teeth")] == MATERIAL_TEETH).all()
    centre = face.landmark_positions["left-eyeball-centre"]
    assert np.linalg.norm(face.mesh.vertices[left] - centre, axis=1).std() < 1.5   # a ball
    opened = api.pose("26E", model=model, face=face).deformed.vertices - face.mesh.vertices
    assert np.ptp(opened[face.mesh.part_mask("upper-teeth")], axis=0).max() < 1e-6
    assert opened[face.mesh.part_mask("lower-teeth"), 1].mean() < -2.0     # the jaw drops
    smile = api.pose("6E+12E+25", model=model, face=face).deformed.vertices
    corner = face.mesh.landmarks["left-mouth-corner"]
    assert smile[corner, 1] - face.mesh.vertices[corner, 1] > 2.0


def test_a_gltf_s_material_names_give_its_parts_too(tmp_path, model):
    """ICT-FaceKit's head as a glTF of one primitive per material, named as ICT names them
    (trimesh merged the primitives and lost their names): its eyeballs and teeth are found by
    them and bound as the OBJ's are; the landmark file gives positions."""
    import trimesh

    from structface.geometry.scanhead import _arrays
    arrays = _arrays()
    vertices, triangles, material = ict_materials()
    scene = trimesh.Scene()
    for name in ICT_MATERIALS:
        piece = trimesh.Trimesh(vertices / 10.0, triangles[material == name], process=False)
        piece.remove_unreferenced_vertices()
        piece.visual = trimesh.visual.TextureVisuals(
            material=trimesh.visual.material.PBRMaterial(name=name,
                                                         baseColorFactor=[150, 150, 150, 255]))
        scene.add_geometry(piece, node_name=name)
    scene.export(tmp_path / "ict.glb")
    marks = vertices[np.asarray(arrays["ibug68"])] / 10.0
    (tmp_path / "ict.landmarks.json").write_text(json.dumps({"ibug68": marks.tolist()}))
    face = api.face(tmp_path / "ict.glb", model=model)
    assert {"left-eyeball", "right-eyeball", "upper-teeth", "lower-teeth"} <= \
        set(face.mesh.part_names)
    opened = api.pose("26E", model=model, face=face).deformed.vertices - face.mesh.vertices
    assert np.ptp(opened[face.mesh.part_mask("upper-teeth")], axis=0).max() < 1e-6
    assert opened[face.mesh.part_mask("lower-teeth"), 1].mean() < -2.0



def _glb(path):
    """A GLB's document and binary chunk (pygltflib)."""
    import pygltflib
    gltf = pygltflib.GLTF2().load(str(path))
    return gltf, gltf.binary_blob()


def _accessor(gltf, blob, index, width, dtype=np.float32):
    accessor = gltf.accessors[index]
    view = gltf.bufferViews[accessor.bufferView]
    start = view.byteOffset + (accessor.byteOffset or 0)
    return np.frombuffer(blob, dtype, accessor.count * width, start).reshape(-1, width)


def _landmarks_beside(mesh_path, model):
    ibug = [list(model.landmarks.landmarks[n].position) for n in model.landmarks.ibug68]
    mesh_path.with_suffix(".landmarks.json").write_text(json.dumps({"ibug68": ibug}))


def test_a_textured_obj_posed_as_gltf_keeps_its_uvs_material_and_texture(tmp_path, head,
                                                                          model):
    """The animator's textured OBJ posed and written as a .glb: one primitive of its own
    material, its texture (the user's PNG, byte for byte) embedded as the base colour with Kd
    as its factor, its corners' texture coordinates (v flipped, as glTF has it) and no vertex
    colours to darken the texture twice; read back, the same corners' coordinates and the
    same sampled colours, and the smile's motion."""
    source = tmp_path / "in"
    source.mkdir()
    _textured_obj(source, head, "skin_mat", "Kd 0.9 0.8 0.7\nmap_Kd skin.png", (200, 60, 40),
                  (40, 60, 200))
    _landmarks_beside(source / "t.obj", model)
    out = tmp_path / "posed.glb"
    assert main(["pose", "12E", "--face", str(source / "t.obj"), "-q", "-o", str(out)]) == 0
    gltf, blob = _glb(out)
    assert [m.name for m in gltf.materials] == ["skin_mat"]
    pbr = gltf.materials[0].pbrMetallicRoughness
    assert np.allclose(pbr.baseColorFactor, [0.9, 0.8, 0.7, 1.0])
    image = gltf.images[gltf.textures[pbr.baseColorTexture.index].source]
    view = gltf.bufferViews[image.bufferView]
    assert blob[view.byteOffset:view.byteOffset + view.byteLength] == \
        (source / "skin.png").read_bytes()
    primitive = gltf.meshes[0].primitives[0]
    assert primitive.attributes.COLOR_0 is None and primitive.attributes.TEXCOORD_0 is not None
    uv = _accessor(gltf, blob, primitive.attributes.TEXCOORD_0, 2)
    corners = _accessor(gltf, blob, primitive.indices, 1, np.uint32).reshape(-1, 3)
    given = _uv_by_xy(head.vertices)[head.triangles]
    assert np.abs(uv[corners] - given * [1, -1] - [0, 1]).max() < 1e-5
    from structface.exchange.meshes import read_mesh_file
    back = read_mesh_file(out)
    assert back.appearance.names == ("skin_mat",)
    assert np.abs(back.appearance.corner_uv - given).max() < 1e-5
    _, _, before = read_coloured_mesh(source / "t.obj")
    assert np.abs(back.colours[back.triangles] - before[head.triangles]).max() < 0.02
    moved = np.linalg.norm(back.vertices[back.triangles] - head.vertices[head.triangles], axis=2)
    assert moved.max() > 1.0


def test_a_seam_splits_a_vertex_in_the_gltf_and_keeps_its_motion(tmp_path):
    """Two triangles sharing an edge whose corners have different texture coordinates on
    each side (a UV seam): the glTF has the seam's two vertices twice, each copy with its own
    coordinate and the same morph target."""
    from structface.exchange.gltf import write_glb
    from structface.exchange.materials import Appearance, Material
    base = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)
    triangles = np.array([[0, 1, 2], [1, 3, 2]])
    corner_uv = np.array([[[0, 0], [0.5, 0], [0, 1]], [[0.6, 0], [1, 1], [0.6, 1]]])
    Image.fromarray(np.full((4, 4, 3), 128, np.uint8)).save(tmp_path / "t.png")
    look = Appearance(corner_uv, np.array([0, 0]), ("m",),
                      {"m": Material(np.ones(3), tmp_path / "t.png", 1)})
    moved = base + [0.0, 0.0, 2.0]
    write_glb(tmp_path / "s.glb", base, triangles, np.ones((4, 3)), moved[None], np.zeros(1),
              scale=1.0, look=look)
    gltf, blob = _glb(tmp_path / "s.glb")
    primitive = gltf.meshes[0].primitives[0]
    positions = _accessor(gltf, blob, primitive.attributes.POSITION, 3)
    uv = _accessor(gltf, blob, primitive.attributes.TEXCOORD_0, 2)
    corners = _accessor(gltf, blob, primitive.indices, 1, np.uint32).reshape(-1, 3)
    assert len(positions) == 6
    assert np.allclose(positions[corners], base[triangles])
    assert np.allclose(uv[corners], corner_uv * [1, -1] + [0, 1])
    target = _accessor(gltf, blob, primitive.targets[0]["POSITION"], 3)
    assert np.allclose(target, [0, 0, 2])


def _textured_glb(path, head, colour):
    """``head`` as a glTF of one primitive, material "face", its texture ``colour`` on the
    left half and blue on the right, texture coordinates by x and y."""
    import trimesh
    pixels = np.zeros((64, 64, 3), np.uint8)
    pixels[:, :32], pixels[:, 32:] = colour, (40, 60, 200)
    mesh = trimesh.Trimesh(head.vertices, head.triangles, process=False)
    mesh.visual = trimesh.visual.TextureVisuals(
        uv=_uv_by_xy(head.vertices), material=trimesh.visual.material.PBRMaterial(
            name="face", baseColorTexture=Image.fromarray(pixels)))
    mesh.export(path)
    return pixels


def test_a_textured_gltf_is_exported_with_its_texture_as_obj_and_as_gltf(tmp_path, head,
                                                                          model):
    """A glTF whose texture is embedded in it, posed: as an OBJ its texture is written as a
    PNG beside the MTL that names it, so that reading the OBJ gives the glTF's colours; as a
    .gltf (one JSON file) the texture is embedded again, with the coordinates."""
    pixels = _textured_glb(tmp_path / "g.glb", head, (200, 60, 40))
    _landmarks_beside(tmp_path / "g.glb", model)
    _, _, before = read_coloured_mesh(tmp_path / "g.glb")
    out = tmp_path / "out" / "posed.obj"
    out.parent.mkdir()
    assert main(["pose", "12E", "--face", str(tmp_path / "g.glb"), "-q", "-o", str(out)]) == 0
    library = (out.parent / "posed.mtl").read_text()
    assert "newmtl face" in library and "map_Kd posed_face.png" in library
    assert (np.asarray(Image.open(out.parent / "posed_face.png"))[..., :3] == pixels).all()
    _, _, after = read_coloured_mesh(out)
    assert np.abs(after - before).max() < 0.02
    assert np.abs(before[:, 0] - before[:, 2]).max() > 0.3      # red and blue halves
    text = tmp_path / "posed.gltf"
    assert main(["pose", "12E", "--face", str(tmp_path / "g.glb"), "-q", "-o", str(text)]) == 0
    document = json.loads(text.read_text())
    assert document["buffers"][0]["uri"].startswith("data:application/octet-stream;base64,")
    assert document["materials"][0]["name"] == "face" and len(document["images"]) == 1
    from structface.exchange.meshes import read_mesh_file
    again = read_mesh_file(text)
    assert np.abs(again.colours[again.triangles] - before[head.triangles]).max() < 0.02


def test_a_textured_mesh_s_frames_and_animation_keep_its_look(tmp_path, head, model):
    """Animated, the textured OBJ's .glb has its texture coordinates and a morph target per
    frame; its OBJ frames each keep `vt`, `usemtl` and the one shared library."""
    from conftest import EXAMPLE
    _textured_obj(tmp_path, head, "skin_mat", "Kd 1 1 1\nmap_Kd skin.png", (200, 60, 40),
                  (40, 60, 200))
    _landmarks_beside(tmp_path / "t.obj", model)
    out = tmp_path / "a.glb"
    assert main(["animate", str(EXAMPLE), "--face", str(tmp_path / "t.obj"), "--fps", "4",
                 "-q", "-o", str(out)]) == 0
    gltf, _ = _glb(out)
    primitive = gltf.meshes[0].primitives[0]
    assert primitive.attributes.TEXCOORD_0 is not None and len(primitive.targets) == 12
    frames = tmp_path / "frames"
    assert main(["animate", str(EXAMPLE), "--face", str(tmp_path / "t.obj"), "--fps", "2",
                 "-q", "-o", str(frames), "--frames", "obj"]) == 0
    first = (frames / "frame_00000.obj").read_text()
    assert "mtllib materials.mtl" in first and "usemtl skin_mat" in first and "\nvt " in first
    assert "map_Kd ../skin.png" in (frames / "materials.mtl").read_text()


def test_a_built_in_head_posed_as_gltf_is_in_metres_with_its_materials(tmp_path):
    out = tmp_path / "smile.glb"
    assert main(["pose", "6E+12E", "--face", "head-1200", "-q", "-o", str(out)]) == 0
    gltf, blob = _glb(out)
    names = {m.name for m in gltf.materials}
    assert {"skin", "eye", "teeth"} <= names
    attributes = gltf.meshes[0].primitives[0].attributes
    positions = _accessor(gltf, blob, attributes.POSITION, 3)
    assert 0.1 < np.ptp(positions[:, 1]) < 0.4                      # a head, in metres
    normals = _accessor(gltf, blob, attributes.NORMAL, 3)           # smooth, not flat facets
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-4)
    skin = gltf.meshes[0].primitives[[m.name for m in gltf.materials].index("skin")]
    corners = np.unique(_accessor(gltf, blob, skin.indices, 1, np.uint32))
    outward = np.einsum("ij,ij->i", normals[corners], positions[corners] - positions.mean(0))
    assert np.mean(outward > 0) > 0.9
    assert gltf.animations == [] and gltf.meshes[0].primitives[0].targets == []
