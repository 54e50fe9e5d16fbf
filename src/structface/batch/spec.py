"""Batch specs: faces x expressions x intensities x views x sizes x formats, as a YAML file.

```yaml
format: structface-batch/1
seed: 0                                  # item seeds derive from it (blinks, head motion)
faces: [head-1200, head-5000]
expressions:
  - {name: surprise, facs: 1+2+5B+26}
  - {name: smile, emotion: happiness}    # an emotion's affect display
  - {name: blink, script: blink.json}    # an AU script (relative to the spec)
  - {name: hello, say: "Hello there.", emotion: happiness}
intensities: [0.5, 1.0]                  # or {from: 0.25, to: 1.0, steps: 4}
views: [front, three-quarter]
sizes: [256x256]
formats: [png, obj]                      # a format by its suffix (structface formats)
combine: factorial                       # or: list, with `items`
```

A factorial spec pairs each expression with the formats that suit it (a still is not an MP4):
a still is written as an image or a mesh (png, obj, ply), or as `json`, the pose's report; a
script or utterance as an animation (mp4, glb) or in a script format (json, csv, tsv,
rhubarb.json).

An intensity scales every AU of an expression (clipped at 1); for `say` it is the emotion's
weight. Views and sizes multiply only the formats that render (png, mp4); a mesh or JSON file
is made once per face, expression and intensity.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import re
from dataclasses import asdict, dataclass
from pathlib import Path

from structface.errors import StructfaceError
from structface.geometry.builtin import DEFAULT_FACE
from structface.yamlio import load_yaml, read_text

FORMAT = "structface-batch/1"
POSE_REPORT = "json"          # a still's JSON: the pose's report, as `structface pose --json`
KINDS = ("facs", "emotion", "script", "say")
MAX_ITEMS = 100_000


@dataclass(frozen=True)
class Expression:
    name: str
    kind: str                 # facs, emotion, script, say
    value: str                # the FACS string, emotion name, script path or text
    emotion: str = "neutral"  # for say

    @property
    def moving(self) -> bool:
        return self.kind in ("script", "say")


@dataclass(frozen=True)
class Item:
    """One output file of a batch."""

    face: str
    expression: Expression
    intensity: float
    view: str
    size: str
    format: str
    seed: int

    @property
    def key(self) -> str:
        """A stable identity of the item's inputs (the file name is built from it)."""
        text = json.dumps(asdict(self), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:10]

    @property
    def file(self) -> str:
        parts = [self.face, self.expression.name, f"i{self.intensity:g}"]
        if renders(self.format):
            parts += [self.view, self.size]
        stem = "_".join(re.sub(r"[^A-Za-z0-9.+-]+", "-", p) for p in parts)
        return f"{stem}_{self.key[:6]}.{self.format}"

    def to_json(self) -> dict:
        out = asdict(self)
        out["expression"] = self.expression.name
        out["kind"] = self.expression.kind
        out["input"] = self.expression.value
        if self.expression.kind == "say":
            out["emotion"] = self.expression.emotion
        return out


@dataclass(frozen=True)
class BatchSpec:
    source: str
    folder: Path
    seed: int
    items: tuple[Item, ...]


def load_spec(path: Path) -> BatchSpec:
    path = Path(path)
    source = str(path)
    data = load_yaml(read_text(path), source=source)
    unknown = set(data) - {"format", "seed", "faces", "expressions", "intensities", "views",
                           "sizes", "formats", "combine", "items"}
    if unknown:
        key = sorted(unknown)[0]
        raise StructfaceError("unknown key in the batch spec", source=source,
                              line=data.line_of(key), value=key)
    if data.get("format") != FORMAT:
        raise StructfaceError(f"expected `format: {FORMAT}`", source=source,
                              line=data.line_of("format"), value=data.get("format"))
    seed = data.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2 ** 31:
        raise StructfaceError("seed must be a whole number from 0 to 2^31 - 1", source=source,
                              line=data.line_of("seed"), value=seed)
    where = _Where(source, data)
    expressions = _expressions(data.get("expressions"), where)
    faces = _faces(_names(data.get("faces", [DEFAULT_FACE]), "faces", where), where)
    intensities = _intensities(data.get("intensities", [1.0]), where)
    views = _names(data.get("views", ["front"]), "views", where)
    sizes = _names(data.get("sizes", ["512x512"]), "sizes", where)
    formats = _names(data.get("formats", ["png"]), "formats", where)
    combine = data.get("combine", "factorial")
    if combine == "factorial":
        if "items" in data:
            raise StructfaceError("`items` goes with `combine: list`", source=source,
                                  line=data.line_of("items"))
        combos = [c for c in itertools.product(faces, expressions.values(), intensities, views,
                                               sizes, formats) if c[5] in _formats_for(c[1])]
        items = _items(combos, seed, where)
        for expression in expressions.values():
            if not any(item.expression is expression for item in items):
                raise where.error(f"none of the formats suits expression {expression.name!r} "
                                  f"(it can be written as {', '.join(_formats_for(expression))})",
                                  "formats", value=formats)
    elif combine == "list":
        items = _listed(data.get("items"), expressions, seed, where)
    else:
        raise StructfaceError("combine is `factorial` or `list`", source=source,
                              line=data.line_of("combine"), value=combine)
    for item in items:
        _check_item(item, where)
    _check_expressions(expressions.values(), where)
    return BatchSpec(source, path.parent, seed, tuple(items))


def _check_expressions(expressions, where: _Where) -> None:
    """Refuse what would fail on every item before any work starts: FACS strings, emotion
    names, unreadable scripts."""
    from structface import exchange
    from structface.model.tables import tables
    from structface.model.load import load_model
    from structface.model.facs import parse_facs

    catalog = load_model().aus
    for e in expressions:
        try:
            if e.kind == "facs":
                parse_facs(e.value, catalog)
            elif e.kind == "emotion" or e.kind == "say":
                tables().emotion(e.value if e.kind == "emotion" else e.emotion)
            elif e.kind == "script":
                exchange.read(Path(e.value), "script", catalog=catalog)
        except StructfaceError as exc:
            if e.kind == "script":
                raise
            raise where.error(f"expression {e.name!r}: {exc.reason}", "expressions",
                              value=exc.value) from None


@dataclass(frozen=True)
class _Where:
    source: str
    data: object

    def error(self, message: str, key: str | None = None, value=None, line=None):
        if line is None and key is not None and hasattr(self.data, "line_of"):
            line = self.data.line_of(key)
        return StructfaceError(message, source=self.source, line=line, value=value)


def _expressions(raw, where: _Where) -> dict[str, Expression]:
    if not isinstance(raw, list) or not raw:
        raise where.error("`expressions` must list one or more expressions", "expressions")
    out: dict[str, Expression] = {}
    lines = getattr(raw, "item_lines", [None] * len(raw))
    for entry, line in zip(raw, lines):
        if isinstance(entry, str):
            entry = {"facs": entry}
        if not isinstance(entry, dict):
            raise where.error("an expression is a mapping such as {facs: 1+2}", value=entry,
                              line=line)
        kinds = [k for k in KINDS if k in entry and not (k == "emotion" and "say" in entry)]
        extra = set(entry) - set(KINDS) - {"name"}
        if len(kinds) != 1 or extra:
            raise where.error("an expression has one of facs, emotion, script or say (and a "
                              "name)", value=dict(entry), line=line)
        kind = kinds[0]
        value = entry[kind]
        if not isinstance(value, (str, int)) or not str(value).strip():
            raise where.error(f"`{kind}` must be a non-empty string", value=value, line=line)
        value = str(value)
        if kind == "script":
            value = str((Path(where.source).parent / value))
        name = str(entry.get("name") or (value if kind in ("facs", "emotion") else
                                         f"{kind}{len(out) + 1}"))
        if name in out:
            raise where.error("two expressions have the same name", value=name, line=line)
        out[name] = Expression(name, kind, value, str(entry.get("emotion", "neutral"))
                               if kind == "say" else "neutral")
    return out


def _names(raw, key: str, where: _Where) -> list[str]:
    if isinstance(raw, str):
        raw = [raw]
    if not isinstance(raw, list) or not raw or not all(isinstance(v, str) for v in raw):
        raise where.error(f"`{key}` must list one or more names", key, value=raw)
    if len(set(raw)) != len(raw):
        raise where.error(f"`{key}` lists a name twice", key, value=raw)
    return list(raw)


def _faces(names: list[str], where: _Where) -> list[str]:
    """The faces, each range of people (``person:1-40``) as the people it names."""
    from structface.geometry.person import expand

    out = []
    for name in names:
        try:
            out += expand(name)
        except StructfaceError as exc:
            raise where.error(exc.reason, "faces", value=exc.value) from None
    if len(set(out)) != len(out):
        raise where.error("`faces` names a person twice", "faces", value=names)
    return out


def _intensities(raw, where: _Where) -> list[float]:
    if isinstance(raw, dict):
        try:
            low, high, steps = float(raw["from"]), float(raw["to"]), int(raw["steps"])
        except (KeyError, TypeError, ValueError):
            raise where.error("an intensity range is {from: 0.25, to: 1.0, steps: 4}",
                              "intensities", value=dict(raw)) from None
        if steps < 1 or steps > 1000:
            raise where.error("an intensity range has 1 to 1000 steps", "intensities",
                              value=steps)
        raw = [low] if steps == 1 else [low + (high - low) * i / (steps - 1)
                                         for i in range(steps)]
        raw = [round(v, 6) for v in raw]
    if isinstance(raw, (int, float)) and not isinstance(raw, bool):
        raw = [raw]
    if not isinstance(raw, list) or not raw:
        raise where.error("`intensities` is a list of numbers or a range", "intensities",
                          value=raw)
    for v in raw:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0.0 <= v <= 1.0:
            raise where.error("an intensity is a number from 0 to 1", "intensities", value=v)
    return [float(v) for v in raw]


def _items(combos, seed: int, where: _Where) -> list[Item]:
    """Items of the combinations; image-only dimensions collapse for other formats."""
    seen, out = set(), []
    for face, expression, intensity, view, size, fmt in combos:
        if not renders(fmt):
            view, size = "front", "-"
        if expression.kind == "facs" and expression.value.strip() == "0":
            intensity = 1.0                    # neutral has nothing to scale
        item = Item(face, expression, intensity, view, size, fmt, 0)
        if item in seen:
            continue
        seen.add(item)
        out.append(Item(face, expression, intensity, view, size, fmt, _seed(seed, item)))
        if len(out) > MAX_ITEMS:
            raise where.error(f"the spec makes more than {MAX_ITEMS} files; split it")
    return out


def _seed(seed: int, item: Item) -> int:
    digest = hashlib.sha256(f"{seed}:{item.key}".encode()).digest()
    return int.from_bytes(digest[:4], "big") % (2 ** 31)


def _listed(raw, expressions: dict, seed: int, where: _Where) -> list[Item]:
    if not isinstance(raw, list) or not raw:
        raise where.error("`combine: list` needs `items`", "items")
    combos = []
    lines = getattr(raw, "item_lines", [None] * len(raw))
    for entry, line in zip(raw, lines):
        if not isinstance(entry, dict) or "expression" not in entry:
            raise where.error("an item names its expression (and face, intensity, view, size, "
                              "format)", value=entry, line=line)
        name = str(entry["expression"])
        if name not in expressions:
            raise where.error("the item's expression is not in `expressions`", value=name,
                              line=line)
        intensity = _intensities([entry.get("intensity", 1.0)], where)[0]
        combos.append((str(entry.get("face", DEFAULT_FACE)), expressions[name], intensity,
                       str(entry.get("view", "front")), str(entry.get("size", "512x512")),
                       str(entry.get("format", "png"))))
    return _items(combos, seed, where)


def _formats_for(expression: Expression) -> tuple[str, ...]:
    """The formats (suffixes without the dot) an expression can be written in."""
    from structface import exchange
    if expression.moving:
        return tuple(s[1:] for s in exchange.suffixes(("animation", "script")))
    return tuple(s[1:] for s in exchange.suffixes(("still", "mesh"))) + (POSE_REPORT,)


def _format(fmt: str):
    """The registry's format of a batch format name (a still's report: the script format, which
    neither renders nor checks anything)."""
    from structface import exchange
    return exchange.find(f"item.{fmt}")


def renders(fmt: str) -> bool:
    """Whether the batch format renders (its items multiply by views and sizes)."""
    from structface import exchange
    return any(f.renders for f in exchange.supported() if f".{fmt}" in f.suffixes)


def _check_item(item: Item, where: _Where) -> None:
    from structface.geometry.builtin import is_builtin, unknown_face
    from structface.render.base import VIEWS

    allowed = _formats_for(item.expression)
    if item.format not in allowed:
        kind = "a script or utterance" if item.expression.moving else "a still expression"
        raise where.error(f"{kind} can be written as {', '.join(allowed)}", "formats",
                          value=item.format)
    try:
        known = is_builtin(item.face)
    except StructfaceError as exc:
        raise where.error(exc.reason, "faces", value=exc.value) from None
    if not known and not Path(item.face).suffix:
        raise where.error(unknown_face(item.face).reason, "faces", value=item.face)
    if renders(item.format):
        if item.view not in VIEWS:
            raise where.error(f"views are {', '.join(VIEWS)}", "views", value=item.view)
        if not re.fullmatch(r"[0-9]{2,4}x[0-9]{2,4}", item.size):
            raise where.error("a size is WIDTHxHEIGHT, e.g. 256x256", "sizes", value=item.size)
        check = _format(item.format).check
        if check is not None:
            from structface.render import RenderSettings
            width, height = (int(n) for n in item.size.split("x"))
            try:
                check(RenderSettings(width=width, height=height))
            except StructfaceError as exc:
                raise where.error(exc.reason, "sizes", value=item.size) from None
