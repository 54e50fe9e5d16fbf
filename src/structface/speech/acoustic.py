"""Lip sync from a recording in any language: the mouth's class in each 10-ms frame (at rest,
closed, rounded or open) read from the sound's spectral envelope and loudness by a small
learned classifier, with no phone recogniser and no language of its own (Rhubarb Lip Sync's
"phonetic" recogniser plays the same part beside its English one).

Features: the first 13 cepstra of 26 log-mel bands of 25-ms windows every 10 ms, and the
frame's loudness, both against the recording's own (its loud frames' mean spectrum and its
95th-percentile loudness: a channel, a level and a speaker change them least), stacked over
a window of frames 80 ms either side. An ensemble of five one-hidden-layer networks gives
each frame the four classes' probabilities; the most probable path through them, where
changing class costs ``SWITCH_COST``, gives the segments. ``tools/train_acoustic.py`` trains the network on
espeak-ng's speech in many languages (its phone timings are the truth) and on real
recordings aligned to their transcripts, and writes ``data/acoustic_mouth.npz`` with the
report of what it scored on speech it did not see.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from structface.errors import StructfaceError
from structface.speech.utterance import Phone, Word, heard_words

RATE = 16_000
HOP_S, WINDOW_S = 0.010, 0.025
BANDS = 26
CEPSTRA = 13                 # the spectral envelope's first cepstra: its shape, not a voice's detail
CONTEXT = (-8, -6, -4, -2, -1, 0, 1, 2, 4, 6, 8)        # frames stacked about each frame
CLASSES = ("rest", "closed", "rounded", "open")
# each class as a phone the viseme tables shape (IPA): "open" as a wide or a mid vowel by
# how loud it is against the recording's loud speech [design]
SYMBOLS = {"closed": "m", "rounded": "u", "open": "a", "open-mid": "ə"}
MID_BELOW_DB = 8.0
SWITCH_COST = 4.0            # nats: a class must outscore the one before for a few frames
MIN_WORD_GAP_S = 0.12        # rest this long ends a pseudo-word
MODEL = Path(__file__).resolve().parents[1] / "data" / "acoustic_mouth.npz"


def resampled(audio: np.ndarray, rate: int) -> np.ndarray:
    """int16 samples at ``rate`` Hz as float samples (-1 to 1) at RATE."""
    from structface.exchange.wav import resampled as at_rate
    return at_rate(np.asarray(audio, dtype=float) / 32768.0, rate, RATE)


def _mel_bank(n_fft: int, warp: float = 1.0) -> np.ndarray:
    mel = lambda f: 2595 * np.log10(1 + f / 700)
    edges = np.minimum(warp * 700 * (10 ** (np.linspace(mel(80), mel(7600), BANDS + 2) / 2595)
                                     - 1), RATE / 2 - 40)
    bins = np.floor((n_fft + 1) * edges / RATE).astype(int)
    bank = np.zeros((BANDS, n_fft // 2 + 1))
    for b in range(BANDS):
        lo, mid, hi = bins[b], bins[b + 1], max(bins[b + 2], bins[b + 1] + 1)
        bank[b, lo:mid] = np.linspace(0, 1, max(mid - lo, 1), endpoint=False)[:mid - lo]
        bank[b, mid:hi] = np.linspace(1, 0, max(hi - mid, 1), endpoint=False)[:hi - mid]
    return bank


def frame_features(signal: np.ndarray, warp: float = 1.0) -> np.ndarray:
    """(frames, CEPSTRA + 1) for float samples at RATE: the first cepstra of the log-mel
    bands less the mean of the recording's loud frames, and the loudness in dB less its 95th
    percentile. ``warp`` scales the bands' frequencies (training stretches a voice's vocal
    tract with it)."""
    from scipy.fft import dct

    hop, size = int(HOP_S * RATE), int(WINDOW_S * RATE)
    n_fft = 512
    signal = np.append(signal[:1], signal[1:] - 0.97 * signal[:-1])      # pre-emphasis
    if len(signal) < size:
        signal = np.pad(signal, (0, size - len(signal)))
    count = 1 + (len(signal) - size) // hop
    index = np.arange(size)[None, :] + hop * np.arange(count)[:, None]
    power = np.abs(np.fft.rfft(signal[index] * np.hamming(size), n_fft)) ** 2
    bands = np.log(power @ _mel_bank(n_fft, warp).T + 1e-10)
    loudness = 10 * np.log10(power.sum(axis=1) + 1e-10)
    top = np.percentile(loudness, 95)
    loud = loudness > top - 25.0
    cepstra = dct(bands - bands[loud].mean(axis=0), type=2, norm="ortho", axis=1)[:, :CEPSTRA]
    return np.column_stack([cepstra, (loudness - top) / 10.0])


def stacked(frames: np.ndarray) -> np.ndarray:
    """Each frame with its neighbours at CONTEXT (edge frames repeated)."""
    n = len(frames)
    rows = [frames[np.clip(np.arange(n) + k, 0, n - 1)] for k in CONTEXT]
    return np.concatenate(rows, axis=1)


def _load(path: Path | None = None) -> dict:
    path = path or MODEL
    try:
        with np.load(path) as stored:
            return {k: stored[k].astype(float) for k in ("mean", "scale", "w1", "b1", "w2", "b2")}
    except (OSError, KeyError, ValueError):
        raise StructfaceError("the acoustic lip-sync model is missing or damaged; reinstall "
                              "structface", source=str(path)) from None


def probabilities(signal: np.ndarray, net: dict | None = None) -> np.ndarray:
    """(frames, len(CLASSES)) class probabilities of float samples at RATE: the mean of the
    ensemble's networks (their weights stacked on a first axis)."""
    return _heard(signal, net)[0]


def _heard(signal: np.ndarray, net: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``probabilities`` and each frame's loudness in dB under the recording's 95th
    percentile."""
    features = frame_features(signal)
    return ensemble_probabilities(stacked(features), net or _load()), -10.0 * features[:, -1]


def ensemble_probabilities(x: np.ndarray, net: dict) -> np.ndarray:
    x = (x - net["mean"]) / net["scale"]
    total = 0.0
    for w1, b1, w2, b2 in zip(net["w1"], net["b1"], net["w2"], net["b2"]):
        logits = np.maximum(x @ w1 + b1, 0.0) @ w2 + b2
        p = np.exp(logits - logits.max(axis=1, keepdims=True))
        total = total + p / p.sum(axis=1, keepdims=True)
    return total / len(net["w1"])


def best_path(p: np.ndarray, switch_cost: float = SWITCH_COST) -> np.ndarray:
    """The class per frame of the most probable path (Viterbi), where a change of class
    costs ``switch_cost`` nats."""
    score = np.log(p + 1e-12)
    n, k = score.shape
    total = score[0].copy()
    back = np.zeros((n, k), dtype=np.int8)
    for t in range(1, n):
        stay, best = total, int(np.argmax(total))
        move = total[best] - switch_cost
        back[t] = np.where(stay >= move, np.arange(k), best)
        total = np.maximum(stay, move) + score[t]
    path = np.empty(n, dtype=np.int8)
    path[-1] = int(np.argmax(total))
    for t in range(n - 1, 0, -1):
        path[t - 1] = back[t, path[t]]
    return path


ROUNDED = {"rounded-vowel", "back-rounded-vowel", "rounded-consonant", "postalveolar"}
# how much the recognised phones' classes weigh against the classifier's where both are heard
# (0-1), and how sure a phone's class is taken to be: of 0.3, 0.5 and 0.7, 0.5 gave the most
# agreement with the real recordings' alignments (tools/train_acoustic.py's report)
PHONE_WEIGHT, PHONE_SURE = 0.5, 0.85
# where the phone decoder hears silence, the classifier alone decides stretches of speech at
# least this long and, at their median, at most this far (dB) under the recording's loud
# speech: PocketSphinx heard silence over 15-62% of the speech of espeak-ng's US English
# voices (a mouth shut while it spoke) and over 2-8% of MFA's real recordings' [measured:
# tests/speech/test_recognise.py]; quieter stretches (breath, a room's noise) stay rest
MISSED_SPEECH_S, MISSED_SPEECH_DB = 0.08, 20.0
# and at least this far (dB) above the recording's floor (its quietest tenth of frames): in a
# hiss 15 dB under the speech the classifier hears speech everywhere, and the mouth moved
# through every pause
NOISE_MARGIN_DB = 10.0


def mouth_class(phone: Phone, tables) -> int:
    """The phone's class index (CLASSES) by its viseme cluster: rest (silence), closed (a
    closure: p b m), rounded (rounded vowels and consonants, postalveolars), else open."""
    cluster = tables.cluster_of(phone.symbol, phone.phoneset)
    name = tables.cluster_name(phone.symbol, phone.phoneset) or tables.unknown
    return 0 if cluster.silence else 1 if cluster.closure else 2 if name in ROUNDED else 3


def frame_classes(phones, count: int, tables) -> np.ndarray:
    """Each of ``count`` 10-ms frames' class index from timed phones (rest where none)."""
    times = frame_times(count)
    out = np.zeros(count, dtype=np.int8)
    for p in phones:
        out[(times >= p.start) & (times < p.end)] = mouth_class(p, tables)
    return out


def frame_times(count: int) -> np.ndarray:
    """The centre of each frame's window, in seconds."""
    return np.arange(count) * HOP_S + WINDOW_S / 2


def listen(audio: np.ndarray, rate: int) -> tuple[list[Phone], list[Word]]:
    """Phones standing for the mouth's classes in int16 mono ``audio`` at ``rate`` Hz, from
    the classifier alone (IPA: m closed, u rounded, a or ə open), and the runs of them
    between rests as words."""
    p, under = _heard(resampled(audio, rate))
    path = best_path(p)
    segments = []
    start = 0
    for t in range(1, len(path) + 1):
        if t == len(path) or path[t] != path[start]:
            name = CLASSES[path[start]]
            if name == "open" and _mid(under[start:t]):
                name = "open-mid"
            segments.append((name, start * HOP_S, t * HOP_S))
            start = t
    return heard_words(segments, silent=lambda name: name == "rest", phoneset="ipa", rest="_",
                       symbol=SYMBOLS.get, min_gap=MIN_WORD_GAP_S)


def refine(phones, audio: np.ndarray, rate: int, tables) -> list[Phone]:
    """Recognised phones checked against the classifier: per frame, the phones' class and
    the classifier's probabilities weighed together (PHONE_WEIGHT) and smoothed into a path;
    where a phone is heard as speech and the path gives another class of speech, that
    stretch of it becomes the path's class (its symbol in SYMBOLS). Where a silence was
    heard, the classifier's own path keeps the loud stretches of speech it hears there
    (``_missed_speech``); the rest of it stays silence."""
    p, under = _heard(resampled(audio, rate))
    heard = frame_classes(phones, len(p), tables)
    sure = PHONE_SURE * np.eye(len(CLASSES))[heard] + (1 - PHONE_SURE) / len(CLASSES)
    path = best_path((1 - PHONE_WEIGHT) * p + PHONE_WEIGHT * sure)
    alone = best_path(p)
    # loud against the recording's speech, and well above its own floor (its quietest tenth)
    loud_enough = min(MISSED_SPEECH_DB, float(np.percentile(under, 90)) - NOISE_MARGIN_DB)
    out = []
    for phone in phones:
        own = mouth_class(phone, tables)
        first = max(0, int(np.ceil((phone.start - WINDOW_S / 2) / HOP_S)))
        last = min(len(path), int(np.ceil((phone.end - WINDOW_S / 2) / HOP_S)))
        if last <= first:
            out.append(phone)
            continue
        if own == 0:
            classes = _missed_speech(alone[first:last], under[first:last], loud_enough)
        else:
            classes = np.where(path[first:last] == 0, own, path[first:last])
        out.extend(_split(phone, own, classes, first, under) if classes.any() else [phone])
    return out


def regrouped(phones, tables, min_gap: float = MIN_WORD_GAP_S) -> tuple[list[Phone], list[Word]]:
    """Refined phones and their pseudo-words again: runs of speech between silences of
    ``min_gap`` seconds or more are words (written "·"), each phone of a run (a stop's
    shorter gap in it too) taking its index, every other silence -1. Speech the classifier
    found in a heard silence (``refine``) joins or makes a word: left as the silence's, it
    counted as a pause (a blink's and a nod's cue), and a recording heard by the classifier
    alone had no words at all."""
    import dataclasses

    out, words, run, gap = [], [], [], []

    def close_run():
        if run:
            words.append(Word("·", run[0].start, run[-1].end))
            out.extend(dataclasses.replace(p, word=len(words) - 1) for p in run)
            run.clear()
        out.extend(dataclasses.replace(p, word=-1) for p in gap)
        gap.clear()

    for phone in sorted(phones, key=lambda p: p.start):
        if mouth_class(phone, tables) != 0:
            run.extend(gap)
            gap.clear()
            run.append(phone)
        elif phone.end - phone.start >= min_gap or not run:
            gap.append(phone)
            close_run()
        else:
            gap.append(phone)
    close_run()
    out.sort(key=lambda p: p.start)
    return out, words


def _missed_speech(classes: np.ndarray, under: np.ndarray, loud_enough: float) -> np.ndarray:
    """A heard silence's frames: the classifier's classes where it hears a run of speech at
    least MISSED_SPEECH_S long whose median loudness is at most ``loud_enough`` dB under the
    recording's loud speech, rest (0) elsewhere."""
    out = np.zeros_like(classes)
    shortest = int(round(MISSED_SPEECH_S / HOP_S))
    start = 0
    while start < len(classes):
        if classes[start] == 0:
            start += 1
            continue
        end = start
        while end < len(classes) and classes[end] != 0:
            end += 1
        if end - start >= shortest and np.median(under[start:end]) <= loud_enough:
            out[start:end] = classes[start:end]
        start = end
    return out


def _split(phone: Phone, own: int, classes: np.ndarray, first: int, under) -> list[Phone]:
    """The phone cut where ``classes`` (its frames' from ``first`` on) change: runs of its own
    class keep it, the others take their class's symbol."""
    import dataclasses

    pieces, start = [], 0
    for t in range(1, len(classes) + 1):
        if t < len(classes) and classes[t] == classes[start]:
            continue
        begin = phone.start if start == 0 else (first + start) * HOP_S + WINDOW_S / 2
        end = phone.end if t == len(classes) else (first + t) * HOP_S + WINDOW_S / 2
        kind = int(classes[start])
        if kind == own:
            pieces.append(dataclasses.replace(phone, start=begin, end=end))
        else:
            name = CLASSES[kind]
            if name == "open" and _mid(under[first + start:first + t]):
                name = "open-mid"
            pieces.append(Phone(SYMBOLS[name], begin, end, phone.stress, phone.word, "ipa"))
        start = t
    return [p for p in pieces if p.end > p.start]


def _mid(under: np.ndarray) -> bool:
    """Whether an open stretch is a mid vowel: even its loudest quarter is MID_BELOW_DB
    under the recording's loud speech."""
    return len(under) > 0 and float(np.percentile(under, 25)) > MID_BELOW_DB
