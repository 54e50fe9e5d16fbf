"""The format registry (``structface.exchange``): one table of what is read and written, chosen
by suffix, and Rhubarb Lip Sync's mouth cues as the format added through it."""

from __future__ import annotations

import json
import sys
import textwrap
from pathlib import Path

import pytest

from structface import api, exchange
from structface.cli import EXIT_INPUT, main
from structface.errors import StructfaceError

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "smile-and-blink.json"
SHAPES = set("ABCDEFGHX")


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_each_suffix_names_one_format_per_kind_and_direction():
    for mode in ("read", "write"):
        seen = {}
        for f in exchange.supported(mode=mode):
            for suffix in f.suffixes:
                assert (suffix, f.kind) not in seen, (suffix, f.name, seen.get((suffix, f.kind)))
                seen[(suffix, f.kind)] = f.name
    assert exchange.find("x.rhubarb.json").name == "rhubarb-json"     # the longest suffix wins
    assert exchange.find("x.JSON").name == "script"


def test_an_unknown_suffix_is_refused_listing_what_is_supported(tmp_path, capsys):
    with pytest.raises(StructfaceError) as err:
        exchange.find(tmp_path / "x.avi", ("animation", "script"))
    message = str(err.value)
    assert "x.avi" in message and ".mp4" in message and ".tsv" in message
    assert ".png" not in message                       # not an animation's format
    code, _, err_text = run(capsys, "animate", str(EXAMPLE), "-o", str(tmp_path / "x.avi"))
    assert code == EXIT_INPUT and ".rhubarb.json" in err_text and "Traceback" not in err_text
    assert not list(tmp_path.iterdir())


def test_the_formats_command_lists_the_registry(capsys):
    code, out, _ = run(capsys, "formats", "--json")
    assert code == 0
    listed = {f["name"]: f for f in json.loads(out)}
    assert listed["rhubarb-tsv"]["suffixes"] == [".tsv"] and listed["rhubarb-tsv"]["write"]
    assert listed["openface"]["read"] and listed["openface"]["write"]
    assert set(listed) == {f.name for f in exchange.formats()}


def test_a_format_is_one_module_dropped_into_the_package(tmp_path, monkeypatch):
    """A new module beside the others that declares FORMATS is read and written through the
    registry, the API and the CLI's checks, with nothing else changed."""
    package = tmp_path / "extra"
    package.mkdir()
    (package / "curves.py").write_text(textwrap.dedent('''
        from structface.exchange import Format

        def _write(path, script, **_options):
            path.write_text("\\n".join(f"{e.au} {e.channel}" for e in script.events) + "\\n")

        FORMATS = (Format("curves", (".curves",), "script", "AU events, a line each",
                          write=_write),)
    '''))
    monkeypatch.setattr(exchange, "__path__", list(exchange.__path__) + [str(package)])
    exchange.formats.cache_clear()
    try:
        assert ".curves" in exchange.suffixes("script")
        script = exchange.read(EXAMPLE, "script", catalog=api.load_model().aus)
        api.write(tmp_path / "x.curves", script)
        assert (tmp_path / "x.curves").read_text().splitlines()[0].startswith("12 ")
    finally:
        monkeypatch.undo()
        sys.modules.pop("structface.exchange.curves", None)
        exchange.formats.cache_clear()
    assert ".curves" not in exchange.suffixes("script")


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


def test_a_viseme_key_with_an_intensity_letter_is_refused(data_copy):
    """`28B` in a table reads as AU28 at intensity B (both lips); the lower lip is B28."""
    from structface.model.tables import load_tables
    from structface.model.landmarks import default_path

    path = data_copy / "visemes.yaml"
    path.write_text(default_path("visemes.yaml").read_text().replace("B28: 0.45", "28B: 0.45"))
    with pytest.raises(StructfaceError) as err:
        load_tables(visemes_path=path)
    assert "28B" in str(err.value) and err.value.line is not None
    assert load_tables().clusters["labiodental"].aus["B28"] == 0.45
