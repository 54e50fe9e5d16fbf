"""Recorded speech: a WAV plus a Praat TextGrid with words and phones tiers (as the Montreal
Forced Aligner writes them). The phones may be ARPAbet with stress digits (MFA's
english_us_arpa), IPA (english_mfa), X-SAMPA or espeak mnemonics: each file's set is detected from
its labels, or named, and looked up in that set's own table; silences and empty intervals are
pauses with the lips at rest."""

from __future__ import annotations

import warnings
from pathlib import Path

from structface.errors import StructfaceError, StructfaceWarning
from structface.speech.utterance import Phone, Word, word_finder

TOLERANCE_S = 0.05


def read_textgrid(path: Path, duration: float, *, phones: str | None = None, tables=None
                  ) -> tuple[list[Phone], list[Word]]:
    """The phones and words of a TextGrid; ``phones`` names the phone set (arpabet, ipa,
    xsampa, espeak) or None to detect it, in the viseme ``tables`` (a model's; the built-in
    ones by default). A phone its set's table does not know is warned about once
    (StructfaceWarning) and shaped as the table's ``unknown`` cluster."""
    from praatio import textgrid

    from structface.model.tables import PHONE_SETS, normalise, tables as built_in

    path = Path(path)
    if phones is not None and phones not in PHONE_SETS:
        raise StructfaceError(f"the phone set is {', '.join(PHONE_SETS)}", value=phones)
    if not path.is_file():
        raise StructfaceError("TextGrid not found", source=str(path))
    try:
        grid = textgrid.openTextgrid(str(path), includeEmptyIntervals=True)
    except Exception as exc:  # praatio raises several kinds for malformed files
        raise StructfaceError(f"cannot read the TextGrid: {exc}", source=str(path)) from None
    names = {n.lower(): n for n in grid.tierNames}
    words_name = next((names[n] for n in ("words", "word") if n in names), None)
    phones_name = next((names[n] for n in ("phones", "phone", "phonemes") if n in names), None)
    if words_name is None or phones_name is None:
        raise StructfaceError("the TextGrid needs a `words` and a `phones` tier",
                              source=str(path), value=list(grid.tierNames))
    if grid.maxTimestamp > duration + TOLERANCE_S:
        raise StructfaceError(f"the TextGrid runs to {grid.maxTimestamp:.2f} s but the audio "
                              f"lasts {duration:.2f} s", source=str(path))
    t = tables or built_in()
    words = [Word(label.strip(), float(start), float(end), False, "")
             for start, end, label in grid.getTier(words_name).entries
             if not t.is_silence(label)]
    entries = [(float(start), float(end), label.strip())
               for start, end, label in grid.getTier(phones_name).entries if end > start]
    phoneset = phones or t.detect_phoneset(label for _, _, label in entries)
    result, unknown = [], []
    word_of = word_finder(words, 1e-3)
    for start, end, label in entries:
        if t.is_silence(label):
            result.append(Phone("sil", start, end, 0, -1, phoneset))
            continue
        symbol = normalise(label, phoneset)
        if t.cluster_name(symbol, phoneset) is None and label not in unknown:
            unknown.append(label)
        stress = int(label[-1]) if phoneset == "arpabet" and label[-1].isdigit() else 0
        word = word_of(start)
        result.append(Phone(symbol, start, end, {1: 1, 2: 2}.get(stress, 0), word, phoneset))
    if all(t.is_silence(label) for _, _, label in entries):
        raise StructfaceError("the phones tier is empty", source=str(path))
    for label in unknown:
        shown = label if len(label) <= 24 else label[:24] + "..."
        warnings.warn(StructfaceWarning(
            f"{path}: phone {shown!r} is not in the {phoneset} table; shaped as the {t.unknown} "
            f"cluster (name the phone set if it was detected wrongly)"), stacklevel=2)
    return result, words
