"""The format registry (exchange): one module per format."""

from __future__ import annotations

import json
import sys
import textwrap

import pytest

from structface import api, exchange
from structface.cli import EXIT_INPUT, main
from structface.errors import StructfaceError

from conftest import EXAMPLE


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
