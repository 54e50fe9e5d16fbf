"""Front ends: text through espeak-ng, or a recording with its TextGrid; both give an Utterance
with its intonation read from the audio."""

from __future__ import annotations

from pathlib import Path

from structface.errors import StructfaceError
from structface.speech import intonation
from structface.speech.utterance import Utterance, Word


def _warn_unknown(phones, tables) -> None:
    import warnings

    from structface.errors import StructfaceWarning
    from structface.model.tables import tables as built_in

    t = tables or built_in()
    unknown = sorted({(p.symbol, p.phoneset) for p in phones
                      if t.cluster_name(p.symbol, p.phoneset) is None})
    for symbol, phoneset in unknown:
        warnings.warn(StructfaceWarning(f"espeak-ng phone {symbol!r} is not in the {phoneset} "
                                        f"table; shaped as the {t.unknown} cluster"),
                      stacklevel=3)


def _finish(phones, words, audio, rate, speech_rate) -> Utterance:
    f0_times, f0 = intonation.f0_track(audio, rate)
    accented = intonation.accents(phones, words, f0_times, f0)
    words = tuple(Word(w.text, w.start, w.end, i in accented, w.punctuation)
                  for i, w in enumerate(words))
    duration = len(audio) / rate
    speech = [(w.start, w.end) for w in words]
    first = min((s for s, _ in speech), default=0.0)
    last = max((e for _, e in speech), default=duration)
    def inside_a_word(a, b):          # a stop's closure silence, not a pause
        return any(w.start + 0.03 < (a + b) / 2 < w.end - 0.03 for w in words)

    found = [p for p in intonation.silences(audio, rate)
             if p[1] > first + 0.02 and p[0] < last and not inside_a_word(*p)]
    for p in phones:                      # espeak's and MFA's explicit pauses
        if p.word < 0 and p.end - p.start >= intonation.PAUSE_S:
            found.append((p.start, p.end))
    pauses = []
    for a, b in sorted(found):
        if pauses and a <= pauses[-1][1] + 0.02:
            pauses[-1] = (pauses[-1][0], max(pauses[-1][1], b))
        else:
            pauses.append((a, b))
    pauses = [(round(a, 3), round(b, 3)) for a, b in pauses]
    tone = intonation.boundary_tone(f0_times, f0, last)
    return Utterance(tuple(phones), words, duration, audio, rate, f0_times, f0, tuple(pauses),
                     tone, speech_rate)


def from_text(text: str, *, rate: str | int = "normal", pitch: int = 50, pitch_range: int = 50,
              voice: str = "en-us", tables=None) -> Utterance:
    """Text spoken by espeak-ng; a phone the viseme ``tables`` do not know is warned about
    once."""
    return from_text_marked(text, (), rate=rate, pitch=pitch, pitch_range=pitch_range,
                            voice=voice, tables=tables)[0]


def from_text_marked(text: str, marks, *, rate: str | int = "normal", pitch: int = 50,
                     pitch_range: int = 50, voice: str = "en-us", tables=None):
    """``from_text``, and the time of each mark ((name, character offset) in ``text``, as
    BML's sync points and SSML's marks sit between words): the start of the first word
    espeak-ng begins at or after the offset, or the end of the speech after the last."""
    from structface.speech.espeak import mark_times, phones_and_words, synthesise

    # English voices' phonemes are named in the espeak table; every other voice's come as
    # IPA, which the IPA table shapes whatever the language
    ipa = not voice.lower().startswith("en")
    text = speakable(text, voice)
    audio, sample_rate, events = synthesise(text, voice=voice, rate=rate, pitch=pitch,
                                            pitch_range=pitch_range, ipa=ipa)
    phones, words = phones_and_words(text, audio, sample_rate, events,
                                     "ipa" if ipa else "espeak")
    _warn_unknown(phones, tables)
    label = rate if isinstance(rate, str) else ("slow" if rate < 140 else
                                                 "fast" if rate > 200 else "normal")
    utterance = _finish(phones, words, audio, sample_rate, label)
    return utterance, mark_times(events, sample_rate, marks, utterance.duration)


# the scripts each language's voices read (by the first part of the voice's name); a voice
# not listed reads Latin letters
SCRIPTS = {("ru", "uk", "be", "bg", "mk", "sr", "kk", "ky", "tt", "ba", "cv", "mn"):
           ("CYRILLIC",),
           ("el", "grc"): ("GREEK",), ("ar", "fa", "ur", "ps", "sd", "ug"): ("ARABIC",),
           ("he",): ("HEBREW",), ("hi", "mr", "ne", "sa", "kok"): ("DEVANAGARI",),
           ("bn", "as"): ("BENGALI",), ("ta",): ("TAMIL",), ("te",): ("TELUGU",),
           ("kn",): ("KANNADA",), ("ml",): ("MALAYALAM",), ("gu",): ("GUJARATI",),
           ("pa",): ("GURMUKHI",), ("th",): ("THAI",), ("ka",): ("GEORGIAN",),
           ("hy",): ("ARMENIAN",), ("am",): ("ETHIOPIC",), ("si",): ("SINHALA",),
           ("my",): ("MYANMAR",), ("ko",): ("HANGUL",), ("ja",): ("CJK", "HIRAGANA", "KATAKANA"),
           ("cmn", "yue", "zh", "hak"): ("CJK",)}


def speakable(text: str, voice: str) -> str:
    """The text without the letters of scripts the voice does not read (espeak-ng says
    "Chinese letter" for each ideograph an English voice meets), with one warning naming
    them; Latin letters and digits every voice reads."""
    import unicodedata
    import warnings

    from structface.errors import StructfaceWarning

    language = voice.lower().partition("+")[0].split("-")[0].split("/")[-1]
    scripts = next((v for k, v in SCRIPTS.items() if language in k), ()) + ("LATIN",)
    dropped, kept = [], []
    for c in text:
        name = unicodedata.name(c, "") if c.isalpha() else ""
        if name and not any(name.startswith(s) for s in scripts):
            dropped.append(c)
            kept.append(" ")
        else:
            kept.append(c)
    if dropped:
        shown = "".join(dict.fromkeys(dropped))[:20]
        warnings.warn(StructfaceWarning(
            f"the voice {voice} does not read {len(dropped)} letters of the text ({shown}): "
            f"left out; `structface voices` lists a voice for each language"), stacklevel=3)
    return "".join(kept)


def from_recording(wav: Path, textgrid: Path, *, rate: str = "normal",
                   phones: str | None = None, tables=None) -> Utterance:
    """A recording and its TextGrid; ``phones`` names the TextGrid's phone set (arpabet, ipa,
    xsampa, espeak), or None to detect it, in the viseme ``tables``."""
    from structface.exchange.wav import read_wav
    from structface.speech.textgrid import read_textgrid

    audio, sample_rate = read_wav(wav)
    phones, words = read_textgrid(textgrid, len(audio) / sample_rate, phones=phones,
                                  tables=tables)
    return _finish(phones, words, audio, sample_rate, rate)


# how a recording alone is heard: PocketSphinx's English phones checked by the acoustic
# classifier, or the classifier alone (no language of its own)
RECOGNISERS = ("phones", "acoustic")


def from_audio(wav: Path, *, rate: str = "normal", recogniser: str = "phones",
               tables=None) -> Utterance:
    """A recording alone: its phones recognised offline (``speech.recognise``) and checked
    against the acoustic classifier (``speech.acoustic.refine``), or with ``recogniser``
    "acoustic" the mouth's classes from the classifier alone (``speech.acoustic.listen``)."""
    from structface.exchange.wav import read_wav
    from structface.speech import acoustic
    from structface.speech.recognise import recognise

    if recogniser not in RECOGNISERS:
        raise StructfaceError(f"the recogniser is {' or '.join(RECOGNISERS)}", value=recogniser)
    audio, sample_rate = read_wav(wav)
    if recogniser == "acoustic":
        phones, words = acoustic.listen(audio, sample_rate)
    else:
        if tables is None:
            from structface.model.load import load_model
            tables = load_model().tables
        phones, _ = recognise(audio, sample_rate)
        phones, words = acoustic.regrouped(acoustic.refine(phones, audio, sample_rate, tables),
                                           tables)
    if not words:
        raise StructfaceError("no speech was heard in the recording", source=str(wav))
    return _finish(phones, words, audio, sample_rate, rate)


def from_transcript(wav: Path, transcript: str, *, rate: str = "normal",
                    voice: str = "en-us") -> Utterance:
    """A recording and its transcript in ``voice``'s language, aligned offline
    (``speech.align``)."""
    return from_transcript_marked(wav, transcript, (), rate=rate, voice=voice)[0]


def from_transcript_marked(wav: Path, transcript: str, marks, *, rate: str = "normal",
                           voice: str = "en-us"):
    """``from_transcript``, and the time of each mark ((name, character offset) in the
    transcript) on the recording: the start of the first word at or after it."""
    from structface.speech.align import align_marked
    from structface.exchange.wav import read_wav

    audio, sample_rate = read_wav(wav)
    try:
        phones, words, times = align_marked(speakable(transcript, voice), marks, audio,
                                            sample_rate, voice)
    except StructfaceError as exc:
        raise exc.at(source=str(wav)) from None
    return _finish(phones, words, audio, sample_rate, rate), times
