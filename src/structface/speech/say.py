"""Say: an utterance (text, or a recording with its TextGrid) and an emotion become an AU script
whose audio is the speech itself."""

from __future__ import annotations

from pathlib import Path

from structface.behaviour.rules import script_for
from structface.behaviour.tables import tables
from structface.errors import StructfaceError
from structface.speech.espeak import RATES
from structface.speech.utterance import padded

EMOTIONS = ("neutral", "happiness", "sadness", "fear", "anger", "surprise", "disgust")
# Silence before and after an utterance, so that its video starts and ends at rest: enough for
# the phrase-end blink (0.27 s, behaviour.yaml), the emotion's release after the last word
# (0.25 s, 0.375 s at sadness's slower pace) and the tissue settling after them (relax_ms up to
# 250). On head-1200 the last frame of "Julia prefers popcorn." lies within 0.5 mm of rest at
# 0.8 s for five of the seven emotions (1.1 for sadness and surprise); 1.4-3.2 mm at 0.6.
DEFAULT_PAD_S = 0.8
MAX_PAD_S = 10.0


def utterance_for(*, text: str | None = None, audio: Path | None = None,
                  textgrid: Path | None = None, transcript: str | None = None,
                  emotion: str = "neutral", rate: str = "normal", phones: str | None = None):
    from structface.speech import front

    voice = tables().emotion(emotion)["voice"]
    if rate not in RATES:
        raise StructfaceError(f"the rate is {', '.join(RATES)}", value=rate)
    if audio is None:
        if textgrid is not None or transcript is not None:
            raise StructfaceError("a textgrid or transcript goes with a recording (audio)")
        if phones is not None:
            raise StructfaceError("a phone set (phones) goes with a textgrid")
        if text is None or not text.strip():
            raise StructfaceError("there is no text to say", value=text)
        words_per_minute = int(round(RATES[rate] * voice["rate"]))
        spoken = front.from_text(text, rate=words_per_minute, pitch=int(voice["pitch"]),
                                 pitch_range=int(voice["range"]))
        return _with_rate(spoken, rate)
    if text:
        raise StructfaceError("give text or a recording (audio), not both")
    if textgrid is not None and transcript is not None:
        raise StructfaceError("give a textgrid or a transcript, not both")
    if transcript is not None:
        if phones is not None:
            raise StructfaceError("a phone set (phones) goes with a textgrid")
        return front.from_transcript(Path(audio), transcript, rate=rate)
    if textgrid is None:
        raise StructfaceError("a recording (audio) needs its textgrid (words and phones) or its "
                              "transcript")
    return front.from_recording(Path(audio), Path(textgrid), rate=rate, phones=phones)


def _with_rate(utterance, rate: str):
    import dataclasses
    return dataclasses.replace(utterance, speech_rate=rate)


def say(*, emotion: str = "neutral", seed: int = 0, audio_name: str | None = None,
        pad: float = DEFAULT_PAD_S, **kwargs):
    """(utterance, script) for text or a recording spoken with an emotion, with ``pad`` seconds
    of silence before and after it (the utterance's audio and times include them; a recording
    named by ``audio_name`` begins ``pad`` seconds into the script)."""
    import math

    tables().emotion(emotion)            # refuses unknown emotions and bad blends first
    if isinstance(pad, bool) or not isinstance(pad, (int, float)) or not math.isfinite(pad) \
            or not 0.0 <= pad <= MAX_PAD_S:
        raise StructfaceError(f"the pad is seconds from 0 to {MAX_PAD_S:g}", value=pad)
    utterance = padded(utterance_for(emotion=emotion, **kwargs), pad, pad)
    script = script_for(utterance, emotion=emotion, seed=seed, audio=audio_name)
    if audio_name:
        import dataclasses
        script = dataclasses.replace(script, audio_offset=float(pad))
    return utterance, script
