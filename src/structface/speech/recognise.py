"""Lip sync from a recording alone, as Rhubarb Lip Sync does it: the recording's phones
recognised offline by PocketSphinx's phone decoder (its US English acoustic model and phone
language model ship in its wheel), without a transcript or an alignment.

The phones are ARPAbet; their runs between silences stand for words (the behaviour rules time
blinks, brows and nods to words and accents; a recognised phone string has no word
boundaries of its own). Recognition is approximate: a phone is often a neighbour of the one
said, which the viseme clusters mostly absorb (the share of 10-ms frames whose mouth shape
agrees with the aligned transcript's is measured in tests/speech/test_recognise.py: 0.72 and
0.74, Cohen's kappa 0.41 and 0.43). The decoder is not bound to English words, so it serves
other languages' speech too, less well: on espeak-ng's own German, French and Spanish speech,
with its phone timings as the truth, kappa 0.21, 0.05 and 0.18 (English 0.36). Rules from
Praat's intensity and formants alone (closures at intensity dips, rounding at low F2, the
rest open) scored kappa 0.0-0.11 on the recordings above, and are not used; a learned
classifier of the mouth (``speech.acoustic``) checks these phones instead (``refine``).
"""

from __future__ import annotations

import os

import numpy as np

from structface.errors import StructfaceError
from structface.speech.utterance import Phone, Word, heard_words

RATE = 16_000                     # the acoustic model's sample rate
FRAME_S = 0.01
# PocketSphinx's silence and filler labels
SILENT = {"SIL", "+NSN+", "+SPN+", "+BREATH+", "+COUGH+", "+NOISE+", "+SMACK+", "+UH+", "+UM+"}
MIN_WORD_GAP_S = 0.12             # a silence this long ends a pseudo-word
# the phone language model's weight: of 1, 2, 4 and 6 on MFA's two test recordings, 4 gave
# the most frames of the aligned transcript's mouth shape (0.72 and 0.74; 2: 0.51 and 0.73;
# 6: 0.79 and 0.67); the phone insertion penalty made no difference
LANGUAGE_WEIGHT = 4.0


def recognise(audio: np.ndarray, rate: int) -> tuple[list[Phone], list[Word]]:
    """The phones PocketSphinx hears in int16 mono ``audio`` at ``rate`` Hz, and the runs of
    them between silences as words."""
    try:
        from pocketsphinx import Decoder, get_model_path
    except ImportError:                         # pragma: no cover - a dependency
        raise StructfaceError("lip sync from audio alone needs the pocketsphinx package") \
            from None
    samples = _at_model_rate(audio, rate)
    model = os.path.join(get_model_path(), "en-us")
    decoder = Decoder(hmm=os.path.join(model, "en-us"),
                      allphone=os.path.join(model, "en-us-phone.lm.bin"), lw=LANGUAGE_WEIGHT,
                      beam=1e-20, pbeam=1e-20, samprate=RATE, loglevel="FATAL")
    decoder.start_utt()
    decoder.process_raw(samples.astype("<i2").tobytes(), full_utt=True)
    decoder.end_utt()
    segments = [(s.word, s.start_frame * FRAME_S, (s.end_frame + 1) * FRAME_S)
                for s in decoder.seg()]
    return heard_words(segments, silent=lambda label: label in SILENT, phoneset="arpabet",
                       rest="sil", min_gap=MIN_WORD_GAP_S)


def _at_model_rate(audio: np.ndarray, rate: int) -> np.ndarray:
    """The samples resampled to the acoustic model's 16 kHz."""
    from structface.exchange.wav import resampled_int16
    return resampled_int16(audio, rate, RATE)
