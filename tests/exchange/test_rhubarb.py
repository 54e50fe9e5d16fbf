"""Rhubarb Lip Sync mouth cues (exchange.rhubarb)."""

from __future__ import annotations

import json
from pathlib import Path

from structface.cli import main

from conftest import EXAMPLE

SHAPES = set("ABCDEFGHX")


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def _tsv(path: Path) -> list[tuple[float, str]]:
    rows = []
    for line in path.read_text().splitlines():
        time, shape = line.split("\t")
        rows.append((float(time), shape))
    return rows


def test_rhubarb_tsv_of_speech_follows_rhubarbs_layout_and_the_lips(tmp_path, capsys):
    """`say` to .tsv: Rhubarb's layout (a first line at 0.00, times rising in 0.01 s steps, a
    last line at the duration, closed), and the shapes where the lips are: closed (A) for p,
    the lower lip under the teeth (G) for f and v, rounded (E, F) for oo."""
    out = tmp_path / "x.tsv"
    code, _, err = run(capsys, "say", "Five pop tunes, Sue.", "-o", str(out),
                       "--script-out", str(tmp_path / "x.json"))
    assert code == 0, err
    rows = _tsv(out)
    duration = json.loads((tmp_path / "x.json").read_text())["duration"]
    assert rows[0][0] == 0.0 and rows[0][1] == "X"
    assert rows[-1] == (int(duration * 100) / 100, "X")
    times = [t for t, _ in rows]
    assert all(b > a for a, b in zip(times[:-2], times[1:-1]))
    assert all(abs(t * 100 - round(t * 100)) < 1e-6 for t in times)
    shapes = [s for _, s in rows]
    assert set(shapes) <= SHAPES
    assert {"A", "G"} <= set(shapes) and {"E", "F"} & set(shapes)
    assert all(a != b for a, b in zip(shapes[:-2], shapes[1:-1]))      # runs are merged


def test_rhubarb_json_of_an_animated_script_is_contiguous(tmp_path, capsys):
    out = tmp_path / "x.rhubarb.json"
    code, _, err = run(capsys, "animate", str(EXAMPLE), "-o", str(out))
    assert code == 0, err
    body = json.loads(out.read_text())
    cues = body["mouthCues"]
    assert cues[0]["start"] == 0.0 and cues[-1]["end"] == body["metadata"]["duration"]
    assert all(a["end"] == b["start"] for a, b in zip(cues, cues[1:]))
    assert {c["value"] for c in cues} <= SHAPES
    # the example smiles (12) with closed lips, then drops the jaw (26 at 0.4) about 2.4 s
    at = lambda t: next(c["value"] for c in cues if c["start"] <= t < c["end"])
    assert at(1.0) == "X" and at(2.4) == "C" and at(2.95) == "X"
