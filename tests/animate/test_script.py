"""AU scripts (animate.script): envelopes and channels."""

import json

import numpy as np

from structface.animate.script import parse_script

from conftest import SCRIPT


def test_envelopes_and_channels(model):
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    values = script.values(np.array([0.0, 0.3, 0.8, 1.5, 2.6, 3.0]))
    assert np.allclose(values[(12, None)], [0, 0, 0.8, 0.8, 0, 0])
    assert values[(1, "L")][4] == 0 and 0 < values[(1, "L")][3] < 0.6
    terms = script.terms_at(1.5)
    assert {(t.au, t.side) for t in terms} >= {(12, None), (6, None), (1, "L")}
