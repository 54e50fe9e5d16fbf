"""The script JSON (exchange.script): round trip and the errors it names."""

import json

import pytest

from structface.animate.script import parse_script
from structface.errors import StructfaceError

from conftest import SCRIPT


def test_script_json_round_trip(model):
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    again = parse_script(json.dumps(script.to_json()), model.aus, source="again")
    assert again == script
    assert again.seed == 7 and again.events[2].source == "rule"


@pytest.mark.parametrize("change,fragment", [
    (lambda e: e.update(au=99), "AU99"),
    (lambda e: e.update(start=float("nan")), "time in seconds"),
    (lambda e: e.update(apex=0.1), "start <= apex"),
    (lambda e: e.update(intensity=1.5), "from 0 to 1"),
    (lambda e: e.update(side="X"), "side"),
    (lambda e: e.update(colour="red"), "unknown key"),
    (lambda e: e.pop("end"), "needs end"),
])
def test_bad_events_name_their_line(model, change, fragment):
    data = json.loads(json.dumps(SCRIPT))
    change(data["events"][1])
    text = json.dumps(data, indent=1)
    with pytest.raises(StructfaceError) as info:
        parse_script(text, model.aus, source="s.json")
    assert fragment in str(info.value)
    line = info.value.line
    assert line is not None and '"au": ' in "\n".join(text.splitlines()[line - 1:line + 1])


def test_unsorted_keyframes_are_refused(model):
    data = json.loads(json.dumps(SCRIPT))
    data["events"][2]["keyframes"] = [[1.0, 0.2], [0.5, 0.3]]
    with pytest.raises(StructfaceError, match="must increase"):
        parse_script(json.dumps(data), model.aus, source="s")
