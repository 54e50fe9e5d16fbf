"""BML (exchange.bml)."""

import pytest

from structface import exchange
from structface.errors import StructfaceError

from conftest import growth


def test_bml_face_facs(tmp_path, model):
    (tmp_path / "b.xml").write_text(
        '<bml id="b1" xmlns="http://www.bml-initiative.org/bml/bml-1.0">'
        '<faceFacs id="f1" au="12" side="LEFT" amount="0.6" start="0.2" attackPeak="0.6" '
        'relax="1.8" end="2.4"/><faceFacs id="f2" au="1" start="0" end="1"/></bml>')
    script = exchange.read(tmp_path / "b.xml", "script", catalog=model.aus)
    assert [(e.au, e.side, e.intensity) for e in script.events] == [(12, "L", 0.6), (1, None, 1.0)]
    assert script.events[0].apex == 0.6 and script.events[0].source == "bml:f1"
    (tmp_path / "bad.xml").write_text("<bml><faceFacs au='12' end='x'/></bml>")
    with pytest.raises(StructfaceError, match="must be a number"):
        exchange.read(tmp_path / "bad.xml", "script", catalog=model.aus)


def test_reading_bml_is_linear_in_its_events(tmp_path, model):
    def made(events):
        body = "".join(f'<faceFacs id="f{i}" au="12" start="{i * 0.1:.2f}" '
                       f'end="{i * 0.1 + 0.08:.2f}"/>\n' for i in range(events))
        path = tmp_path / f"b{events}.bml"
        path.write_text('<bml id="b" xmlns="http://www.bml-initiative.org/bml/bml-1.0">\n'
                        f"{body}</bml>\n")
        return path
    assert growth(lambda p: exchange.read(p, "script", catalog=model.aus), made, 1500) < 8
