"""Offline alignment of a recording to its transcript, with nothing but the packages we ship.

espeak-ng speaks the transcript; both signals become log-mel spectral frames (25 ms windows,
10 ms apart, mean-normalised per band); dynamic time warping finds the cheapest monotone path
between them; each synthetic phone and word boundary is carried along the path to the recording.
A reference voice is not the speaker, so boundaries are approximate (tens of milliseconds), but
lips, blinks and brows are timed to them, and long pauses in the recording are found in its audio.
"""

from __future__ import annotations

import numpy as np
from structface.compiled import njit

from structface.errors import StructfaceError
from structface.speech.utterance import Phone, Word

HOP = 0.010
WINDOW = 0.025
BANDS = 26
# The warping keeps a byte per reference frame and band frame: 10 minutes in a 20-s band are
# 240 MB. Longer recordings come with an aligner's TextGrid.
MAX_ALIGN_S = 600.0
MAX_TRANSCRIPT_CHARS = 12000         # about ten minutes of speech
MIN_BAND, MAX_BAND = 300, 2000       # frames (10 ms each)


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
def _dtw(a, b, band):
    """For every frame of ``a``, the mean frame of ``b`` the cheapest monotone path matches it
    to, searched within ``band`` frames of the diagonal: two rows of costs and a byte per cell
    for the way back (the whole table of costs wanted 86 GB for an hour)."""
    n, m = a.shape[0], b.shape[0]
    width = 2 * band + 1
    steps = np.zeros((n + 1, width), dtype=np.uint8)      # 0 diagonal, 1 from above, 2 left
    low = np.empty(n + 1, dtype=np.int64)                 # each row's first column
    for i in range(n + 1):
        low[i] = max(0, (i * m) // max(n, 1) - band)
    previous = np.full(width, np.inf)
    previous[0 - low[0]] = 0.0                            # the path starts at (0, 0)
    current = np.empty(width)
    for i in range(1, n + 1):
        current[:] = np.inf
        for j in range(max(1, low[i]), min(m, low[i] + width - 1) + 1):
            d = 0.0
            for k in range(a.shape[1]):
                diff = a[i - 1, k] - b[j - 1, k]
                d += diff * diff
            d = np.sqrt(d)
            diag = _at(previous, j - 1 - low[i - 1], width)
            up = _at(previous, j - low[i - 1], width)
            left = _at(current, j - 1 - low[i], width)
            if diag <= up and diag <= left:
                best, step = diag, 0
            elif up <= left:
                best, step = up, 1
            else:
                best, step = left, 2
            current[j - low[i]] = d + best
            steps[i, j - low[i]] = step
        previous, current = current, previous
    # trace back: for every frame of a, the mean matched frame of b
    i, j = n, m
    match = np.zeros(n)
    counts = np.zeros(n)
    while i > 0 and j > 0:
        match[i - 1] += j - 1
        counts[i - 1] += 1
        step = steps[i, j - low[i]]
        if step == 0:
            i, j = i - 1, j - 1
        elif step == 1:
            i -= 1
        else:
            j -= 1
    return match / np.maximum(counts, 1)


@njit(cache=True, inline="always")
def _at(row, index, width):
    return row[index] if 0 <= index < width else np.inf


def _band(n: int, m: int) -> int:
    """How far (frames) the path may stray from the diagonal: a fifth of the longer signal,
    from 3 s up to 20 s, and always enough to join consecutive rows."""
    wanted = min(MAX_BAND, max(MIN_BAND, max(n, m) // 5))
    return max(wanted, -(-m // max(n, 1)) + 1)


def align(transcript: str, audio: np.ndarray, rate: int, voice: str = "en-us"
          ) -> tuple[list[Phone], list[Word]]:
    """Phones and words of ``transcript`` timed on the recording ``audio``, spoken for the
    warping by espeak-ng's ``voice`` (the transcript's language: its phones are that
    language's, IPA for every voice but English ones, as ``say`` speaks them)."""
    phones, words, _ = align_marked(transcript, (), audio, rate, voice)
    return phones, words


def align_marked(transcript: str, marks, audio: np.ndarray, rate: int, voice: str = "en-us"):
    """``align``, and the time on the recording of each mark ((name, character offset) in
    the transcript, as BML's sync points sit between words): the start of the first word at
    or after the offset, or the recording's end after the last."""
    from structface.speech.espeak import mark_times, phones_and_words, synthesise

    if not transcript or not transcript.strip():
        raise StructfaceError("the transcript is empty", value=transcript)
    if len(audio) > MAX_ALIGN_S * rate:
        raise StructfaceError(f"a recording of {len(audio) / rate:.0f} s is too long to align to "
                              f"its transcript here (at most {MAX_ALIGN_S:g} s); give its "
                              "TextGrid from an aligner such as the Montreal Forced Aligner")
    if len(transcript) > MAX_TRANSCRIPT_CHARS:
        raise StructfaceError(f"a transcript of {len(transcript):,} characters is too long to "
                              f"align (at most {MAX_TRANSCRIPT_CHARS:,})")
    ipa = not voice.lower().startswith("en")
    reference, ref_rate, events = synthesise(transcript, voice=voice, ipa=ipa)
    phones, words = phones_and_words(transcript, reference, ref_rate, events,
                                     "ipa" if ipa else "espeak")
    a, b = _mel_frames(reference, ref_rate), _mel_frames(audio, rate)
    if len(b) > 12 * len(a) or len(a) > 12 * len(b):
        raise StructfaceError("the recording and the transcript differ too much in length to "
                              "align (is it the right transcript?)")
    matched = _dtw(a, b, _band(len(a), len(b))) * HOP   # recording time per reference frame
    ref_times = np.arange(len(a)) * HOP
    duration = len(audio) / rate

    def warp(t: float) -> float:
        return float(np.clip(np.interp(t, ref_times, matched), 0.0, duration))

    timed_phones = [Phone(p.symbol, warp(p.start), warp(p.end), p.stress, p.word, p.phoneset)
                    for p in phones]
    timed_words = [Word(w.text, warp(w.start), warp(w.end), w.accented, w.punctuation)
                   for w in words]
    times = mark_times(events, ref_rate, marks, duration, warp)
    return [p for p in timed_phones if p.end > p.start], timed_words, times
