"""The behaviour rules (behaviour.rules): lips, brows, blinks, emotions."""

import numpy as np
import pytest

from structface.api import say
from structface.errors import StructfaceError
from structface.model.tables import tables

JULIA = "Julia prefers popcorn."


@pytest.fixture(scope="module", params=["normal", "slow"])
def julia(request):
    utterance, script = say(text=JULIA, rate=request.param, seed=3)
    return utterance, script


def _values(script, times):
    values = script.values(times)
    return lambda au: values.get((au, None), np.zeros(len(times)))


def test_lips_close_for_each_p_from_the_closure_silence(julia):
    utterance, script = julia
    times = np.arange(0.0, utterance.duration, 0.002)
    value = _values(script, times)
    press, part = value(24), value(25)
    for p in [p for p in utterance.phones if p.symbol == "p"]:
        before = (times > p.start - 0.03) & (times < p.start - 0.005)
        assert press[before].min() > 0.3, p          # closed in the closure before the burst
        assert part[before].max() < 0.1, p           # and not parted
        # the closure begins before the burst, not at it
        rising = times[(press > 0.2) & (times <= p.start) & (times > p.start - 0.3)]
        assert rising.min() < p.start - 0.03


def test_brows_rise_on_the_accented_words(julia):
    utterance, script = julia
    accented = [w for w in utterance.words if w.accented]
    assert accented
    flashes = [e for e in script.events if e.source == "rule:brows:accent" and e.au in (1, 2)]
    for word in accented:
        assert any(word.start - 0.05 <= e.apex <= word.end for e in flashes), word


def test_blinks_occur_at_the_pause():
    utterance, script = say(text="Well, Julia prefers popcorn.", seed=1)
    assert utterance.pauses
    blinks = [e for e in script.events if e.au == 45]
    for start, end in utterance.pauses:
        assert any(start - 0.05 <= b.start <= end + 0.1 for b in blinks)
    assert any(b.source == "rule:blink:phrase-end" for b in blinks)
    starts = sorted(b.start for b in blinks)
    assert all(b - a >= 0.69 for a, b in zip(starts, starts[1:]))


def test_every_event_names_its_rule_and_the_seed_is_kept(julia):
    _, script = julia
    assert all(e.source.startswith("rule:") for e in script.events)
    again = say(text=JULIA, rate=script.meta["speech_rate"], seed=3)[1]
    assert again.to_json() == script.to_json()
    other = say(text=JULIA, rate=script.meta["speech_rate"], seed=4)[1]
    assert other.to_json() != script.to_json()


def test_the_six_emotions_each_give_a_different_face(model):
    from structface import api
    from structface.solve.ual import initialise, resolve
    homes, pivots = api.face_frame(model)
    states = {}
    for emotion in tables().emotions[1:]:
        utterance, script = say(text=JULIA, emotion=emotion)
        mid = utterance.duration / 2
        actions, _ = initialise(script.terms_at(mid), regions=model.regions,
                                macros=model.macros, catalog=model.aus)
        states[emotion] = resolve(actions, regions=model.regions, homes=homes,
                                  pivots=pivots).displacement
    names = list(states)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            assert np.abs(states[a] - states[b]).max() > 1.5, (a, b)


def test_sad_faces_move_less_and_slower_frightened_ones_faster():
    sad = say(text=JULIA, emotion="sadness")[1]
    fear = say(text=JULIA, emotion="fear")[1]
    onset = lambda s: np.mean([e.apex - e.start for e in s.events
                               if e.source.startswith("rule:emotion") and not e.keyframes])
    assert onset(sad) > onset(fear)
    sizes = lambda s: max((e.intensity for e in s.events if e.source == "rule:brows:accent"),
                          default=0.0)
    assert sizes(sad) < sizes(fear)


def test_emotion_blends_mix_the_tables():
    from structface.model.tables import tables
    blend = tables().emotion("happiness:0.5+surprise:0.5")
    happy, surprised = tables().emotion("happiness"), tables().emotion("surprise")
    assert blend["aus"][12] == pytest.approx(0.5 * happy["aus"][12])
    assert blend["aus"][1] == pytest.approx(0.5 * surprised["aus"][1])
    assert blend["speed"] == pytest.approx(0.5 * (happy["speed"] + surprised["speed"]))
    weak = tables().emotion("sadness:0.4")
    assert weak["aus"][15] == pytest.approx(0.4 * tables().emotion("sadness")["aus"][15])
    with pytest.raises(StructfaceError, match="unknown emotion"):
        tables().emotion("happiness:0.5+boredom:0.5")
    with pytest.raises(StructfaceError, match="weight"):
        tables().emotion("happiness:2")
