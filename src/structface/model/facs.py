"""FACS notation both ways: coder strings such as ``1+2+5B+26`` or ``R12A+L14``.

Grammar (FACS_REFERENCE.md 1.4, with a continuous extension)::

    event     = "0" | term { "+" term }
    term      = ["AU"] [side] ["AU"] code [letter | "@" number]   (AU12, AU 1, L12, R12A)
    side      = L | R (subject's left/right) | T | B (top/bottom lip) | U (one side, unspecified)
              | A (asymmetric) | S (symmetric)
    letter    = A | B | C | D | E      (trace .. maximum)
    number    = intensity in [0, 1], e.g. 12@0.35

``0`` is the neutral face. Spaces around ``+`` and an ``AU`` prefix (OpenFace's and papers'
``AU12``, ``AU1+AU2``, ``AU 1+4+15``) are accepted; the canonical form prints without them. A
``U`` term (one-sided, side unspecified) is parsed and printed but moves nothing.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from structface.errors import StructfaceError
from structface.model.aus import LETTERS, AUCatalog

SIDES = "LRTBUAS"
# ASCII digits only: \d took Arabic-Indic and other digits, so that "١٢" posed AU12
_CODE = r"^(?:AU\s*)?(?P<side>[LRTBUAS])?\s*(?:AU\s*)?(?P<au>[0-9]{1,2})"   # AU12, L12, AU 1
_TERM = re.compile(_CODE + r"(?:\s*(?P<letter>[A-E])|\s*@\s*(?P<value>[-+0-9.eE]+|nan|inf)"
                   r"|\s*:\s*(?P<scaled>[-+0-9.eE]+|nan|inf))?$", re.IGNORECASE)
_BAD_LETTER = re.compile(_CODE + r"\s*[A-Z]+$", re.IGNORECASE)     # 12F: past E
SOURCE = "FACS string"


@dataclass(frozen=True)
class AUTerm:
    """One AU of an event: code, optional side, optional letter or continuous intensity."""

    au: int
    side: str | None = None
    letter: str | None = None
    value: float | None = None

    def intensity(self, catalog: AUCatalog) -> float:
        if self.value is not None:
            return self.value
        if self.letter is not None:
            return catalog.letters[self.letter]
        return catalog.default_intensity(self.au)

    @property
    def bilateral(self) -> bool:
        return self.side in (None, "A", "S")

    def label(self) -> str:
        return f"{self.side or ''}{self.au}"


# the neutral face as coders and new users write it (upper case; "neutral" was a new user's
# first try, refused as an unknown term)
NEUTRAL = ("0", "AU0", "AU 0", "NEUTRAL")


def parse_facs(text: str, catalog: AUCatalog) -> tuple[AUTerm, ...]:
    """Parse a coder string; ``0`` (or ``AU0``, ``neutral``) gives the empty (neutral) event.

    Raises StructfaceError naming the term and its position for unknown AUs, sides an AU cannot
    take, intensities outside [0, 1], repeated AUs and FACS's mutually exclusive pairs.
    """
    if not isinstance(text, str):
        raise StructfaceError("a FACS string must be text", source=SOURCE, value=text)
    cleaned = text.strip()
    if not cleaned:
        raise StructfaceError("empty FACS string (write 0 for the neutral face)", source=SOURCE,
                              value=text)
    if cleaned.upper() in NEUTRAL:
        return ()
    if len(cleaned) > MAX_CHARS:
        raise StructfaceError(f"a FACS string of {len(cleaned):,} characters; one event is at "
                              f"most {MAX_CHARS:,} (every AU on both sides is under 1,000)",
                              source=SOURCE, value=_shown(cleaned))
    terms, left_out = [], []
    for position, raw in enumerate(cleaned.split("+"), start=1):
        code = _supplementary(raw.strip(), catalog)
        if code is not None:
            left_out.append(f"{code} ({SUPPLEMENTARY[code]})")
            continue
        terms.append(_parse_term(raw.strip(), position, text, catalog))
    _check_repeats(terms, text)
    _check_exclusive(terms, text, catalog)
    if left_out:
        import warnings

        from structface.errors import StructfaceWarning
        warnings.warn(StructfaceWarning(f"FACS {_shown(cleaned)!r}: not face movements, left "
                                        f"out: {', '.join(left_out)}"), stacklevel=2)
    return tuple(terms)


# FACS's supplementary codes that datasets carry in their AU strings and a face cannot show
# (FACS_REFERENCE section 1, [S3]): codes for speech, visibility and gross behaviour
SUPPLEMENTARY = {50: "speech", 70: "brows and forehead not visible", 71: "eyes not visible",
                 72: "lower face not visible", 73: "entire face not visible", 74: "unscorable",
                 80: "swallow", 81: "chewing", 82: "shoulder shrug",
                 84: "head shake back and forth", 85: "head nod up and down", 91: "flash",
                 92: "partial flash"}


def _supplementary(raw: str, catalog: AUCatalog) -> int | None:
    """The code of a term that is one of SUPPLEMENTARY (and not in the catalogue), or None."""
    match = _TERM.match(raw)
    if not match:
        return None
    code = int(match["au"])
    return code if code in SUPPLEMENTARY and catalog.info(code) is None else None


MAX_CHARS = 4000


def _shown(text: str) -> str:
    """The text as a message quotes it: a long one by its start and end."""
    text = text.strip()
    return text if len(text) <= 80 else f"{text[:60]} ... {text[-12:]}"


def validate_terms(terms, catalog: AUCatalog) -> tuple[AUTerm, ...]:
    """Check AUTerm values built in code by the same rules as a parsed string, keeping their
    intensities exactly."""
    terms = tuple(terms)
    text = format_facs(terms, catalog, continuous=True) if all(
        isinstance(t, AUTerm) for t in terms) else repr(terms)
    checked = []
    for position, term in enumerate(terms, start=1):
        if not isinstance(term, AUTerm):
            raise StructfaceError(f"term {position} is not an AUTerm", source=SOURCE, value=term)
        value = term.value
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))):
            raise StructfaceError(f"term {position}: intensity must be a number", source=SOURCE,
                                  value=value)
        if term.letter is not None and term.letter not in LETTERS:
            raise StructfaceError(f"term {position}: intensity letters are A to E", source=SOURCE,
                                  value=term.letter)
        if term.side is not None and (not isinstance(term.side, str) or term.side not in SIDES):
            raise StructfaceError(f"term {position}: sides are {', '.join(SIDES)}", source=SOURCE,
                                  value=term.side)
        raw = format_facs([AUTerm(term.au, term.side, term.letter, None)], catalog) \
            if isinstance(term.au, int) and not isinstance(term.au, bool) else str(term.au)
        parsed = _parse_term(raw, position, text, catalog)
        if value is not None and (not math.isfinite(value) or not 0.0 <= value <= 1.0):
            raise StructfaceError(f"term {position}: intensity must be from 0 to 1", source=SOURCE,
                                  value=value)
        checked.append(AUTerm(parsed.au, parsed.side, parsed.letter,
                              None if value is None else float(value)))
    _check_repeats(checked, text)
    _check_exclusive(checked, text, catalog)
    return tuple(checked)


def _parse_term(raw: str, position: int, text: str, catalog: AUCatalog) -> AUTerm:
    where = f"term {position} of {_shown(text)!r}"
    match = _TERM.match(raw)
    if not match and _BAD_LETTER.match(raw):
        raise StructfaceError(f"{where}: intensity letters run A (trace) to E (maximum); "
                              f"or write @0.35 for a number from 0 to 1", source=SOURCE,
                              value=raw)
    if not match:
        raise StructfaceError(f"{where} is not [side]AU[intensity], e.g. 12, R12A, 25B, 12@0.4, "
                              "12:3 (0-5)", source=SOURCE, value=raw)
    code = int(match["au"])
    info = catalog.info(code)
    if info is None:
        raise StructfaceError(f"{where}: AU{code} is not in the AU catalogue", source=SOURCE,
                              value=raw)
    side = match["side"].upper() if match["side"] else None
    if side in ("L", "R", "U") and not info.unilateral:
        raise StructfaceError(f"{where}: AU{code} ({info.name}) has no one-sided form",
                              source=SOURCE, value=raw)
    if side in ("T", "B") and not info.lips:
        raise StructfaceError(f"{where}: AU{code} ({info.name}) has no top/bottom-lip form",
                              source=SOURCE, value=raw)
    if side in (None, "A", "S") and not info.bilateral:
        raise StructfaceError(f"{where}: AU{code} ({info.name}) is one-sided: write L{code} or "
                              f"R{code}", source=SOURCE, value=raw)
    value = None
    if match["value"] is not None:
        try:
            value = float(match["value"])
        except ValueError:
            raise StructfaceError(f"{where}: intensity after @ must be a number", source=SOURCE,
                                  value=raw) from None
        if not math.isfinite(value) or not 0.0 <= value <= 1.0:
            raise StructfaceError(f"{where}: intensity must be from 0 to 1", source=SOURCE,
                                  value=raw)
    letter = match["letter"].upper() if match["letter"] else None
    if match["scaled"] is not None:
        letter, value = _from_five(match["scaled"], where, raw, catalog)
    return AUTerm(code, side, letter, value)


def _from_five(number: str, where: str, raw: str, catalog: AUCatalog):
    """(letter, value) of an intensity on the 0-5 scale of DISFA, BP4D and OpenFace: a whole
    1-5 is that letter (1 = A ... 5 = E, as those datasets code them), 0 is none, and a number
    between runs straight between its neighbours' letter values."""
    try:
        x = float(number)
    except ValueError:
        x = math.nan
    if not math.isfinite(x) or not 0.0 <= x <= 5.0:
        raise StructfaceError(f"{where}: intensity after : is a number from 0 to 5 (1 = A ... "
                              f"5 = E)", source=SOURCE, value=raw)
    if x == int(x) and x >= 1:
        return LETTERS[int(x) - 1], None
    levels = [0.0] + [catalog.letters[k] for k in LETTERS]
    return None, float(np.interp(x, range(6), levels))


def _sides_covered(term: AUTerm) -> set[str]:
    if term.side in ("L", "R"):
        return {term.side}
    if term.side in ("T", "B"):
        return {term.side}
    if term.side == "U":
        return {"U"}
    return {"L", "R", "T", "B"}


def _check_repeats(terms: list[AUTerm], text: str) -> None:
    seen: dict[int, list[AUTerm]] = {}
    for term in terms:
        for other in seen.get(term.au, []):
            if _sides_covered(term) & _sides_covered(other) or "U" in (term.side, other.side):
                raise StructfaceError(f"AU{term.au} appears twice in {_shown(text)!r} "
                                      f"({other.label()} and {term.label()})", source=SOURCE,
                                      value=term.label())
        seen.setdefault(term.au, []).append(term)


def _matches(pattern, term: AUTerm, catalog: AUCatalog) -> bool:
    if pattern.au != term.au:
        return False
    if pattern.side == "S" and not term.bilateral:
        return False
    if pattern.side in ("T", "B") and term.side not in (pattern.side, None, "A", "S"):
        return False
    if pattern.letter is not None and term.intensity(catalog) < catalog.letters[pattern.letter]:
        return False
    return True


def _check_exclusive(terms: list[AUTerm], text: str, catalog: AUCatalog) -> None:
    present = {t.au for t in terms}
    for rule in catalog.exclusions:
        if rule.first.au not in present or rule.second.au not in present:
            continue                    # (a rule's patterns match only their own AU)
        firsts = [t for t in terms if _matches(rule.first, t, catalog)]
        seconds = [t for t in terms if _matches(rule.second, t, catalog)]
        for a in firsts:
            for b in seconds:
                if a is not b and _same_place(a, b):
                    raise StructfaceError(
                        f"{_shown(text)!r} combines {rule.first.text} and {rule.second.text}, "
                        f"which FACS scores as mutually exclusive "
                        f"({catalog.aus[a.au].name} / {catalog.aus[b.au].name})",
                        source=SOURCE, value=f"{format_term(a, catalog)}+{format_term(b, catalog)}")


def _same_place(a: AUTerm, b: AUTerm) -> bool:
    """Two one-sided terms on opposite sides do not collide (L5 with R43 is a valid event)."""
    if a.side in ("L", "R") and b.side in ("L", "R"):
        return a.side == b.side
    return True


def format_term(term: AUTerm, catalog: AUCatalog | None = None, *, continuous: bool = False) -> str:
    text = f"{term.side or ''}{term.au}"
    if term.letter is not None and (term.value is None or not continuous):
        return text + term.letter
    if term.value is not None:
        if continuous or catalog is None:
            return text + "@" + f"{term.value:.4f}".rstrip("0").rstrip(".").replace("@", "")
        return text + catalog.letter_for(term.value)
    return text


def format_facs(terms, catalog: AUCatalog | None = None, *, continuous: bool = False) -> str:
    """Print an event as a coder string; the neutral event prints as ``0``.

    Continuous intensities print as the letter whose band holds them, or as ``@value`` with
    ``continuous=True``.
    """
    terms = tuple(terms)
    if not terms:
        return "0"
    return "+".join(format_term(t, catalog, continuous=continuous) for t in terms)
