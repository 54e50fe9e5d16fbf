"""Write data/ict/: ICT-FaceKit Light's neutral head and its first identity modes (USC ICT
Vision and Graphics Lab, MIT licence; github.com/ICT-VGL/ICT-FaceKit, FaceXModel/) as compact
arrays, with its licence.

Kept: the face, head and neck, mouth socket, eye sockets, gums and tongue, teeth and
eyeballs (sclera and iris), by the vertex ranges of its README's topology table; and, apart
(lacrimal.npz, grown on the head as a part of its own), the lacrimal fluid: the wet film
along the lids' margins and the lake at each eye's inner corner, which Unreal Engine's eye
shaders draw clear and is drawn opaque here as wet tissue; and (uv.npz) the kept triangles'
texture coordinates, where a fitted face's photo is laid. Left out: the eye blend and eye
occlusion meshes, transparent overlays for those shaders, and the eyelashes, strips drawn
through an alpha texture: drawn opaque here, each was a band of grey across the lid (seen on
renders).
The identity modes (``identityNNN.obj``: a face one standard deviation along the mode, as
ICT's ``randomize_identity`` draws N(0, 1) weights) are kept as deltas from the neutral mesh,
the first MODES of the 100 (98% of the variance of all 100; mode 40's RMS is 0.18 mm against
mode 1's 3.9 mm), each in int8 steps of its own scale (error under 0.06 mm): 1.8 MB where all
100 in float16 took 13.2 MB.
Quads are fanned into triangles; vertices stay in centimetres, in the file's order (the
README's landmark indices name them). Run with the repository's FaceXModel folder:

    python tools/vendor_ict.py /path/to/ICT-FaceKit
"""

import shutil
import sys
from pathlib import Path

import numpy as np

from structface.exchange.meshes import parse_obj, read_obj

TARGET = Path(__file__).parents[1] / "src" / "structface" / "data" / "ict"
# (part, first vertex, last vertex + 1): README, "Face Model Topology"
KEPT = (("skin", 0, 11248), ("mouth", 11248, 13294), ("socket", 13294, 14062),
        ("gums-and-tongue", 14062, 17039), ("upper-teeth", 17039, 19247),
        ("lower-teeth", 19247, 21451), ("eyeball", 21451, 24591))
# README, "Facial Landmarks": the Multi-PIE 68 points, 0-based
IBUG68 = (1225, 1888, 1052, 367, 1719, 1722, 2199, 1447, 966, 3661, 4390, 3927, 3924, 2608, 3272,
          4088, 3443, 268, 493, 1914, 2044, 1401, 3615, 4240, 4114, 2734, 2509, 978, 4527, 4942,
          4857, 1140, 2075, 1147, 4269, 3360, 1507, 1542, 1537, 1528, 1518, 1511, 3742, 3751,
          3756, 3721, 3725, 3732, 5708, 5695, 2081, 0, 4275, 6200, 6213, 6346, 6461, 5518,
          5957, 5841, 5702, 5711, 5533, 6216, 6207, 6470, 5517, 5966)
# sclera and iris of each eyeball: README, "Eyeball Details"
IRIS = ((22221, 23021), (23791, 24591))
LACRIMAL = (24591, 24999)              # lacrimal fluid, left and right: README, topology
MODES = 40


def main(repository: Path) -> None:
    folder = repository / "FaceXModel"
    vertices, triangles = read_obj(folder / "generic_neutral_mesh.obj")
    assert len(vertices) == 26719, len(vertices)
    keep = np.zeros(len(vertices), bool)
    part = np.zeros(len(vertices), np.uint8)
    for code, (_, first, stop) in enumerate(KEPT):
        keep[first:stop] = True
        part[first:stop] = code
    iris = np.zeros(len(vertices), bool)
    for first, stop in IRIS:
        iris[first:stop] = True
    renumber = np.cumsum(keep) - 1
    kept_triangles = triangles[keep[triangles].all(axis=1)]
    TARGET.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(TARGET / "neutral.npz", vertices=vertices[keep].astype(np.float32),
                        triangles=renumber[kept_triangles].astype(np.int32),
                        part=part[keep], iris=iris[keep],
                        parts=np.array([name for name, _, _ in KEPT]),
                        ibug68=renumber[np.array(IBUG68)].astype(np.int32))
    _write_modes(folder, vertices, keep)
    _write_lacrimal(folder, vertices, triangles)
    _write_uv(folder, keep)
    shutil.copy(repository / "LICENSE", TARGET / "LICENSE")
    for name in ("neutral.npz", "identity.npz", "lacrimal.npz", "uv.npz"):
        print(f"{TARGET / name}: {(TARGET / name).stat().st_size / 1e6:.2f} MB")
    print(f"{int(keep.sum())} of {len(vertices)} vertices, {len(kept_triangles)} triangles")


def _write_modes(folder: Path, neutral: np.ndarray, keep: np.ndarray) -> None:
    steps, scales = _mode_steps(folder, neutral, keep)
    np.savez_compressed(TARGET / "identity.npz", steps=steps, scales=scales)


def _mode_steps(folder: Path, neutral: np.ndarray, keep: np.ndarray) -> tuple:
    """The first MODES identity modes at the ``keep`` vertices, as int8 steps of each mode's
    own scale (cm)."""
    deltas = np.array([read_obj(folder / f"identity{mode:03d}.obj")[0][keep] - neutral[keep]
                       for mode in range(MODES)])
    scales = np.abs(deltas).reshape(MODES, -1).max(axis=1) / 127.0
    steps = np.round(deltas / scales[:, None, None]).astype(np.int8)
    error = np.abs(steps * scales[:, None, None] - deltas).max()
    print(f"{MODES} identity modes of {int(keep.sum())} vertices, largest int8 error "
          f"{error * 10:.3f} mm")
    return steps, scales.astype(np.float32)


UV_STEPS = 16000            # uv.npz's steps per unit: ICT's tiles run u 0-4 (0.06 px at 1024)


def _write_uv(folder: Path, keep: np.ndarray) -> None:
    """The kept triangles' corners' texture coordinates (ICT's UDIM tiles: the skin's u runs
    0-2), in the order of neutral.npz's triangles, as uint16 steps of 1 / UV_STEPS."""
    obj = parse_obj(folder / "generic_neutral_mesh.obj")
    kept = keep[obj.triangles].all(axis=1)
    steps = np.round(obj.corner_uv[kept] * UV_STEPS).astype(np.uint16)
    np.savez_compressed(TARGET / "uv.npz", corner_uv=steps, steps=np.float32(UV_STEPS))


def _write_lacrimal(folder: Path, vertices: np.ndarray, triangles: np.ndarray) -> None:
    """The lacrimal fluid's vertices (cm), triangles (its own numbering) and identity modes."""
    first, stop = LACRIMAL
    keep = np.zeros(len(vertices), bool)
    keep[first:stop] = True
    steps, scales = _mode_steps(folder, vertices, keep)
    np.savez_compressed(TARGET / "lacrimal.npz", vertices=vertices[keep].astype(np.float32),
                        triangles=(triangles[keep[triangles].all(axis=1)] - first).astype(
                            np.int32), steps=steps, scales=scales)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
