"""AU descriptions in the formalism of the paper's Figure 7, checked when an AU is applied.

::

    AU 1 -- Inner Brow Raiser
    Primary Changes:
      PC1: Move(dir=up): (* brow central)
    Secondary Changes:
      SC4: Wrinkle(angle=0): (forehead central)
    Tertiary Changes:
      TC5: Wrinkle(angle=0): (forehead medial *)
      TC6: Bulge: (forehead medial *)
    Predicates:
      P1: TC5 -> SC4
      P2: not (TC5 and TC6)
    Mandatory:
      PC1 or SC4

A change names a primitive (Move, Rotate, Wrinkle, Line, Furrow, Bulge, ...) with its parameters
and a region or group written as words in parentheses, ``*`` standing for the side the AU is applied
on. After an AU is applied, each change is *present* when the resolved face shows it (a move of at
least ``presence.move_fraction`` of the region's maximal motion that way, a scalar of at least
``presence.scalar`` of its capacity); then every predicate and the mandatory clause are evaluated.
Predicates use ``not``, ``and``, ``or``, ``->`` (implication, weakest) and parentheses.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import numpy as np

from structface.errors import StructfaceError
from structface.model.aus import AUCatalog
from structface.model.directions import (MOVE_DIRECTIONS, ROTATE_DIRECTIONS, axis_limits,
                                         canonical_direction, rotation_axis, rotation_limits, unit)
from structface.model.landmarks import default_path
from structface.model.macros import reach
from structface.model.regions import PRIMITIVES, RegionDB
from structface.yamlio import MAX_DATA_BYTES, read_text

SECTIONS = {"primary changes": "primary", "secondary changes": "secondary",
            "tertiary changes": "tertiary", "predicates": "predicates", "mandatory": "mandatory"}
CHANGE_KINDS = ("move", "rotate", "wrinkle", "line") + PRIMITIVES
_HEADER = re.compile(r"^AU\s*(?P<code>[0-9]{1,2})\s*(?:--|-|:)\s*(?P<name>.+)$", re.IGNORECASE)
_CHANGE = re.compile(r"^(?P<id>[A-Za-z]+\d+)\s*:\s*(?P<kind>[A-Za-z-]+)\s*(?:\((?P<args>[^)]*)\))?"
                     r"\s*:\s*(?P<targets>(\([^)]*\)\s*)+)$")
_PREDICATE = re.compile(r"^(?P<id>[A-Za-z]+\d+)\s*:\s*(?P<expr>.+)$")
_TOKENS = re.compile(r"\s*(->|\(|\)|[A-Za-z]+\d+|not\b|and\b|or\b|\S)", re.IGNORECASE)


@dataclass(frozen=True)
class Change:
    id: str
    level: str                  # primary | secondary | tertiary
    kind: str                   # move, rotate, wrinkle, line or a shape primitive
    direction: str | None
    angle: float | None
    targets: tuple[str, ...]    # region/group names with "*" for the side, e.g. "*-brow-central"
    line: int


@dataclass(frozen=True)
class Predicate:
    id: str
    text: str
    tree: tuple
    line: int


@dataclass(frozen=True)
class Description:
    au: int
    name: str
    changes: Mapping[str, Change]
    predicates: tuple[Predicate, ...]
    mandatory: Predicate | None
    sided: bool                 # some target names a side with "*"
    line: int


@dataclass(frozen=True)
class DescriptionSet:
    source: str
    descriptions: Mapping[int, Description]

    def get(self, au: int) -> Description | None:
        return self.descriptions.get(au)


@dataclass(frozen=True)
class Check:
    """The outcome of checking one AU (one side of it) against its description."""

    au: int
    side: str | None            # "left"/"right" for a sided description, else None
    present: tuple[str, ...]    # ids of the changes the face shows
    violated: tuple[str, ...]   # ids of predicates that do not hold
    mandatory_met: bool

    @property
    def ok(self) -> bool:
        return not self.violated and self.mandatory_met


def load_descriptions(path: Path | None = None, *, regions: RegionDB,
                      catalog: AUCatalog) -> DescriptionSet:
    path = Path(path) if path is not None else default_path("au_descriptions.txt")
    return parse_descriptions(read_text(path, max_bytes=MAX_DATA_BYTES), source=str(path),
                              regions=regions, catalog=catalog)


def parse_descriptions(text: str, *, source: str, regions: RegionDB,
                       catalog: AUCatalog) -> DescriptionSet:
    entries: dict[int, Description] = {}
    current = None
    section = None

    def finish():
        if current is not None:
            entries[current["au"]] = _build(current, source)

    for number, raw in enumerate(text.splitlines(), start=1):
        body = raw.split("#", 1)[0].strip()
        if not body or body.startswith("```"):
            continue
        header = _HEADER.match(body)
        if header:
            finish()
            code = int(header["code"])
            if catalog.info(code) is None:
                raise StructfaceError("description of an AU that is not in the catalogue",
                                      source=source, line=number, value=code)
            if code in entries:
                raise StructfaceError("AU described twice", source=source, line=number,
                                      value=code)
            current = {"au": code, "name": header["name"].strip(), "line": number,
                       "changes": {}, "predicates": [], "mandatory": None}
            section = None
            continue
        if current is None:
            raise StructfaceError("expected `AU n -- Name` before the first section",
                                  source=source, line=number, value=body)
        key = body.rstrip(":").strip().lower()
        if body.endswith(":") and key in SECTIONS:
            section = SECTIONS[key]
            continue
        if section is None:
            raise StructfaceError("expected a section (Primary Changes:, Secondary Changes:, "
                                  "Tertiary Changes:, Predicates:, Mandatory:)", source=source,
                                  line=number, value=body)
        if section in ("primary", "secondary", "tertiary"):
            change = _parse_change(body, section, number, source, regions)
            if change.id in current["changes"]:
                raise StructfaceError("change id used twice", source=source, line=number,
                                      value=change.id)
            current["changes"][change.id] = change
        elif section == "predicates":
            match = _PREDICATE.match(body)
            if not match:
                raise StructfaceError("expected `P1: expression`", source=source, line=number,
                                      value=body)
            current["predicates"].append(Predicate(match["id"].upper(), match["expr"].strip(),
                                                   _parse_expr(match["expr"], source, number),
                                                   number))
        else:
            if current["mandatory"] is not None:
                raise StructfaceError("only one mandatory clause per AU", source=source,
                                      line=number, value=body)
            current["mandatory"] = Predicate("M", body, _parse_expr(body, source, number), number)
    finish()
    return DescriptionSet(source, MappingProxyType(entries))


def _build(entry: dict, source: str) -> Description:
    changes = entry["changes"]
    for predicate in entry["predicates"] + ([entry["mandatory"]] if entry["mandatory"] else []):
        for name in _names(predicate.tree):
            if name not in changes:
                raise StructfaceError(f"AU {entry['au']}: the predicate names an undefined change",
                                      source=source, line=predicate.line, value=name)
    sided = any("*" in t for c in changes.values() for t in c.targets)
    return Description(entry["au"], entry["name"], MappingProxyType(dict(changes)),
                       tuple(entry["predicates"]), entry["mandatory"], sided, entry["line"])


def _parse_change(body, level, line, source, regions: RegionDB) -> Change:
    match = _CHANGE.match(body)
    if not match:
        raise StructfaceError("expected `ID: Kind(params): (region words)`", source=source,
                              line=line, value=body)
    kind = match["kind"].lower()
    if kind not in CHANGE_KINDS:
        raise StructfaceError("unknown change kind", source=source, line=line,
                              value=match["kind"])
    direction, angle = None, None
    for arg in filter(None, (a.strip() for a in (match["args"] or "").split(","))):
        key, _, value = arg.partition("=")
        key = key.strip().lower()
        if key == "dir":
            direction = canonical_direction(value)
            allowed = ROTATE_DIRECTIONS if kind == "rotate" else MOVE_DIRECTIONS
            if direction is None or direction not in allowed:
                raise StructfaceError("unknown direction", source=source, line=line, value=value)
        elif key == "angle":
            try:
                angle = float(value)
            except ValueError:
                raise StructfaceError("angle must be a number", source=source, line=line,
                                      value=value) from None
        else:
            raise StructfaceError("unknown parameter (dir= or angle=)", source=source, line=line,
                                  value=arg)
    if kind in ("move", "rotate") and direction is None:
        raise StructfaceError(f"{kind.title()} needs dir=", source=source, line=line, value=body)
    targets = tuple(_target(words, regions, source, line)
                    for words in re.findall(r"\(([^)]*)\)", match["targets"]))
    return Change(match["id"].upper(), level, kind, direction, angle, targets, line)


def _target(words: str, regions: RegionDB, source: str, line: int) -> str:
    """``* brow central`` -> ``*-brow-central``; ``forehead medial *`` -> ``*-forehead-medial``."""
    parts = words.lower().replace("-", " ").split()
    sided = "*" in parts
    side_words = [p for p in parts if p in ("left", "right")]
    rest = "-".join(p for p in parts if p not in ("*", "left", "right"))
    if not rest:
        raise StructfaceError("empty region in a change", source=source, line=line, value=words)
    if sided:
        name = f"*-{rest}"
        probe = f"left-{rest}"
    elif side_words:
        name = probe = f"{side_words[0]}-{rest}"
    else:
        name = probe = rest
    if regions.members(probe) is None:
        raise StructfaceError("unknown region or group in a change", source=source, line=line,
                              value=f"({words})")
    return name


MAX_PREDICATE_WORDS = 256    # a predicate's words and brackets (the built-in ones: at most 13)
MAX_PREDICATE_DEPTH = 32     # brackets, nots and implications inside one another


def _parse_expr(text: str, source: str, line: int) -> tuple:
    tokens = [t for t in _TOKENS.findall(text)]
    if len(tokens) > MAX_PREDICATE_WORDS:
        raise StructfaceError(f"a predicate of over {MAX_PREDICATE_WORDS} words", source=source,
                              line=line, value=text[:60] + "...")
    position = 0
    depth = 0

    def nested(parse):
        nonlocal depth
        depth += 1
        if depth > MAX_PREDICATE_DEPTH:
            raise StructfaceError(f"a predicate nested over {MAX_PREDICATE_DEPTH} deep",
                                  source=source, line=line, value=text[:60] + "...")
        node = parse()
        depth -= 1
        return node

    def peek():
        return tokens[position].lower() if position < len(tokens) else None

    def take(expected=None):
        nonlocal position
        token = peek()
        if token is None or (expected is not None and token != expected):
            raise StructfaceError(f"malformed predicate (expected {expected or 'more'})",
                                  source=source, line=line, value=text)
        position += 1
        return tokens[position - 1]

    def implication():
        left = disjunction()
        if peek() == "->":
            take("->")
            return ("->", left, nested(implication))
        return left

    def disjunction():
        node = conjunction()
        while peek() == "or":
            take("or")
            node = ("or", node, conjunction())
        return node

    def conjunction():
        node = unary()
        while peek() == "and":
            take("and")
            node = ("and", node, unary())
        return node

    def unary():
        token = peek()
        if token == "not":
            take("not")
            return ("not", nested(unary))
        if token == "(":
            take("(")
            node = nested(implication)
            take(")")
            return node
        word = take()
        if not re.fullmatch(r"[A-Za-z]+\d+", word):
            raise StructfaceError("malformed predicate", source=source, line=line, value=text)
        return ("id", word.upper())

    tree = implication()
    if position != len(tokens):
        raise StructfaceError("malformed predicate (trailing words)", source=source, line=line,
                              value=text)
    return tree


def _names(tree) -> set[str]:
    if tree[0] == "id":
        return {tree[1]}
    return set().union(*(_names(child) for child in tree[1:]))


def evaluate(tree, present: set[str]) -> bool:
    op = tree[0]
    if op == "id":
        return tree[1] in present
    if op == "not":
        return not evaluate(tree[1], present)
    if op == "and":
        return evaluate(tree[1], present) and evaluate(tree[2], present)
    if op == "or":
        return evaluate(tree[1], present) or evaluate(tree[2], present)
    return (not evaluate(tree[1], present)) or evaluate(tree[2], present)


# --------------------------------------------------------------------------------------------------
# checking a resolved face


def check_au(description: Description, side: str | None, state, regions: RegionDB) -> Check:
    """Which changes of ``description`` the resolved ``state`` shows, and whether its predicates
    and mandatory clause hold, with ``*`` read as ``side``."""
    present = {cid for cid, change in description.changes.items()
               if _present(change, side, state, regions)}
    violated = tuple(p.id for p in description.predicates if not evaluate(p.tree, present))
    mandatory = description.mandatory is None or evaluate(description.mandatory.tree, present)
    return Check(description.au, side if description.sided else None,
                 tuple(sorted(present, key=_id_order)), violated, mandatory)


def _id_order(cid: str):
    digits = re.search(r"\d+", cid)
    return (int(digits.group()) if digits else 0, cid)


def _present(change: Change, side, state, regions: RegionDB) -> bool:
    for target in change.targets:
        name = target.replace("*", side) if "*" in target else target
        for member in regions.members(name) or ():
            if _shows(change, regions.regions[member], state, regions):
                return True
    return False


def _shows(change: Change, region, state, regions: RegionDB) -> bool:
    i = state.index(region.name)
    fraction = regions.presence_move_fraction
    if change.kind in ("wrinkle", "line"):
        capacity = region.wrinkle_capacity if change.kind == "wrinkle" else region.line_capacity
        value = state.wrinkle[i] if change.kind == "wrinkle" else state.line[i]
        return capacity > 0 and value >= regions.presence_scalar * capacity - 1e-12
    if change.kind == "furrow" and region.furrow is not None:
        return state.furrow[i] >= regions.presence_scalar * region.furrow.max_depth - 1e-12
    if change.kind == "rotate":
        if region.rigid is None:
            return False
        axis, sign = rotation_axis(change.direction, region.side) or (None, 0)
        if axis is None:
            return False
        low, high = rotation_limits(region.rigid.max_rotation, region.side)
        limit = high[axis] if sign > 0 else -low[axis]
        return limit > 0 and state.rotation[i][axis] * sign >= fraction * limit - 1e-12
    directions = ((change.direction,) if change.kind == "move"
                  else region.primitives.get(change.kind, ()))
    if not directions:
        return False
    low, high = axis_limits(region.max_motion, region.side)
    for direction in directions:
        vector = unit(direction, region.side)
        if vector is None:
            return False
        limit = reach(vector, low, high)
        moved = float(np.asarray(state.displacement[i]) @ vector)
        if limit <= 0 or moved < fraction * limit - 1e-12:
            return False
    return True
