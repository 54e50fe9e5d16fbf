"""BML (exchange.bml)."""

import pytest

from structface import exchange
from structface.errors import StructfaceError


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
