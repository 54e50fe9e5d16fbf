"""Mesh files: OBJ and PLY written by structface; OBJ read as it stands, PLY and glTF through
trimesh; their colours and materials by exchange/materials.py."""

from __future__ import annotations

import io
import warnings
from pathlib import Path
from typing import NamedTuple

import numpy as np

from structface.colour import srgb
from structface.errors import StructfaceError
from structface.exchange import Format, Surface
from structface.atomic import atomic_output
from structface.geometry.mesh import MATERIAL_NAMES, triangle_materials

READ_SUFFIXES = (".obj", ".ply", ".glb", ".gltf")


def _srgb8(linear: np.ndarray) -> np.ndarray:
    return np.round(srgb(np.clip(linear, 0, 1)) * 255).astype(np.uint8)


def obj_text(vertices: np.ndarray, triangles: np.ndarray, colors: np.ndarray | None = None,
             comment: str = "", materials: np.ndarray | None = None, library: str = "") -> str:
    """Wavefront OBJ with per-vertex colours (the common `v x y z r g b` extension); with
    ``materials`` (a MATERIAL_* per vertex), the faces grouped by material (`usemtl`), from
    the MTL file ``library``."""
    out = _obj_head(vertices, colors, comment, library)
    if materials is None:
        _write_rows(out, triangles + 1, "f %d %d %d")
        return out.getvalue()
    per_face = triangle_materials(materials, triangles)
    for material in np.unique(per_face):
        out.write(f"usemtl {MATERIAL_NAMES[material]}\n")
        _write_rows(out, triangles[per_face == material] + 1, "f %d %d %d")
    return out.getvalue()


def mtl_text(materials) -> str:
    """The MTL library for ``materials`` (MATERIAL_* indices): white diffuse (the vertex
    colours carry the colour), each material's specular strength and exponent as the renderer
    shades it."""
    from structface.render.raster import surface_finish

    out = ["# structface materials: diffuse from the vertex colours"]
    for material in sorted(set(int(m) for m in materials)):
        finish = surface_finish(material)
        ks = min(finish["specular"], 1.0)
        out += [f"newmtl {MATERIAL_NAMES[material]}", f"Kd {finish['albedo']:.3f} "
                f"{finish['albedo']:.3f} {finish['albedo']:.3f}", f"Ks {ks:.3f} {ks:.3f} {ks:.3f}",
                f"Ns {finish['exponent']:.1f}", "illum 2", ""]
    return "\n".join(out)


def ply_bytes(vertices: np.ndarray, triangles: np.ndarray, colors: np.ndarray | None = None,
              comment: str = "") -> bytes:
    """Binary little-endian PLY with optional uchar vertex colours."""
    n, m = len(vertices), len(triangles)
    header = ["ply", "format binary_little_endian 1.0"]
    if comment:
        header.append(f"comment {comment}")
    header += [f"element vertex {n}", "property float x", "property float y", "property float z"]
    fields = [("x", "<f4"), ("y", "<f4"), ("z", "<f4")]
    if colors is not None:
        header += ["property uchar red", "property uchar green", "property uchar blue"]
        fields += [("r", "u1"), ("g", "u1"), ("b", "u1")]
    header += [f"element face {m}", "property list uchar int vertex_indices", "end_header"]
    vert = np.empty(n, dtype=fields)
    vert["x"], vert["y"], vert["z"] = vertices[:, 0], vertices[:, 1], vertices[:, 2]
    if colors is not None:
        c = _srgb8(colors)
        vert["r"], vert["g"], vert["b"] = c[:, 0], c[:, 1], c[:, 2]
    face = np.empty(m, dtype=[("k", "u1"), ("a", "<i4"), ("b", "<i4"), ("c", "<i4")])
    face["k"] = 3
    face["a"], face["b"], face["c"] = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    return ("\n".join(header) + "\n").encode("ascii") + vert.tobytes() + face.tobytes()


def refuse_non_finite(points: np.ndarray, path: Path) -> None:
    """Never write NaN or infinity into a mesh file (OBJ, PLY, glTF)."""
    if not np.isfinite(points).all():
        raise StructfaceError("the mesh to write has coordinates that are not finite numbers",
                              source=str(path))


def _obj_head(vertices: np.ndarray, colors, comment: str, library: str) -> io.StringIO:
    """An OBJ's comment, `mtllib` (where ``library``) and `v` lines (with sRGB colours where
    ``colors``), to go on with its faces."""
    out = io.StringIO()
    if comment:
        out.write(f"# {comment}\n")
    if library:
        out.write(f"mtllib {library}\n")
    if colors is not None:
        _write_rows(out, np.column_stack([vertices, _srgb8(colors) / 255.0]),
                    "v %.5f %.5f %.5f %.4f %.4f %.4f")
    else:
        _write_rows(out, vertices, "v %.5f %.5f %.5f")
    return out


def _write_rows(out: io.StringIO, rows: np.ndarray, fmt: str) -> None:
    """Each row of ``rows`` as a line of ``fmt``, as ``np.savetxt`` writes them, character
    for character, but in one formatting of the whole block (savetxt formats row by row in
    Python: 0.37 s of a 30,000-point OBJ against 0.11)."""
    rows = np.asarray(rows)
    out.write(((fmt + "\n") * len(rows)) % tuple(rows.ravel().tolist()))


def _write_with_library(path: Path, data: bytes, mtl: Path | None, library_text: str,
                        shared: bool, images=()) -> None:
    """A mesh file and its MTL (where ``mtl``) and the texture ``images`` it names ((path,
    PIL image) pairs), each whole or not at all: the MTL and images first, and taken back if
    the mesh cannot be written, unless they are ``shared`` by other files (a shared library's
    image already written stays as it is)."""
    written = []
    try:
        for image_path, image in images:
            if shared and image_path.exists():
                continue
            with atomic_output(image_path) as handle:
                image.save(handle, format="PNG")
            written.append(image_path)
        if mtl is not None:
            with atomic_output(mtl) as handle:
                handle.write(library_text.encode("utf-8"))
            written.append(mtl)
        with atomic_output(path) as handle:
            handle.write(data)
    except BaseException:
        if not shared:                          # the file's own library, not a shared one
            for made in written:
                made.unlink(missing_ok=True)
        raise


def write_mesh(path: Path, vertices, triangles, colors=None, comment: str = "",
               materials=None, library: str | None = None) -> None:
    """An OBJ or PLY file; an OBJ with ``materials`` (per vertex) gets its MTL file beside it,
    named after it or ``library`` (a sequence of frames shares one)."""
    path = Path(path)
    suffix = path.suffix.lower()
    vertices = np.asarray(vertices, dtype=float)
    triangles = np.asarray(triangles, dtype=np.int64)
    refuse_non_finite(vertices, path)
    mtl = None
    if suffix == ".obj":
        if materials is not None:
            mtl = path.parent / library if library else path.with_suffix(".mtl")
        data = obj_text(vertices, triangles, colors, comment, materials,
                        mtl.name if mtl else "").encode("utf-8")
    elif suffix == ".ply":
        data = ply_bytes(vertices, triangles, colors, comment)
    else:
        raise StructfaceError(f"cannot write meshes as {suffix}", source=str(path))
    library_text = mtl_text(triangle_materials(materials, triangles)) if mtl else ""
    _write_with_library(path, data, mtl, library_text, bool(library))


def read_mesh(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (n, 3) and triangles (m, 3) of an OBJ, PLY or glTF file, as stored (no merging)."""
    mesh = read_mesh_file(path, colours=False)
    return mesh.vertices, mesh.triangles


def read_coloured_mesh(path: Path) -> tuple:
    """Vertices, triangles and per-vertex linear colours (None where the file gives none) of
    an OBJ, PLY or glTF file."""
    mesh = read_mesh_file(path)
    return mesh.vertices, mesh.triangles, mesh.colours


class MeshFile(NamedTuple):
    """What a mesh file gives: its shape, its vertices' linear colours (None where it gives
    none: exchange/materials.py says what is read) and, for an OBJ, each triangle's material
    (an index into ``material_names``, -1 for none)."""

    vertices: np.ndarray
    triangles: np.ndarray
    colours: np.ndarray | None
    triangle_material: np.ndarray | None = None
    material_names: tuple[str, ...] = ()
    appearance: object = None          # its texture coordinates and materials (an Appearance)


def read_mesh_file(path: Path, *, colours: bool = True) -> MeshFile:
    """An OBJ, PLY or glTF file's shape, colours, and (OBJ, glTF) materials and texture
    coordinates (with ``colours``)."""
    from structface.exchange import materials

    path = Path(path)
    if path.suffix.lower() not in READ_SUFFIXES:
        raise StructfaceError(f"a face mesh must be {', '.join(READ_SUFFIXES)}", source=str(path),
                              value=path.suffix)
    if not path.is_file():
        raise StructfaceError("file not found", source=str(path))
    if path.suffix.lower() == ".obj":
        parsed = parse_obj(path)
        vertices, triangles = _checked(parsed.vertices, parsed.triangles, str(path))
        vertex_colours, appearance = materials.obj_look(path, parsed) if colours else \
            (None, None)
        return MeshFile(vertices, triangles, vertex_colours, parsed.triangle_material,
                        parsed.material_names, appearance)
    import trimesh

    gltf = path.suffix.lower() in (".glb", ".gltf")
    try:
        with warnings.catch_warnings():      # an overflowing float32 warns; it is refused below
            warnings.simplefilter("ignore", RuntimeWarning)
            loaded = trimesh.load(str(path), process=False, force="scene" if gltf else "mesh")
    except Exception as exc:  # trimesh raises many types for malformed files
        raise StructfaceError(f"cannot read the mesh: {exc}", source=str(path)) from None
    if gltf:
        return _gltf_mesh(loaded, path, colours)
    vertices = np.asarray(getattr(loaded, "vertices", np.zeros((0, 3))), dtype=float)
    faces = np.asarray(getattr(loaded, "faces", np.zeros((0, 3))), dtype=np.int64)
    vertices, faces = _checked(vertices, faces, str(path))
    return MeshFile(vertices, faces, materials.trimesh_colours(loaded) if colours else None)


def _gltf_mesh(scene, path: Path, colours: bool) -> MeshFile:
    """A glTF scene's primitives as one mesh, in trimesh's order (its merged mesh's, so that a
    landmark file's vertex indices mean what they meant): each triangle's material by its
    primitive's material name (which names its parts, as an OBJ's `usemtl` does); each
    primitive's colours its vertex colours (COLOR_0), or its material's base colour times its
    texture at its corners' coordinates, as an OBJ's are sampled (those without: the skin's);
    its look (materials.gltf_look), to be written back."""
    import trimesh

    from structface.exchange import materials
    from structface.geometry.head import SKIN

    pieces = [g for g in scene.dump() if isinstance(g, trimesh.Trimesh)]
    sizes = [len(p.vertices) for p in pieces]
    vertices = np.concatenate([np.asarray(p.vertices, dtype=float) for p in pieces]) \
        if pieces else np.zeros((0, 3))
    offsets = np.cumsum([0] + sizes[:-1])
    faces = np.concatenate([np.asarray(p.faces, dtype=np.int64) + o
                            for p, o in zip(pieces, offsets)]) if pieces else \
        np.zeros((0, 3), dtype=np.int64)
    vertices, faces = _checked(vertices, faces, str(path))
    named = [getattr(getattr(getattr(p, "visual", None), "material", None), "name", None)
             for p in pieces]
    names = tuple(dict.fromkeys(n for n in named if n))
    triangle_material = np.concatenate([np.full(len(p.faces), names.index(n) if n else -1)
                                        for p, n in zip(pieces, named)]) if pieces else \
        np.zeros(0, dtype=np.int64)
    if not colours:
        return MeshFile(vertices, faces, None, triangle_material.astype(np.int64), names)
    look = materials.gltf_look(pieces)
    vertex_colours = None if look is None or not look.names else \
        materials.look_colours(path, len(vertices), faces, look)
    for piece, first in zip(pieces, offsets):       # COLOR_0 where a primitive has it
        if getattr(getattr(piece, "visual", None), "kind", None) == "vertex":
            if vertex_colours is None:
                vertex_colours = np.tile(SKIN, (len(vertices), 1))
            given = materials.trimesh_colours(piece)
            if given is not None:
                vertex_colours[first:first + len(piece.vertices)] = given
    return MeshFile(vertices, faces, vertex_colours, triangle_material.astype(np.int64), names,
                    look)


class ObjFile(NamedTuple):
    """What an OBJ holds beyond its shape: its `v` lines' colours (sRGB 0-1, or None), each
    triangle's corners' texture coordinates (NaN where a corner has none), each triangle's
    material (an index into ``material_names``; -1 for none) and its `mtllib` files with the
    lines naming them."""

    vertices: np.ndarray
    triangles: np.ndarray
    vertex_colours: np.ndarray | None
    corner_uv: np.ndarray
    triangle_material: np.ndarray
    material_names: tuple[str, ...]
    libraries: tuple[tuple[str, int], ...]


def read_obj(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """An OBJ's `v` and `f` lines as they stand (``parse_obj``): vertices and triangles."""
    parsed = parse_obj(path)
    return parsed.vertices, parsed.triangles


def parse_obj(path: Path) -> ObjFile:
    """An OBJ's `v` and `f` lines as they stand: vertices in the file's order, so that a
    landmark file's vertex indices name the points they were written for (trimesh splits a
    vertex wherever its texture coordinate or normal changes, at every UV seam: ICT-FaceKit's
    26,719 vertices read as 28,911), each face's vertex the index before its first `/`
    (negative ones counted back from the last vertex so far), polygons fanned into
    triangles; with the `v` lines' colours, `vt`, `usemtl` and `mtllib`. A bad number or
    index is named with its line."""
    source = str(path)
    vertices: list[list[float]] = []
    colours: list[list[float]] = []
    uvs: list[tuple[float, float]] = []
    faces: list[tuple[int, int, int]] = []
    corner_uv: list[tuple[int, int, int]] = []
    face_material: list[int] = []
    materials: dict[str, int] = {}
    libraries: list[tuple[str, int]] = []
    current = -1
    text = path.read_bytes().decode("latin-1").replace("\\\r\n", " ").replace("\\\n", " ")
    for number, line in enumerate(text.splitlines(), 1):
        fields = line.split()
        if not fields:
            continue
        if fields[0] == "v":
            numbers = _numbers(fields[1:], "a vertex needs three numbers", source, number, line)
            if len(numbers) < 3:
                raise StructfaceError("a vertex needs three numbers", source=source, line=number,
                                      value=line.strip())
            vertices.append(numbers[:3])
            if len(numbers) >= 6:
                colours.append(numbers[3:6])
        elif fields[0] == "vt":
            numbers = _numbers(fields[1:3], "a texture coordinate needs two numbers", source,
                               number, line)
            uvs.append((numbers + [0.0])[:2])
        elif fields[0] == "f":
            corners = [_obj_corner(field, len(vertices), len(uvs), source, number)
                       for field in fields[1:]]
            if len(corners) < 3:
                raise StructfaceError("a face needs three vertices", source=source, line=number,
                                      value=line.strip())
            for k in range(1, len(corners) - 1):
                fan = (corners[0], corners[k], corners[k + 1])
                faces.append(tuple(c[0] for c in fan))
                corner_uv.append(tuple(c[1] for c in fan))
                face_material.append(current)
        elif fields[0] == "usemtl" and len(fields) > 1:
            current = materials.setdefault(" ".join(fields[1:]), len(materials))
        elif fields[0] == "mtllib" and len(fields) > 1:
            libraries.append((" ".join(fields[1:]), number))
    if colours and len(colours) != len(vertices):
        colours = []                   # colours on some `v` lines only: not a colour scheme
    uv_table = np.vstack([np.array(uvs, dtype=float).reshape(-1, 2), [np.nan, np.nan]])
    return ObjFile(np.array(vertices, dtype=float).reshape(-1, 3),
                   np.array(faces, dtype=np.int64).reshape(-1, 3),
                   np.array(colours, dtype=float) if colours else None,
                   uv_table[np.array(corner_uv, dtype=np.int64).reshape(-1, 3)],
                   np.array(face_material, dtype=np.int64), tuple(materials), tuple(libraries))


def _numbers(fields: list[str], message: str, source: str, number: int, line: str) -> list:
    try:
        return [float(x) for x in fields]
    except ValueError:
        raise StructfaceError(message, source=source, line=number, value=line.strip()) from None


def _obj_corner(field: str, count: int, uv_count: int, source: str, line: int) -> tuple:
    """A face corner's vertex and texture coordinate (0-based; -1: none, or one the file
    does not have, which only its texture's colour needs)."""
    vertex = _obj_index(field, count, source, line)
    parts = field.split("/")
    try:
        uv = int(parts[1]) if len(parts) > 1 and parts[1] else 0
    except ValueError:
        uv = 0
    resolved = uv - 1 if uv > 0 else uv_count + uv
    return vertex, resolved if uv != 0 and 0 <= resolved < uv_count else -1


def _obj_index(field: str, count: int, source: str, line: int) -> int:
    """A face corner's vertex (0-based) from `v`, `v/vt`, `v//vn` or `v/vt/vn`, where ``count``
    vertices have been read so far."""
    try:
        index = int(field.split("/", 1)[0])
    except ValueError:
        raise StructfaceError("a face's vertex must be a whole number", source=source, line=line,
                              value=field) from None
    resolved = index - 1 if index > 0 else count + index
    if index == 0 or not 0 <= resolved < count:
        raise StructfaceError(f"a face names a vertex that is not there ({count} so far)",
                              source=source, line=line, value=field)
    return resolved


MAX_COORDINATE = 1e6        # a face in any unit (metres to micrometres) lies well inside this


def _checked(vertices: np.ndarray, faces: np.ndarray, source: str) -> tuple:
    """Refuse a mesh that cannot be a face, naming the first bad vertex or triangle (counted
    from 1): a negative PLY index was written to the OBJ as `f 1 2 -4`, one out of range
    raised an IndexError, and a vertex at 1e300 gave NaN everywhere."""
    if len(vertices) < 20 or len(faces) < 20:
        raise StructfaceError("the mesh has too few vertices or triangles to be a face",
                              source=source, value=(len(vertices), len(faces)))
    bad = ~np.all(np.isfinite(vertices) & (np.abs(vertices) <= MAX_COORDINATE), axis=1)
    if bad.any():
        first = int(np.flatnonzero(bad)[0])
        raise StructfaceError(f"vertex {first + 1} is not a finite number within "
                              f"{MAX_COORDINATE:g} of the origin", source=source,
                              value=vertices[first].tolist())
    if faces.ndim != 2 or faces.shape[1] != 3:
        raise StructfaceError("the mesh's faces are not triangles", source=source,
                              value=faces.shape)
    wrong = ((faces < 0) | (faces >= len(vertices))).any(axis=1)
    if wrong.any():
        first = int(np.flatnonzero(wrong)[0])
        raise StructfaceError(f"triangle {first + 1} names a vertex that is not there (the mesh "
                              f"has {len(vertices)})", source=source, value=faces[first].tolist())
    return vertices, faces


def _write_surface(path: Path, surface: Surface, *, library: str | None = None,
                   **_options) -> None:
    if surface.appearance is not None and Path(path).suffix.lower() == ".obj":
        write_obj_look(path, surface, library)
        return
    write_mesh(path, surface.vertices, surface.triangles, surface.colors, surface.comment,
               surface.materials, library)


def write_obj_look(path: Path, surface: Surface, library: str | None = None) -> None:
    """A posed user OBJ with its own look written back (``surface.appearance``): its texture
    coordinates (`vt`, each face's corners as the file gave them), its faces grouped by its own
    materials (`usemtl`), and an MTL beside it (named after it or ``library``) with their `Kd`
    and their texture maps' paths from the OBJ's folder; vertex colours too, for tools that
    read no textures."""
    path = Path(path)
    look = surface.appearance
    vertices = np.asarray(surface.vertices, dtype=float)
    refuse_non_finite(vertices, path)
    mtl = path.parent / library if library else path.with_suffix(".mtl")
    out = _obj_head(vertices, surface.colors, surface.comment, mtl.name)
    corner = look.corner_uv.reshape(-1, 2)
    known = ~np.isnan(corner).any(axis=1)
    uv, uv_index = np.unique(corner[known], axis=0, return_inverse=True)
    _write_rows(out, uv, "vt %.6f %.6f")
    index = np.full(len(corner), -1, dtype=np.int64)
    index[known] = uv_index.ravel()
    index = index.reshape(-1, 3)
    triangles = np.asarray(surface.triangles, dtype=np.int64) + 1
    used = []
    for material in np.unique(look.triangle_material):
        if material >= 0:
            used.append(look.names[material])
            out.write(f"usemtl {look.names[material]}\n")
        for t in np.flatnonzero(look.triangle_material == material):
            a, b, c = triangles[t]
            if (index[t] >= 0).all():
                ta, tb, tc = index[t] + 1
                out.write(f"f {a}/{ta} {b}/{tb} {c}/{tc}\n")
            else:
                out.write(f"f {a} {b} {c}\n")
    text, images = _library_text(used, look.library, mtl)
    _write_with_library(path, out.getvalue().encode("utf-8"), mtl, text, bool(library), images)


def _library_text(names, library: dict, mtl: Path) -> tuple[str, list]:
    """An MTL (to be written at ``mtl``) of the materials ``names`` as ``library`` (name:
    Material) gives them, their texture maps by paths from its folder; a texture the mesh's
    file embedded (a glTF's) is named as a PNG beside it (MTL-STEM_MATERIAL.png), to be
    written: the text and those (path, image) pairs."""
    import os

    folder = mtl.parent
    lines = ["# structface: the materials of the mesh posed, as its own library gave them"]
    images = []
    for name in names:
        lines.append(f"newmtl {name}")
        material = library.get(name)
        if material is not None:
            lines.append("Kd " + " ".join(f"{c:.4f}" for c in material.diffuse))
            if material.texture is not None:
                relative = os.path.relpath(Path(material.texture).resolve(), folder.resolve())
                lines.append(f"map_Kd {Path(relative).as_posix()}")
            elif material.image is not None:
                image_path = folder / f"{mtl.stem}_{_file_name(name)}.png"
                images.append((image_path, material.image))
                lines.append(f"map_Kd {image_path.name}")
        lines.append("")
    return "\n".join(lines), images


def _file_name(name: str) -> str:
    """A material's name as a safe part of a file name."""
    import re
    return re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._") or "texture"


def _read(path: Path) -> MeshFile:
    return read_mesh_file(path)


FORMATS = (
    Format("obj", (".obj",), "mesh", "a Wavefront OBJ mesh, with its MTL beside it",
           read=_read, write=_write_surface),
    Format("ply", (".ply",), "mesh", "a PLY mesh with vertex colours", read=_read,
           write=_write_surface),
)
