"""What a first run has to prepare, and how long that takes, so that the CLI can say so.

Two things are made once and kept: the compiled kernels (numba's cache, beside the installed
modules) and each built-in head with its binding to the regions (``geometry.meshcache``). A
fresh install makes them on its first command; without a word that looked like a hang.
"""

from __future__ import annotations

import importlib
import os

# the modules whose compiled kernels each kind of work needs (disjoint groups)
POSE = ("structface.geometry.kernels",)
ANIMATE = ("structface.solve.kernels", "structface.animate.timeline",
           "structface.animate.spline")
RENDER = ("structface.render.raster",)
VIDEO = ("structface.exchange._yuv",)
# seconds to compile each group the first time on the 2-core development machine (a fresh numba
# cache, head-5000 already built): `pose -o x.obj` 5.3 s against 1.8 warm; then `animate -o
# x.glb` 29.4 s; then `animate -o x.mp4` 23.9 s against 2.4 warm
COMPILE_S = {POSE: 4, ANIMATE: 27, RENDER: 20, VIDEO: 2}


def _compiled(module_name: str) -> bool:
    """Whether the module's kernels have been compiled into numba's cache before: any of them
    with an index there (kernels a command never calls have none, and the rest of a module that
    was used compiles in moments). Unknown layouts count as compiled: no false alarms."""
    from numba.core.registry import CPUDispatcher

    module = importlib.import_module(module_name)
    kernels = [value for value in vars(module).values()
               if isinstance(value, CPUDispatcher) and value._cache is not None]
    try:
        return not kernels or any(os.path.exists(k._cache._cache_file._index_path)
                                  for k in kernels)
    except AttributeError:
        return True


def kernels_to_compile(*groups: tuple[str, ...]) -> int:
    """Estimated seconds of compiling for the groups of kernels that are not cached yet."""
    seconds = 0
    for group in groups:
        if not all(_compiled(name) for name in group):
            seconds += COMPILE_S.get(group, 10)
    return seconds


def head_to_prepare(name: str | None) -> int:
    """Estimated seconds of building and binding a built-in head that is not cached yet."""
    from structface.geometry.builtin import stored_faces
    from structface.geometry.head import DEFAULT_FACE, RESOLUTIONS
    from structface.geometry.meshcache import mesh_path

    name = name or DEFAULT_FACE
    if name not in RESOLUTIONS or mesh_path(name).is_file():
        return 0
    return max(1, int(stored_faces().get(name, {}).get("prepare_s", 10)))


def notice(face: str | None, *groups: tuple[str, ...], head: bool = True) -> str | None:
    """One line saying what a first run prepares and for about how long, or None. ``face`` is
    the face the command uses (None: the default head); ``head=False`` for work without one."""
    from structface.geometry.head import DEFAULT_FACE

    face = face or DEFAULT_FACE
    compile_s = kernels_to_compile(*groups)
    head_s = head_to_prepare(face) if head else 0
    parts = (["the face kernels"] if compile_s else []) + ([face] if head_s else [])
    if not parts:
        return None
    return (f"preparing {' and '.join(parts)} once (about {compile_s + head_s} s); "
            f"later runs start in seconds")
