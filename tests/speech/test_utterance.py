"""Utterances, phones and words (speech.utterance)."""

from hypothesis import given, settings
from hypothesis import strategies as st

from structface.speech.utterance import Word, word_finder


@st.composite
def timed_words(draw):
    gaps = draw(st.lists(st.tuples(st.floats(0.0, 0.5), st.floats(0.01, 0.6)), max_size=30))
    words, t = [], 0.0
    for gap, length in gaps:
        t += gap
        words.append(Word("w", t, t + length, False, ""))
        t += length
    return words


@settings(max_examples=200, deadline=None)
@given(timed_words(), st.lists(st.floats(-1.0, 30.0), max_size=40),
       st.sampled_from([0.0, 1e-4, 1e-3]))
def test_the_word_a_time_falls_in_is_found_by_bisection_as_by_scanning(words, times, tolerance):
    """Scanning every word for every phone took 23-29 s for 14,000 phones; bisecting must
    find what the scan found."""
    find = word_finder(words, tolerance)
    for time in times + [w.start for w in words] + [w.end for w in words]:
        scanned = next((i for i, w in enumerate(words)
                        if w.start - tolerance <= time < w.end), -1)
        assert find(time) == scanned, time
