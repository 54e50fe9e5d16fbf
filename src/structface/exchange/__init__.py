"""Every file format structface reads or writes, in one registry.

Each module of this package that handles a format declares ``FORMATS``, a tuple of ``Format``:
the suffixes it owns, the kind of value it holds, and the functions that read and write it.
``read(path, ...)`` and ``write(path, value, ...)`` choose the format by the file's suffix
(the longest that matches: ``x.rhubarb.json`` before ``x.json``) and refuse an unknown one with
one message that lists what is supported. Adding a format is one new module here.

The kinds and the values their writers take:

- ``still``: an sRGB image, (height, width, 3) uint8.
- ``mesh``: a ``Surface`` (a posed mesh in its own frame and units).
- ``animation``: an ``animate.animation.Animation`` (its face says the frame and units to
  write in); options name what a format needs (``settings``, ``frames`` and ``audio`` for
  video). Writers take the options they know and ignore the rest.
- ``script``: an ``animate.script.AUScript`` (``catalog`` and ``fps`` for AU curves).
- ``audio``: anything with ``audio`` (int16 samples) and ``rate`` (Hz), such as an Utterance.

Readers take the path and what they need to make sense of it (``catalog``: the AU catalogue,
for scripts).
"""

from __future__ import annotations

import functools
import importlib
import pkgutil
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from structface.errors import StructfaceError

KINDS = ("still", "mesh", "animation", "script", "audio")


@dataclass(frozen=True)
class Format:
    """A file format: its name, the suffixes it owns (lower case, with the dot), what kind of
    value it holds, a line for messages and help, and its reader and writer (None where it is
    only read or only written); whether writing it renders (an image or a video: the writer
    takes ``settings``, RenderSettings) and a check of those settings to run before any work
    (an MP4 needs an even size); whether it carries a sound track (the writer takes
    ``audio``: a WAV's path, or the sound itself)."""

    name: str
    suffixes: tuple[str, ...]
    kind: str
    description: str
    read: Callable | None = None
    write: Callable | None = None
    renders: bool = False
    check: Callable | None = None
    sound: bool = False


@dataclass(frozen=True)
class Surface:
    """A posed mesh as a file holds it: vertices in the mesh's own frame and units, triangles,
    linear RGB colours per vertex, each vertex's material (geometry.mesh.MATERIAL_NAMES; None
    for none), a comment for the file's header, a user mesh's own texture coordinates and
    materials, and whether the units are a built-in head's millimetres."""

    vertices: np.ndarray
    triangles: np.ndarray
    colors: np.ndarray | None = None
    materials: np.ndarray | None = None
    comment: str = ""
    appearance: object = None        # a mesh's own look (geometry.look.Appearance)
    millimetres: bool = False        # a built-in head's (glTF is written in metres)


@functools.lru_cache(maxsize=1)
def formats() -> tuple[Format, ...]:
    """Every format the package's modules declare, in module order."""
    found = []
    for module in sorted(m.name for m in pkgutil.iter_modules(__path__)):
        if not module.startswith("_"):
            found += getattr(importlib.import_module(f"{__name__}.{module}"), "FORMATS", ())
    return tuple(found)


def _modes(mode: str) -> str:
    if mode not in ("read", "write"):
        raise ValueError(f"mode is read or write, not {mode!r}")
    return mode


def supported(kinds=None, mode: str = "write") -> tuple[Format, ...]:
    """The formats of these kinds (a kind or a tuple of them; None for all) that can be read
    or written."""
    kinds = (kinds,) if isinstance(kinds, str) else kinds
    return tuple(f for f in formats() if getattr(f, _modes(mode)) is not None
                 and (kinds is None or f.kind in kinds))


def suffixes(kinds=None, mode: str = "write") -> tuple[str, ...]:
    """The suffixes of ``supported(kinds, mode)``."""
    return tuple(s for f in supported(kinds, mode) for s in f.suffixes)


def find(path, kinds=None, mode: str = "write") -> Format:
    """The format of ``path`` by its suffix among ``supported(kinds, mode)``; a
    StructfaceError naming the file and listing the supported suffixes if there is none."""
    name = Path(path).name.lower()
    candidates = supported(kinds, mode)
    matches = [(len(s), f) for f in candidates for s in f.suffixes if name.endswith(s)]
    if matches:
        return max(matches, key=lambda match: match[0])[1]
    suffix = Path(path).suffix
    listing = ", ".join(f"{s} ({f.description})" for f in candidates for s in f.suffixes)
    what = "an input" if mode == "read" else "an output"
    raise StructfaceError(f"{what} here must end in {listing}", source=str(path),
                          value=suffix or Path(path).name)


def output(path, kinds=None) -> Format:
    """The format ``path`` will be written in (``find``), its folder checked before any work
    starts (``atomic.check_writable``)."""
    from structface.atomic import check_writable
    chosen = find(path, kinds, "write")
    check_writable(path)
    return chosen


def read(path, kinds=None, **context):
    """The value the file at ``path`` holds, read by its format (``find``)."""
    return find(path, kinds, "read").read(Path(path), **context)


def write(path, value, kinds=None, **options) -> None:
    """Write ``value`` to ``path`` in the format its suffix names (``find``)."""
    find(path, kinds, "write").write(Path(path), value, **options)
