"""The AU catalogue: codes, names, sidedness, intensity letters and curves, exclusive pairs."""

from __future__ import annotations

import bisect
import math
import re
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

from structface.errors import StructfaceError
from structface import validate
from structface.model.landmarks import default_path
from structface.yamlio import load_data_file

LETTERS = "ABCDE"
KINDS = ("AU", "AD", "GB", "position")
_PATTERN = re.compile(r"^(?P<side>[LRTBS])?(?P<au>[0-9]{1,2})(?P<letter>[A-E])?$")


@dataclass(frozen=True)
class AUInfo:
    code: int
    name: str
    muscles: str
    kind: str
    unilateral: bool        # L/R allowed
    bilateral: bool         # allowed without a side
    lips: bool              # T/B allowed
    unscored: float | None  # intensity when written without a letter (None: the catalogue's)
    curve: tuple[tuple[float, float], ...]
    line: int


@dataclass(frozen=True)
class TermPattern:
    """One half of an exclusive pair: an AU, optionally limited to a side and a minimum letter."""

    au: int
    side: str | None
    letter: str | None
    text: str


@dataclass(frozen=True)
class Exclusion:
    first: TermPattern
    second: TermPattern
    line: int


@dataclass(frozen=True)
class AUCatalog:
    source: str
    aus: Mapping[int, AUInfo]
    letters: Mapping[str, float]
    unscored: float
    exclusions: tuple[Exclusion, ...]

    def info(self, code: int) -> AUInfo | None:
        return self.aus.get(code)

    def letter_for(self, value: float) -> str:
        """The letter whose band holds ``value`` (bands split halfway between letters)."""
        values = [self.letters[l] for l in LETTERS]
        cuts = [(a + b) / 2 for a, b in zip(values, values[1:])]
        return LETTERS[bisect.bisect_right(cuts, value)]

    def default_intensity(self, code: int) -> float:
        info = self.aus[code]
        return info.unscored if info.unscored is not None else self.unscored

    def gain(self, code: int, intensity: float) -> float:
        """Fraction of the AU's macro applied at ``intensity`` (its curve, else identity)."""
        curve = self.aus[code].curve
        if not curve:
            return intensity
        xs = [0.0] + [x for x, _ in curve]
        ys = [0.0] + [y for _, y in curve]
        if intensity >= xs[-1]:
            return ys[-1]
        i = bisect.bisect_right(xs, intensity) - 1
        t = (intensity - xs[i]) / (xs[i + 1] - xs[i])
        return ys[i] + t * (ys[i + 1] - ys[i])


def load_aus(path: Path | None = None) -> AUCatalog:
    source, data = load_data_file(path, default_path("aus.yaml"), format_tag="structface-aus/1",
                                  keys={"intensity", "curves", "aus", "exclusive"}, what="the AU catalogue")
    intensity = validate.mapping(data.get("intensity"), what="intensity", source=source,
                                 line=data.line_of("intensity"))
    letters_raw = validate.mapping(intensity.get("letters"), what="intensity.letters",
                                   source=source, line=intensity.line_of("letters"))
    letters = {}
    for letter in LETTERS:
        if letter not in letters_raw:
            raise StructfaceError(f"intensity.letters needs {letter}", source=source,
                                  line=intensity.line_of("letters"))
        letters[letter] = validate.number(letters_raw[letter], what=f"letter {letter}",
                                          source=source, line=intensity.line_of("letters"),
                                          low=0, high=1)
    if any(letters[a] >= letters[b] for a, b in zip(LETTERS, LETTERS[1:])):
        raise StructfaceError("intensity letters must increase from A to E", source=source,
                              line=intensity.line_of("letters"), value=letters)
    unscored = validate.number(intensity.get("unscored", 0.5), what="unscored", source=source,
                               line=intensity.line_of("unscored"), low=0, high=1)
    curves = _curves(validate.mapping(data.get("curves", {}), what="curves", source=source,
                                      line=data.line_of("curves")), source)
    aus = {}
    table = validate.mapping(data.get("aus"), what="aus", source=source, line=data.line_of("aus"))
    for key, entry in table.items():
        line = table.line_of(key)
        if isinstance(key, bool) or not isinstance(key, int) or not 1 <= key <= 99:
            raise StructfaceError("AU codes must be whole numbers from 1 to 99", source=source,
                                  line=line, value=key)
        aus[key] = _au_info(key, entry, curves, source, line)
    pairs = validate.sequence(data.get("exclusive", []), what="exclusive (a list of pairs)",
                              source=source, line=data.line_of("exclusive"))
    exclusions = tuple(_exclusion(text, aus, source, pairs.line_of(i))
                       for i, text in enumerate(pairs))
    return AUCatalog(source, MappingProxyType(aus), MappingProxyType(letters), unscored,
                     exclusions)


def _curves(raw, source):
    curves = {}
    for name, points in raw.items():
        line = raw.line_of(name)
        if not isinstance(points, list) or not points:
            raise StructfaceError("a curve is a list of [intensity, gain] pairs", source=source,
                                  line=line, value=name)
        parsed = []
        for point in points:
            if not isinstance(point, list) or len(point) != 2:
                raise StructfaceError("a curve point is [intensity, gain]", source=source,
                                      line=line, value=point)
            x = validate.number(point[0], what="curve intensity", source=source, line=line,
                                low=0, high=1)
            y = validate.number(point[1], what="curve gain", source=source, line=line, low=0,
                                high=2)
            parsed.append((x, y))
        xs = [0.0] + [x for x, _ in parsed]
        ys = [0.0] + [y for _, y in parsed]
        if any(b <= a for a, b in zip(xs, xs[1:])) or any(b < a for a, b in zip(ys, ys[1:])):
            raise StructfaceError("a curve must rise: intensities strictly, gains never falling",
                                  source=source, line=line, value=name)
        curves[name] = tuple(parsed)
    return curves


def _au_info(code, entry, curves, source, line) -> AUInfo:
    entry = validate.mapping(entry, what=f"AU {code}", source=source, line=line)
    validate.known_keys(entry, {"name", "muscles", "kind", "unilateral", "bilateral", "lips",
                                "unscored", "curve"}, what=f"AU {code}", source=source)
    kind = entry.get("kind", "AU")
    if kind not in KINDS:
        raise StructfaceError(f"AU {code}: kind must be one of {', '.join(KINDS)}", source=source,
                              line=line, value=kind)
    for flag in ("unilateral", "bilateral", "lips"):
        if flag in entry and not isinstance(entry[flag], bool):
            raise StructfaceError(f"AU {code}: {flag} must be true or false", source=source,
                                  line=line, value=entry[flag])
    curve_name = entry.get("curve")
    if curve_name is not None and curve_name not in curves:
        raise StructfaceError(f"AU {code}: unknown curve", source=source, line=line,
                              value=curve_name)
    unscored = entry.get("unscored")
    if unscored is not None:
        unscored = validate.number(unscored, what=f"AU {code} unscored", source=source, line=line,
                                   low=0, high=1)
    return AUInfo(code=code, name=str(entry.get("name", f"AU{code}")),
                  muscles=str(entry.get("muscles", "")), kind=kind,
                  unilateral=entry.get("unilateral", False), bilateral=entry.get("bilateral", True),
                  lips=entry.get("lips", False), unscored=unscored,
                  curve=curves.get(curve_name, ()) if curve_name else (), line=line)


def _exclusion(text, aus, source, line) -> Exclusion:
    parts = str(text).split()
    if len(parts) != 2:
        raise StructfaceError("an exclusive pair is two terms such as `26 27` or `5 7E`",
                              source=source, line=line, value=text)
    patterns = []
    for part in parts:
        match = _PATTERN.match(part.upper())
        if not match or int(match["au"]) not in aus:
            raise StructfaceError("unknown AU term in an exclusive pair", source=source,
                                  line=line, value=part)
        patterns.append(TermPattern(int(match["au"]), match["side"], match["letter"], part))
    return Exclusion(patterns[0], patterns[1], line)


def finite_intensity(value: float, *, what: str, source: str) -> float:
    if not isinstance(value, (int, float)) or isinstance(value, bool) or math.isnan(value) \
            or not 0.0 <= value <= 1.0:
        raise StructfaceError(f"{what}: an intensity must be a number from 0 to 1", source=source,
                              value=value)
    return float(value)
