"""The behaviour and viseme tables (data/behaviour.yaml, data/visemes.yaml), loaded once."""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

from structface import validate
from structface.errors import StructfaceError
from structface.model.landmarks import default_path
from structface.yamlio import load_data_file


@dataclass(frozen=True)
class Cluster:
    name: str
    rank: int                       # how much context deforms it (1 least); see visemes.yaml
    aus: Mapping[str, float]        # FACS terms ("B28", "24") -> intensity
    closure: bool                   # the lips close (p b m): never blended away
    vowel: bool = False
    silence: bool = False


PHONE_SETS = ("arpabet", "ipa", "xsampa", "espeak")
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
    unknown: str = "velar"          # the cluster of a phone no table knows (warned about)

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
        if name is None and phoneset == "ipa" and len(symbol) > 1:
            # a diphthong or cluster the table does not list (Mandarin's ɑu, Dutch's ɛi):
            # shaped as its first sound
            name = table.get(symbol[:2]) or table.get(symbol[0])
        return name

    def cluster_of(self, symbol: str, phoneset: str = "espeak") -> Cluster:
        """The symbol's cluster; the table's ``unknown`` one for a symbol it does not know
        (the front ends warn about those as they read them)."""
        return self.clusters[self.cluster_name(symbol, phoneset) or self.unknown]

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
        for key in ("aus", "baton", "accent", "posed"):
            mixed: dict = {}
            for table, w in parts:
                for au, value in (posed(table) if key == "posed" else table[key]).items():
                    mixed[au] = mixed.get(au, 0.0) + w * value
            blend[key] = mixed
        for key in ("signals", "amplitude", "speed", "blink"):
            blend[key] = sum(w * table[key] for table, w in parts)
        blend["voice"] = {k: sum(w * table["voice"][k] for table, w in parts)
                          for k in ("pitch", "range", "rate")}
        return blend


def posed(emotion: Mapping) -> Mapping[str, float]:
    """An emotion's posed prototype at intensity 1 (what a still of it shows): its table's
    ``posed`` terms, or its affect display where the table gives none."""
    return emotion.get("posed", emotion["aus"])


def table_terms(aus: Mapping[str, float]) -> list:
    """A table's AU mapping (``{"L12": 0.5, "25": 0.3}``) as AU terms with those intensities,
    by AU code."""
    from structface.model.facs import AUTerm
    terms = [AUTerm(*key_term(key), None, float(value)) for key, value in aus.items()]
    return sorted(terms, key=lambda t: (t.au, t.side or ""))


def key_term(key) -> tuple[int, str | None]:
    """A table's AU key (``L12``, ``B28``, ``25``; checked by ``_check_terms``) as its AU code
    and side (upper case, or None)."""
    from structface.model.facs import _TERM
    match = _TERM.match(str(key))
    return int(match["au"]), match["side"].upper() if match["side"] else None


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


VISEME_KEYS = {"rate", "visual_lead_s", "closure_search_s", "deformable_rank", "silences",
               "unknown", "clusters"}
CLUSTER_KEYS = {"rank", "aus", "closure", "vowel", "silence", *PHONE_SETS}
BEHAVIOUR_KEYS = {"blink", "accent_brows", "question_brows", "head", "gaze_away", "emotions"}
EMOTION_KEYS = {"aus", "signals", "amplitude", "speed", "blink", "baton", "accent", "voice"}
OPTIONAL_EMOTION_KEYS = {"posed"}


def load_tables(visemes_path: Path | None = None, behaviour_path: Path | None = None, *,
                catalog=None) -> Tables:
    """The viseme and behaviour tables from these files (the built-in ones by default),
    checked as the region and action files are (file, line and value on a mistake; AU keys
    against ``catalog`` where given), and frozen."""
    viseme_source, visemes = load_data_file(visemes_path, default_path("visemes.yaml"),
                                            format_tag="structface-visemes/1", keys=VISEME_KEYS,
                                            what="the viseme table")
    behaviour_source, behaviour = load_data_file(behaviour_path, default_path("behaviour.yaml"),
                                                 format_tag="structface-behaviour/1",
                                                 keys=BEHAVIOUR_KEYS, what="the behaviour table")
    clusters = {}
    symbols: dict[str, dict[str, str]] = {phoneset: {} for phoneset in PHONE_SETS}
    body_of = validate.mapping(visemes.get("clusters"), what="clusters", source=viseme_source,
                               line=visemes.line_of("clusters"))
    for name, body in body_of.items():
        clusters[name] = _cluster(str(name), body, viseme_source, catalog)
        for phoneset in PHONE_SETS:
            listed = body.get(phoneset, [])
            if not isinstance(listed, list):
                raise StructfaceError(f"cluster {name}: {phoneset} is a list of phones",
                                      source=viseme_source, line=body.line_of(phoneset),
                                      value=listed)
            for symbol in listed:
                symbols[phoneset].setdefault(str(symbol), str(name))
    unknown = str(visemes.get("unknown", "velar"))
    if unknown not in clusters:
        raise StructfaceError("unknown: the cluster of phones no table knows must be one of "
                              "the clusters", source=viseme_source,
                              line=visemes.line_of("unknown"), value=unknown)
    if not any(c.silence for c in clusters.values()) or not any(c.vowel for c in clusters.values()):
        raise StructfaceError("the clusters need one with `silence: true` and vowels with "
                              "`vowel: true`", source=viseme_source,
                              line=visemes.line_of("clusters"))
    rate = _rates(visemes, viseme_source)
    numbers = {key: validate.number(visemes.get(key), what=key, source=viseme_source,
                                    line=visemes.line_of(key), low=0, high=high)
               for key, high in (("visual_lead_s", 0.5), ("closure_search_s", 1.0),
                                 ("deformable_rank", 20))}
    silences = visemes.get("silences", [])
    if not isinstance(silences, list):
        raise StructfaceError("silences is a list of labels", source=viseme_source,
                              line=visemes.line_of("silences"), value=silences)
    _check_emotions(behaviour, behaviour_source, catalog)
    return Tables(MappingProxyType(clusters),
                  MappingProxyType({k: MappingProxyType(v) for k, v in symbols.items()}),
                  frozenset(str(label).strip().lower() for label in silences),
                  MappingProxyType(rate), numbers["visual_lead_s"], numbers["closure_search_s"],
                  int(numbers["deformable_rank"]), _frozen(behaviour), unknown)


def _cluster(name: str, body, source: str, catalog) -> Cluster:
    what = f"cluster {name}"
    body = validate.mapping(body, what=what, source=source, line=getattr(body, "line", None))
    validate.known_keys(body, CLUSTER_KEYS, what=what, source=source)
    rank = validate.number(body.get("rank"), what=f"{what} rank", source=source,
                           line=body.line_of("rank"), low=0, high=20)
    flags = {}
    for flag in ("closure", "vowel", "silence"):
        value = body.get(flag, False)
        if not isinstance(value, bool):
            raise StructfaceError(f"{what}: {flag} is true or false", source=source,
                                  line=body.line_of(flag), value=value)
        flags[flag] = value
    aus = _aus(body.get("aus", {}), what, source, catalog, line=body.line_of("aus"))
    return Cluster(name, int(rank), aus, **flags)


def _aus(aus, what: str, source: str, catalog, *, line) -> Mapping[str, float]:
    """A table's AU terms and their intensities (0-1), checked."""
    aus = validate.mapping(aus, what=f"{what} aus", source=source, line=line)
    _check_terms(aus, what, source)
    out = {}
    for key, value in aus.items():
        at = aus.line_of(key) if hasattr(aus, "line_of") else line
        out[str(key)] = validate.number(value, what=f"{what}: AU {key}", source=source, line=at,
                                        low=0, high=1)
        if catalog is not None:
            code, _ = key_term(key)
            if code not in catalog.aus:
                raise StructfaceError(f"{what}: AU{code} is not in the AU catalogue",
                                      source=source, line=at, value=key)
    return MappingProxyType(out)


def _rates(visemes, source: str) -> dict:
    rates = validate.mapping(visemes.get("rate"), what="rate", source=source,
                             line=visemes.line_of("rate"))
    out = {}
    for name in ("slow", "normal", "fast"):
        row = validate.mapping(rates.get(name), what=f"rate {name}", source=source,
                               line=rates.line_of(name) if name in rates else rates.line)
        out[name] = MappingProxyType({part: validate.number(
            row.get(part), what=f"rate {name} {part}", source=source,
            line=row.line_of(part) if part in row else row.line, low=0, high=2)
            for part in ("lips", "jaw")})
    return out


def _check_emotions(behaviour, source: str, catalog) -> None:
    emotions = validate.mapping(behaviour.get("emotions"), what="emotions", source=source,
                                line=behaviour.line_of("emotions"))
    if "neutral" not in emotions:
        raise StructfaceError("emotions need a neutral one", source=source,
                              line=behaviour.line_of("emotions"))
    for name, body in emotions.items():
        what = f"emotion {name}"
        body = validate.mapping(body, what=what, source=source, line=emotions.line_of(name))
        validate.known_keys(body, EMOTION_KEYS | OPTIONAL_EMOTION_KEYS, what=what,
                            source=source)
        missing = EMOTION_KEYS - set(body)
        if missing:
            raise StructfaceError(f"{what}: give {', '.join(sorted(missing))}", source=source,
                                  line=emotions.line_of(name))
        for key in ("aus", "baton", "accent", "posed"):
            if key in body:
                _aus(body[key], f"{what} {key}", source, catalog, line=body.line_of(key))
        for key in ("signals", "amplitude", "speed", "blink"):
            validate.number(body[key], what=f"{what} {key}", source=source,
                            line=body.line_of(key), low=0, high=5)
        voice = validate.mapping(body["voice"], what=f"{what} voice", source=source,
                                 line=body.line_of("voice"))
        for key, high in (("pitch", 100), ("range", 100), ("rate", 3)):
            validate.number(voice.get(key), what=f"{what} voice {key}", source=source,
                            line=body.line_of("voice"), low=0, high=high)


def _frozen(value):
    """A loaded YAML value, read-only all the way down."""
    if isinstance(value, dict):
        return MappingProxyType({k: _frozen(v) for k, v in value.items()})
    if isinstance(value, list):
        return tuple(_frozen(v) for v in value)
    return value
