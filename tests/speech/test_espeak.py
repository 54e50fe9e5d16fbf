"""The espeak-ng front end (speech.espeak)."""

import numpy as np
import pytest

from structface.api import say

JULIA = "Julia prefers popcorn."


@pytest.fixture(scope="module", params=["normal", "slow"])
def julia(request):
    utterance, script = say(text=JULIA, rate=request.param, seed=3)
    return utterance, script


def test_espeak_gives_phonemes_words_stress_and_audio(julia):
    utterance, _ = julia
    assert [w.text for w in utterance.words] == ["Julia", "prefers", "popcorn"]
    assert utterance.words[-1].punctuation == "."
    symbols = [p.symbol for p in utterance.phones]
    assert symbols.count("p") == 3
    assert any(p.stress == 1 for p in utterance.phones)
    assert len(utterance.audio) / utterance.rate == pytest.approx(utterance.duration)
    assert np.isfinite(utterance.f0).sum() > 20
    starts = [p.start for p in utterance.phones]
    assert starts == sorted(starts)


def test_slow_speech_takes_longer():
    normal, _ = say(text=JULIA, rate="normal")
    slow, _ = say(text=JULIA, rate="slow")
    assert slow.duration > normal.duration * 1.15
