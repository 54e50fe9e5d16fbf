"""AU scripts (animate.script): envelopes and channels."""

import json

import numpy as np

from structface.animate.script import parse_script

SCRIPT = {
    "format": "structface-script/1", "duration": 3.0, "seed": 7,
    "events": [
        {"au": 12, "side": None, "intensity": 0.8, "start": 0.3, "apex": 0.8, "release": 2.0,
         "end": 2.6, "source": "user"},
        {"au": 6, "side": None, "intensity": 0.5, "start": 0.4, "apex": 0.9, "release": 1.9,
         "end": 2.5, "source": "user"},
        {"au": 1, "side": "L", "keyframes": [[0.0, 0.0], [1.2, 0.6], [1.6, 0.0]], "source": "rule"},
        {"au": 45, "side": None, "intensity": 1.0, "start": 1.0, "apex": 1.08, "release": 1.12,
         "end": 1.3, "source": "user"},
        {"au": 26, "side": None, "intensity": 0.6, "start": 2.0, "apex": 2.3, "release": 2.6,
         "end": 2.9, "source": "user"},
    ],
}


def test_envelopes_and_channels(model):
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    values = script.values(np.array([0.0, 0.3, 0.8, 1.5, 2.6, 3.0]))
    assert np.allclose(values[(12, None)], [0, 0, 0.8, 0.8, 0, 0])
    assert values[(1, "L")][4] == 0 and 0 < values[(1, "L")][3] < 0.6
    terms = script.terms_at(1.5)
    assert {(t.au, t.side) for t in terms} >= {(12, None), (6, None), (1, "L")}
