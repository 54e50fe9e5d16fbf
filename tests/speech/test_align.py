"""Aligning a recording to its transcript (speech.align)."""

import numpy as np

from structface.speech.front import from_text


def test_a_recording_aligned_to_its_transcript():
    from structface.speech.align import align
    text = "Julia prefers popcorn, but her brother likes peanuts."
    recorded = from_text(text, rate=120, pitch=35, pitch_range=70)   # another voice, slower
    phones, words = align(text, recorded.audio, recorded.rate)
    assert [w.text for w in words] == [w.text for w in recorded.words]
    for true, found in zip(recorded.words, words):
        assert abs(true.start - found.start) < 0.06
    errors = [abs(a.start - b.start) for a, b in zip(recorded.phones, phones)]
    assert np.median(errors) < 0.03
