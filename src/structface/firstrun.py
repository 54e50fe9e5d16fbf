"""What a first run has to prepare, and how long that takes, so that the CLI can say so.

Two things are made once and kept: the compiled kernels (numba's cache, beside the installed
modules) and each built-in head with its binding to the regions (``geometry.meshcache``). A
wheel built on this machine carries the kernels compiled (``structface.precompile``) and the
usual heads come built; what is still missing (a wheel built elsewhere, another NumPy, a head
not shipped) is made on the first command that needs it, and said, since without a word that
looked like a hang.
"""

from __future__ import annotations

import importlib
import os
import sys

# the modules whose compiled kernels each kind of work needs (disjoint groups)
POSE = ("structface.geometry.kernels",)
ANIMATE = ("structface.solve.kernels", "structface.animate.timeline",
           "structface.animate.spline")
RENDER = ("structface.render.raster",)
VIDEO = ("structface.exchange._yuv",)
# seconds to compile each group the first time on the 2-core development machine (a fresh numba
# cache; numba's compile events): the deformation's kernels 3 s, the frames solver's and the
# animation's 8 s, the renderer's 12 s, of which its draw kernel's 7 s, the encoder's 2 s
COMPILE_S = {POSE: 3, ANIMATE: 8, RENDER: 12, VIDEO: 2}
# of a group a helper compiles, the seconds it takes before the command needs it: the draw
# kernel (the command compiles the renderer's others itself when it gets to them first)
AHEAD_S = {RENDER: 7}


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
    from structface.geometry.builtin import DEFAULT_FACE, stored_faces
    from structface.geometry.head import RESOLUTIONS
    from structface.geometry.meshcache import mesh_stored

    name = name or DEFAULT_FACE
    if name not in RESOLUTIONS or mesh_stored(name):
        return 0
    return max(1, int(stored_faces().get(name, {}).get("prepare_s", 10)))


def notice(face: str | None, *groups: tuple[str, ...], head: bool = True) -> str | None:
    """One line saying what a first run prepares and for about how long, or None. ``face`` is
    the face the command uses (None: the default face); ``head=False`` for work without one."""
    from structface.geometry.builtin import DEFAULT_FACE

    face = face or DEFAULT_FACE
    beside = _helped(groups)
    compile_s = kernels_to_compile(*(g for g in groups if g not in beside))
    ahead_s = kernels_to_compile(*beside)
    for group in beside:
        if kernels_to_compile(group):
            own = COMPILE_S[group] - AHEAD_S.get(group, COMPILE_S[group])   # the command's share
            ahead_s, compile_s = ahead_s - own, compile_s + own
    head_s = head_to_prepare(face) if head else 0
    parts = (["the face kernels"] if compile_s or ahead_s else []) + ([face] if head_s else [])
    if not parts:
        return None
    total = max(compile_s + head_s, ahead_s + 1 if ahead_s else 0)   # the helper's beside it
    return (f"preparing {' and '.join(parts)} once (about {total} s); "
            f"later runs start in seconds")


# kernels a helper process compiles beside the command on a first run (``structface.ahead``),
# as the kinds of work it reports done in turn: the renderer's draw kernel first, then the
# encoder's, then the renderer's others (which the command compiles itself if it gets to them
# first)
AHEAD = {RENDER: ("draw", "render"), VIDEO: ("video",)}


def compile_ahead(*groups: tuple[str, ...]) -> None:
    """Start the helper for those of ``groups`` it compiles that are not cached yet (nothing
    on one core, or when all are cached)."""
    todo = [g for g in _helped(groups) if not all(_compiled(name) for name in g)]
    if todo:
        from structface import ahead
        kinds = [kind for g in todo for kind in AHEAD[g]]
        ahead.start(kinds, [sys.executable, "-m", "structface.firstrun", *kinds])


def _helped(groups) -> list:
    """Those of ``groups`` a helper compiles beside the command (none on one core)."""
    return [g for g in groups if g in AHEAD] if (os.cpu_count() or 1) >= 2 else []


def _compile(names) -> None:
    """The helper's work, kind by kind, each reported done: the draw kernel; a frame encoded;
    a small head posed (the reference solve: nothing else to compile) and rendered, as the
    commands do, so that the cache holds the very specialisations they use."""
    import numpy as np

    from structface import ahead, api
    from structface.render import RenderSettings
    from structface.render.raster import compile_draw

    if "draw" in names:
        compile_draw()
        ahead.done("draw")
    if "video" in names:            # before the renderer's others: the command may be at those
        from structface.exchange._yuv import yuv420
        yuv420(np.zeros((16, 16, 3), np.uint8), np.empty(16 * 16 * 3 // 2, dtype=np.uint8))
        ahead.done("video")
    api.render(api.pose("12", face="head-400", solver="reference"),
               RenderSettings(width=16, height=16))
    ahead.done("render")


if __name__ == "__main__":
    _compile(sys.argv[1:])
