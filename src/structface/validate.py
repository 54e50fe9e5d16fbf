"""Small checks shared by the data-file loaders; each raises a located StructfaceError."""

from __future__ import annotations

import math

from structface.errors import StructfaceError


def number(value, *, what: str, source: str, line: int | None, low: float | None = None,
           high: float | None = None) -> float:
    """A finite real number within [low, high]."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise StructfaceError(f"{what} must be a number", source=source, line=line, value=value)
    value = float(value)
    if not math.isfinite(value):
        raise StructfaceError(f"{what} must be finite", source=source, line=line, value=value)
    if low is not None and value < low:
        raise StructfaceError(f"{what} must be at least {low:g}", source=source, line=line,
                              value=value)
    if high is not None and value > high:
        raise StructfaceError(f"{what} must be at most {high:g}", source=source, line=line,
                              value=value)
    return value


def vector3(value, *, what: str, source: str, line: int | None) -> tuple[float, float, float]:
    """Three finite numbers."""
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise StructfaceError(f"{what} must be a list of three numbers [x, y, z]", source=source,
                              line=line, value=value)
    x, y, z = (number(v, what=what, source=source, line=line) for v in value)
    return (x, y, z)


def mapping(value, *, what: str, source: str, line: int | None) -> dict:
    if not isinstance(value, dict):
        raise StructfaceError(f"{what} must be a mapping", source=source, line=line, value=value)
    return value


def sequence(value, *, what: str, source: str, line: int | None) -> list:
    if not isinstance(value, list):
        raise StructfaceError(f"{what} must be a list", source=source, line=line, value=value)
    return value


def known_keys(data: dict, allowed: set[str], *, what: str, source: str) -> None:
    """Refuse keys a loader does not know (a typo would otherwise be ignored silently)."""
    for key in data:
        if key not in allowed:
            line = data.line_of(key) if hasattr(data, "line_of") else None
            raise StructfaceError(f"unknown key in {what}; expected one of {', '.join(sorted(allowed))}",
                                  source=source, line=line, value=key)


def name(value, *, what: str, source: str, line: int | None) -> str:
    """A lower-case hyphenated name."""
    if not isinstance(value, str) or not value or value != value.strip():
        raise StructfaceError(f"{what} must be a non-empty name", source=source, line=line,
                              value=value)
    text = value.lower()
    if not all(c.isalnum() or c == "-" for c in text):
        raise StructfaceError(f"{what} may hold only letters, digits and hyphens", source=source,
                              line=line, value=value)
    return text
