"""Offline alignment of a recording to its transcript, with nothing but the packages we ship.

espeak-ng speaks the transcript; both signals become log-mel spectral frames (25 ms windows,
10 ms apart, mean-normalised per band); dynamic time warping finds the cheapest monotone path
between them; each synthetic phone and word boundary is carried along the path to the recording.
A reference voice is not the speaker, so boundaries are approximate (tens of milliseconds), but
lips, blinks and brows are timed to them, and long pauses in the recording are found in its audio.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from structface.errors import StructfaceError
from structface.speech.utterance import Phone, Word

HOP = 0.010
WINDOW = 0.025
BANDS = 26
# The warping's table holds recording x reference frames: 120 s of each is 1.2 GB (an hour
# wanted 86 GB). Longer recordings come with an aligner's TextGrid.
MAX_ALIGN_S = 120.0
MAX_TRANSCRIPT_CHARS = 3000          # about two minutes of speech


def _mel_frames(audio: np.ndarray, rate: int) -> np.ndarray:
    """(frames, BANDS) log-mel energies, mean-normalised per band."""
    signal = audio.astype(float) / 32768.0
    hop, size = int(HOP * rate), int(WINDOW * rate)
    n_fft = 1 << (size - 1).bit_length()
    if len(signal) < size:
        signal = np.pad(signal, (0, size - len(signal)))
    count = 1 + (len(signal) - size) // hop
    index = np.arange(size)[None, :] + hop * np.arange(count)[:, None]
    frames = signal[index] * np.hanning(size)
    power = np.abs(np.fft.rfft(frames, n_fft)) ** 2
    mel = lambda f: 2595 * np.log10(1 + f / 700)
    edges = 700 * (10 ** (np.linspace(mel(80), mel(min(7600, rate / 2 - 1)), BANDS + 2) / 2595) - 1)
    bins = np.floor((n_fft + 1) * edges / rate).astype(int)
    bank = np.zeros((BANDS, power.shape[1]))
    for b in range(BANDS):
        lo, mid, hi = bins[b], bins[b + 1], max(bins[b + 2], bins[b + 1] + 1)
        bank[b, lo:mid] = np.linspace(0, 1, max(mid - lo, 1), endpoint=False)[:mid - lo]
        bank[b, mid:hi] = np.linspace(1, 0, max(hi - mid, 1), endpoint=False)[:hi - mid]
    energies = np.log(power @ bank.T + 1e-8)
    return energies - energies.mean(axis=0)


@njit(cache=True)
def _dtw(a, b):
    n, m = a.shape[0], b.shape[0]
    cost = np.full((n + 1, m + 1), np.inf)
    cost[0, 0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            d = 0.0
            for k in range(a.shape[1]):
                diff = a[i - 1, k] - b[j - 1, k]
                d += diff * diff
            d = np.sqrt(d)
            best = min(cost[i - 1, j - 1], min(cost[i - 1, j], cost[i, j - 1]))
            cost[i, j] = d + best
    # trace back: for every frame of a, the mean matched frame of b
    i, j = n, m
    match = np.zeros(n)
    counts = np.zeros(n)
    while i > 0 and j > 0:
        match[i - 1] += j - 1
        counts[i - 1] += 1
        diag, up, left = cost[i - 1, j - 1], cost[i - 1, j], cost[i, j - 1]
        if diag <= up and diag <= left:
            i, j = i - 1, j - 1
        elif up <= left:
            i -= 1
        else:
            j -= 1
    return match / np.maximum(counts, 1)


def align(transcript: str, audio: np.ndarray, rate: int) -> tuple[list[Phone], list[Word]]:
    """Phones and words of ``transcript`` timed on the recording ``audio``."""
    from structface.speech.espeak import phones_and_words, synthesise

    if not transcript or not transcript.strip():
        raise StructfaceError("the transcript is empty", value=transcript)
    if len(audio) > MAX_ALIGN_S * rate:
        raise StructfaceError(f"a recording of {len(audio) / rate:.0f} s is too long to align to "
                              f"its transcript here (at most {MAX_ALIGN_S:g} s); give its "
                              "TextGrid from an aligner such as the Montreal Forced Aligner")
    if len(transcript) > MAX_TRANSCRIPT_CHARS:
        raise StructfaceError(f"a transcript of {len(transcript):,} characters is too long to "
                              f"align (at most {MAX_TRANSCRIPT_CHARS:,})")
    reference, ref_rate, events = synthesise(transcript)
    phones, words = phones_and_words(transcript, reference, ref_rate, events)
    a, b = _mel_frames(reference, ref_rate), _mel_frames(audio, rate)
    if len(b) > 12 * len(a) or len(a) > 12 * len(b):
        raise StructfaceError("the recording and the transcript differ too much in length to "
                              "align (is it the right transcript?)")
    matched = _dtw(a, b) * HOP                    # recording time for each reference frame
    ref_times = np.arange(len(a)) * HOP
    duration = len(audio) / rate

    def warp(t: float) -> float:
        return float(np.clip(np.interp(t, ref_times, matched), 0.0, duration))

    timed_phones = [Phone(p.symbol, warp(p.start), warp(p.end), p.stress, p.word, p.phoneset)
                    for p in phones]
    timed_words = [Word(w.text, warp(w.start), warp(w.end), w.accented, w.punctuation)
                   for w in words]
    return [p for p in timed_phones if p.end > p.start], timed_words
