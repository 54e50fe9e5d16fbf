"""The behaviour and viseme tables (data/behaviour.yaml, data/visemes.yaml), loaded once."""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

from structface.errors import StructfaceError
from structface.model.landmarks import default_path
from structface.yamlio import load_data_file


@dataclass(frozen=True)
class Cluster:
    name: str
    rank: int
    aus: Mapping[str, float]        # FACS terms ("B28", "24") -> intensity
    closure: bool


PHONE_SETS = ("arpabet", "ipa", "xsampa", "espeak")
UNKNOWN_CLUSTER = "velar"           # a phone no table knows: a neutral, slightly open consonant
# IPA modifier letters that only colour a phone (aspiration, labialisation, palatalisation,
# velarisation, pharyngealisation, length, ejective); combining marks go the same way
_IPA_MODIFIERS = dict.fromkeys(map(ord, "ʰʷʲˠˤːˑʼ˞"), None)


def normalise(label: str, phoneset: str) -> str:
    """A phone label as its set's table spells it: ARPAbet upper case without stress digits
    (AH0, the schwa, as AX); IPA without length, diacritics or tie bars; X-SAMPA and espeak
    without length, "_" diacritics, syllabic "=" or stress marks."""
    label = label.strip()
    if phoneset == "arpabet":
        if label.upper() == "AH0":     # unstressed AH is the schwa (CMU's AX), not the open ʌ
            return "AX"
        return re.sub(r"\d", "", label).upper()
    if phoneset == "ipa":
        decomposed = unicodedata.normalize("NFD", label).translate(_IPA_MODIFIERS)
        base = "".join(c for c in decomposed if not unicodedata.combining(c))
        return unicodedata.normalize("NFC", base).replace("ɡ", "g")
    label = label.lstrip("'\",%")
    if phoneset == "xsampa":
        return label.split("_", 1)[0].replace("=", "").rstrip(":")
    return label


@dataclass(frozen=True)
class Tables:
    clusters: Mapping[str, Cluster]
    symbols: Mapping[str, Mapping[str, str]]    # phone set -> symbol -> cluster name
    silences: frozenset                          # labels meaning silence, lower case
    rate: Mapping[str, Mapping[str, float]]
    visual_lead: float
    closure_search: float
    deformable_rank: int
    behaviour: Mapping

    def is_silence(self, label: str) -> bool:
        return label.strip().lower() in self.silences

    def cluster_name(self, symbol: str, phoneset: str = "espeak") -> str | None:
        """The cluster of a (normalised) symbol of ``phoneset``, or None for one its table
        does not know."""
        if self.is_silence(symbol):
            return "silence"
        table = self.symbols[phoneset]
        name = table.get(symbol)
        if name is None and phoneset == "espeak":
            name = table.get(symbol.rstrip(":#2-/").strip())
        return name

    def cluster_of(self, symbol: str, phoneset: str = "espeak") -> Cluster:
        return self.clusters[self.cluster_name(symbol, phoneset) or UNKNOWN_CLUSTER]

    def detect_phoneset(self, labels) -> str:
        """Which set a list of aligner labels is in: IPA where any is not ASCII; otherwise the
        set whose table knows most of them (ARPAbet first on a tie, then X-SAMPA, espeak)."""
        spoken = [label.strip() for label in labels if not self.is_silence(label)]
        if not spoken:
            return "arpabet"
        if any(not label.isascii() for label in spoken):
            return "ipa"

        def known(phoneset):
            return sum(self.cluster_name(normalise(label, phoneset), phoneset) is not None
                       for label in spoken)

        return max(("arpabet", "xsampa", "espeak"), key=known)

    @property
    def emotions(self) -> tuple[str, ...]:
        """The emotions the behaviour table knows, neutral first."""
        return tuple(self.behaviour["emotions"])

    def emotion(self, name: str) -> Mapping:
        """An emotion's table, or a blend such as ``happiness:0.5+surprise:0.5`` (weights 0-1;
        ``sadness:0.4`` is a weak sadness): displays and actions scale by weight, rates and
        factors mix by weight with neutral filling the rest."""
        emotions = self.behaviour["emotions"]
        parts = []
        for piece in str(name).split("+"):
            label, _, weight = piece.strip().partition(":")
            if label not in emotions:
                raise StructfaceError(f"unknown emotion; expected one of {', '.join(emotions)}, "
                                      f"or a blend such as happiness:0.5+surprise:0.5",
                                      value=label)
            try:
                w = float(weight) if weight else 1.0
            except ValueError:
                w = float("nan")
            if not 0.0 <= w <= 1.0:
                raise StructfaceError("an emotion's weight is a number from 0 to 1", value=piece)
            parts.append((emotions[label], w))
        if len(parts) == 1 and parts[0][1] == 1.0:
            return parts[0][0]
        total = sum(w for _, w in parts)
        if total > 1.0 + 1e-9:
            raise StructfaceError("the weights of a blend add up to at most 1", value=name)
        parts.append((emotions["neutral"], 1.0 - total))
        blend = {}
        for key in ("aus", "baton", "accent"):
            mixed: dict = {}
            for table, w in parts:
                for au, value in table[key].items():
                    mixed[au] = mixed.get(au, 0.0) + w * value
            blend[key] = mixed
        for key in ("signals", "amplitude", "speed", "blink"):
            blend[key] = sum(w * table[key] for table, w in parts)
        blend["voice"] = {k: sum(w * table["voice"][k] for table, w in parts)
                          for k in ("pitch", "range", "rate")}
        return blend


def _check_terms(aus, what: str, source: str) -> None:
    """A table's AU keys are terms without an intensity (their values are the intensities):
    a one-sided lip AU is ``B28``; ``28B`` would read as AU28 at intensity B, both lips."""
    from structface.model.facs import _TERM
    for key in aus:
        match = _TERM.match(str(key))
        if match is None or match["letter"] or match["value"]:
            line = aus.line_of(key) if hasattr(aus, "line_of") else None
            raise StructfaceError(f"{what}: an AU key is [side]AU without an intensity (T28, "
                                  f"B28, L12, 25), its value the intensity", source=source,
                                  line=line, value=key)


@lru_cache(maxsize=1)
def tables() -> Tables:
    """The built-in viseme and behaviour tables."""
    return load_tables()


def load_tables(visemes_path: Path | None = None, behaviour_path: Path | None = None) -> Tables:
    """The viseme and behaviour tables from these files (the built-in ones by default)."""
    viseme_source, visemes = load_data_file(visemes_path, default_path("visemes.yaml"),
                                format_tag="structface-visemes/1",
                                keys={"rate", "visual_lead_s", "closure_search_s",
                                      "deformable_rank", "silences", "clusters"},
                                what="the viseme table")
    _, behaviour = load_data_file(behaviour_path, default_path("behaviour.yaml"),
                                  format_tag="structface-behaviour/1",
                                  keys={"blink", "accent_brows", "question_brows", "head",
                                        "gaze_away", "emotions"}, what="the behaviour table")
    clusters = {}
    symbols: dict[str, dict[str, str]] = {phoneset: {} for phoneset in PHONE_SETS}
    for name, body in visemes["clusters"].items():
        _check_terms(body["aus"], f"cluster {name}", viseme_source)
        clusters[name] = Cluster(name, int(body["rank"]),
                                 MappingProxyType({str(k): float(v) for k, v in body["aus"].items()}),
                                 bool(body.get("closure", False)))
        for phoneset in PHONE_SETS:
            for symbol in body.get(phoneset, []):
                symbols[phoneset].setdefault(str(symbol), name)
    silences = frozenset(str(label).strip().lower() for label in visemes["silences"])
    return Tables(MappingProxyType(clusters),
                  MappingProxyType({k: MappingProxyType(v) for k, v in symbols.items()}), silences,
                  MappingProxyType(dict(visemes["rate"])), float(visemes["visual_lead_s"]),
                  float(visemes["closure_search_s"]), int(visemes["deformable_rank"]), behaviour)
