"""glTF 2.0 (.glb, or .gltf with its data embedded): a posed mesh, or an animation with one
morph target per frame, their weights keyed.

Blender imports the targets as shape keys with their animation; three.js plays them with an
AnimationMixer. The built-in heads are written in metres (glTF's unit, ``scale=MM``), a user's
mesh in its own units and frame (``scale=1``), in the head frame's axes (+y up, +z forward);
with smooth normals, and with a user mesh's own materials, texture coordinates and textures.

Memory and size grow linearly with the frames: the binary chunk is laid out once and filled
block by block, and the weights (one frame's target at 1, the rest 0) are a sparse accessor
of one value per key instead of the dense frames x frames table.
"""

from __future__ import annotations

import functools
import json
import struct
from pathlib import Path
from typing import NamedTuple

import numpy as np

from structface.exchange import Format
from structface.exchange.meshes import read_mesh_file, refuse_non_finite
from structface.atomic import atomic_output
from structface.geometry.mesh import MATERIAL_NAMES, triangle_materials

MM = 0.001
_FLOAT, _UINT = 5126, 5125
_ARRAY_BUFFER, _ELEMENT_ARRAY_BUFFER = 34962, 34963


def _blocks(frames):
    """(B, n, 3) arrays from an (F, n, 3) array or an iterable of blocks."""
    if isinstance(frames, np.ndarray):
        yield frames
        return
    for block in frames:
        yield np.asarray(block)


class _Layout:
    """The binary chunk's views and accessors, placed before any bytes are written."""

    def __init__(self):
        self.views, self.accessors, self.size = [], [], 0

    def view(self, nbytes: int, target=None) -> tuple[int, int]:
        offset = self.size
        view = {"buffer": 0, "byteOffset": offset, "byteLength": nbytes}
        if target is not None:
            view["target"] = target
        self.views.append(view)
        self.size += nbytes + (-nbytes) % 4
        return len(self.views) - 1, offset

    def accessor(self, **fields) -> int:
        self.accessors.append(fields)
        return len(self.accessors) - 1


class _Primitives(NamedTuple):
    """The mesh as glTF lays it out: its vertices (``source``: the mesh vertex each one is),
    their texture coordinates (glTF's, v down; None without), the triangles in their groups'
    order, and each group's glTF material and triangle count."""

    source: np.ndarray
    uv: np.ndarray | None
    indices: np.ndarray
    groups: list


def _primitives(points: int, triangles: np.ndarray, materials, look,
                images: "_Images") -> _Primitives:
    """One group of triangles per material: the user's own (``look``, an Appearance: its
    base colour, its texture embedded) where it has one, else structface's (MATERIAL_*, from
    ``materials`` per vertex); the user's first, in their order. Where ``look`` has texture
    coordinates a vertex is split at every seam, as glTF keeps one coordinate per vertex;
    without, the ``points`` vertices stay as they are."""
    count = len(triangles)
    ours = np.zeros(count, dtype=np.int64) if materials is None else \
        triangle_materials(materials, triangles)
    own = np.full(count, -1, dtype=np.int64)
    corner_uv, names = None, ()
    if look is not None:
        names, given = look.names, min(count, len(look.triangle_material))
        own[:given] = look.triangle_material[:given]
        corner_uv = np.full((count, 3, 2), np.nan)
        corner_uv[:given] = look.corner_uv[:given]
        if np.isnan(corner_uv).all():
            corner_uv = None
    rank = np.where(own >= 0, own, len(names) + ours)
    order = np.argsort(rank, kind="stable")
    groups = []
    for value in np.unique(rank):
        chosen = int(np.count_nonzero(rank == value))
        if value < len(names):
            name = names[value]
            groups.append((_own_material(name, look.library.get(name), images), chosen))
        else:
            groups.append((_material(int(value) - len(names)), chosen))
    ordered = np.asarray(triangles, dtype=np.int64)[order]
    if corner_uv is None:
        return _Primitives(np.arange(points), None, ordered.reshape(-1).astype(np.uint32),
                           groups)
    corners = corner_uv[order].reshape(-1, 2)
    known = ~np.isnan(corners).any(axis=1)
    keys = np.column_stack([ordered.reshape(-1), np.where(known[:, None], corners, np.inf)])
    unique, inverse = np.unique(keys, axis=0, return_inverse=True)
    uv = np.where(np.isfinite(unique[:, 1:]), unique[:, 1:], 0.0)
    uv[:, 1] = 1.0 - uv[:, 1]                     # glTF's v runs down the image
    return _Primitives(unique[:, 0].astype(np.int64), uv.astype(np.float32),
                       inverse.reshape(-1).astype(np.uint32), groups)


class _Images:
    """The textures embedded in the file: each distinct image once, as PNG or JPEG bytes."""

    def __init__(self):
        self.blobs, self.known = [], {}

    def index(self, material, name: str) -> int | None:
        """The texture index of ``material``'s texture (a Material), or None where it has
        none or it cannot be read (said once)."""
        where = material.texture if material.image is None else id(material.image)
        if where is None:
            return None
        if where not in self.known:
            self.known[where] = self._add(material, name)
        return self.known[where]

    def _add(self, material, name: str) -> int | None:
        import io
        import warnings

        from PIL import Image

        from structface.errors import StructfaceWarning
        try:
            if material.image is not None:
                image = material.image
            else:
                suffix = Path(material.texture).suffix.lower()
                if suffix in _MIME:
                    data = Path(material.texture).read_bytes()
                    self.blobs.append((data, _MIME[suffix]))
                    return len(self.blobs) - 1
                image = Image.open(material.texture)
            out = io.BytesIO()
            image.save(out, format="PNG")
        except (OSError, ValueError) as exc:
            warnings.warn(StructfaceWarning(
                f"material {name}'s texture cannot be read ({exc}); its colours are written "
                f"per vertex"), stacklevel=4)
            return None
        self.blobs.append((out.getvalue(), "image/png"))
        return len(self.blobs) - 1


_MIME = {".png": "image/png", ".jpg": "image/jpeg", ".jpeg": "image/jpeg"}


def _own_material(name: str, material, images: _Images) -> dict:
    """A user's material as glTF has it: its base colour (and texture, embedded), not metal,
    skin's roughness. Without a texture its colour is the vertex colours' (``COLOR_0``)."""
    from structface.render.raster import surface_finish

    out = {"name": name, "pbrMetallicRoughness": {
        "baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0,
        "roughnessFactor": round(surface_finish(0)["roughness"], 3)}}
    texture = None if material is None else images.index(material, name)
    if texture is not None:
        pbr = out["pbrMetallicRoughness"]
        pbr["baseColorFactor"] = [float(c) for c in material.diffuse] + [1.0]
        pbr["baseColorTexture"] = {"index": texture}
    return out


def _textured(material: dict) -> bool:
    return "baseColorTexture" in material.get("pbrMetallicRoughness", {})


def write_glb(path: Path, base: np.ndarray, triangles: np.ndarray, colors: np.ndarray,
              frames, times: np.ndarray | None, *, scale: float = MM,
              name: str = "structface", materials: np.ndarray | None = None,
              look=None) -> None:
    """Write the mesh ``base`` (n, 3) with one morph target per frame of ``frames`` ((F, n, 3),
    or an iterable of (B, n, 3) blocks of F frames in all), keyed at ``times`` (F,); with
    ``frames`` None, the mesh alone. Coordinates are multiplied by ``scale`` (MM for
    millimetres to glTF's metres; 1 to keep a user mesh's own units). ``materials`` (a
    MATERIAL_* per vertex) splits the mesh into one primitive per material (skin, eye, teeth,
    mouth), each with its finish as the renderer shades it; ``look`` (a user mesh's
    materials.Appearance) gives its triangles their own materials, texture coordinates and
    textures (embedded). A path ending .gltf gets the JSON form, its buffer embedded."""
    base = (np.asarray(base, dtype=np.float64) * scale)
    refuse_non_finite(base, path)
    images = _Images()
    triangles = np.asarray(triangles)
    laid = _primitives(len(base), triangles, materials, look, images)
    count = len(times) if frames is not None else 0
    layout = _Layout()
    arrays = {"POSITION": base[laid.source].astype(np.float32),
              "NORMAL": _normals(base, triangles)[laid.source],
              "COLOR_0": np.column_stack([colors, np.ones(len(colors))])[laid.source].astype(
                  np.float32)}
    if laid.uv is not None:
        arrays["TEXCOORD_0"] = laid.uv
    placed = {key: layout.view(array.nbytes, _ARRAY_BUFFER) for key, array in arrays.items()}
    attributes = {key: layout.accessor(bufferView=placed[key][0], componentType=_FLOAT,
                                       count=len(array), type=_TYPES[array.shape[1]],
                                       **_bounds(key, array))
                  for key, array in arrays.items()}
    index_view, index_at = layout.view(laid.indices.nbytes, _ELEMENT_ARRAY_BUFFER)
    first = np.cumsum([0] + [chosen for _, chosen in laid.groups])
    index_accessors = [layout.accessor(bufferView=index_view, byteOffset=12 * int(first[k]),
                                       componentType=_UINT, count=3 * chosen, type="SCALAR")
                       for k, (_, chosen) in enumerate(laid.groups)]
    image_views = [layout.view(len(data)) for data, _mime in images.blobs]
    target_views = [layout.view(arrays["POSITION"].nbytes, _ARRAY_BUFFER) for _ in range(count)]
    keys = _Keys(layout, np.asarray(times, dtype=np.float32)) if frames is not None else None
    blob = np.zeros(layout.size, dtype=np.uint8)
    put = functools.partial(_put, blob)
    for key, array in arrays.items():
        put(placed[key][1], array)
    put(index_at, laid.indices)
    for (_view, offset), (data, _mime) in zip(image_views, images.blobs):
        put(offset, data)
    targets = []
    if keys is not None:
        keys.fill(put)
        targets = _targets(frames, base, laid.source, scale, target_views, layout, put, count)
    primitives = []
    for k, (material, _count) in enumerate(laid.groups):
        own = {key: accessor for key, accessor in attributes.items()
               if not (key == "COLOR_0" and _textured(material))}   # the texture colours it
        primitives.append({"attributes": own, "indices": index_accessors[k], "material": k,
                           **({"targets": targets} if keys is not None else {})})
    mesh = {"name": name, "primitives": primitives}
    document = {
        "asset": {"generator": "structface", "version": "2.0"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "name": name}],
        "meshes": [mesh], "materials": [material for material, _count in laid.groups],
        "accessors": layout.accessors, "bufferViews": layout.views,
        "buffers": [{"byteLength": layout.size}],
    }
    if images.blobs:
        document["images"] = [{"bufferView": view, "mimeType": mime}
                              for (view, _offset), (_data, mime) in
                              zip(image_views, images.blobs)]
        document["textures"] = [{"source": i} for i in range(len(images.blobs))]
    if keys is not None:
        keys.animate(document, mesh, name)
    _write_container(Path(path), document, blob)


_TYPES = {2: "VEC2", 3: "VEC3", 4: "VEC4"}


def _bounds(key: str, array: np.ndarray) -> dict:
    """The min and max glTF requires of POSITION."""
    if key != "POSITION":
        return {}
    return {"min": array.min(axis=0).tolist(), "max": array.max(axis=0).tolist()}


def _put(blob: np.ndarray, offset: int, array) -> None:
    raw = np.frombuffer(array, np.uint8) if isinstance(array, bytes) else \
        np.ascontiguousarray(array).view(np.uint8).reshape(-1)
    blob[offset:offset + raw.size] = raw


class _Keys:
    """The animation of the morph weights: its key times and a sparse weights accessor (one
    frame's target at 1, the rest 0: one value per key, not the frames x frames table)."""

    def __init__(self, layout: _Layout, times: np.ndarray):
        self.times, self.layout = np.ascontiguousarray(times), layout
        count = len(times)
        self.time_view, self.time_at = layout.view(self.times.nbytes)
        self.index_view, self.index_at = layout.view(4 * count)
        self.value_view, self.value_at = layout.view(4 * count)

    def fill(self, put) -> None:
        count = len(self.times)
        put(self.time_at, self.times)
        put(self.index_at, np.arange(count, dtype=np.uint32) * np.uint32(count + 1))
        put(self.value_at, np.ones(count, dtype=np.float32))

    def animate(self, document: dict, mesh: dict, name: str) -> None:
        """The mesh's weights, their target names and the animation, into ``document``."""
        count, layout = len(self.times), self.layout
        times = layout.accessor(bufferView=self.time_view, componentType=_FLOAT, count=count,
                                type="SCALAR", min=[float(self.times.min())],
                                max=[float(self.times.max())])
        weights = layout.accessor(componentType=_FLOAT, count=count * count, type="SCALAR",
                                  sparse={"count": count,
                                          "indices": {"bufferView": self.index_view,
                                                      "componentType": _UINT},
                                          "values": {"bufferView": self.value_view}})
        mesh["weights"] = [0.0] * count
        mesh["extras"] = {"targetNames": [f"frame_{i:05d}" for i in range(count)]}
        document["animations"] = [{
            "name": name, "samplers": [{"input": times, "output": weights,
                                        "interpolation": "LINEAR"}],
            "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}]


def _normals(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Smooth unit normals of the mesh as it stands (float32; +z where a vertex is in no
    triangle): without them a glTF viewer draws every triangle flat. A split vertex's copies
    share their vertex's normal, so a UV seam does not show in the shading."""
    from structface.geometry.kernels import vertex_normals

    normals = vertex_normals(vertices, triangles) if len(triangles) else \
        np.zeros((len(vertices), 3))
    lost = np.linalg.norm(normals, axis=1) < 0.5
    normals[lost] = (0.0, 0.0, 1.0)
    return normals.astype(np.float32)


def _targets(frames, base, source, scale, views, layout, put, count) -> list:
    """Each frame's morph target (its offsets from ``base``, at the laid-out vertices
    ``source``) written into its view; their accessors, in order."""
    targets, done = [], 0
    for block in _blocks(frames):
        for frame in block:
            if done >= count:
                raise ValueError(f"more frames than the {count} times")
            delta = ((np.asarray(frame, dtype=np.float64) * scale) - base)[source]
            delta = delta.astype(np.float32)
            view, offset = views[done]
            put(offset, delta)
            targets.append({"POSITION": layout.accessor(
                bufferView=view, componentType=_FLOAT, count=len(source), type="VEC3",
                min=delta.min(axis=0).tolist(), max=delta.max(axis=0).tolist())})
            done += 1
    if done != count:
        raise ValueError(f"{done} frames for {count} times")
    return targets


def _write_container(path: Path, document: dict, blob: np.ndarray) -> None:
    """A .glb (the JSON and the binary chunk), or a .gltf (the JSON, its buffer embedded as
    a base64 data URI), whole or not at all."""
    if path.suffix.lower() == ".gltf":
        import base64
        document["buffers"][0]["uri"] = "data:application/octet-stream;base64," + \
            base64.b64encode(memoryview(blob)).decode("ascii")
        with atomic_output(path) as handle:
            handle.write(json.dumps(document, separators=(",", ":")).encode("utf-8"))
        return
    text = json.dumps(document, separators=(",", ":")).encode("utf-8")
    text += b" " * ((-len(text)) % 4)
    total = 12 + 8 + len(text) + 8 + len(blob)
    with atomic_output(path) as handle:
        handle.write(struct.pack("<4sII", b"glTF", 2, total))
        handle.write(struct.pack("<I4s", len(text), b"JSON"))
        handle.write(text)
        handle.write(struct.pack("<I4s", len(blob), b"BIN\x00"))
        handle.write(memoryview(blob))


def _material(material: int) -> dict:
    """A glTF material: white base (the vertex colours carry the colour), not metal, the
    roughness that matches the renderer's specular exponent for it."""
    from structface.render.raster import surface_finish

    finish = surface_finish(material)
    return {"name": MATERIAL_NAMES[material], "pbrMetallicRoughness": {
        "baseColorFactor": [finish["albedo"]] * 3 + [1.0], "metallicFactor": 0.0,
        "roughnessFactor": round(finish["roughness"], 3)}}


def write_animation(path: Path, animation) -> None:
    """An Animation as glTF, streamed block by block: a built-in head in metres, a user's mesh
    in its own units and frame (the face's), with its own materials, texture coordinates and
    textures."""
    face = animation.face
    mesh = face.mesh
    write_glb(path, face.own(mesh.vertices), mesh.triangles, mesh.colors,
              (face.own(block.vertices) for block in animation.blocks()), animation.times,
              scale=MM if face.frame is None else 1.0, materials=mesh.material,
              look=face.appearance)


def write_surface(path: Path, surface, **_options) -> None:
    """A posed mesh (exchange.Surface) as glTF: a built-in head in metres, a user's mesh in
    its own units, with its materials (and a user's own texture coordinates and textures)."""
    colors = surface.colors if surface.colors is not None else \
        np.ones((len(surface.vertices), 3))
    write_glb(path, surface.vertices, surface.triangles, colors, None, None,
              scale=MM if surface.millimetres else 1.0, materials=surface.materials,
              look=surface.appearance)


def _write(path: Path, animation, **_options) -> None:
    write_animation(path, animation)


def _read(path: Path):
    return read_mesh_file(path)


FORMATS = (Format("glb", (".glb",), "animation",
                  "a binary glTF: the mesh with a morph target per frame (Blender, three.js)",
                  write=_write),
           Format("gltf", (".glb", ".gltf"), "mesh",
                  "a glTF mesh with its materials, texture coordinates and textures (.gltf: "
                  "one JSON file, its data embedded)", read=_read, write=write_surface))
