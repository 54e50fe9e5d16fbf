"""A mesh's 68 iBUG landmarks found without a landmark file: the mesh is rendered as a face is
photographed (trying each way up and each way round, as a scan's frame is anyone's: the way
MediaPipe's face detector is surest of, then turned and tilted until the face is square on),
MediaPipe Face Mesh finds the face's 478 landmarks in that render, the 68 are
taken from those (data/mediapipe68.yaml) and cast back onto the surface along the camera's
rays. Needs the fit extra: ``pip install 'structface[fit]'`` (MediaPipe 0.10.14, whose wheel
carries its face models)."""

from __future__ import annotations

import contextlib
import functools
import itertools
import warnings

import numpy as np

from structface.errors import StructfaceError, StructfaceWarning

SIZE = 384                      # px: the search renders
FINAL_SIZE = 640                # px: the render the landmarks are read from
HEAD_HEIGHT = 250.0             # mm: a mesh is scaled to about a head's size for the renders
TURNS = 8                       # ways round about each way up, for the search
REFINE_DEGREES = (-20.0, -10.0, 0.0, 10.0, 20.0)
# the face detector's confidence in the search: the front of a face scored 0.90-0.96, views
# of the back of a bald head or of its side up to 0.76 (ICT-FaceKit's head and head-5000,
# without colours, each way up and round), and no face below 0.5
MIN_SCORE = 0.5
CONTOUR = 17                    # iBUG 0-16: the jaw's outline
FIT_EXTRA = ("finding its landmarks automatically needs the fit extra: pip install "
             "'structface[fit]' (MediaPipe 0.10.14, which needs numpy below 2)")


def detect(image: np.ndarray) -> np.ndarray | None:
    """MediaPipe's 478 landmarks (pixels x, y and its relative depth) of the largest face in
    an sRGB ``image`` (h, w, 3), or None when it finds none."""
    points = detect_all(image)
    return max(points, key=lambda p: np.ptp(p[:, 0]) * np.ptp(p[:, 1])) if points else None


def detect_all(image: np.ndarray) -> list[np.ndarray]:
    """Each face's 478 landmarks in ``image`` (up to four faces)."""
    with _quiet():
        found = _landmarker().process(np.ascontiguousarray(image[..., :3], dtype=np.uint8))
    height, width = image.shape[:2]
    return [np.array([[p.x * width, p.y * height, p.z * width] for p in f.landmark])
            for f in (getattr(found, "multi_face_landmarks", None) or ())]


# MediaPipe's C++ and TensorFlow Lite write these to the process's stderr as its graphs start
# (four lines on a first search: the delegate made, absl's note, the feedback manager twice)
NOISE = ("INFO: Created TensorFlow Lite", "WARNING: All log messages before absl::",
         "inference_feedback_manager.cc")


@contextlib.contextmanager
def _quiet():
    """MediaPipe's noise unsaid: protobuf's deprecation warning, which it sets off on every
    image, and its C++ log lines (NOISE), caught at the process's stderr while it works; any
    other line written there meanwhile is passed on after."""
    import os
    import sys
    import tempfile

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*GetPrototype", category=UserWarning)
        try:
            sys.stderr.flush()
            saved = os.dup(2)
        except (OSError, ValueError):          # no stderr to catch
            yield
            return
        with tempfile.TemporaryFile() as caught:
            os.dup2(caught.fileno(), 2)
            try:
                yield
            finally:
                sys.stderr.flush()
                os.dup2(saved, 2)
                os.close(saved)
                caught.seek(0)
                kept = [line for line in caught.read().decode("utf-8", "replace").splitlines()
                        if line.strip() and not any(n in line for n in NOISE)]
                if kept:
                    print("\n".join(kept), file=sys.stderr)


@functools.lru_cache(maxsize=1)
def _landmarker():
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            from mediapipe.python.solutions.face_mesh import FaceMesh
    except ImportError:
        return None
    with _quiet():
        return FaceMesh(static_image_mode=True, max_num_faces=4, refine_landmarks=True,
                    min_detection_confidence=0.3)


def face_score(image: np.ndarray) -> float:
    """MediaPipe's face detector's confidence in the likeliest face of ``image`` (0: none)."""
    with _quiet():
        found = _detector().process(np.ascontiguousarray(image[..., :3], dtype=np.uint8))
    return max((float(d.score[0]) for d in (found.detections or ())), default=0.0)


@functools.lru_cache(maxsize=1)
def _detector():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        from mediapipe.python.solutions.face_detection import FaceDetection
    with _quiet():
        return FaceDetection(model_selection=0, min_detection_confidence=0.2)


def available() -> bool:
    return _landmarker() is not None


def find_landmarks(vertices: np.ndarray, triangles: np.ndarray, colours, names, source: str
                   ) -> dict[str, np.ndarray]:
    """The mesh's iBUG landmarks but the jaw's contour (``names``: the 68 iBUG landmark names,
    in order), in its own frame and units, found in renders; one warning line reports how; no
    face in any render: StructfaceError naming ``source`` and the landmark file that would do
    instead. The contour (iBUG 0-16) is left to the binding's warp: it is the face's outline
    as seen, and cast back at the outline its rays graze the cheek or pass to the ears and
    neck (on ICT-FaceKit's head, 9-36 mm from its documented points; the rest: median 2.7)."""
    if not available():
        raise StructfaceError(f"the mesh has no landmark file; {FIT_EXTRA}; or give its "
                              f"landmarks in a file (MESH.landmarks.json, see the README)",
                              source=source)
    placed = _Placement.of(vertices)
    best = (MIN_SCORE, None, None)
    for up, turn in itertools.product(range(6), range(TURNS)):
        image, _, _ = _render(placed, triangles, colours, _rotation(up, 360.0 * turn / TURNS, 0.0),
                              SIZE)
        score = face_score(image)
        if score > best[0]:
            best = (score, up, turn)
    if best[1] is None:
        raise StructfaceError(f"no face was found in renders of the mesh from {6 * TURNS} "
                              f"directions; give its landmarks in a file (MESH.landmarks.json, "
                              f"see the README, 'Your own mesh')", source=source)
    _, up, turn = best
    yaw, pitch = _refined(placed, triangles, colours, up, 360.0 * turn / TURNS)
    rotation = _rotation(up, yaw, pitch)
    image, settings, moved = _render(placed, triangles, colours, rotation, FINAL_SIZE)
    found = detect(image)
    if found is None:
        raise StructfaceError("a face was found in the search renders but not in the final "
                              "one; give its landmarks in a file (MESH.landmarks.json)",
                              source=source)
    inner = np.arange(CONTOUR, len(names))
    pixels = found[np.array(_ibug_indices())[inner], :2]
    points = cast(pixels, moved, triangles, settings)
    warnings.warn(StructfaceWarning(
        f"{source}: no landmark file; {len(inner)} of its landmarks were found in a render of it "
        f"(up {_AXES[up]}, turned {yaw:.0f} degrees, tilted {pitch:.0f}); give a landmark "
        f"file (MESH.landmarks.json) to choose them yourself"), stacklevel=2)
    return dict(zip([names[i] for i in inner], placed.back(points, rotation)))


class _Placement:
    """The mesh centred at the renders' target and scaled to a head's size."""

    def __init__(self, vertices: np.ndarray, centre: np.ndarray, scale: float):
        self.vertices, self.centre, self.scale = vertices, centre, scale

    @classmethod
    def of(cls, vertices: np.ndarray) -> "_Placement":
        from structface.render.base import TARGET
        low, high = vertices.min(axis=0), vertices.max(axis=0)
        centre = (low + high) / 2
        scale = HEAD_HEIGHT / max(float(np.max(high - low)), 1e-12)
        return cls((vertices - centre) * scale + TARGET, centre, scale)

    def back(self, points: np.ndarray, rotation: np.ndarray) -> np.ndarray:
        """Points of the render turned by ``rotation``, in the mesh's own frame."""
        from structface.render.base import TARGET
        return (points - TARGET) @ rotation / self.scale + self.centre


# the six ways up a mesh can come (its +y, +z, -y, -z, +x, -x as the head's up)
_AXES = ("+y", "+z", "-y", "-z", "+x", "-x")
_UP = np.array([[0, 1, 0], [0, 0, 1], [0, -1, 0], [0, 0, -1], [1, 0, 0], [-1, 0, 0]], float)


def _rotation(up: int, yaw_deg: float, pitch_deg: float) -> np.ndarray:
    """The rotation R (a point p goes to R p) taking the mesh's ``up`` axis to +y, then
    turning it ``yaw_deg`` about y and tilting it ``pitch_deg`` about x."""
    new_up = _UP[up]
    helper = np.array([1.0, 0, 0]) if abs(new_up[0]) < 0.9 else np.array([0, 0, 1.0])
    forward = helper - new_up * (helper @ new_up)
    forward /= np.linalg.norm(forward)
    side = np.cross(new_up, forward)
    base = np.stack([side, new_up, forward])          # rows: the mesh's axes as x, y, z
    yaw, pitch = np.radians(yaw_deg), np.radians(pitch_deg)
    turn = np.array([[np.cos(yaw), 0, np.sin(yaw)], [0, 1, 0], [-np.sin(yaw), 0, np.cos(yaw)]])
    tilt = np.array([[1, 0, 0], [0, np.cos(pitch), -np.sin(pitch)],
                     [0, np.sin(pitch), np.cos(pitch)]])
    return tilt @ turn @ base


def _render(placed: _Placement, triangles, colours, rotation: np.ndarray, size: int):
    from structface.render import RenderSettings
    from structface.render.base import TARGET, Scene, get_renderer
    from structface.geometry.head import SKIN

    moved = (placed.vertices - TARGET) @ rotation.T + TARGET
    n = len(moved)
    scene = Scene(moved, triangles, np.tile(SKIN, (n, 1)) if colours is None else colours,
                  np.zeros(n, dtype=np.int64), np.zeros(n), np.zeros(n), np.zeros(n))
    settings = RenderSettings(width=size, height=size)
    return get_renderer().render(scene, settings), settings, moved


def _refined(placed, triangles, colours, up: int, yaw: float) -> tuple[float, float]:
    """The turn and tilt, near ``yaw``, that show the face square on: where MediaPipe's depths
    put both eyes' outer corners alike and the forehead FRONTAL_TILT of the face's height
    behind the chin (as on a face photographed square on; tilting it 10 degrees changed that
    by 0.16-0.2, turning it 10 degrees the eyes' by 0.19 of their spread)."""
    tilt = 0.0
    for steps in (REFINE_DEGREES, tuple(d / 4 for d in REFINE_DEGREES)):
        best = (np.inf, yaw, tilt)
        for turn, lean in itertools.product(steps, steps):
            error = _squareness(placed, triangles, colours, _rotation(up, yaw + turn,
                                                                       tilt + lean))
            if error < best[0]:
                best = (error, yaw + turn, tilt + lean)
        _, yaw, tilt = best
    return yaw, tilt


FRONTAL_TILT = -0.07


def _squareness(placed, triangles, colours, rotation) -> float:
    image, _, _ = _render(placed, triangles, colours, rotation, SIZE)
    found = detect(image)
    if found is None:
        return np.inf
    across = np.linalg.norm(found[263, :2] - found[33, :2])
    height = found[152, 1] - found[10, 1]
    if across <= 0 or height <= 0:
        return np.inf
    return abs(found[263, 2] - found[33, 2]) / across + \
        abs((found[10, 2] - found[152, 2]) / height - FRONTAL_TILT)


def cast(pixels: np.ndarray, vertices: np.ndarray, triangles: np.ndarray, settings
         ) -> np.ndarray:
    """The surface points the camera of ``settings`` sees at ``pixels`` (the nearest hit along each ray; a
    ray that misses, at a silhouette: the nearest vertex in the image of those nearest the
    camera)."""
    from structface.render.base import project, view_camera

    camera = view_camera(settings.view, yaw_deg=settings.yaw_deg, pitch_deg=settings.pitch_deg)
    focal = 0.5 * settings.height / np.tan(np.radians(camera.fov_deg) / 2)
    right, up, backward = camera.rotation
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    xy = project(vertices, settings)
    depth = (vertices - camera.position) @ -backward
    out = []
    for px, py in pixels:
        direction = ((px - settings.width / 2) / focal) * right + \
            (-(py - settings.height / 2) / focal) * up - backward
        direction /= np.linalg.norm(direction)
        hit = _first_hit(camera.position, direction, a, b, c)
        if hit is None:
            near = np.linalg.norm(xy - [px, py], axis=1) < 4.0
            pool = np.flatnonzero(near) if near.any() else \
                np.argsort(np.linalg.norm(xy - [px, py], axis=1))[:20]
            hit = vertices[pool[np.argmin(depth[pool])]]
        out.append(hit)
    return np.array(out)


def _first_hit(origin, direction, a, b, c) -> np.ndarray | None:
    """Möller and Trumbore's ray-triangle test over all triangles: the nearest hit."""
    edge1, edge2 = b - a, c - a
    p = np.cross(direction, edge2)
    det = np.einsum("ij,ij->i", edge1, p)
    # a near-degenerate triangle's determinant is rounding, and its "hit" anywhere
    ok = np.abs(det) > 1e-9 * np.linalg.norm(edge1, axis=1) * np.linalg.norm(edge2, axis=1)
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    t_vec = origin - a
    u = np.einsum("ij,ij->i", t_vec, p) * inv
    q = np.cross(t_vec, edge1)
    v = (q @ direction) * inv
    t = np.einsum("ij,ij->i", edge2, q) * inv
    slack = 1e-6                     # a ray through a vertex or along an edge still hits
    hit = ok & (u >= -slack) & (v >= -slack) & (u + v <= 1 + slack) & (t > 0)
    if not hit.any():
        return None
    return origin + direction * t[hit].min()


def bare_scan_head(model):
    """The scan head bound to ``model`` with its skin in one colour, as the search draws a
    mesh that has none: what MediaPipe finds on a face's shape alone (the tables of
    tools/derive_mediapipe68.py and derive_mediapipe478.py are made on it)."""
    import dataclasses

    from structface.geometry.builtin import get_face
    from structface.geometry.head import SKIN
    from structface.geometry.mesh import MATERIAL_SKIN

    face = get_face("person", model)
    skin = face.mesh.material == MATERIAL_SKIN
    colours = np.where(skin[:, None], SKIN, face.mesh.colors)
    return dataclasses.replace(face, mesh=dataclasses.replace(face.mesh, colors=colours))


@functools.lru_cache(maxsize=1)
def _ibug_indices() -> list[int]:
    from structface.model.landmarks import default_path
    from structface.yamlio import load_data_file

    _, data = load_data_file(None, default_path("mediapipe68.yaml"),
                             format_tag="structface-mediapipe68/1", keys={"ibug68"},
                             what="the MediaPipe-to-iBUG table")
    return [int(i) for i in data["ibug68"]]
