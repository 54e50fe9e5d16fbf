"""AU scripts (animate.script): envelopes and channels, events by the line, their bounds."""

import json

import numpy as np
import pytest

from structface.animate.script import parse_script
from structface.errors import StructfaceError

from conftest import SCRIPT, growth


def test_envelopes_and_channels(model):
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    values = script.values(np.array([0.0, 0.3, 0.8, 1.5, 2.6, 3.0]))
    assert np.allclose(values[(12, None)], [0, 0, 0.8, 0.8, 0, 0])
    assert values[(1, "L")][4] == 0 and 0 < values[(1, "L")][3] < 0.6
    terms = script.terms_at(1.5)
    assert {(t.au, t.side) for t in terms} >= {(12, None), (6, None), (1, "L")}


def _events_text(count: int) -> str:
    events = [{"au": 12, "side": None, "intensity": 0.5, "start": i * 0.01,
               "apex": i * 0.01 + 0.003, "release": i * 0.01 + 0.006, "end": i * 0.01 + 0.009,
               "source": "user"} for i in range(count)]
    return json.dumps({"format": "structface-script/1", "duration": 3600, "events": events},
                      indent=1)


def test_finding_the_events_lines_is_linear_in_their_number():
    """Each event's line was counted from the top of the file: 250,000 events took 20 s.
    Timed at n and 4n: linear is about 4x, the old count 16x."""
    from structface.animate.script import _item_lines
    assert growth(lambda text: _item_lines(text, "events"), _events_text, 5000) < 8


def test_a_script_of_too_many_events_is_refused(model):
    text = '{"format": "structface-script/1", "duration": 1, "events": [' + "{}, " * 200_000 \
        + "{}]}"
    with pytest.raises(StructfaceError, match="200,001 events; a script has at most 200,000"):
        parse_script(text, model.aus, source="s.json")
