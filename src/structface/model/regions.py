"""The region database: created hierarchy (types), instanced hierarchy (regions) and connections.

Loaded at run time from ``data/regions.yaml`` (or a user's copy), validated once, and returned as
frozen values. Each minimal region carries the paper's three kinds of state in their static form:
physical (its site on the face, from which its points and centroid are bound), functional (maximal
motion, flexibility, dynamics, wrinkle/line/furrow capacities) and connective (its connections).
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import numpy as np

from structface.errors import StructfaceError
from structface import validate
from structface.model.directions import (MOVE_DIRECTIONS, ROTATE_DIRECTIONS, SIDE_NAMES,
                                         canonical_direction)
from structface.model.landmarks import LandmarkSet, default_path
from structface.yamlio import LineDict, load_data_file

MOVEMENT_CLASSES = ("high", "regular", "low")
PRIMITIVES = ("bulge", "bag", "pouch", "elongate", "de-elongate", "protrude", "flatten", "tighten",
              "stretch", "narrow", "widen", "puff", "furrow")
TYPE_KEYS = {"parent", "description", "max_motion", "flexibility", "movement_class", "dynamics",
             "smoothing", "wrinkle_capacity", "line_capacity", "primitives", "furrow", "rigid",
             "crease", "pores"}
CREASE_KEYS = {"spacing", "along", "around", "meridians", "rings", "angle", "count", "offset",
               "radius", "texture", "plane", "aspect", "hair"}
CREASE_MODES = ("along", "around", "meridians", "rings", "angle")
MERGED_KEYS = ("max_motion", "primitives", "dynamics", "furrow", "rigid")


@dataclass(frozen=True)
class FurrowSpec:
    max_depth: float
    max_flatten: float
    width: float = 3.0                            # mm, the strip of skin on a mesh


@dataclass(frozen=True)
class CreaseSpec:
    """How a region's wrinkles and lines lie: creases ``spacing`` mm apart, parallel to a
    landmark polyline (``along``), fanning out from a landmark (``around``), down the head
    from a landmark's vertical like meridians from a pole (``meridians``), in rings about the
    landmarks' mean ``aspect`` times taller than wide (``rings``), or straight at
    ``angle`` degrees (mirrored on the right); the first ``offset`` spacings from the path,
    at most ``count`` of them (0: no limit). A fan's spacing is measured ``radius`` mm from
    its landmark. ``texture``: a strength the creases always have (hair's strands, an ear's
    folds), to which the region's wrinkles add. ``plane``: the layout is drawn on the face's
    front (x, y) or on the head's side (z, y: an ear's)."""

    spacing: float
    mode: str                                     # one of CREASE_MODES
    landmarks: tuple[str, ...] = ()               # resolved to the side
    angle: float = 0.0
    count: int = 0
    offset: float = 0.5
    radius: float = 12.0
    texture: float = 0.0
    plane: str = "front"                          # the plane its layout is drawn in: front, side
    aspect: float = 1.0                           # rings: how much taller than wide
    hair: bool = False                            # its texture only where the colour is hair's


@dataclass(frozen=True)
class RigidSpec:
    pivot: str                                    # landmark name (resolved to the side)
    max_rotation: Mapping[str, float]             # degrees per rotate direction
    glide_per_degree: Mapping[str, tuple[float, float, float]]


@dataclass(frozen=True)
class Region:
    """A minimal region of the instanced hierarchy."""

    name: str
    type: str
    side: int                                     # +1 left, -1 right, 0 midline
    groups: tuple[str, ...]                       # enclosing groups, outermost first
    site: tuple[str, ...]                         # landmark names, resolved to this side
    path: tuple[str, ...]                         # furrows: landmark polyline of the strip
    offset: tuple[float, float, float]            # mm, already mirrored for the side
    max_motion: Mapping[str, float]
    flexibility: float
    smoothing: float                              # mm of skin blending on a mesh
    movement_class: str
    contract_ms: float
    relax_ms: float
    wrinkle_capacity: float
    line_capacity: float
    primitives: Mapping[str, tuple[str, ...]]     # primitive -> move directions
    furrow: FurrowSpec | None
    rigid: RigidSpec | None
    line: int
    crease: CreaseSpec | None = None
    pores: float = 0.5                            # how deep the skin's pores are drawn, 0-1

    @property
    def is_furrow(self) -> bool:
        return self.furrow is not None

    @property
    def is_rigid(self) -> bool:
        return self.rigid is not None


@dataclass(frozen=True)
class Connection:
    """One directed connection: motion of ``source`` is passed to ``target``."""

    source: str
    target: str
    kind: str                                     # "skin", "carry", "furrow", "blend", "part"
    factors: Mapping[str, float]                  # per direction (all six for a plain number)
    deepen: Mapping[str, float]                   # furrow only: mm of depth per mm toward a direction
    side: int                                     # frame for med/lat in factors and deepen
    line: int

    @property
    def passes_motion(self) -> bool:
        """Whether the solver passes motion along it (`~~` and `//` are for the skin only)."""
        return self.kind not in ("blend", "part")


@dataclass(frozen=True)
class RegionDB:
    source: str
    regions: Mapping[str, Region]
    groups: Mapping[str, tuple[str, ...]]
    types: Mapping[str, Mapping]
    connections: tuple[Connection, ...]
    max_hops: int
    presence_move_fraction: float
    presence_scalar: float

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.regions)

    def outgoing(self, name: str) -> tuple[Connection, ...]:
        return self._outgoing.get(name, ())

    def carries(self) -> tuple:
        """What each rigid figure carries, by its `carry` connections: (figure's index, the
        carried regions' indices, their factors for the figure's positive and negative motion
        per axis (m, 3) each), in region order; made once."""
        cached = self.__dict__.get("_carries")
        if cached is None:
            from structface.model.directions import signed_factors
            index = {name: i for i, name in enumerate(self.regions)}
            groups: dict[int, list] = {}
            for conn in self.connections:
                if conn.kind == "carry" and conn.passes_motion:
                    pos, neg = signed_factors(conn.factors, conn.side, 0.0)
                    groups.setdefault(index[conn.source], []).append(
                        (index[conn.target], pos, neg))
            cached = tuple((i, np.array([t for t, _, _ in items], dtype=np.int64),
                            np.array([p for _, p, _ in items]), np.array([q for _, _, q in items]))
                           for i, items in sorted(groups.items()))
            self.__dict__["_carries"] = cached
        return cached

    def __post_init__(self):
        outgoing: dict[str, list[Connection]] = {}
        for conn in self.connections:
            outgoing.setdefault(conn.source, []).append(conn)
        object.__setattr__(self, "_outgoing", {k: tuple(v) for k, v in outgoing.items()})

    def members(self, name: str) -> tuple[str, ...] | None:
        """The minimal regions a region or group name stands for (None if unknown)."""
        if name in self.regions:
            return (name,)
        return self.groups.get(name)

    def homes(self, landmark_positions: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Each region's home (the centroid target on a face), from that face's landmarks."""
        return {r.name: site_position(r.site, r.offset, landmark_positions)
                for r in self.regions.values()}

    def pivots(self, landmark_positions: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {r.name: np.asarray(landmark_positions[r.rigid.pivot], dtype=float)
                for r in self.regions.values() if r.rigid is not None}


def site_position(site, offset, landmark_positions) -> np.ndarray:
    points = np.array([landmark_positions[name] for name in site], dtype=float)
    return points.mean(axis=0) + np.asarray(offset, dtype=float)


# --------------------------------------------------------------------------------------------------
# loading


def load_regions(path: Path | None = None, *, landmarks: LandmarkSet) -> RegionDB:
    """Load and validate a region database; raise StructfaceError naming file, line and value."""
    source, data = load_data_file(path, default_path("regions.yaml"), format_tag="structface-regions/1",
                                  keys={"units", "propagation", "presence", "types", "hierarchy",
                               "connections"}, what="the region file")
    for key in ("types", "hierarchy", "connections"):
        if key not in data:
            raise StructfaceError(f"missing `{key}`", source=source, line=1)
    types = _resolve_types(data["types"], source)
    regions, groups = _instance_hierarchy(data["hierarchy"], types, landmarks, source)
    connections = _parse_connections(data["connections"], data.line_of("connections"), regions,
                                     source, groups)
    prop = validate.mapping(data.get("propagation", LineDict()), what="propagation", source=source,
                            line=data.line_of("propagation"))
    pres = validate.mapping(data.get("presence", LineDict()), what="presence", source=source,
                            line=data.line_of("presence"))
    line_of = lambda d, k: d.line_of(k) if hasattr(d, "line_of") else None  # noqa: E731
    max_hops = validate.number(prop.get("max_hops", 3), what="max_hops", source=source,
                               line=line_of(prop, "max_hops"), low=0, high=50)
    if max_hops != int(max_hops):
        raise StructfaceError("max_hops must be a whole number", source=source,
                              line=line_of(prop, "max_hops"), value=max_hops)
    _check_landmark_regions(landmarks, regions, source)
    return RegionDB(
        source=source,
        regions=MappingProxyType(regions),
        groups=MappingProxyType(groups),
        types=MappingProxyType(types),
        connections=tuple(connections),
        max_hops=int(max_hops),
        presence_move_fraction=validate.number(pres.get("move_fraction", 0.05),
                                               what="move_fraction", source=source,
                                               line=line_of(pres, "move_fraction"), low=0, high=1),
        presence_scalar=validate.number(pres.get("scalar", 0.05), what="scalar", source=source,
                                        line=line_of(pres, "scalar"), low=0, high=1),
    )


MAX_TYPE_DEPTH = 32          # types inheriting from types (the built-in ones go four deep)


def _resolve_types(raw: LineDict, source: str) -> dict[str, Mapping]:
    raw = validate.mapping(raw, what="types", source=source, line=None)
    declared: dict[str, LineDict] = {}
    for key, body in raw.items():
        line = raw.line_of(key)
        name = validate.name(key, what="a type name", source=source, line=line)
        body = validate.mapping(body, what=f"type {name}", source=source, line=line)
        validate.known_keys(body, TYPE_KEYS, what=f"type {name}", source=source)
        declared[name] = body
    resolved: dict[str, dict] = {}

    def resolve(name: str, chain: tuple[str, ...]) -> dict:
        if name in resolved:
            return resolved[name]
        if name in chain:
            cycle = " -> ".join(chain[chain.index(name):] + (name,))
            raise StructfaceError(f"type inheritance has a cycle: {cycle}", source=source,
                                  line=declared[name].line, value=name)
        if len(chain) >= MAX_TYPE_DEPTH:
            shown = " -> ".join(chain[:3] + ("...", name))
            raise StructfaceError(f"types inherit over {MAX_TYPE_DEPTH} deep: {shown}",
                                  source=source, line=declared[name].line, value=name)
        body = declared[name]
        parent = body.get("parent")
        if parent is None:
            base: dict = {}
        else:
            if parent not in declared:
                raise StructfaceError(f"type {name} names an unknown parent type", source=source,
                                      line=body.line_of("parent"), value=parent)
            base = resolve(parent, chain + (name,))
        merged = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
        for key, value in body.items():
            if key == "parent":
                continue
            if key in MERGED_KEYS and isinstance(value, dict) and isinstance(merged.get(key), dict):
                merged[key] = {**merged[key], **value}
            else:
                merged[key] = dict(value) if isinstance(value, dict) else value
        merged["_line"] = body.line
        merged["_chain"] = (chain + (name,)) if parent is None else resolved_chain(parent) + (name,)
        resolved[name] = merged
        return merged

    def resolved_chain(name: str) -> tuple[str, ...]:
        return resolved[name]["_chain"]

    for name in declared:
        resolve(name, ())
    for name, props in resolved.items():
        _check_type(name, props, declared[name], source)
    return {k: MappingProxyType(v) for k, v in resolved.items()}


def _check_type(name: str, props: dict, body: LineDict, source: str) -> None:
    def line(key):
        return body.line_of(key) if key in body else props["_line"]

    for key in ("max_motion",):
        motion = validate.mapping(props.get(key, {}), what=f"{name}.{key}", source=source,
                                  line=line(key))
        for direction, amount in motion.items():
            if direction not in MOVE_DIRECTIONS:
                raise StructfaceError(f"type {name}: unknown direction in max_motion",
                                      source=source, line=line(key), value=direction)
            validate.number(amount, what=f"type {name} max_motion.{direction}", source=source,
                            line=line(key), low=0, high=200)
    validate.number(props.get("flexibility", 1.0), what=f"type {name} flexibility", source=source,
                    line=line("flexibility"), low=0, high=1)
    for key in ("wrinkle_capacity", "line_capacity"):
        validate.number(props.get(key, 0.0), what=f"type {name} {key}", source=source,
                        line=line(key), low=0, high=1)
    validate.number(props.get("smoothing", 5.0), what=f"type {name} smoothing", source=source,
                    line=line("smoothing"), low=0, high=50)
    if props.get("movement_class", "regular") not in MOVEMENT_CLASSES:
        raise StructfaceError(f"type {name}: movement_class must be one of "
                              f"{', '.join(MOVEMENT_CLASSES)}", source=source,
                              line=line("movement_class"), value=props.get("movement_class"))
    dynamics = validate.mapping(props.get("dynamics", {}), what=f"type {name} dynamics",
                                source=source, line=line("dynamics"))
    validate.known_keys(dynamics, {"contract_ms", "relax_ms"}, what=f"type {name} dynamics",
                        source=source)
    for key in ("contract_ms", "relax_ms"):
        validate.number(dynamics.get(key, 80.0), what=f"type {name} dynamics.{key}",
                        source=source, line=line("dynamics"), low=1, high=10000)
    for primitive, spec in validate.mapping(props.get("primitives", {}), what="primitives",
                                            source=source, line=line("primitives")).items():
        if primitive not in PRIMITIVES:
            raise StructfaceError(f"type {name}: unknown primitive", source=source,
                                  line=line("primitives"), value=primitive)
        _parse_compound(spec, what=f"type {name} primitive {primitive}", source=source,
                        line=line("primitives"))
    if "furrow" in props and props["furrow"] is not None:
        furrow = validate.mapping(props["furrow"], what=f"type {name} furrow", source=source,
                                  line=line("furrow"))
        validate.known_keys(furrow, {"max_depth", "max_flatten", "width"},
                            what=f"type {name} furrow", source=source)
        for key in ("max_depth", "max_flatten", "width"):
            validate.number(furrow.get(key, 0.0), what=f"type {name} furrow.{key}", source=source,
                            line=line("furrow"), low=0, high=50)
    if props.get("crease") is not None:
        _check_crease(name, props["crease"], source, line("crease"))
    validate.number(props.get("pores", 0.5), what=f"type {name} pores", source=source,
                    line=line("pores"), low=0, high=1)
    if "rigid" in props and props["rigid"] is not None:
        rigid = validate.mapping(props["rigid"], what=f"type {name} rigid", source=source,
                                 line=line("rigid"))
        validate.known_keys(rigid, {"pivot", "max_rotation", "glide_per_degree"},
                            what=f"type {name} rigid", source=source)
        if "pivot" not in rigid:
            raise StructfaceError(f"type {name}: a rigid type needs a `pivot` landmark",
                                  source=source, line=line("rigid"))
        for direction, angle in validate.mapping(rigid.get("max_rotation", {}), what="max_rotation",
                                                 source=source, line=line("rigid")).items():
            if direction not in ROTATE_DIRECTIONS:
                raise StructfaceError(f"type {name}: unknown rotation direction", source=source,
                                      line=line("rigid"), value=direction)
            validate.number(angle, what=f"type {name} max_rotation.{direction}", source=source,
                            line=line("rigid"), low=0, high=180)
        for direction, glide in validate.mapping(rigid.get("glide_per_degree", {}),
                                                 what="glide_per_degree", source=source,
                                                 line=line("rigid")).items():
            if direction not in ROTATE_DIRECTIONS:
                raise StructfaceError(f"type {name}: unknown rotation direction", source=source,
                                      line=line("rigid"), value=direction)
            validate.vector3(glide, what=f"type {name} glide", source=source, line=line("rigid"))


# a crease's numbers: their bounds (its defaults are CreaseSpec's)
CREASE_NUMBERS = {"spacing": (0.5, 50), "angle": (-180, 180), "count": (0, 50),
                  "offset": (0, 10), "radius": (1, 300), "texture": (0, 1), "aspect": (0.1, 10)}


def _crease_default(key: str):
    field = next(f for f in dataclasses.fields(CreaseSpec) if f.name == key)
    return None if field.default is dataclasses.MISSING else field.default


def _check_crease(name: str, crease, source: str, line: int) -> None:
    crease = validate.mapping(crease, what=f"type {name} crease", source=source, line=line)
    validate.known_keys(crease, CREASE_KEYS, what=f"type {name} crease", source=source)
    modes = [key for key in CREASE_MODES if key in crease]
    if len(modes) > 1:
        raise StructfaceError(f"type {name} crease: give one of {', '.join(CREASE_MODES)}",
                              source=source, line=line, value=", ".join(modes))
    for key, (low, high) in CREASE_NUMBERS.items():
        validate.number(crease.get(key, _crease_default(key)), what=f"type {name} crease.{key}",
                        source=source, line=line, low=low, high=high)
    if not isinstance(crease.get("hair", False), bool):
        raise StructfaceError(f"type {name} crease: hair must be true or false", source=source,
                              line=line, value=crease.get("hair"))
    if crease.get("plane", "front") not in ("front", "side"):
        raise StructfaceError(f"type {name} crease: plane must be front or side", source=source,
                              line=line, value=crease.get("plane"))


def _crease_spec(crease, full, side, landmarks, source, line) -> CreaseSpec | None:
    if crease is None:
        return None
    mode = next((key for key in CREASE_MODES[:-1] if key in crease), "angle")
    names = ()
    if mode != "angle":
        names = tuple(_landmark_list(crease[mode], f"crease {mode}", full, side, landmarks,
                                     source, line))
        if mode == "along" and len(names) < 2:
            raise StructfaceError(f"region {full}: a crease `along` needs two landmarks or "
                                  "more", source=source, line=line, value=crease[mode])
    numbers = {key: (int if key == "count" else float)(crease[key])
               for key in CREASE_NUMBERS if key in crease}
    if side < 0:                # a straight layout's angle, mirrored
        numbers["angle"] = 180.0 - numbers.get("angle", 0.0)
    return CreaseSpec(mode=mode, landmarks=names, **numbers,
                      **{key: crease[key] for key in ("plane", "hair") if key in crease})


def _parse_compound(spec, *, what: str, source: str, line: int | None) -> tuple[str, ...]:
    """``down+fwd`` -> ("down", "fwd"); ``none`` -> ()."""
    if not isinstance(spec, str):
        raise StructfaceError(f"{what} must be a direction such as `fwd` or `down+fwd`",
                              source=source, line=line, value=spec)
    if spec.strip().lower() == "none":
        return ()
    parts = []
    for word in spec.split("+"):
        direction = canonical_direction(word)
        if direction is None or direction not in MOVE_DIRECTIONS:
            raise StructfaceError(f"{what}: unknown direction", source=source, line=line,
                                  value=word.strip())
        parts.append(direction)
    return tuple(parts)


def _side_name(base: str, side: int) -> str:
    return base if side == 0 else f"{SIDE_NAMES[side]}-{base}"


def _resolve_landmark(name: str, side: int, landmarks: LandmarkSet) -> str | None:
    for candidate in (_side_name(name, side), name):
        if candidate in landmarks.landmarks:
            return candidate
    return None


def _instance_hierarchy(raw, types, landmarks: LandmarkSet, source: str):
    raw = validate.mapping(raw, what="hierarchy", source=source, line=None)
    regions: dict[str, Region] = {}
    groups: dict[str, list[str]] = {}
    node_keys = {"children", "bilateral", "type", "site", "offset", "path"}

    def add_group(name: str, members: list[str], line: int) -> None:
        if name in regions or (name in groups and groups[name] != members):
            raise StructfaceError("a group name is used twice", source=source, line=line,
                                  value=name)
        groups[name] = members

    def visit(key, body, sides: tuple[int, ...], enclosing: tuple[tuple[str, ...], ...],
              line: int) -> list[list[str]]:
        """Instance one node for each side; return the minimal regions below it, per side."""
        base = validate.name(key, what="a region name", source=source, line=line)
        body = validate.mapping(body if body is not None else LineDict(), what=f"region {base}",
                                source=source, line=line)
        validate.known_keys(body, node_keys, what=f"region {base}", source=source)
        if body.get("bilateral", False) is True and sides == (0,):
            sides = (1, -1)
        elif body.get("bilateral", False) not in (True, False):
            raise StructfaceError("bilateral must be true or false", source=source, line=line,
                                  value=body.get("bilateral"))
        members_per_side = []
        for index, side in enumerate(sides):
            full = _side_name(base, side)
            if "children" in body:
                children = validate.mapping(body["children"], what=f"children of {base}",
                                            source=source, line=body.line_of("children"))
                members: list[str] = []
                for child_key, child_body in children.items():
                    for per_side in visit(child_key, child_body, (side,),
                                          enclosing + ((full,),), children.line_of(child_key)):
                        members.extend(per_side)
                add_group(full, members, line)
            else:
                members = [_make_region(full, base, side, body, enclosing, types, landmarks,
                                        source, line, regions)]
            members_per_side.append(members)
        if len(sides) == 2:
            add_group(base, members_per_side[0] + members_per_side[1], line)
        return members_per_side

    for key, body in raw.items():
        visit(key, body, (0,), (), raw.line_of(key))
    _add_both_sides_groups(regions, groups)
    return regions, {k: tuple(v) for k, v in groups.items()}


def _add_both_sides_groups(regions: dict, groups: dict) -> None:
    """`lip-corner` names both `left-lip-corner` and `right-lip-corner` (regions or groups)."""
    def members(name):
        return [name] if name in regions else list(groups[name])

    for name in list(regions) + list(groups):
        if not name.startswith("left-"):
            continue
        base, twin = name[len("left-"):], "right-" + name[len("left-"):]
        if (twin in regions or twin in groups) and base not in regions and base not in groups:
            groups[base] = members(name) + members(twin)


def _make_region(full, base, side, body, enclosing, types, landmarks, source, line, regions):
    if full in regions:
        raise StructfaceError("duplicate region name", source=source, line=line, value=full)
    type_name = body.get("type", base)
    if type_name not in types:
        raise StructfaceError(f"region {full} has no type (add a type named {type_name} or "
                              f"set `type:`)", source=source, line=line, value=type_name)
    props = types[type_name]
    site = _landmark_list(body.get("site"), "site", full, side, landmarks, source, line)
    path = ()
    if "path" in body:
        path = tuple(_landmark_list(body["path"], "path", full, side, landmarks, source, line))
        if props.get("furrow") is None:
            raise StructfaceError(f"region {full}: only furrows have a `path`", source=source,
                                  line=line)
    offset = body.get("offset", [0.0, 0.0, 0.0])
    offset = validate.vector3(offset, what=f"region {full} offset", source=source, line=line)
    if side < 0:
        offset = (-offset[0], offset[1], offset[2])
    primitives = {}
    for primitive, spec in props.get("primitives", {}).items():
        directions = _parse_compound(spec, what="primitive", source=source, line=line)
        if directions:
            primitives[primitive] = directions
    furrow = props.get("furrow")
    rigid = props.get("rigid")
    rigid_spec = None
    if rigid is not None:
        pivot = _resolve_landmark(str(rigid["pivot"]).lower(), side, landmarks)
        if pivot is None:
            raise StructfaceError(f"type {type_name}: unknown pivot landmark", source=source,
                                  line=props["_line"], value=rigid["pivot"])
        rigid_spec = RigidSpec(
            pivot=pivot,
            max_rotation=MappingProxyType({k: float(v) for k, v in
                                           rigid.get("max_rotation", {}).items()}),
            glide_per_degree=MappingProxyType({k: tuple(float(x) for x in v) for k, v in
                                               rigid.get("glide_per_degree", {}).items()}))
    dynamics = props.get("dynamics", {})
    groups = tuple(g[0] for g in enclosing)
    region = Region(
        name=full, type=type_name, side=side, groups=groups, site=tuple(site), path=path,
        offset=offset,
        max_motion=MappingProxyType({k: float(v) for k, v in props.get("max_motion", {}).items()}),
        flexibility=float(props.get("flexibility", 1.0)),
        smoothing=float(props.get("smoothing", 5.0)),
        movement_class=props.get("movement_class", "regular"),
        contract_ms=float(dynamics.get("contract_ms", 80.0)),
        relax_ms=float(dynamics.get("relax_ms", 150.0)),
        wrinkle_capacity=float(props.get("wrinkle_capacity", 0.0)),
        line_capacity=float(props.get("line_capacity", 0.0)),
        primitives=MappingProxyType(primitives),
        furrow=FurrowSpec(float(furrow.get("max_depth", 0.0)), float(furrow.get("max_flatten", 0.0)),
                          float(furrow.get("width", 3.0)))
        if furrow is not None else None,
        rigid=rigid_spec,
        line=line,
        crease=_crease_spec(props.get("crease"), full, side, landmarks, source, line),
        pores=float(props.get("pores", 0.5)),
    )
    regions[full] = region
    return full


def _landmark_list(text, key, full, side, landmarks, source, line) -> list[str]:
    if not isinstance(text, str) or not text.strip():
        raise StructfaceError(f"region {full} needs a `{key}`: landmark names joined by +",
                              source=source, line=line, value=text)
    names = []
    for word in text.split("+"):
        resolved = _resolve_landmark(word.strip().lower(), side, landmarks)
        if resolved is None:
            raise StructfaceError(f"region {full}: unknown landmark in {key}", source=source,
                                  line=line, value=word.strip())
        names.append(resolved)
    return names


_CONNECTION = re.compile(r"^(?P<a>\S+)\s+(?P<arrow>--|->|~~|//)\s+(?P<b>\S+)"
                         r"(?P<rest>(\s+\S+)*)\s*$")
ALL_SIX = ("up", "down", "med", "lat", "fwd", "back")


def _parse_factor_spec(text: str, *, source: str, line: int) -> dict[str, float]:
    """``0.4`` (all directions) or ``up:0.4,down:0.3``."""
    if ":" not in text:
        value = validate.number(_to_float(text, source, line), what="a factor", source=source,
                                line=line, low=-1, high=1)
        return {d: value for d in ALL_SIX}
    spec = {}
    for part in text.split(","):
        key, _, val = part.partition(":")
        direction = canonical_direction(key)
        if direction is None or direction not in MOVE_DIRECTIONS:
            raise StructfaceError("unknown direction in a connection", source=source, line=line,
                                  value=key)
        spec[direction] = validate.number(_to_float(val, source, line), what=f"factor {key}",
                                          source=source, line=line, low=-1, high=1)
    return spec


def _to_float(text: str, source: str, line: int):
    try:
        return float(text)
    except ValueError:
        raise StructfaceError("expected a number", source=source, line=line, value=text) from None


# connections that pass no motion: the skin stretches across (`~~`), or parts and never blends
# (`//`: the lips and the lids, where a scan with closed mouth or eyes joins them)
_SKIN_ONLY = {"~~": "skin only", "//": "parting"}


def _parse_connections(text, first_line: int, regions: dict[str, Region], source: str,
                       groups: Mapping[str, tuple[str, ...]]):
    if not isinstance(text, str):
        raise StructfaceError("`connections` must be a block of lines (connections: |)",
                              source=source, line=first_line)
    seen: dict[tuple[str, str], int] = {}
    out: list[Connection] = []
    for offset, raw_line in enumerate(text.splitlines()):
        line = first_line + 1 + offset
        body = raw_line.split("#", 1)[0].strip()
        if not body:
            continue
        match = _CONNECTION.match(body)
        if not match:
            raise StructfaceError("expected `REGION -- REGION FACTOR`, `REGION -> REGION FACTOR`, "
                                  "`REGION ~~ REGION` or `REGION // REGION`", source=source,
                                  line=line, value=body)
        arrow = match["arrow"]
        if arrow in _SKIN_ONLY:
            if match["rest"].strip():
                raise StructfaceError(f"a `{arrow}` ({_SKIN_ONLY[arrow]}) connection takes no "
                                      "factor", source=source, line=line,
                                      value=match["rest"].strip())
            for side, src, dst in _instances(match["a"].lower(), match["b"].lower(), regions,
                                             groups, source, line):
                key = (src, dst)
                if key in seen:
                    raise StructfaceError(f"connection {src} {arrow} {dst} is already given on "
                                          f"line {seen[key]}", source=source, line=line)
                seen[key] = line
                out.append(Connection(src, dst, "blend" if arrow == "~~" else "part",
                                      MappingProxyType({}), MappingProxyType({}), side, line))
            continue
        factors, deepen, carry = None, None, False
        for token in match["rest"].split():
            if token == "carry":
                carry = True
            elif token.startswith("deepen="):
                deepen = _parse_factor_spec(token[len("deepen="):], source=source, line=line)
            elif factors is None:
                factors = _parse_factor_spec(token, source=source, line=line)
            else:
                raise StructfaceError("unexpected word in a connection", source=source, line=line,
                                      value=token)
        a, b = match["a"].lower(), match["b"].lower()
        for side, src, dst in _instances(a, b, regions, groups, source, line):
            pairs = [(src, dst)] + ([(dst, src)] if match["arrow"] == "--" else [])
            for s, t in pairs:
                conn = _make_connection(s, t, side, factors, deepen, carry, regions, source, line)
                if conn is None:
                    continue
                key = (conn.source, conn.target)
                if key in seen:
                    raise StructfaceError(f"connection {s} -> {t} is already given on line "
                                          f"{seen[key]}", source=source, line=line)
                seen[key] = line
                out.append(conn)
    return out


def _instances(a: str, b: str, regions, groups, source: str, line: int):
    """(side, source region, target region) of each connection a line stands for. A name
    without a side is instanced for the left and the right; a group's name stands for each of
    its regions (`upper-lip-central -- upper-lip-red-central` connects the skin to both
    bands of the red; between two groups, every region of one to every region of the other)."""
    def kind(name: str) -> str:
        if name in regions:
            return "fixed"
        sides = (f"left-{name}", f"right-{name}")
        if all(s in regions or s in groups for s in sides):
            return "sided"
        if name in groups:
            return "fixed"
        raise StructfaceError("unknown region in a connection", source=source, line=line,
                              value=name)

    def members(name: str) -> tuple[str, ...]:
        return (name,) if name in regions else groups[name]

    ka, kb = kind(a), kind(b)
    if ka == "fixed" and kb == "fixed":
        named = [(a, b)]
    else:
        named = [(_side_name(a, side) if ka == "sided" else a,
                  _side_name(b, side) if kb == "sided" else b) for side in (1, -1)]
    result = []
    for na, nb in named:
        for ra in members(na):
            for rb in members(nb):
                result.append((regions[rb].side or regions[ra].side, ra, rb))
    return result


def _make_connection(s, t, side, factors, deepen, carry, regions, source, line):
    src, dst = regions[s], regions[t]
    if src.is_furrow:
        return None                      # a furrow never passes motion on
    if dst.is_furrow:
        if deepen is None:
            raise StructfaceError(f"connection into furrow {t} needs `deepen=...`", source=source,
                                  line=line)
        return Connection(s, t, "furrow", MappingProxyType({}), MappingProxyType(deepen), side,
                          line)
    if deepen is not None:
        raise StructfaceError(f"`deepen` is only for connections into a furrow ({t} is not one)",
                              source=source, line=line)
    if factors is None:
        raise StructfaceError("a connection needs a factor", source=source, line=line)
    if carry:
        if not src.is_rigid:
            raise StructfaceError(f"`carry` needs a rigid source ({s} is not rigid)",
                                  source=source, line=line)
        if dst.is_rigid:
            raise StructfaceError(f"a rigid figure ({t}) cannot be carried", source=source,
                                  line=line)
        return Connection(s, t, "carry", MappingProxyType(factors), MappingProxyType({}), side,
                          line)
    if src.is_rigid or dst.is_rigid:
        if dst.is_rigid and not src.is_rigid:
            return None                  # skin does not push bone: the reverse half of a `--`
        raise StructfaceError(f"connections from a rigid figure ({s}) must be `carry`",
                              source=source, line=line)
    return Connection(s, t, "skin", MappingProxyType(factors), MappingProxyType({}), side, line)


def _check_landmark_regions(landmarks: LandmarkSet, regions: dict[str, Region], source: str):
    for lm in landmarks.landmarks.values():
        candidates = (_side_name(lm.region, lm.side), lm.region)
        if not any(c in regions for c in candidates):
            raise StructfaceError(f"landmark {lm.name} rides on region {lm.region!r}, which "
                                  f"{source} does not define", source=landmarks.source,
                                  line=lm.line, value=lm.region)


def landmark_region(landmark, regions: Mapping[str, Region]) -> str:
    """The full region name a landmark rides on."""
    for candidate in (_side_name(landmark.region, landmark.side), landmark.region):
        if candidate in regions:
            return candidate
    raise KeyError(landmark.region)
