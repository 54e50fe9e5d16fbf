"""Action macros: the paper's Figure 9 format, extended with primitives, rotations and templates.

A macro is a list of steps, each a primitive action on a region or group (or a call of another
macro). Loading checks every step against the region database: an action a region cannot take is
refused with its file and line (paper 7.1: non-accessible actions are rejected).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

from structface.errors import StructfaceError
from structface.model.directions import (MOVE_DIRECTIONS, ROTATE_DIRECTIONS, axis_limits,
                                         canonical_direction, rotation_axis, rotation_limits, unit)
from structface.model.landmarks import default_path
from structface.model.regions import PRIMITIVES, Region, RegionDB
from structface.yamlio import MAX_DATA_BYTES, read_text

SCALARS = ("wrinkle", "line")
MAX_AMOUNT = 2.0


@dataclass(frozen=True)
class Step:
    target: str              # region or group name; for a call, the macro's name
    primitive: str           # "move", "rotate", "wrinkle", "line", "call", or a shape primitive
    direction: str | None
    amount: float
    above: float             # engages above this intensity
    angle: float | None      # wrinkle/line orientation, degrees from horizontal
    line: int


@dataclass(frozen=True)
class Macro:
    name: str
    steps: tuple[Step, ...]
    line: int


@dataclass(frozen=True)
class MacroSet:
    source: str
    macros: Mapping[str, Macro]

    def __contains__(self, name: str) -> bool:
        return name.upper() in self.macros

    def get(self, name: str) -> Macro | None:
        return self.macros.get(name.upper())


@dataclass(frozen=True)
class Primitive:
    """One expanded primitive action on one minimal region, before intensity is applied."""

    region: str
    primitive: str
    direction: str | None
    amount: float
    above: float
    angle: float | None
    line: int


def load_macros(path: Path | None = None, *, regions: RegionDB) -> MacroSet:
    path = Path(path) if path is not None else default_path("actions.macros")
    return parse_macros(read_text(path, max_bytes=MAX_DATA_BYTES), source=str(path),
                        regions=regions)


def parse_macros(text: str, *, source: str, regions: RegionDB) -> MacroSet:
    raw: list[tuple[str, int, list[tuple[int, list[str]]]]] = []
    for number, raw_line in enumerate(text.splitlines(), start=1):
        body = raw_line.split(";", 1)[0].split("#", 1)[0].strip()
        if not body:
            continue
        words = body.split()
        if words[0].upper() == "MACRO":
            if len(words) != 2:
                raise StructfaceError("expected `MACRO NAME`", source=source, line=number,
                                      value=body)
            raw.append((words[1].upper(), number, []))
        elif not raw:
            raise StructfaceError("an action line before the first MACRO", source=source,
                                  line=number, value=body)
        else:
            raw[-1][2].append((number, words))
    macros: dict[str, Macro] = {}
    for name, line, lines in raw:
        for instance, side in _instances(name):
            if instance in macros:
                raise StructfaceError("macro defined twice", source=source, line=line,
                                      value=instance)
            steps = tuple(_parse_step(words, number, side, source) for number, words in lines)
            if not steps:
                raise StructfaceError("macro has no actions", source=source, line=line,
                                      value=instance)
            macros[instance] = Macro(instance, steps, line)
    macro_set = MacroSet(source, MappingProxyType(macros))
    _check(macro_set, regions)
    return macro_set


def _instances(name: str) -> list[tuple[str, str | None]]:
    if name.endswith("*"):
        stem = name[:-1]
        if not stem:
            raise StructfaceError("a template needs a name before *", value=name)
        return [(stem + "L", "left"), (stem + "R", "right")]
    return [(name, None)]


def _amount(word: str, source: str, line: int) -> float:
    try:
        value = float(word)
    except ValueError:
        raise StructfaceError("expected an amount (a number)", source=source, line=line,
                              value=word) from None
    if not (0.0 < value <= MAX_AMOUNT):
        raise StructfaceError(f"an amount must be above 0 and at most {MAX_AMOUNT:g}",
                              source=source, line=line, value=word)
    return value


def _parse_step(words: list[str], line: int, side: str | None, source: str) -> Step:
    options = {}
    plain = []
    for word in words:
        if "=" in word:
            key, _, value = word.partition("=")
            key = key.lower()
            if key not in ("above", "angle"):
                raise StructfaceError("unknown option (expected above= or angle=)", source=source,
                                      line=line, value=word)
            try:
                options[key] = float(value)
            except ValueError:
                raise StructfaceError(f"option {key} needs a number", source=source, line=line,
                                      value=word) from None
        else:
            plain.append(word)
    above = options.get("above", 0.0)
    if not 0.0 <= above < 1.0:
        raise StructfaceError("above= must be in [0, 1)", source=source, line=line, value=above)
    angle = options.get("angle")
    if angle is not None and not -180.0 <= angle <= 180.0:
        raise StructfaceError("angle= must be in [-180, 180] degrees", source=source, line=line,
                              value=angle)
    if not plain:
        raise StructfaceError("expected a region or macro before the options", source=source,
                              line=line, value=" ".join(words))
    target = _target(plain[0], side, source, line)
    if len(plain) == 2:
        return Step(target, "call", None, _amount(plain[1], source, line), above, angle, line)
    if len(plain) == 3:
        word = plain[1].lower()
        direction = canonical_direction(word)
        if direction is not None and direction in MOVE_DIRECTIONS:
            return Step(target, "move", direction, _amount(plain[2], source, line), above, angle,
                        line)
        if word in PRIMITIVES or word in SCALARS:
            return Step(target, word, None, _amount(plain[2], source, line), above, angle, line)
        raise StructfaceError("expected a direction (UP, DOWN, MED, LAT, FWD, BACK, LEFT, RIGHT) "
                              "or a primitive (BULGE, WRINKLE, ...)", source=source, line=line,
                              value=plain[1])
    if len(plain) == 4 and plain[1].upper() in ("MOVE", "ROTATE"):
        kind = plain[1].lower()
        direction = canonical_direction(plain[2])
        allowed = MOVE_DIRECTIONS if kind == "move" else ROTATE_DIRECTIONS
        if direction is None or direction not in allowed:
            raise StructfaceError(f"unknown {kind.upper()} direction", source=source, line=line,
                                  value=plain[2])
        return Step(target, kind, direction, _amount(plain[3], source, line), above, angle, line)
    raise StructfaceError("expected `REGION DIRECTION AMOUNT`, `REGION MOVE|ROTATE DIRECTION "
                          "AMOUNT`, `REGION PRIMITIVE AMOUNT` or `MACRO AMOUNT`", source=source,
                          line=line, value=" ".join(words))


def _target(word: str, side: str | None, source: str, line: int) -> str:
    name = word.lower()
    if name.startswith("*-") or name.endswith("*"):
        if side is None:
            raise StructfaceError("`*` stands for a side only inside a template (MACRO NAME*)",
                                  source=source, line=line, value=word)
        if name.startswith("*-"):
            return f"{side}-{name[2:]}"
        return name[:-1] + side[0]
    return name


# --------------------------------------------------------------------------------------------------
# checking against the regions


def _check(macros: MacroSet, regions: RegionDB) -> None:
    for macro in macros.macros.values():
        for step in macro.steps:
            if step.primitive == "call":
                if step.target.upper() not in macros.macros:
                    raise StructfaceError("unknown macro or region (a two-word line calls a "
                                          "macro)", source=macros.source, line=step.line,
                                          value=step.target.upper())
                continue
            members = regions.members(step.target)
            if members is None:
                raise StructfaceError("unknown region", source=macros.source, line=step.line,
                                      value=step.target.upper())
            reasons = [refusal(regions.regions[m], step.primitive, step.direction)
                       for m in members]
            if all(reasons):
                raise StructfaceError(f"{step.target.upper()} cannot take this action: "
                                      f"{reasons[0]}", source=macros.source, line=step.line,
                                      value=step.primitive.upper() +
                                      (f" {step.direction.upper()}" if step.direction else ""))
    sizes: dict[str, tuple[int, tuple[str, ...]]] = {}
    for name in macros.macros:
        _flattened(macros, regions, name, (), sizes)


MAX_CALL_DEPTH = 32          # macros calling macros: the built-in ones go three deep
MAX_EXPANDED = 20_000        # primitive actions one macro may flatten to (the largest: 44)


def _flattened(macros: MacroSet, regions: RegionDB, name: str, chain: tuple[str, ...],
               known: dict) -> tuple[int, tuple[str, ...]]:
    """How many primitive actions ``name`` flattens to and its deepest chain of calls, each
    macro worked out once (``known``): walking every path, a file of 40 macros each calling
    the next twice took 2^40 steps to check. Refuses a cycle, calls over MAX_CALL_DEPTH deep
    and a macro that flattens to over MAX_EXPANDED actions, naming the chain."""
    if name in known:
        return known[name]
    macro = macros.macros[name]
    if name in chain:
        raise StructfaceError("macros call each other in a cycle: " + " -> ".join(chain + (name,)),
                              source=macros.source, line=macro.line, value=name)
    if len(chain) >= MAX_CALL_DEPTH:
        raise StructfaceError(f"macros call each other over {MAX_CALL_DEPTH} deep: "
                              + _chain_text(chain + (name,)), source=macros.source,
                              line=macro.line, value=name)
    total, deepest = 0, ()
    for step in macro.steps:
        if step.primitive == "call":
            count, calls = _flattened(macros, regions, step.target.upper(), chain + (name,),
                                      known)
            total += count
            deepest = max(deepest, calls, key=len)
        else:
            total += len(regions.members(step.target))
        if total > MAX_EXPANDED:
            raise StructfaceError(f"macro {name} expands to over {MAX_EXPANDED:,} actions "
                                  f"(through {_chain_text((name, step.target.upper()))})",
                                  source=macros.source, line=step.line, value=name)
    deepest = (name,) + deepest
    if len(deepest) > MAX_CALL_DEPTH:
        raise StructfaceError(f"macros call each other over {MAX_CALL_DEPTH} deep: "
                              + _chain_text(deepest), source=macros.source, line=macro.line,
                              value=name)
    known[name] = total, deepest
    return known[name]


def _chain_text(chain: tuple[str, ...]) -> str:
    shown = chain if len(chain) <= 6 else chain[:3] + ("...",) + chain[-2:]
    return " -> ".join(shown)


def refusal(region: Region, primitive: str, direction: str | None) -> str | None:
    """Why ``region`` cannot take the action, or None when it can (paper 7.1, accessibility)."""
    if primitive == "rotate":
        if region.rigid is None:
            return f"{region.name} is not a rigid figure and cannot ROTATE"
        axis = rotation_axis(direction, region.side)
        if axis is None:
            return f"{direction} is not a rotation of a midline figure"
        low, high = rotation_limits(region.rigid.max_rotation, region.side)
        limit = high[axis[0]] if axis[1] > 0 else -low[axis[0]]
        return None if limit > 0 else f"{region.name} cannot rotate {direction}"
    if primitive in SCALARS:
        capacity = region.wrinkle_capacity if primitive == "wrinkle" else region.line_capacity
        return None if capacity > 0 else f"{region.name} has no {primitive} capacity"
    if primitive == "furrow" and region.furrow is not None:
        return None if region.furrow.max_depth > 0 else f"{region.name} cannot deepen"
    if primitive == "move":
        directions = (direction,)
    else:
        directions = region.primitives.get(primitive)
        if not directions:
            return f"{region.name} does not define {primitive.upper()}"
    for d in directions:
        vector = unit(d, region.side)
        if vector is None:
            return f"{d} is not a direction of a midline region (use left/right)"
        low, high = axis_limits(region.max_motion, region.side)
        if reach(vector, low, high) <= 0:
            return f"{region.name} cannot move {d}"
    return None


def reach(vector, low, high) -> float:
    """How far a region can move along a unit axis vector (mm)."""
    return float(sum(abs(v) * (high[i] if v > 0 else -low[i]) for i, v in enumerate(vector) if v))


def expand(macros: MacroSet, name: str, regions: RegionDB, *, scale: float = 1.0,
           above: float = 0.0) -> list[Primitive]:
    """All primitive actions of a macro on minimal regions, calls flattened, in file order."""
    out: list[Primitive] = []
    for step in macros.macros[name.upper()].steps:
        gate = max(above, step.above)
        if step.primitive == "call":
            out.extend(expand(macros, step.target, regions, scale=scale * step.amount,
                              above=gate))
            continue
        for member in regions.members(step.target):
            out.append(Primitive(member, step.primitive, step.direction, scale * step.amount, gate,
                                 step.angle, step.line))
    return out
