"""Text to speech with espeak-ng (the library espeakng-loader ships), with its phoneme and word
events at exact sample positions.

espeak keeps global state, so one synthesis runs at a time in a process (a lock serialises them).
"""

from __future__ import annotations

import _ctypes
import contextlib
import functools
import ctypes
import os
import re
import shutil
import tempfile
import threading
from pathlib import Path

import numpy as np

from structface.errors import StructfaceError
from structface.speech.utterance import Phone, Word, word_finder

AUDIO_OUTPUT_SYNCHRONOUS = 2
INITIALIZE_PHONEME_EVENTS = 0x0001
INITIALIZE_PHONEME_IPA = 0x0002        # phoneme events name IPA phones, not espeak mnemonics
INITIALIZE_DONT_EXIT = 0x8000
EVENT_WORD, EVENT_SENTENCE, EVENT_END, EVENT_PHONEME, EVENT_SAMPLERATE = 1, 2, 5, 7, 8
RATE, PITCH, RANGE = 1, 3, 4
POS_CHARACTER, CHARS_UTF8 = 1, 1
RATES = {"slow": 120, "normal": 165, "fast": 230}
_LOCK = threading.Lock()


class _Id(ctypes.Union):
    _fields_ = [("number", ctypes.c_int), ("name", ctypes.c_char_p), ("string", ctypes.c_char * 8)]


class _Event(ctypes.Structure):
    _fields_ = [("type", ctypes.c_int), ("unique_identifier", ctypes.c_uint),
                ("text_position", ctypes.c_int), ("length", ctypes.c_int),
                ("audio_position", ctypes.c_int), ("sample", ctypes.c_int),
                ("user_data", ctypes.c_void_p), ("id", _Id)]


_CALLBACK = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.POINTER(ctypes.c_short), ctypes.c_int,
                             ctypes.POINTER(_Event))


class _Voice(ctypes.Structure):
    _fields_ = [("name", ctypes.c_char_p), ("languages", ctypes.c_char_p),
                ("identifier", ctypes.c_char_p), ("gender", ctypes.c_ubyte),
                ("age", ctypes.c_ubyte), ("variant", ctypes.c_ubyte), ("xx1", ctypes.c_ubyte),
                ("score", ctypes.c_int), ("spare", ctypes.c_void_p)]


@contextlib.contextmanager
def _library(ipa: bool = False):
    """A freshly loaded copy of libespeak-ng, initialised, then unloaded again.

    espeak-ng keeps state between syntheses that makes the same text come out a few samples
    different each time; a fresh copy of the library (its own static state) makes every synthesis
    identical for the same input.
    """
    try:
        import espeakng_loader
    except ImportError:  # pragma: no cover - a dependency
        raise StructfaceError("speech synthesis needs the espeakng-loader package") from None
    folder = tempfile.mkdtemp(prefix="structface-espeak-")
    try:
        copy = os.path.join(folder, "libespeak-ng.so")
        shutil.copyfile(espeakng_loader.get_library_path(), copy)
        lib = ctypes.CDLL(copy)
        data = Path(espeakng_loader.get_data_path())
        lib.espeak_Initialize.restype = ctypes.c_int
        lib.espeak_Initialize.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_char_p,
                                          ctypes.c_int]
        options = INITIALIZE_PHONEME_EVENTS | INITIALIZE_DONT_EXIT | \
            (INITIALIZE_PHONEME_IPA if ipa else 0)
        rate = lib.espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, str(data.parent).encode(),
                                     options)
        if rate <= 0:
            raise StructfaceError("espeak-ng could not start (its data was not found)")
        lib.espeak_SetVoiceByName.argtypes = [ctypes.c_char_p]
        lib.espeak_SetParameter.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_int]
        lib.espeak_Synth.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_uint,
                                     ctypes.c_int, ctypes.c_uint, ctypes.c_uint,
                                     ctypes.POINTER(ctypes.c_uint), ctypes.c_void_p]
        lib.espeak_SetSynthCallback.argtypes = [_CALLBACK]
        try:
            yield lib, rate
        finally:
            lib.espeak_Terminate()
            _ctypes.dlclose(lib._handle)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def voices() -> list[tuple[str, str, str]]:
    """espeak-ng's voices that can speak here: (the language to pass as a voice, the voice's
    name, its file). A voice whose pronunciation dictionary the wheel does not carry (fo, kaa,
    xex in espeakng-loader 0.2) is left out: it could only say "Can't read dictionary file"."""
    return [v for v in _listed() if _has_dictionary(v[0], v[2])]


@functools.lru_cache(maxsize=1)
def _listed() -> tuple:
    found = []
    with _LOCK, _library() as (lib, _):
        lib.espeak_ListVoices.restype = ctypes.POINTER(ctypes.POINTER(_Voice))
        lib.espeak_ListVoices.argtypes = [ctypes.c_void_p]
        listed = lib.espeak_ListVoices(None)
        i = 0
        while listed[i]:
            v = listed[i].contents
            languages = ctypes.string_at(v.languages, 64) if v.languages else b""
            language = languages[1:].split(b"\0", 1)[0].decode("utf-8", "replace")
            found.append((language or (v.identifier or b"").decode(),
                          (v.name or b"").decode("utf-8", "replace"),
                          (v.identifier or b"").decode("utf-8", "replace")))
            i += 1
    return tuple(sorted(found))


def _has_dictionary(language: str, identifier: str) -> bool:
    """Whether the voice's dictionary (its file's ``dictionary`` line, else its language's
    first subtag) is in the data folder; unknown layouts count as present."""
    try:
        import espeakng_loader
        data = Path(espeakng_loader.get_data_path())
    except (ImportError, OSError):               # pragma: no cover - a dependency
        return True
    if not any(data.glob("*_dict")):
        return True
    name = language.split("-")[0]
    voice_file = data / "lang" / identifier
    if voice_file.is_file():
        for line in voice_file.read_text(encoding="utf-8", errors="replace").splitlines():
            words = line.split()
            if len(words) >= 2 and words[0] == "dictionary":
                name = words[1]
    return (data / f"{name}_dict").is_file()


def selected_voice(voice) -> str | None:
    """What espeak-ng selects for ``voice``: a listed voice's name, language or file, with
    an optional variant (``en-us+f3``: a female voice; ``variants()``), as its file and the
    variant; None for a voice not listed or a variant not there."""
    if not isinstance(voice, str):
        return None
    name, _, variant = voice.partition("+")
    found = _voice_files().get(name.strip().lower())
    if found is None or not variant:
        return found
    chosen = {v.lower(): v for v in variants()}.get(variant.strip().lower())
    return None if chosen is None else f"{found}+{chosen}"


@functools.lru_cache(maxsize=1)
def variants() -> tuple[str, ...]:
    """espeak-ng's voice variants (``NAME+VARIANT``): f1-f5 female, m1-m8 male, klatt the
    Klatt synthesiser's, and named ones."""
    try:
        import espeakng_loader
        folder = Path(espeakng_loader.get_data_path()) / "voices" / "!v"
    except (ImportError, OSError):               # pragma: no cover - a dependency
        return ()
    return tuple(sorted((p.name for p in folder.iterdir() if p.is_file()), key=str.lower)) \
        if folder.is_dir() else ()


@functools.lru_cache(maxsize=1)
def _voice_files() -> dict:
    """Every name espeak-ng takes for a voice (languages, names, files), lower-cased, to the
    voice's file, which selects it whatever name it was given (espeak-ng itself finds en-gb,
    fr-fr and chr-US-Qaaa-x-west by none of their languages)."""
    files = {}
    for language, name, identifier in voices():
        for key in (identifier, identifier.split("/")[-1], name, language):
            files.setdefault(key.lower(), identifier)
    return files


def synthesise(text: str, *, voice: str = "en-us", rate: int | str = "normal", pitch: int = 50,
               pitch_range: int = 50, ipa: bool = False
               ) -> tuple[np.ndarray, int, list[tuple[int, str, int, int]]]:
    """Audio (int16), its sample rate and the events: (sample, kind, text_position, length) for
    words, (sample, 'phoneme:<name>', 0, 0) for phonemes (espeak's mnemonics, or IPA where
    ``ipa``)."""
    if not isinstance(text, str) or not text.strip():
        raise StructfaceError("there is no text to say", value=text)
    words_per_minute = RATES.get(rate, rate) if isinstance(rate, str) else rate
    if not isinstance(words_per_minute, int) or not 60 <= words_per_minute <= 450:
        raise StructfaceError("rate is slow, normal, fast or 60-450 words per minute", value=rate)
    for name, value in (("pitch", pitch), ("range", pitch_range)):
        if not isinstance(value, int) or not 0 <= value <= 100:
            raise StructfaceError(f"{name} must be 0-100", value=value)
    chunks: list[np.ndarray] = []
    events: list[tuple[int, str, int, int]] = []

    def callback(wav, count, event_ptr):
        if count > 0:
            chunks.append(np.ctypeslib.as_array(wav, shape=(count,)).copy())
        i = 0
        while event_ptr[i].type != 0:
            e = event_ptr[i]
            if e.type == EVENT_WORD:
                events.append((e.sample, "word", e.text_position, e.length))
            elif e.type == EVENT_PHONEME:
                raw = bytes(e.id.string).split(b"\0", 1)[0].decode("utf-8", "replace")
                events.append((e.sample, "phoneme:" + raw, 0, 0))
            elif e.type == EVENT_END:
                events.append((e.sample, "end", 0, 0))
            i += 1
        return 0

    keep = _CALLBACK(callback)
    data = text.encode("utf-8") + b"\0"
    voice_file = selected_voice(voice)
    with _LOCK, _library(ipa) as (lib, sample_rate):
        lib.espeak_SetSynthCallback(keep)
        if voice_file is None or lib.espeak_SetVoiceByName(voice_file.encode()) != 0:
            raise StructfaceError("espeak-ng has no such voice (`structface voices` lists them)",
                                  value=voice)
        lib.espeak_SetParameter(RATE, words_per_minute, 0)
        lib.espeak_SetParameter(PITCH, pitch, 0)
        lib.espeak_SetParameter(RANGE, pitch_range, 0)
        buffer = ctypes.create_string_buffer(data)
        lib.espeak_Synth(buffer, len(data), 0, POS_CHARACTER, 0, CHARS_UTF8, None, None)
        lib.espeak_Synchronize()
    audio = np.concatenate(chunks) if chunks else np.zeros(0, dtype=np.int16)
    return audio.astype(np.int16), sample_rate, sorted(events, key=lambda e: e[0])


STRESS = {"'": 1, ",": 2}
IPA_STRESS = {"ˈ": 1, "ˌ": 2}
PAUSES = ("_", "_:", "_!", "||", "|")
_WORD_CHARS = re.compile(r"[\w'-]+", re.UNICODE)
_LANGUAGE_SWITCH = re.compile(r"^\([\w-]+\)$")


def mark_times(events, rate: int, marks, end: float, warp=None) -> dict:
    """Each mark's time ((name, character offset) in the spoken text, as BML's sync points
    sit between words): the start of the first word espeak-ng began at or after the offset,
    or ``end`` after the last; ``warp`` carries a time onto another recording."""
    starts = [(position - 1, sample / rate) for sample, kind, position, _ in events
              if kind == "word"]
    carry = warp or (lambda t: t)
    return {name: next((carry(t) for position, t in starts if position >= offset), end)
            for name, offset in marks}


def phones_and_words(text: str, audio: np.ndarray, rate: int, events,
                     phoneset: str = "espeak") -> tuple[list, list]:
    """espeak's events as Phone and Word values (times in seconds); ``phoneset`` "ipa" where
    the events name IPA phones (stress marked ˈ and ˌ)."""
    from structface.model.tables import normalise
    duration = len(audio) / rate
    words: list[Word] = []
    word_starts = [(s, pos, length) for s, kind, pos, length in events if kind == "word"]
    # "(en)", "(fr)": espeak-ng switching language for a word it knows as foreign; no phone
    phone_events = [(s, kind[len("phoneme:"):]) for s, kind, _, _ in events
                    if kind.startswith("phoneme:") and not _LANGUAGE_SWITCH.match(kind[8:])]
    spans = []
    for i, (sample, pos, length) in enumerate(word_starts):
        start = sample / rate
        end = word_starts[i + 1][0] / rate if i + 1 < len(word_starts) else duration
        chunk = text[max(pos - 1, 0):max(pos - 1, 0) + length]
        tail = text[max(pos - 1, 0) + length:max(pos - 1, 0) + length + 2]
        mark = next((c for c in tail if c in ",.?!;:"), "")
        spans.append((start, end, chunk.strip(), mark))
    phones: list[Phone] = []
    for i, (sample, raw) in enumerate(phone_events):
        if phoneset == "ipa":
            # espeak marks a reduced vowel with a trailing "-" (ə-, e-)
            symbol = normalise(raw.lstrip("ˈˌ").rstrip("-"), "ipa") if raw not in PAUSES else raw
            stress = IPA_STRESS.get(raw[:1], 0)
        else:
            symbol = raw.lstrip("',")
            stress = STRESS.get(raw[:1], 0)
        start = sample / rate
        end = phone_events[i + 1][0] / rate if i + 1 < len(phone_events) else duration
        if not symbol or end <= start:
            continue
        phones.append(Phone(symbol, start, end, stress))
    for start, end, chunk, mark in spans:
        words.append(Word(chunk or "?", start, end, False, mark))
    # a phone belongs to the word whose span holds its start; pauses belong to none
    labelled = []
    word_of = word_finder(words, 1e-4)
    for p in phones:
        index = word_of(p.start)
        if p.symbol in PAUSES:
            index = -1
        labelled.append(Phone(p.symbol, p.start, p.end, p.stress, index, phoneset))
    return labelled, words
