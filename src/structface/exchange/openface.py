"""OpenFace 2 CSV: AU intensity curves (``AU01_r`` ... on FACS's 0-5 scale, its whole numbers
the letters A-E: ``on_letters``) with timestamps, and the head pose and gaze angles as AU51-58
and AU61-64.

OpenFace's pose and gaze live in its camera frame (x to the image's right, y down, z away from
the camera; rotations in radians, OpenFace wiki, "Output Format"). Seen from the camera the
subject's left is the image's right, so: ``pose_Ry`` > 0 turns the face toward the subject's
right (AU52), ``pose_Rx`` > 0 pitches it down (AU54), ``pose_Rz`` > 0 tilts its top toward the
subject's left (AU55); ``gaze_angle_x`` > 0 looks to the subject's left (AU61), ``gaze_angle_y``
> 0 looks down (AU64); ``pose_Tz`` (mm from the camera) below its first row's is the head
forward (AU57): rotations have the camera's zero, translation only the head's start. Degrees
per AU come from its intensity curve and the figure's range at E (FACS_REFERENCE 8.1-8.2, the
region file's ``max_rotation``)."""

from __future__ import annotations

import csv
import io
import math
import warnings
from pathlib import Path

import numpy as np

from structface.errors import StructfaceError, StructfaceWarning
from structface.exchange import Format
from structface.atomic import atomic_output
from structface.model.aus import LETTERS

# the intensity and presence columns OpenFace 2 writes, in its order
R_AUS = (1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 45)
C_AUS = (1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 28, 45)
SCALE = 5.0                      # OpenFace intensities run 0-5

# (column, the AU a positive value shows, the AU a negative one shows)
POSITION_COLUMNS = (
    ("pose_Rx", 54, 53),              # head down / up
    ("pose_Ry", 52, 51),              # head turn right / left
    ("pose_Rz", 55, 56),              # head tilt left / right
    ("gaze_angle_x", 61, 62),         # eyes left / right
    ("gaze_angle_y", 64, 63),         # eyes down / up
)
# degrees (mm for 57 and 58) each position AU reaches at E: FACS_REFERENCE.md 8.1-8.2, as the
# region file's skull and eyeball ranges
AT_E = {51: 60.0, 52: 60.0, 53: 45.0, 54: 40.0, 55: 30.0, 56: 30.0, 57: 40.0, 58: 40.0,
        61: 40.0, 62: 40.0, 63: 28.0, 64: 28.0}
REFERENCE_TZ = 500.0              # mm from the camera of the head written neither forward nor back


def _gains(catalog, au: int) -> tuple[np.ndarray, np.ndarray]:
    """The AU's intensity curve as (intensities, fractions of E), increasing."""
    xs = np.linspace(0.0, 1.0, 201)
    return xs, np.array([catalog.gain(au, x) for x in xs])


def _to_amount(catalog, au: int, intensity: np.ndarray) -> np.ndarray:
    xs, ys = _gains(catalog, au)
    return np.interp(intensity, xs, ys) * AT_E[au]


def _to_intensity(catalog, au: int, amount: np.ndarray) -> np.ndarray:
    xs, ys = _gains(catalog, au)
    return np.interp(np.clip(amount / AT_E[au], 0.0, 1.0), ys, xs)


def curve_event(au: int, side, source: str, times, values):
    """An AU event following ``values`` (0-1) at ``times`` (seconds)."""
    from structface.animate.script import AUEvent
    return AUEvent(au, side, source, keyframes=tuple(
        (float(t), float(v)) for t, v in zip(times, values)))


def signed_events(signed: dict, times, catalog, source: str) -> list:
    """AU events from signed amounts (degrees; mm for 57 and 58) keyed by (the AU a positive
    amount shows, the AU a negative one shows), through each AU's intensity curve; those
    that never move are left out."""
    events = []
    for (positive, negative), values in signed.items():
        for au, amount in ((positive, values), (negative, -values)):
            intensity = _to_intensity(catalog, au, np.maximum(amount, 0.0))
            if au in catalog.aus and intensity.max() > 1e-3:
                events.append(curve_event(au, None, source, times, intensity))
    return events


def _position_events(columns, rows, times, catalog):
    """AU51-58 and 61-64 from the pose and gaze columns a file has."""
    signed = {}
    for name, positive, negative in POSITION_COLUMNS:
        if name in columns:
            degrees = np.degrees(rows[:, columns[name]])
            signed[(positive, negative)] = degrees
    if "pose_Tz" in columns:
        depth = rows[:, columns["pose_Tz"]]
        signed[(58, 57)] = depth - depth[0]       # from where the head began; further: back
    return signed_events(signed, times, catalog, "openface")


def _rows(reader, source: str):
    """The CSV's rows, a field over the csv module's limit (128 KB) refused with its line."""
    while True:
        try:
            yield next(reader)
        except StopIteration:
            return
        except csv.Error as exc:
            raise StructfaceError(f"unreadable CSV: {exc}", source=source,
                                  line=reader.line_num) from None


ON_LOST = ("hold", "neutral")
# AU45's steady level between blinks (its 20th percentile over the file), up to this (on
# OpenFace's 0-5 scale), is the tracker's noise on open eyes, not a lid lowering: it reads 0
# and the range above it is stretched over 0-1 [design: OpenFace's AU45_r rests at 0.3-0.8 on
# open eyes]. A file whose AU45 rests at 0 (ours) reads back as written.
BLINK_DEADBAND = 1.0


def on_letters(share: np.ndarray, catalog) -> np.ndarray:
    """Intensities as shares of the 0-5 scale (0-1) on the catalogue's letter values: a
    whole 1-5 is that letter (1 = A ... 5 = E, as DISFA and BP4D, whose labels OpenFace learnt
    from, code them, and as a FACS string's `12:3` reads), straight between neighbours. Read
    straight as x / 5, OpenFace's 1 was 0.2 where A is 0.1 and its 3 was 0.6 where C is 0.5."""
    levels = [0.0] + [catalog.letters[k] for k in LETTERS]
    return np.interp(np.asarray(share) * 5.0, np.arange(6), levels)


def on_five(intensity: np.ndarray, catalog) -> np.ndarray:
    """``on_letters``' inverse: intensities (0-1) on the 0-5 scale, each letter its number."""
    levels = [0.0] + [catalog.letters[k] for k in LETTERS]
    return np.interp(np.asarray(intensity), levels, np.arange(6.0))


def parse_openface(text: str, catalog, *, source: str, on_lost: str = "hold",
                   face_id: int | None = None, keep_time: bool = False,
                   au_scale: float = SCALE):
    """An OpenFace 2 CSV as an AU script. Frames whose tracking failed (``success`` 0) are held
    at the last tracked frame's values (``on_lost="hold"``) or eased to the neutral face
    (``"neutral"``); of a file with several faces (FaceLandmarkVidMulti's ``face_id``), the face
    ``face_id`` (default: the one in the most frames); the script starts at the first frame's
    timestamp (``keep_time`` keeps the offset); intensities are on a 0-``au_scale`` scale
    (OpenFace's 0-5: 5 is E)."""
    from structface.animate.script import MAX_SECONDS, AUScript

    if on_lost not in ON_LOST:
        raise StructfaceError(f"on_lost is {' or '.join(ON_LOST)}", source=source,
                              value=on_lost)
    if isinstance(au_scale, bool) or not isinstance(au_scale, (int, float)) or \
            not math.isfinite(au_scale) or au_scale <= 0:
        raise StructfaceError("the AU scale is a number above 0 (OpenFace's is 5)",
                              source=source, value=au_scale)
    reader = _rows(csv.reader(io.StringIO(text)), source)
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise StructfaceError("empty CSV", source=source, line=1) from None
    if "timestamp" not in header:
        raise StructfaceError("an OpenFace CSV needs a `timestamp` column", source=source,
                              line=1)
    columns = {h: i for i, h in enumerate(header)}
    au_columns = [(int(h[2:4]), i) for h, i in columns.items()
                  if h.startswith("AU") and h.endswith("_r") and h[2:4].isdigit()]
    if not au_columns:
        raise StructfaceError("no AU intensity columns (AU01_r ...)", source=source, line=1)
    wanted = [name for name, _, _ in POSITION_COLUMNS if name in columns]
    wanted += ["pose_Tz"] if "pose_Tz" in columns else []
    face = _chosen_face(text, columns, face_id, source)
    times, rows, positions, tracked = [], [], [], []
    for number, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) < len(header):
            raise StructfaceError(f"row has {len(row)} cells, the header {len(header)}",
                                  source=source, line=number)
        if face is not None and int(float(row[columns["face_id"]])) != face:
            continue
        try:
            t = float(row[columns["timestamp"]])
            values = [float(row[i]) for _, i in au_columns]
            position = [float(row[columns[name]]) for name in wanted]
            ok = float(row[columns["success"]]) >= 0.5 if "success" in columns else True
        except ValueError as exc:
            raise StructfaceError(f"not a number: {exc}", source=source, line=number) from None
        if not math.isfinite(t) or t < 0 or (times and t <= times[-1]):
            raise StructfaceError("timestamps must be finite and increase", source=source,
                                  line=number, value=t)
        if t > MAX_SECONDS:
            raise StructfaceError(f"timestamps run to at most {MAX_SECONDS:g} s (an AU script's "
                                  "longest)", source=source, line=number, value=t)
        if ok and not all(math.isfinite(v) and 0.0 <= v <= au_scale + 1e-6 for v in values):
            raise StructfaceError(f"AU intensities must be from 0 to {au_scale:g}",
                                  source=source, line=number, value=row)
        if ok and not all(math.isfinite(v) for v in position):
            raise StructfaceError("head pose and gaze must be finite numbers", source=source,
                                  line=number, value=row)
        times.append(t)
        rows.append(values)
        positions.append(position)
        tracked.append(ok)
    if len(times) < 2:
        raise StructfaceError("an OpenFace CSV needs two rows or more", source=source)
    if not any(tracked):
        raise StructfaceError("the tracker lost the face in every frame (success 0)",
                              source=source)
    data = _recovered(np.array(rows, dtype=float), tracked, on_lost) / au_scale
    positions = _recovered(np.array(positions, dtype=float).reshape(len(times), -1), tracked,
                           on_lost)
    times = np.array(times) - (0.0 if keep_time else times[0])
    events = []
    for k, (au, _) in enumerate(au_columns):
        curve = np.clip(data[:, k], 0.0, 1.0)
        if au == 45:
            floor = min(float(np.percentile(curve, 20)), BLINK_DEADBAND / au_scale)
            curve = np.clip((curve - floor) / (1.0 - floor), 0.0, 1.0) if floor < 1 else 0 * curve
        if au not in catalog.aus or not curve.any():
            continue
        events.append(curve_event(au, None, "openface", times, on_letters(curve, catalog)))
    if wanted:
        events += _position_events({n: i for i, n in enumerate(wanted)}, positions,
                                   list(times), catalog)
    _warn_if_lower_scale(data, tracked, au_scale, source)
    lost = len(tracked) - sum(tracked)
    if lost:
        treated = "held at the last tracked frame" if on_lost == "hold" else \
            "eased to the neutral face"
        warnings.warn(StructfaceWarning(f"{source}: the tracker lost the face in {lost} of "
                                        f"{len(tracked)} frames (success 0): {treated}"))
    # each row is one frame: the script lasts to the end of the last one, so that a file of N
    # rows at a steady rate animates as N frames at that rate
    step = float(np.median(np.diff(times)))
    return AUScript(tuple(events), float(times[-1]) + step, 0)


# a file of this many AU columns or more whose tracked intensities never pass this share of
# the scale's top, but reach it within 2%, reads as written on a lower scale (FACSvatar's
# cleaned OpenFace files clip at 1); a hand-made file of a column or two is not suspected
LOW_SCALE_SHARE = 0.2
LOW_SCALE_COLUMNS = 5


def _warn_if_lower_scale(data: np.ndarray, tracked, au_scale: float, source: str) -> None:
    """One warning where every AU stays at or under LOW_SCALE_SHARE of the scale and some AU
    reaches it: most likely a file rescaled to 0-1 read on OpenFace's 0-5."""
    top = float(data[np.asarray(tracked)].max()) * au_scale
    low = LOW_SCALE_SHARE * au_scale
    if data.shape[1] >= LOW_SCALE_COLUMNS and au_scale > 1.0 and \
            low * 0.98 <= top <= low + 1e-9:
        warnings.warn(StructfaceWarning(
            f"{source}: no AU intensity passes {top:g} of the 0-{au_scale:g} scale: if the file "
            f"holds 0-{top:g} (a rescaled OpenFace file), give --au-scale {top:g}"))


def _chosen_face(text: str, columns, face_id, source: str) -> int | None:
    """The face whose rows to read: ``face_id``, or the one in the most rows; None where the
    file has no face_id column (one face). A first pass over the rows, reading that column."""
    if "face_id" not in columns:
        if face_id not in (None, 0):
            raise StructfaceError("the file has no face_id column: one face, 0", source=source,
                                  value=face_id)
        return None
    from collections import Counter

    index, counts = columns["face_id"], Counter()
    rows = _rows(csv.reader(io.StringIO(text)), source)
    next(rows)
    for number, row in enumerate(rows, start=2):
        if len(row) <= index or not row[index].strip():
            continue                         # blank or short: the second pass says so
        try:
            counts[int(float(row[index]))] += 1
        except (ValueError, OverflowError):
            raise StructfaceError("face_id is not a whole number", source=source, line=number,
                                  value=row[index]) from None
    if face_id is None:
        return counts.most_common(1)[0][0] if counts else None
    if face_id not in counts:
        raise StructfaceError(f"no face {face_id} in the file (its faces: "
                              f"{', '.join(map(str, sorted(counts)))})", source=source,
                              value=face_id)
    return face_id


def _recovered(values: np.ndarray, tracked, on_lost: str) -> np.ndarray:
    """Lost frames' values: the last tracked frame's (the first tracked one's before it), or
    0 for the neutral face."""
    out = values.copy()
    good = np.flatnonzero(tracked)
    if on_lost == "neutral":
        out[~np.asarray(tracked)] = 0.0
        return out
    last = np.maximum.accumulate(np.where(tracked, np.arange(len(tracked)), -1))
    source = np.where(last < 0, good[0], last)
    return out[source]


def write_openface(path: Path, times: np.ndarray, values: dict, catalog) -> None:
    """AU curves in OpenFace 2's column layout (frame, face_id, timestamp, confidence, success,
    gaze angles, head pose, AUxx_r ..., AUxx_c ...); bilateral and one-sided channels of an AU
    are combined by maximum, and AU51-58 and 61-64 become the pose and gaze columns."""
    combined = {}
    for (au, _side), curve in values.items():
        combined[au] = np.maximum(combined.get(au, 0.0), curve)
    zero = np.zeros(len(times))

    def amount(au):
        return _to_amount(catalog, au, combined.get(au, zero)) if au in combined else zero

    angles = {name: np.radians(amount(positive) - amount(negative))
              for name, positive, negative in POSITION_COLUMNS}
    depth = REFERENCE_TZ - amount(57) + amount(58)
    header = ["frame", "face_id", "timestamp", "confidence", "success", "gaze_angle_x",
              "gaze_angle_y", "pose_Tx", "pose_Ty", "pose_Tz", "pose_Rx", "pose_Ry", "pose_Rz"]
    header += [f"AU{a:02d}_r" for a in R_AUS] + [f"AU{a:02d}_c" for a in C_AUS]
    scale = {a: on_five(combined.get(a, zero), catalog) for a in R_AUS}
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    for i, t in enumerate(times):
        pose = [f"{angles['gaze_angle_x'][i]:.5f}", f"{angles['gaze_angle_y'][i]:.5f}",
                "0.0", "0.0", f"{depth[i]:.3f}", f"{angles['pose_Rx'][i]:.5f}",
                f"{angles['pose_Ry'][i]:.5f}", f"{angles['pose_Rz'][i]:.5f}"]
        r = [f"{scale[a][i]:.3f}" for a in R_AUS]
        c = [f"{1 if combined.get(a, zero)[i] >= 0.2 else 0}" for a in C_AUS]
        writer.writerow([i + 1, 0, f"{t:.4f}", "0.98", 1, *pose, *r, *c])
    with atomic_output(Path(path), "w") as handle:
        handle.write(out.getvalue())


def _read(path: Path, *, catalog, on_lost: str = "hold", face_id: int | None = None,
          keep_time: bool = False, au_scale: float = SCALE):
    """An OpenFace CSV, or an ARKit capture's (Live Link Face, MediaPipe), by its header."""
    from structface.exchange import arkit
    from structface.yamlio import read_text

    text = read_text(path)
    first = next(csv.reader(io.StringIO(text)), [])
    if arkit.is_capture(first):
        return arkit.parse_capture(text, catalog, source=str(path), keep_time=keep_time)
    return parse_openface(text, catalog, source=str(path), on_lost=on_lost, face_id=face_id,
                          keep_time=keep_time, au_scale=au_scale)


def _write(path: Path, script, *, catalog, fps: float, **_options) -> None:
    """A script's AU curves sampled at ``fps``."""
    from structface.animate.timeline import frame_times
    times = frame_times(script.duration, fps)
    write_openface(path, times, script.values(times), catalog)


FORMATS = (Format("openface", (".csv",), "script",
                  "OpenFace 2 AU curves (intensities, head pose, gaze); read: ARKit captures "
                  "too (Live Link Face, MediaPipe blend shapes)", read=_read,
                  write=_write),)
