"""ARKit face captures as AU scripts: Live Link Face's CSV (``Timecode``, ``BlendShapeCount``,
the 52 blend shapes, head and eye angles) and MediaPipe FaceLandmarker's blend-shape CSV (a
``timestamp`` or ``timestamp_ms`` column and the same names), by ``data/arkit_aus.yaml``.

A capture starts at its first row (``keep_time`` keeps its clock's offset). Live Link Face's
timecode is HH:MM:SS:FF.ff at the capture's frame rate, which the file does not state: it is the
standard rate (24, 25, 30, 48, 50, 60) whose frames the FF field fills.
"""

from __future__ import annotations

import csv
import io
import math
import re
import warnings
from functools import lru_cache
from pathlib import Path

import numpy as np

from structface.errors import StructfaceError, StructfaceWarning
from structface.exchange.openface import curve_event, signed_events

MAPPING = Path(__file__).resolve().parents[1] / "data" / "arkit_aus.yaml"
RATES = (24, 25, 30, 48, 50, 60)
_TIMECODE = re.compile(r"^\s*(\d+):(\d{1,2}):(\d{1,2})[:;](\d{1,3})(?:\.(\d+))?\s*$")
# Live Link Face's head angles (radians) and the AUs they show, positive then negative
# [recalled: Live Link Face's CSV as Unreal's Live Link reads it; the sample here holds no head
# motion, so the signs are untested]
HEAD = (("HeadYaw", 51, 52), ("HeadPitch", 54, 53), ("HeadRoll", 55, 56))


@lru_cache(maxsize=1)
def mapping() -> tuple[dict, dict]:
    """({AU term: [blend shapes]}, {blend shape: why it maps to none}), names lower-cased."""
    from structface.yamlio import load_yaml, read_text
    data = load_yaml(read_text(MAPPING), source=str(MAPPING))
    terms = {str(term): [s.lower() for s in shapes] for term, shapes in data["terms"].items()}
    return terms, {k.lower(): v for k, v in data["not_mapped"].items()}


def is_capture(header) -> bool:
    """Whether a CSV header is an ARKit capture's (Live Link Face's or MediaPipe's)."""
    names = {h.strip().lower() for h in header}
    return "blendshapecount" in names or len(names & _shape_names()) >= 10


@lru_cache(maxsize=1)
def _shape_names() -> frozenset:
    terms, unmapped = mapping()
    return frozenset({s for shapes in terms.values() for s in shapes} | set(unmapped))


def parse_capture(text: str, catalog, *, source: str, keep_time: bool = False):
    from structface.animate.script import MAX_SECONDS, AUScript
    from structface.model.facs import parse_facs

    rows = list(csv.reader(io.StringIO(text)))
    header = [h.strip() for h in rows[0]]
    lower = {h.lower(): i for i, h in enumerate(header)}
    times = _times(rows[1:], header, lower, source)
    if len(times) < 2:
        raise StructfaceError("a capture needs two rows or more", source=source)
    if not np.all(np.diff(times) > 0):
        bad = int(np.argmax(np.diff(times) <= 0)) + 3
        raise StructfaceError("the rows' times must increase", source=source, line=bad)
    if times[-1] - times[0] > MAX_SECONDS:
        raise StructfaceError(f"a capture of at most {MAX_SECONDS:g} s", source=source,
                              value=float(times[-1] - times[0]))
    start = 0.0 if keep_time else float(times[0])
    times = times - start
    terms, unmapped = mapping()
    values = {}
    for name, i in lower.items():
        if name in _shape_names():
            values[name] = _column(rows[1:], i, name, source)
    events = []
    for term, shapes in terms.items():
        present = [values[s] for s in shapes if s in values]
        if not present:
            continue
        curve = np.clip(np.mean(present, axis=0), 0.0, 1.0)
        (parsed,) = parse_facs(term, catalog)
        if curve.max() > 1e-3:
            events.append(curve_event(parsed.au, parsed.side, "arkit", times, curve))
    events += _head(rows[1:], lower, times, catalog, source)
    left = sorted(n for n in unmapped if n in values and values[n].max() > 1e-3)
    if left:
        warnings.warn(StructfaceWarning(
            f"{source}: ARKit shapes with no AU, not shown: {', '.join(left)}"))
    step = float(np.median(np.diff(times)))
    return AUScript(tuple(events), float(times[-1]) + step, 0)


def _times(rows, header, lower, source: str) -> np.ndarray:
    """Each row's time in seconds: Live Link Face's timecode, or MediaPipe's timestamp."""
    if "timecode" in lower:
        parsed = []
        for number, row in enumerate(rows, start=2):
            match = _TIMECODE.match(row[lower["timecode"]]) if len(row) > lower["timecode"] \
                else None
            if not match:
                raise StructfaceError("a timecode is HH:MM:SS:FF or HH:MM:SS:FF.ff",
                                      source=source, line=number,
                                      value=row[lower["timecode"]] if row else None)
            h, m, s, f = (int(match[k]) for k in range(1, 5))
            parsed.append((h * 3600 + m * 60 + s, f + float(f"0.{match[5] or 0}")))
        top = max(f for _, f in parsed)
        rate = next((r for r in RATES if top < r), None)
        if rate is None:
            raise StructfaceError(f"timecode frames run to {int(top)}: past the 60 of the "
                                  f"fastest capture rate", source=source)
        return np.array([s + f / rate for s, f in parsed])
    for name, scale in (("timestamp", 1.0), ("timestamp_ms", 1e-3), ("time", 1.0)):
        if name in lower:
            return _column(rows, lower[name], name, source, low=None) * scale
    raise StructfaceError("a capture needs a Timecode (Live Link Face) or timestamp column",
                          source=source, line=1)


def _column(rows, index: int, name: str, source: str, low: float | None = -1e-6):
    out = np.empty(len(rows))
    for number, row in enumerate(rows, start=2):
        try:
            value = float(row[index])
        except (IndexError, ValueError):
            raise StructfaceError(f"{name}: not a number", source=source, line=number,
                                  value=row[index] if index < len(row) else None) from None
        if not math.isfinite(value) or (low is not None and not low <= value <= 1.0 + 1e-6):
            raise StructfaceError(f"{name} must be a finite number" +
                                  ("" if low is None else " from 0 to 1"), source=source,
                                  line=number, value=row[index])
        out[number - 2] = value
    return out


def _head(rows, lower, times, catalog, source: str) -> list:
    """AU51-56 from Live Link Face's head angles (radians), where the capture moved."""
    signed = {(positive, negative): np.degrees(_column(rows, lower[name.lower()], name, source,
                                                       low=None))
              for name, positive, negative in HEAD if name.lower() in lower}
    return signed_events(signed, times, catalog, "arkit")


# ------------------------------------------------------------------------ ARKit JSON captures
# The layouts capture apps and web recorders write (no one standard exists): a list of frames,
# or {"frames": [...]}, each frame a time (timestamp, timestamp_ms, time, t) and its shapes as
# {name: value}, as MediaPipe's categories [{categoryName, score}] (also under
# faceBlendshapes[0].categories, as FaceLandmarker's result holds them), or as the frame's own
# keys; {time: {name: value}}; or parallel blendShapeKeys/blendShapeValues with timestamps or
# fps. Frames without times are 1/fps apart (fps default 60, ARKit's rate).
TIME_KEYS = (("timestamp", 1.0), ("time", 1.0), ("t", 1.0), ("timestamp_ms", 1e-3))
SHAPE_KEYS = ("blendShapes", "blendshapes", "blend_shapes", "faceBlendshapes", "shapes")
DEFAULT_FPS = 60.0


def capture_frames(data, source: str) -> list | None:
    """The frames of parsed JSON in one of the ARKit capture layouts above, or None where it
    is not one (our script, say); a frame the layouts cannot place makes it not one."""
    if isinstance(data, dict) and "format" in data:
        return None
    try:
        frames = _json_frames(data, source)
    except StructfaceError:
        return None
    return frames if frames and len({k.lower() for k in frames[0][1]} & _shape_names()) >= 10 \
        else None


def parse_capture_json(frames, catalog, *, source: str, keep_time: bool = False):
    """An ARKit JSON capture (its ``capture_frames``) as an AU script: the frames laid out
    as Live Link Face's CSV columns and read as one."""
    if len(frames) < 2:
        raise StructfaceError("a capture needs two frames or more", source=source)
    names = sorted({k for _, shapes in frames for k in shapes})
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["timestamp", *names])
    for number, (t, shapes) in enumerate(frames):
        row = [repr(float(t))]
        for name in names:
            value = shapes.get(name, 0.0)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                    not math.isfinite(value):
                raise StructfaceError(f"frame {number}: {name} is not a number", source=source,
                                      value=value)
            row.append(repr(float(value)))
        writer.writerow(row)
    try:
        return parse_capture(out.getvalue(), catalog, source=source, keep_time=keep_time)
    except StructfaceError as exc:        # a table line is frame line - 2
        frame = None if exc.line is None else exc.line - 2
        where = f"frame {frame}: " if frame is not None and frame >= 0 else ""
        raise StructfaceError(where + exc.reason, source=source, value=exc.value) from None


def _json_frames(data, source: str) -> list[tuple[float, dict]]:
    """[(seconds, {shape: value})] of any layout above."""
    fps = DEFAULT_FPS
    if isinstance(data, dict):
        fps = _fps(data.get("fps", data.get("frameRate", DEFAULT_FPS)), source)
        keys = data.get("blendShapeKeys", data.get("blend_shape_keys"))
        if keys is not None:
            return _parallel(data, keys, fps, source)
        if isinstance(data.get("frames"), list):
            data = data["frames"]
        else:
            try:
                stamped = sorted((float(k), v) for k, v in data.items())
            except (TypeError, ValueError):
                raise StructfaceError("an ARKit JSON capture is a list of frames, "
                                      "{\"frames\": [...]}, {time: shapes} or blendShapeKeys "
                                      "with blendShapeValues", source=source) from None
            return [(t, _shapes(v, i, source)) for i, (t, v) in enumerate(stamped)]
    if not isinstance(data, list):
        raise StructfaceError("an ARKit JSON capture is a list of frames", source=source)
    frames = []
    for i, frame in enumerate(data):
        if not isinstance(frame, dict):
            raise StructfaceError(f"frame {i} is not an object", source=source, value=frame)
        t = next((frame[k] * scale for k, scale in TIME_KEYS
                  if isinstance(frame.get(k), (int, float))
                  and not isinstance(frame.get(k), bool)), i / fps)
        held = next((frame[k] for k in SHAPE_KEYS if k in frame), None)
        shapes = _shapes(frame if held is None else held, i, source)
        frames.append((float(t), shapes))
    return frames


def _shapes(held, i: int, source: str) -> dict:
    """{name: value} of a frame's shapes in any of the layouts above."""
    if isinstance(held, list) and held and isinstance(held[0], dict) and "categories" in held[0]:
        held = held[0]["categories"]              # FaceLandmarker's faceBlendshapes: face 0
    if isinstance(held, list):
        out = {}
        for c in held:
            name = c.get("categoryName", c.get("name")) if isinstance(c, dict) else None
            value = c.get("score", c.get("value")) if isinstance(c, dict) else None
            if not isinstance(name, str):
                raise StructfaceError(f"frame {i}: a shape without categoryName or name",
                                      source=source, value=c)
            out[name] = value
        return out
    if isinstance(held, dict):
        return {k: v for k, v in held.items() if k.lower() in _frame_keys()}
    raise StructfaceError(f"frame {i}: its shapes are not an object or a list", source=source,
                          value=held)


@lru_cache(maxsize=1)
def _frame_keys() -> frozenset:
    """The keys of a frame object that are its shapes or head angles (lower-cased)."""
    return _shape_names() | {name.lower() for name, _, _ in HEAD}


def _parallel(data: dict, keys, fps: float, source: str) -> list:
    values = data.get("blendShapeValues", data.get("blend_shape_values"))
    if not isinstance(keys, list) or not isinstance(values, list):
        raise StructfaceError("blendShapeKeys and blendShapeValues are lists", source=source)
    stamps = data.get("timestamps")
    frames = []
    for i, row in enumerate(values):
        if not isinstance(row, list) or len(row) != len(keys):
            raise StructfaceError(f"frame {i} has {len(row) if isinstance(row, list) else 0} "
                                  f"values for {len(keys)} keys", source=source)
        t = stamps[i] if isinstance(stamps, list) and i < len(stamps) else i / fps
        frames.append((float(t), dict(zip(keys, row))))
    return frames


def _fps(value, source: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or \
            not math.isfinite(value) or not 1.0 <= value <= 1000.0:
        raise StructfaceError("fps is a number from 1 to 1000", source=source, value=value)
    return float(value)
