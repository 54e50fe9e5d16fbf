"""The value every speech front end produces."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


# Silence before and after an utterance, so that its video starts and ends at rest: enough for
# the phrase-end blink (0.27 s, behaviour.yaml), the emotion's release after the last word
# (0.25 s, 0.375 s at sadness's slower pace) and the tissue settling after them (relax_ms up to
# 250). On head-1200 the last frame of "Julia prefers popcorn." lies within 0.5 mm of rest at
# 0.8 s for five of the seven emotions (1.1 for sadness and surprise); 1.4-3.2 mm at 0.6.
DEFAULT_PAD_S = 0.8
MAX_PAD_S = 10.0


@dataclass(frozen=True)
class Phone:
    symbol: str            # in its phone set's spelling (model.tables.normalise)
    start: float           # seconds
    end: float
    stress: int = 0        # 0 none, 1 primary, 2 secondary
    word: int = -1         # index into Utterance.words, -1 for pauses
    phoneset: str = "espeak"   # arpabet, ipa, xsampa or espeak


@dataclass(frozen=True)
class Word:
    text: str
    start: float
    end: float
    accented: bool = False
    punctuation: str = ""  # the mark that follows the word (",", ".", "?", "!")


@dataclass(frozen=True)
class Utterance:
    phones: tuple[Phone, ...]
    words: tuple[Word, ...]
    duration: float
    audio: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0, dtype=np.int16))
    rate: int = 22050                                # audio samples per second
    f0_times: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    f0: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))   # Hz, nan unvoiced
    pauses: tuple[tuple[float, float], ...] = ()     # silent stretches inside the utterance
    boundary: str = "L%"                              # the final boundary tone: L% falls, H% rises
    speech_rate: str = "normal"

    def __repr__(self) -> str:
        return (f"<Utterance {self.duration:.2f} s: {len(self.words)} words, "
                f"{len(self.phones)} phones, {len(self.audio)} samples at {self.rate} Hz>")


def word_finder(words, tolerance: float):
    """A function from a time to the index of the first of ``words`` (in time order, not
    overlapping) whose span holds it (its start brought ``tolerance`` earlier), or -1. It
    bisects: scanning every word for every phone took 23-29 s for 14,000 phones."""
    import bisect
    begins = [w.start - tolerance for w in words]
    ends = [w.end for w in words]

    def find(time: float) -> int:
        k = bisect.bisect_right(begins, time)        # words begun by then
        j = bisect.bisect_right(ends, time)          # the first not yet ended
        return j if j < k else -1
    return find


def padded(utterance: Utterance, lead: float, tail: float) -> Utterance:
    """The utterance with ``lead`` seconds of silence before it and ``tail`` after: every time
    moves by ``lead``, the audio gains silent samples at both ends (and the pitch track unvoiced
    frames), and the silences become pauses of the phone list."""
    import dataclasses

    if lead <= 0 and tail <= 0:
        return utterance
    shift = lambda x: x + lead  # noqa: E731
    before = np.zeros(int(round(lead * utterance.rate)), dtype=np.int16)
    after = np.zeros(int(round(tail * utterance.rate)), dtype=np.int16)
    audio = np.concatenate([before, np.asarray(utterance.audio, dtype=np.int16), after])
    duration = utterance.duration + lead + tail
    phones = [dataclasses.replace(p, start=shift(p.start), end=shift(p.end))
              for p in utterance.phones]
    phoneset = phones[0].phoneset if phones else "espeak"
    if lead > 0:
        phones.insert(0, Phone("sil", 0.0, lead, 0, -1, phoneset))
    if tail > 0:
        phones.append(Phone("sil", duration - tail, duration, 0, -1, phoneset))
    words = tuple(dataclasses.replace(w, start=shift(w.start), end=shift(w.end))
                  for w in utterance.words)
    f0_times, f0 = utterance.f0_times, utterance.f0
    if len(f0_times):
        step = float(np.median(np.diff(f0_times))) if len(f0_times) > 1 else 0.01
        head = np.arange(0.0, lead, step)
        tail_times = np.arange(f0_times[-1] + lead + step, duration, step)
        f0_times = np.concatenate([head, f0_times + lead, tail_times])
        f0 = np.concatenate([np.full(len(head), np.nan), f0, np.full(len(tail_times), np.nan)])
    pauses = tuple((shift(a), shift(b)) for a, b in utterance.pauses)
    return dataclasses.replace(utterance, phones=tuple(phones), words=words, duration=duration,
                               audio=audio, f0_times=f0_times, f0=f0, pauses=pauses)


def heard_words(segments, *, silent, phoneset: str, rest: str, symbol=None,
                min_gap: float = 0.12) -> tuple[list[Phone], list[Word]]:
    """Phones and pseudo-words of what a recogniser heard, ``segments`` of (label, start,
    end): runs of labels between silences (``silent(label)``) of ``min_gap`` seconds or more
    are words (written "·"); a shorter silence inside a run is a stop's gap and dropped, one
    between runs a pause phone ``rest``; each label becomes its ``symbol(label)`` (default: as
    it is) in ``phoneset``."""
    symbol = symbol or (lambda label: label)
    words, phones, run = [], [], []

    def close_run():
        if run:
            words.append(Word("·", run[0][1], run[-1][2]))
            for label, start, end in run:
                phones.append(Phone(symbol(label), start, end, 0, len(words) - 1, phoneset))
            run.clear()

    for label, start, end in segments:
        if end <= start:
            continue
        if silent(label):
            if end - start >= min_gap:
                close_run()
            if run:
                continue
            phones.append(Phone(rest, start, end, 0, -1, phoneset))
        else:
            run.append((label, start, end))
    close_run()
    phones.sort(key=lambda p: p.start)
    return phones, words
