"""OpenFace 2 CSV: AU intensity curves (``AU01_r`` ... on FACS's 0-5 scale) with timestamps."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from structface.errors import StructfaceError
from structface.exchange.atomic import atomic_output

# the intensity and presence columns OpenFace 2 writes, in its order
R_AUS = (1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 45)
C_AUS = (1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 28, 45)
SCALE = 5.0                      # OpenFace intensities run 0-5


def parse_openface(text: str, catalog, *, source: str):
    from structface.animate.script import AUEvent, AUScript

    reader = csv.reader(io.StringIO(text))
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
    times, rows = [], []
    for number, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) < len(header):
            raise StructfaceError(f"row has {len(row)} cells, the header {len(header)}",
                                  source=source, line=number)
        try:
            t = float(row[columns["timestamp"]])
            values = [float(row[i]) for _, i in au_columns]
        except ValueError as exc:
            raise StructfaceError(f"not a number: {exc}", source=source, line=number) from None
        if not math.isfinite(t) or t < 0 or (times and t <= times[-1]):
            raise StructfaceError("timestamps must be finite and increase", source=source,
                                  line=number, value=t)
        if not all(math.isfinite(v) and 0.0 <= v <= SCALE + 1e-6 for v in values):
            raise StructfaceError(f"AU intensities must be from 0 to {SCALE:g}", source=source,
                                  line=number, value=row)
        times.append(t)
        rows.append(values)
    if len(times) < 2:
        raise StructfaceError("an OpenFace CSV needs two rows or more", source=source)
    data = np.array(rows) / SCALE
    events = []
    for k, (au, _) in enumerate(au_columns):
        if au not in catalog.aus or not data[:, k].any():
            continue
        events.append(AUEvent(au, None, "openface", keyframes=tuple(
            (float(t), float(min(v, 1.0))) for t, v in zip(times, data[:, k]))))
    return AUScript(tuple(events), float(times[-1]), 0)


def write_openface(path: Path, times: np.ndarray, values: dict) -> None:
    """AU curves in OpenFace 2's column layout (frame, face_id, timestamp, confidence, success,
    AUxx_r ..., AUxx_c ...); bilateral and one-sided channels of an AU are combined by maximum."""
    combined = {}
    for (au, _side), curve in values.items():
        combined[au] = np.maximum(combined.get(au, 0.0), curve)
    header = ["frame", "face_id", "timestamp", "confidence", "success"]
    header += [f"AU{a:02d}_r" for a in R_AUS] + [f"AU{a:02d}_c" for a in C_AUS]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    zero = np.zeros(len(times))
    for i, t in enumerate(times):
        r = [f"{combined.get(a, zero)[i] * SCALE:.2f}" for a in R_AUS]
        c = [f"{1 if combined.get(a, zero)[i] >= 0.2 else 0}" for a in C_AUS]
        writer.writerow([i + 1, 0, f"{t:.3f}", "0.98", 1, *r, *c])
    with atomic_output(Path(path), "w") as handle:
        handle.write(out.getvalue())
