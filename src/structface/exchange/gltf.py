"""glTF 2.0 binary (.glb) with the animation: one morph target per frame, their weights keyed.

Blender imports the targets as shape keys with their animation; three.js plays them with an
AnimationMixer. Positions are in metres (glTF's unit), in the head frame (+y up, +z forward).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from structface.exchange.atomic import atomic_output

MM = 0.001


def write_glb(path: Path, base: np.ndarray, triangles: np.ndarray, colors: np.ndarray,
              frames: np.ndarray, times: np.ndarray, *, name: str = "structface") -> None:
    import pygltflib as g

    base = (np.asarray(base) * MM).astype(np.float32)
    frames = (np.asarray(frames) * MM).astype(np.float32)
    indices = np.asarray(triangles, dtype=np.uint32).reshape(-1)
    color = np.column_stack([colors, np.ones(len(colors))]).astype(np.float32)
    blobs, views, accessors = [], [], []

    def add(array: np.ndarray, kind: str, component: int, target=None, minmax=False) -> int:
        offset = sum(len(b) for b in blobs)
        data = np.ascontiguousarray(array).tobytes()
        pad = (-len(data)) % 4
        blobs.append(data + b"\x00" * pad)
        views.append(g.BufferView(buffer=0, byteOffset=offset, byteLength=len(data),
                                  target=target))
        count = array.shape[0] if kind != "SCALAR" or array.ndim == 1 else array.size
        if kind == "SCALAR":
            count = array.size
        accessor = g.Accessor(bufferView=len(views) - 1, componentType=component, count=count,
                              type=kind)
        if minmax:
            flat = array.reshape(count, -1)
            accessor.min = flat.min(axis=0).tolist()
            accessor.max = flat.max(axis=0).tolist()
        accessors.append(accessor)
        return len(accessors) - 1

    position = add(base, g.VEC3, g.FLOAT, g.ARRAY_BUFFER, minmax=True)
    colour = add(color, g.VEC4, g.FLOAT, g.ARRAY_BUFFER)
    index = add(indices, g.SCALAR, g.UNSIGNED_INT, g.ELEMENT_ARRAY_BUFFER)
    targets = []
    for frame in frames:
        delta = frame - base
        targets.append({"POSITION": add(delta, g.VEC3, g.FLOAT, g.ARRAY_BUFFER, minmax=True)})
    n = len(frames)
    key_times = np.asarray(times, dtype=np.float32)
    weights = np.eye(n, dtype=np.float32).reshape(-1)
    t_acc = add(key_times, g.SCALAR, g.FLOAT, minmax=True)
    w_acc = add(weights, g.SCALAR, g.FLOAT)
    primitive = g.Primitive(attributes=g.Attributes(POSITION=position, COLOR_0=colour),
                            indices=index, material=0, targets=targets)
    mesh = g.Mesh(name=name, primitives=[primitive], weights=[0.0] * n,
                  extras={"targetNames": [f"frame_{i:05d}" for i in range(n)]})
    gltf = g.GLTF2(
        asset=g.Asset(generator="structface", version="2.0"),
        scene=0, scenes=[g.Scene(nodes=[0])], nodes=[g.Node(mesh=0, name=name)], meshes=[mesh],
        materials=[g.Material(name="skin", pbrMetallicRoughness=g.PbrMetallicRoughness(
            baseColorFactor=[1, 1, 1, 1], metallicFactor=0.0, roughnessFactor=0.7))],
        accessors=accessors, bufferViews=views,
        buffers=[g.Buffer(byteLength=sum(len(b) for b in blobs))],
        animations=[g.Animation(name="structface", samplers=[g.AnimationSampler(
            input=t_acc, output=w_acc, interpolation="LINEAR")],
            channels=[g.AnimationChannel(sampler=0, target=g.AnimationChannelTarget(
                node=0, path="weights"))])])
    gltf.set_binary_blob(b"".join(blobs))
    with atomic_output(Path(path)) as handle:
        handle.write(b"".join(gltf.save_to_bytes()))
