"""Rhubarb Lip Sync's mouth cues from an AU script, as TSV and as JSON.

Rhubarb Lip Sync (Daniel Wolf, github.com/DanielSWolf/rhubarb-lip-sync) drives 2D mouths with
nine drawn shapes; many game and animation tools read its files. Its documentation ("Output
formats", "Mouth shapes") fixes both: times in seconds, multiples of 0.01; the TSV holds a line
per cue (start, tab, shape), the first at 0.00 and a last line at the duration with a closed
mouth; the JSON holds ``metadata`` (``soundFile``, ``duration``) and ``mouthCues``, contiguous
``{start, end, value}`` from 0 to the duration. The shapes: A lips closed (M, B, P); B lips
slightly parted, teeth closed (most consonants, EE); C mid-open (EH, AE); D wide open (AH);
E slightly rounded (AW, ER); F rounded and pushed forward (OO, W); G upper teeth on the lower
lip (F, V); H tongue raised behind the teeth (long L; nothing in FACS shows it, so never
written); X idle, for pauses.

A script's mouth is read every 0.01 s from its AU curves: the jaw (AU26, 27), the lips parted
(25), rounded (18, 22), pressed or sucked in (23, 24, 28) and the lower lip tucked under the
upper teeth (28B, as the labiodental viseme has it). The thresholds are [design], set so that
each viseme cluster of ``data/visemes.yaml`` at normal speech rate gives the shape Rhubarb's
documentation names for its sounds.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from structface.exchange import Format
from structface.atomic import atomic_output

STEP = 0.01            # s: Rhubarb's times are multiples of 0.01 s
SHORTEST = 0.02        # s: a cue shorter than this joins the one before it (no flicker)
TUCKED = 0.25          # 28B: the lower lip under the upper teeth (G)
PARTED = 0.15          # 25 or the jaw below this: the lips are together (A or X)
CLOSED = 0.2           # 23, 24 or 28 at this or more on closed lips: talking (A), not idle (X)
ROUNDED = 0.3          # 18 or 22: rounded (E), pushed forward (F) where the jaw is under...
PUCKERED = (0.4, 0.3)  # ... 18 or 22 at least the first and the jaw under the second
WIDE, MID = 0.5, 0.33  # the jaw: wide open (D), mid-open (C); less is B


def _au(values: dict, au: int, sides=(None, "L", "R", "T", "B")) -> np.ndarray:
    """An AU's strongest channel among ``sides`` (zeros where the script has none)."""
    curves = [curve for (code, side), curve in values.items() if code == au and side in sides]
    return np.max(curves, axis=0) if curves else 0.0


def mouth_shapes(values: dict) -> np.ndarray:
    """Rhubarb's shape (a letter) for each sample of AU curves ``values`` (channel ->
    intensities, as ``AUScript.values`` gives them)."""
    n = len(next(iter(values.values()))) if values else 0
    jaw = np.maximum(_au(values, 26), _au(values, 27)) + np.zeros(n)
    parted = np.maximum(_au(values, 25), jaw)
    rounded = np.maximum(_au(values, 18), _au(values, 22)) + np.zeros(n)
    closed = np.maximum.reduce([_au(values, 23) + np.zeros(n), _au(values, 24) + np.zeros(n),
                                _au(values, 28, (None, "L", "R")) + np.zeros(n)])
    tucked = _au(values, 28, ("B",)) + np.zeros(n)
    return np.select(
        [tucked >= TUCKED, (parted < PARTED) & (closed >= CLOSED), parted < PARTED,
         (rounded >= PUCKERED[0]) & (jaw < PUCKERED[1]), rounded >= ROUNDED, jaw >= WIDE,
         jaw >= MID],
        ["G", "A", "X", "F", "E", "D", "C"], "B")


def _duration(script) -> float:
    """The script's length truncated to a multiple of 0.01 s, as Rhubarb writes it."""
    return math.floor(script.duration / STEP + 1e-6) * STEP


def mouth_cues(script) -> list[tuple[float, float, str]]:
    """Contiguous (start, end, shape) from 0 to the script's duration."""
    duration = _duration(script)
    count = int(round(duration / STEP))
    if count == 0:
        return [(0.0, duration, "X")]
    shapes = mouth_shapes(script.values((np.arange(count) + 0.5) * STEP))
    starts = [0] + [i for i in range(1, count) if shapes[i] != shapes[i - 1]]
    cues = []
    for first, after in zip(starts, starts[1:] + [count]):
        if cues and (after - first) * STEP < SHORTEST - 1e-9:
            cues[-1][1] = after                     # too short to show: the cue before holds
        elif cues and cues[-1][2] == shapes[first]:
            cues[-1][1] = after
        else:
            cues.append([first, after, str(shapes[first])])
    return [(round(a * STEP, 2), round(b * STEP, 2), shape) for a, b, shape in cues]


def _write_tsv(path: Path, script, **_options) -> None:
    lines = [f"{start:.2f}\t{shape}" for start, _end, shape in mouth_cues(script)]
    lines.append(f"{_duration(script):.2f}\tX")
    with atomic_output(path, "w") as handle:
        handle.write("\n".join(lines) + "\n")


def _write_json(path: Path, script, **_options) -> None:
    cues = [{"start": start, "end": end, "value": shape} for start, end, shape in
            mouth_cues(script)]
    body = {"metadata": {"soundFile": script.audio or "", "duration": round(_duration(script), 2)},
            "mouthCues": cues}
    with atomic_output(path, "w") as handle:
        handle.write(json.dumps(body, indent=2) + "\n")


FORMATS = (
    Format("rhubarb-tsv", (".tsv",), "script", "Rhubarb Lip Sync mouth cues", write=_write_tsv),
    Format("rhubarb-json", (".rhubarb.json",), "script", "Rhubarb Lip Sync mouth cues as JSON",
           write=_write_json),
)
