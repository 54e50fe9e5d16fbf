"""The renderer interface, cameras for the standard views, and lighting defaults."""

from __future__ import annotations

import abc
import math
from dataclasses import dataclass

import numpy as np

from structface.errors import StructfaceError

VIEWS = ("front", "three-quarter", "profile")
# a free view's bounds (degrees, degrees, mm)
YAW_RANGE, PITCH_RANGE, DISTANCE_RANGE = (-360.0, 360.0), (-80.0, 80.0), (200.0, 3000.0)
MAX_SIZE = 8192


@dataclass(frozen=True)
class RenderSettings:
    width: int = 512
    height: int = 512
    view: str = "front"
    background: tuple[float, float, float] = (0.93, 0.94, 0.95)
    supersample: int = 2               # anti-aliasing: samples per pixel along each axis
    wrinkle_wavelength_mm: float = 3.2
    yaw_deg: float | None = None       # a free view: turned this far toward the subject's left
    pitch_deg: float = 0.0             # ... and from this far above (the view's name is then
    distance_mm: float | None = None   # ignored); the camera's distance from the face

    def checked(self) -> "RenderSettings":
        if self.view not in VIEWS:
            raise StructfaceError(f"unknown view; expected one of {', '.join(VIEWS)}",
                                  value=self.view)
        for name in ("width", "height"):
            value = getattr(self, name)
            if not isinstance(value, int) or not 16 <= value <= MAX_SIZE:
                raise StructfaceError(f"image {name} must be a whole number from 16 to "
                                      f"{MAX_SIZE}", value=value)
        if not 1 <= self.supersample <= 4:
            raise StructfaceError("supersample must be 1 to 4", value=self.supersample)
        for value, (low, high), what in ((self.yaw_deg, YAW_RANGE, "yaw (degrees)"),
                                         (self.pitch_deg, PITCH_RANGE, "pitch (degrees)"),
                                         (self.distance_mm, DISTANCE_RANGE,
                                          "the camera distance (mm)")):
            if value is not None and not (math.isfinite(value) and low <= value <= high):
                raise StructfaceError(f"{what} must be from {low:g} to {high:g}", value=value)
        if len(self.background) != 3 or not all(0 <= c <= 1 for c in self.background):
            raise StructfaceError("background must be three numbers from 0 to 1",
                                  value=self.background)
        return self


@dataclass(frozen=True)
class Camera:
    """A pinhole camera: world-to-camera rotation and position, vertical field of view."""

    rotation: np.ndarray     # (3, 3) rows are the camera's right, up, backward axes in world
    position: np.ndarray     # (3,)
    fov_deg: float


VIEW_YAW = {"front": 0.0, "three-quarter": 40.0, "profile": 90.0}
TARGET = np.array([0.0, -22.0, -30.0])
DISTANCE = 720.0
FOV = 21.0


def view_camera(view: str, *, target=TARGET, distance: float | None = None, fov: float = FOV,
                yaw_deg: float | None = None, pitch_deg: float = 0.0) -> Camera:
    """The standard views, looking at the face from the subject's front, turned toward the
    subject's left by 40 degrees (three-quarter) or 90 degrees (profile); or a free view,
    ``yaw_deg`` toward the subject's left and ``pitch_deg`` from above."""
    yaw = np.radians(VIEW_YAW[view] if yaw_deg is None else yaw_deg)
    pitch = np.radians(pitch_deg)
    distance = DISTANCE if distance is None else distance
    backward = np.array([np.sin(yaw) * np.cos(pitch), np.sin(pitch),
                         np.cos(yaw) * np.cos(pitch)])               # from target toward camera
    up = np.array([0.0, 1.0, 0.0])
    right = np.cross(up, backward)
    right /= np.linalg.norm(right)
    up = np.cross(backward, right)
    position = np.asarray(target, dtype=float) + distance * backward
    return Camera(np.stack([right, up, backward]), position, fov)


@dataclass(frozen=True)
class Scene:
    """What a renderer draws: one triangle mesh with per-vertex attributes."""

    vertices: np.ndarray     # (n, 3) mm
    triangles: np.ndarray    # (m, 3) int
    colors: np.ndarray       # (n, 3) linear RGB 0-1
    material: np.ndarray     # (n,) int: 0 skin, 1 eye (glossy), 2 teeth, 3 mouth interior
    wrinkle: np.ndarray      # (n,) 0-1 wrinkle strength
    wrinkle_angle: np.ndarray  # (n,) degrees from horizontal
    shade: np.ndarray        # (n,) 0-1 darkening (furrow depth, creases)
    cull: np.ndarray | None = None   # (m,) int8 geometry.mesh CULL_* (None: all two-sided)
    creases: np.ndarray | None = None  # (n, 9) geometry.creases field (None: straight, by angle,
    #                                    and no pores)


class Renderer(abc.ABC):
    name: str

    @abc.abstractmethod
    def render(self, scene: Scene, settings: RenderSettings) -> np.ndarray:
        """An sRGB image, (height, width, 3) uint8."""


_RENDERERS: dict = {}


def get_renderer(name: str = "raster") -> Renderer:
    """The named backend (one instance per process, so it can keep its buffers)."""
    if name not in _RENDERERS:
        _RENDERERS[name] = _new_renderer(name)
    return _RENDERERS[name]


def backends() -> dict[str, type]:
    """The renderer backends by name: each module of this package that declares ``RENDERER``
    (its Renderer class) offers one. Adding a backend is one module; none is imported until a
    renderer is asked for."""
    import importlib
    import pkgutil
    from pathlib import Path

    found = {}
    for module in pkgutil.iter_modules([str(Path(__file__).parent)]):
        backend = getattr(importlib.import_module(f"{__package__}.{module.name}"), "RENDERER",
                          None)
        if backend is not None:
            found[backend.name] = backend
    return found


def _new_renderer(name: str) -> Renderer:
    available = backends()
    if name not in available:
        raise StructfaceError(f"unknown renderer backend; backends: {', '.join(sorted(available))}",
                              value=name)
    return available[name]()


def render_sequence(scenes, count: int, settings: RenderSettings, *, name: str = "raster"):
    """Images of ``count`` scenes (an iterable, taken in order in the calling thread), in order,
    rendered frame-parallel: each of up to ``sharing.threads()`` worker threads has its own
    renderer and runs its kernels on one core. Whole frames in parallel beat parallel
    bands within each frame when an encoder shares the cores: no frame waits at a band barrier
    for a core the encoder holds (9 s of `say` video here: 3.5 s instead of 4.4-4.8 s)."""
    import itertools
    import threading
    from collections import deque
    from concurrent.futures import ThreadPoolExecutor

    from structface import sharing

    scenes = itertools.islice(iter(scenes), count)
    first = next(scenes, None)
    if first is None:
        return
    image = get_renderer(name).render(first, settings)
    yield image
    workers = min(sharing.threads(), count - 1)
    if workers < 2:
        previous = first
        for scene in scenes:
            if not same_scene(scene, previous):
                image = get_renderer(name).render(scene, settings)
            previous = scene
            yield image
        return
    local = threading.local()

    def start():
        sharing.set_threads(1)                      # per thread
        local.renderer = _new_renderer(name)

    def frame(scene):
        return local.renderer.render(scene, settings)

    pool = ThreadPoolExecutor(workers, initializer=start, thread_name_prefix="render")
    try:
        # a frame whose scene is the one before's is that frame's image again (a face at
        # rest: 18 of the 347 frames of the benchmark's `say`), not drawn twice
        pending, previous, drawn = deque(), first, None
        for scene in scenes:
            if not same_scene(scene, previous):
                drawn = pool.submit(frame, scene)
            previous = scene
            pending.append(drawn)
            if len(pending) > 2 * workers:
                yield _image(pending.popleft(), image)
        while pending:
            yield _image(pending.popleft(), image)
    finally:
        pool.shutdown(cancel_futures=True)


def _image(future, first: np.ndarray) -> np.ndarray:
    """A pending frame's image (None: the first frame's)."""
    return first if future is None else future.result()


def same_scene(a: Scene, b: Scene) -> bool:
    """Whether two scenes draw the same image: the same arrays or equal ones."""
    return all(x is y or (x is not None and y is not None and np.array_equal(x, y))
               for x, y in ((a.vertices, b.vertices), (a.wrinkle, b.wrinkle),
                            (a.wrinkle_angle, b.wrinkle_angle), (a.shade, b.shade),
                            (a.triangles, b.triangles), (a.colors, b.colors),
                            (a.material, b.material), (a.cull, b.cull),
                            (a.creases, b.creases)))


def project(points, settings: RenderSettings) -> np.ndarray:
    """Pixel coordinates (n, 2) of head-frame points in an image rendered with ``settings``."""
    camera = view_camera(settings.view, yaw_deg=settings.yaw_deg, pitch_deg=settings.pitch_deg,
                         distance=settings.distance_mm)
    local = (np.asarray(points, dtype=float) - camera.position) @ camera.rotation.T
    focal = 0.5 * settings.height / np.tan(np.radians(camera.fov_deg) / 2)
    depth = -local[:, 2]
    return np.column_stack([settings.width / 2 + focal * local[:, 0] / depth,
                            settings.height / 2 - focal * local[:, 1] / depth])
