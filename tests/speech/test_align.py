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


def test_a_recording_too_long_to_align_is_refused_before_any_work(tmp_path, capsys):
    """The warping's table holds recording x reference frames: an hour of audio wanted 86 GB.
    A long recording is refused with what to give instead."""
    import wave
    from structface.cli import main
    path = tmp_path / "long.wav"
    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(8000)
        out.writeframes(bytes(2 * 8000 * 700))
    code = main(["say", "--audio", str(path), "--transcript", "hello", "-o",
                 str(tmp_path / "x.json"), "-q"])
    err = capsys.readouterr().err
    assert code == 1 and "too long to align" in err and "TextGrid" in err
    assert not (tmp_path / "x.json").exists()
