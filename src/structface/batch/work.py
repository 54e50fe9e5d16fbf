"""Making one batch item: its file's bytes, a thumbnail and what the manifest says of it.

Runs in worker processes (local or Dask); returns bytes rather than writing into the output
folder, so that workers need no shared file system. One item at a time per process: espeak and
numba's thread pool are not safe to enter from two threads at once.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import tempfile
import threading
import time
from functools import lru_cache
from pathlib import Path

import numpy as np

from structface import __version__
from structface.batch.spec import Item, renders

THUMB = 112
_LOCK = threading.Lock()


@lru_cache(maxsize=1)
def _model():
    from structface.model.load import load_model
    return load_model()


@lru_cache(maxsize=8)
def _face(name: str):
    """A built-in head or a user's mesh (which keeps its own frame for exports)."""
    from structface import api
    return api.face(name, model=_model())


def make(item: Item) -> dict:
    """The item's result: ``data`` (its file's bytes), ``thumb`` (PNG bytes) and its manifest
    fields; or ``error`` (a message) when it cannot be made."""
    from structface.errors import StructfaceError

    start = time.perf_counter()
    with _LOCK:
        try:
            fields, data, thumb = _make(item)
        except StructfaceError as exc:
            return {"error": str(exc), "seconds": time.perf_counter() - start}
        except Exception as exc:  # a bug, reported in the manifest rather than stopping the set
            return {"error": f"{type(exc).__name__}: {exc}", "seconds": time.perf_counter() - start}
    return {**fields, "data": data, "thumb": thumb, "sha256": hashlib.sha256(data).hexdigest(),
            "bytes": len(data), "version": __version__, "seconds": time.perf_counter() - start}


def _make(item: Item):
    if item.expression.moving:
        return _motion(item)
    return _still(item)


def _terms(item: Item):
    """The still expression's AU terms at the item's intensity."""
    from structface.model.tables import posed, table_terms, tables
    from structface.model.facs import parse_facs

    catalog = _model().aus
    if item.expression.kind == "facs":
        terms = parse_facs(item.expression.value, catalog)
        return [dataclasses.replace(t, letter=None, value=min(1.0, t.intensity(catalog) *
                                                             item.intensity)) for t in terms]
    return [dataclasses.replace(t, value=min(1.0, t.value * item.intensity))
            for t in table_terms(posed(tables().emotion(item.expression.value)))]


def _still(item: Item):
    from structface import api

    model = _model()
    face = _face(item.face)
    terms = [t for t in _terms(item) if t.value > 0]
    posed = api.pose(terms, model=model, face=face)
    shown = posed.to_json()
    fields = {"facs": posed.facs, "points": face.mesh.points,
              "aus": {f"{a['side'] or ''}{a['au']}": round(a["intensity"], 4)
                      for a in shown["aus"]}}
    if item.format == "png":
        image = api.render(posed, _settings(item))
        return fields, _png(image), _png(_shrink(image))
    if item.format == "json":
        data = (json.dumps(shown, indent=1) + "\n").encode()
    else:                    # one file: a mesh without its MTL
        from structface import exchange
        surface = api.surface(posed, materials=False)
        data = _written(f"item.{item.format}",
                        lambda path: exchange.write(path, surface, "mesh"))
    return fields, data, _png(api.render(posed, _settings(item, thumb=True)))


def _motion(item: Item):
    from structface.animate.animation import animate
    from structface.render.frames import frame_scene
    from structface.render import get_renderer

    script, utterance = _script(item)
    fields = _peak(script)
    face = _face(item.face)
    fields["points"] = face.mesh.points
    fields["duration_s"] = script.duration
    from structface import exchange
    kind = exchange.find(f"item.{item.format}", ("animation", "script")).kind
    # a script's own formats need no frames: its animation is only the thumbnail's
    animation = animate(script, model=_model(), face=face, fps=10 if kind == "script" else 30)
    data = _motion_bytes(item, kind, animation, script, utterance)
    middle = frame_scene(animation, animation.frames // 2)
    return fields, data, _png(get_renderer().render(middle, _settings(item, thumb=True)))


def _script(item: Item):
    from structface import exchange

    if item.expression.kind == "script":
        script = exchange.read(Path(item.expression.value), "script", catalog=_model().aus)
        scaled = tuple(_scaled(e, item.intensity) for e in script.events)
        return dataclasses.replace(script, events=scaled, audio=None), None
    from structface.api import say

    emotion = item.expression.emotion
    if emotion != "neutral" and item.intensity < 1.0:
        emotion = f"{emotion}:{item.intensity:g}"
    utterance, script = say(text=item.expression.value, emotion=emotion, seed=item.seed)
    return script, utterance


def _scaled(event, factor: float):
    if factor == 1.0:
        return event
    if event.keyframes:
        return dataclasses.replace(event, keyframes=tuple((t, v * factor)
                                                          for t, v in event.keyframes))
    return dataclasses.replace(event, intensity=event.intensity * factor)


def _peak(script) -> dict:
    """The FACS string at each channel's peak, and the peak intensities."""
    from structface.animate.timeline import frame_times
    from structface.model.facs import AUTerm, format_facs

    values = script.values(frame_times(script.duration, 50))
    terms = [AUTerm(au, side, None, float(v.max())) for (au, side), v in values.items()
             if v.max() > 0]
    return {"facs": format_facs(terms, _model().aus),
            "aus": {f"{t.side or ''}{t.au}": round(t.value, 4) for t in terms}}


def _settings(item: Item, *, thumb: bool = False):
    from structface.render import RenderSettings

    if thumb:
        return RenderSettings(width=THUMB, height=THUMB, view=item.view)
    width, height = (int(v) for v in item.size.split("x"))
    return RenderSettings(width=width, height=height, view=item.view).checked()


def _png(image: np.ndarray) -> bytes:
    from PIL import Image
    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image, dtype=np.uint8)).save(buffer, format="PNG")
    return buffer.getvalue()


def _shrink(image: np.ndarray) -> np.ndarray:
    """The image fitted into a THUMB x THUMB tile, padded with its corner's colour."""
    from PIL import Image, ImageOps
    picture = Image.fromarray(image)
    return np.asarray(ImageOps.pad(picture, (THUMB, THUMB), color=tuple(int(c) for c in image[0, 0])))


def _written(name: str, write) -> bytes:
    """The bytes of a file ``write(path)`` makes, named ``name`` (its suffix picks the
    format) in a temporary folder."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / name
        write(path)
        return path.read_bytes()


def _motion_bytes(item: Item, kind: str, animation, script, utterance) -> bytes:
    """The item's file: a video of its animation (with the speech, if any) or a glTF; or its
    script in a script format (AU curves sampled at 30 fps)."""
    from structface import api

    def write(path: Path) -> None:
        if kind == "script":
            api.write(path, script, catalog=_model().aus, fps=30.0)
            return
        api.write(path, animation, settings=_settings(item) if renders(item.format) else None,
                  audio=utterance)
    return _written(f"item.{item.format}", write)
