"""glTF 2.0 binary (.glb) with the animation: one morph target per frame, their weights keyed.

Blender imports the targets as shape keys with their animation; three.js plays them with an
AnimationMixer. The built-in heads are written in metres (glTF's unit, ``scale=MM``), a user's
mesh in its own units and frame (``scale=1``), in the head frame's axes (+y up, +z forward).

Memory and size grow linearly with the frames: the binary chunk is laid out once and filled
block by block, and the weights (one frame's target at 1, the rest 0) are a sparse accessor
of one value per key instead of the dense frames x frames table.
"""

from __future__ import annotations

import json
import struct
from pathlib import Path

import numpy as np

from structface.exchange import Format
from structface.exchange.meshes import refuse_non_finite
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


def write_glb(path: Path, base: np.ndarray, triangles: np.ndarray, colors: np.ndarray,
              frames, times: np.ndarray, *, scale: float = MM,
              name: str = "structface", materials: np.ndarray | None = None) -> None:
    """Write the mesh ``base`` (n, 3) with one morph target per frame of ``frames`` ((F, n, 3),
    or an iterable of (B, n, 3) blocks of F frames in all), keyed at ``times`` (F,). Coordinates
    are multiplied by ``scale`` (MM for millimetres to glTF's metres; 1 to keep a user mesh's
    own units). ``materials`` (a MATERIAL_* per vertex) splits the mesh into one primitive per
    material (skin, eye, teeth, mouth), each with its finish as the renderer shades it."""
    base = (np.asarray(base, dtype=np.float64) * scale).astype(np.float32)
    refuse_non_finite(base, path)
    n = len(base)
    triangles = np.asarray(triangles)
    per_face = np.zeros(len(triangles), dtype=np.int64) if materials is None else \
        triangle_materials(materials, triangles)
    order = np.argsort(per_face, kind="stable")
    groups = np.unique(per_face)
    counts = [int(np.count_nonzero(per_face == g)) for g in groups]
    indices = np.ascontiguousarray(triangles[order], dtype=np.uint32).reshape(-1)
    color = np.column_stack([colors, np.ones(len(colors))]).astype(np.float32)
    key_times = np.ascontiguousarray(times, dtype=np.float32)
    count = len(key_times)

    layout = _Layout()
    position_view, position_at = layout.view(base.nbytes, _ARRAY_BUFFER)
    position = layout.accessor(bufferView=position_view, componentType=_FLOAT, count=n,
                               type="VEC3", min=base.min(axis=0).tolist(),
                               max=base.max(axis=0).tolist())
    colour_view, colour_at = layout.view(color.nbytes, _ARRAY_BUFFER)
    colour = layout.accessor(bufferView=colour_view, componentType=_FLOAT, count=n,
                             type="VEC4")
    index_view, index_at = layout.view(indices.nbytes, _ELEMENT_ARRAY_BUFFER)
    index_accessors, first = [], 0
    for count_g in counts:
        index_accessors.append(layout.accessor(bufferView=index_view, byteOffset=4 * 3 * first,
                                               componentType=_UINT, count=3 * count_g,
                                               type="SCALAR"))
        first += count_g
    target_views = [layout.view(base.nbytes, _ARRAY_BUFFER) for _ in range(count)]
    time_view, time_at = layout.view(key_times.nbytes)
    sparse_index_view, sparse_index_at = layout.view(4 * count)
    sparse_value_view, sparse_value_at = layout.view(4 * count)

    blob = np.zeros(layout.size, dtype=np.uint8)

    def put(offset: int, array: np.ndarray) -> None:
        raw = np.ascontiguousarray(array).view(np.uint8).reshape(-1)
        blob[offset:offset + raw.size] = raw

    put(position_at, base)
    put(colour_at, color)
    put(index_at, indices)
    put(time_at, key_times)
    put(sparse_index_at, np.arange(count, dtype=np.uint32) * np.uint32(count + 1))
    put(sparse_value_at, np.ones(count, dtype=np.float32))
    targets, done = [], 0
    for block in _blocks(frames):
        for frame in block:
            if done >= count:
                raise ValueError(f"more frames than the {count} times")
            delta = (np.asarray(frame, dtype=np.float64) * scale).astype(np.float32) - base
            view, offset = target_views[done]
            put(offset, delta)
            targets.append({"POSITION": layout.accessor(
                bufferView=view, componentType=_FLOAT, count=n, type="VEC3",
                min=delta.min(axis=0).tolist(), max=delta.max(axis=0).tolist())})
            done += 1
    if done != count:
        raise ValueError(f"{done} frames for {count} times")
    time_accessor = layout.accessor(bufferView=time_view, componentType=_FLOAT, count=count,
                                    type="SCALAR", min=[float(key_times.min())],
                                    max=[float(key_times.max())])
    weights = layout.accessor(componentType=_FLOAT, count=count * count, type="SCALAR",
                              sparse={"count": count,
                                      "indices": {"bufferView": sparse_index_view,
                                                  "componentType": _UINT},
                                      "values": {"bufferView": sparse_value_view}})
    document = {
        "asset": {"generator": "structface", "version": "2.0"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "name": name}],
        "meshes": [{"name": name, "weights": [0.0] * count,
                    "extras": {"targetNames": [f"frame_{i:05d}" for i in range(count)]},
                    "primitives": [{"attributes": {"POSITION": position, "COLOR_0": colour},
                                    "indices": index_accessors[k], "material": k,
                                    "targets": targets} for k in range(len(groups))]}],
        "materials": [_material(int(g)) for g in groups],
        "accessors": layout.accessors, "bufferViews": layout.views,
        "buffers": [{"byteLength": layout.size}],
        "animations": [{"name": name,
                        "samplers": [{"input": time_accessor, "output": weights,
                                      "interpolation": "LINEAR"}],
                        "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}],
    }
    text = json.dumps(document, separators=(",", ":")).encode("utf-8")
    text += b" " * ((-len(text)) % 4)
    total = 12 + 8 + len(text) + 8 + layout.size
    with atomic_output(Path(path)) as handle:
        handle.write(struct.pack("<4sII", b"glTF", 2, total))
        handle.write(struct.pack("<I4s", len(text), b"JSON"))
        handle.write(text)
        handle.write(struct.pack("<I4s", layout.size, b"BIN\x00"))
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
    in its own units and frame (the face's)."""
    face = animation.face
    mesh = face.mesh
    write_glb(path, face.own(mesh.vertices), mesh.triangles, mesh.colors,
              (face.own(block.vertices) for block in animation.blocks()), animation.times,
              scale=MM if face.frame is None else 1.0, materials=mesh.material)


def _write(path: Path, animation, **_options) -> None:
    write_animation(path, animation)


FORMATS = (Format("glb", (".glb",), "animation",
                  "a binary glTF: the mesh with a morph target per frame (Blender, three.js)",
                  write=_write),)
