"""Lip sync from a recording alone (speech.recognise), measured against the aligned
transcript on MFA's real recordings (tests/fixtures/SOURCES.md)."""

import numpy as np
import pytest

from structface.speech.front import from_audio, from_recording

from conftest import MFA

ROUNDED = {"rounded-vowel", "back-rounded-vowel", "rounded-consonant", "postalveolar"}


def _mouth(phones, times, tables):
    """Each 10-ms frame's mouth: rest, closed (p b m), rounded, or open."""
    out = np.array(["rest"] * len(times), dtype=object)
    for p in phones:
        cluster = tables.cluster_of(p.symbol, p.phoneset)
        name = tables.cluster_name(p.symbol, p.phoneset) or tables.unknown
        kind = "rest" if cluster.silence else "closed" if cluster.closure else \
            "rounded" if name in ROUNDED else "open"
        out[(times >= p.start) & (times < p.end)] = kind
    return out


def _kappa(a, b):
    """Cohen's kappa: agreement beyond what the two labellings' shares give by chance."""
    chance = sum(np.mean(a == c) * np.mean(b == c) for c in set(a) | set(b))
    return (np.mean(a == b) - chance) / (1 - chance)


@pytest.mark.parametrize("audio,grid,floor", [
    ("mfa_michael.flac", "mfa_michael.TextGrid", 0.70),      # measured 0.72, kappa 0.41
    ("acoustic_corpus.wav", "acoustic_corpus.TextGrid", 0.70),   # measured 0.74, kappa 0.43
])
def test_the_heard_phones_give_the_aligned_transcript_s_mouth_most_of_the_time(
        audio, grid, floor, model):
    """The share of speech frames whose mouth shape (rest, closed, rounded, open) from the
    recognised phones is the aligned transcript's. That share is near always answering the
    commonest shape (0.73, 0.72), so Cohen's kappa is the test that the heard phones carry
    the mouth: 0.41 and 0.43 (0 is chance). When the speaker speaks and rests it hears well
    (0.93-0.97 of all frames)."""
    aligned = from_recording(MFA / audio, MFA / grid, tables=model.tables)
    heard = from_audio(MFA / audio)
    times = np.arange(0.0, aligned.duration, 0.01) + 0.005
    a = _mouth(aligned.phones, times, model.tables)
    b = _mouth(heard.phones, times, model.tables)
    speech = a != "rest"
    assert np.mean(a[speech] == b[speech]) >= floor
    assert _kappa(a[speech], b[speech]) >= 0.35
    assert np.mean((a != "rest") == (b != "rest")) >= 0.9
    assert heard.words and all(w.end > w.start for w in heard.words)
