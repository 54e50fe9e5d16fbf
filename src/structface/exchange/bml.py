"""BML 1.0 as agent platforms write it, as an AU script.

What is read (element names without their namespaces; the dialects of AsapRealizer, Greta and
SmartBody included):

- ``faceFacs`` (also ASAP's ``ext:faceFacs``) and SmartBody's ``<face type="facs" au="1_left"
  amount=...>``; ``faceLexeme`` and ``faceShift`` by the lexicon in ``data/bml_lexicon.yaml``
  (the BML 1.0 lexemes, and the expression names the platforms send); Greta's and ASAP's
  ``<face lexeme=...>``.
- ``head`` (``lexeme`` or SmartBody's ``type``: NOD, SHAKE, TILT, TILT_LEFT, TILT_RIGHT, TOSS;
  ``repetition``/``repeats``, ``amount``) and ``headDirectionShift``; ``gaze`` and
  ``gazeShift`` (``offsetAngle``, ``offsetDirection``, ``influence``; targets are not in the
  scene here: the viewer's names look straight ahead, any other too, with a warning).
- ``speech``, with its sync points (BML's ``<sync id>``, Greta's ``<tm id>``, SmartBody's
  ``<mark name>``): spoken by the caller's ``speak`` (the API's speech synthesis), which times
  the marks; ``wait``.
- Times: seconds from the block's start, or sync references (``s1:tm2``, ``beh1:end+0.5``,
  ``bml1:beh1:start-0.2``), resolved behaviour by behaviour; a block composed ``APPEND`` (or
  ASAP's ``appendAfter``/``chunkAfter``) starts where the ones before it end.

What is not a face behaviour (gestures, postures, locomotion, emitters, Greta's FML
intentions) is listed in one warning with counts, never dropped silently. Errors name the file
and the line.
"""

from __future__ import annotations

import math
import re
import warnings
from collections import Counter
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Callable, Mapping

from structface.errors import StructfaceError, StructfaceWarning
from structface.exchange import Format

LEXICON = Path(__file__).resolve().parents[1] / "data" / "bml_lexicon.yaml"
FACE = ("faceLexeme", "faceFacs", "faceShift", "face")
HEAD = ("head", "headDirectionShift")
GAZE = ("gaze", "gazeShift")
TIMED = FACE + HEAD + GAZE + ("speech", "wait")
# the sync points of each kind, in order, and where each falls by default (seconds from the
# start) over the kind's default duration (the last point's)
SYNC = {
    "face": (("start", 0.0), ("attackPeak", 0.3), ("relax", 1.2), ("end", 1.5)),
    "head": (("start", 0.0), ("ready", 0.1), ("strokeStart", 0.15), ("stroke", 0.25),
             ("strokeEnd", 0.35), ("relax", 0.4), ("end", 0.5)),
    "gaze": (("start", 0.0), ("ready", 0.2), ("relax", 1.8), ("end", 2.0)),
    "speech": (("start", 0.0), ("end", 0.0)),
    "wait": (("start", 0.0), ("end", 1.0)),
    "other": (("start", 0.0), ("ready", 0.2), ("strokeStart", 0.3), ("stroke", 0.5),
              ("strokeEnd", 0.7), ("relax", 0.8), ("end", 1.0)),
}
# SmartBody's names for sync points
ALIASES = {"stroke": "attackPeak"}
SIDES = {"BOTH": None, "LEFT": "L", "RIGHT": "R", None: None}
SPEECH_TEXT = ("text",)                       # children whose text is spoken
MARKS = {"sync": "id", "tm": "id", "mark": "name"}
NOT_SPOKEN = ("description", "pitchaccent", "boundary")   # Greta's annotations of its speech
# degrees at intensity E (FACS_REFERENCE 8.1, 8.2): eyes 40 horizontally, 28 vertically;
# the head's yaw 60, pitch up 45, down 40
EYES_E = {"x": 40.0, "y": 28.0}
HEAD_E = {61: 60.0, 62: 60.0, 63: 45.0, 64: 40.0}
DIRECTIONS = {"LEFT": (-1, 0), "RIGHT": (1, 0), "UP": (0, 1), "DOWN": (0, -1),
              "UPLEFT": (-1, 1), "UPRIGHT": (1, 1), "DOWNLEFT": (-1, -1), "DOWNRIGHT": (1, -1),
              "POLAR": (1, 0)}
HEAD_AMOUNT = 0.3     # a head movement's amount where none is given: a 12-degree nod [design]
HEAD_SHARE = 0.6      # of a gaze shift that moves the head as well, the head's part [design]
_NAME = r"[A-Za-z_][\w.\-]*?"
_NUMBER = r"(?:\d+(?:\.\d*)?|\.\d+)"
# a sync reference and its offset (which a name's own hyphen does not start: "s1:tm-2+0.5")
_REFERENCE = re.compile(rf"^\s*(?P<ref>{_NAME}(?::{_NAME}){{1,2}}?)\s*"
                        rf"(?P<offset>[+-]\s*{_NUMBER})?\s*$")
_SECONDS = re.compile(rf"^\s*(?P<offset>[+-]?\s*{_NUMBER})\s*$")


@dataclass(frozen=True)
class Behaviour:
    kind: str                          # the element's name, its namespace dropped
    id: str
    block: str
    attrs: Mapping[str, str]           # attribute names without namespaces
    line: int | None
    text: str = ""                     # speech: the words spoken
    marks: tuple[tuple[str, int], ...] = ()    # speech: (name, character offset in text)


@dataclass(frozen=True)
class Block:
    id: str
    append: bool                       # starts where the blocks before it end
    behaviours: tuple[Behaviour, ...]


@dataclass(frozen=True)
class Document:
    source: str
    blocks: tuple[Block, ...]
    skipped: Mapping[str, int] = field(default_factory=dict)     # not face behaviours
    unused: Mapping[str, int] = field(default_factory=dict)      # understood, not realised

    @property
    def speeches(self) -> tuple[Behaviour, ...]:
        return tuple(b for block in self.blocks for b in block.behaviours if b.kind == "speech")


@dataclass(frozen=True)
class Spoken:
    """What ``speak`` returns for one speech: its duration, its marks' times (seconds from
    its start), and the AU events its lips and behaviour rules make (times from its start)."""

    duration: float
    marks: Mapping[str, float]
    events: tuple
    utterance: object = None


# ---------------------------------------------------------------------------------- parsing

def parse_document(data: bytes | str, *, source: str) -> Document:
    """The BML blocks of a file (a ``<bml>`` root, or ``<bml>`` elements anywhere below it:
    SmartBody's ``<act>``, Greta's ``<fml-apml>``)."""
    root, lines = _parse_xml(data, source)
    blocks, skipped, unused = [], Counter(), Counter()
    found = [root] if _local(root.tag) == "bml" else [e for e in root.iter()
                                                     if _local(e.tag) == "bml"]
    if not found:
        raise StructfaceError("no <bml> element", source=source, line=lines.get(id(root)))
    for e in root.iter():                   # Greta's FML: intentions, not behaviours
        if _local(e.tag) == "fml":
            unused.update(_local(c.tag) for c in e.iter() if c is not e)
    for index, element in enumerate(found):
        block_id = element.attrib.get("id") or f"bml{index + 1}"
        attrs = _attrs(element)
        append = attrs.get("composition", "").upper().startswith("APPEND") or \
            any(k in attrs for k in ("appendAfter", "chunkAfter"))
        behaviours, ids = [], set()
        for child in element:
            kind = _local(child.tag)
            line = lines.get(id(child))
            if not isinstance(child.tag, str):
                continue
            if child.attrib.get("id") is not None and child.attrib["id"] in ids:
                raise StructfaceError(f"two behaviours of block {block_id} have the id "
                                      f"{child.attrib['id']!r}", source=source, line=line)
            ids.add(child.attrib.get("id"))
            if kind == "speech":
                behaviours.append(_speech(child, block_id, line, lines, unused, source))
                continue
            if kind not in TIMED:
                skipped[kind] += 1          # kept, so that references to it are timed
            behaviours.append(Behaviour(kind, child.attrib.get("id") or
                                        f"{kind}{len(behaviours) + 1}", block_id,
                                        _attrs(child), line))
        blocks.append(Block(block_id, append, tuple(behaviours)))
    return Document(source, tuple(blocks), dict(skipped), dict(unused))


def _parse_xml(data, source: str):
    """The root element and each element's line (by ``id``), refusing what defusedxml
    refuses (entities, DTDs)."""
    from xml.etree.ElementTree import ParseError, TreeBuilder

    from defusedxml.common import DefusedXmlException
    from defusedxml.ElementTree import DefusedXMLParser

    class Lines(TreeBuilder):
        def __init__(self):
            super().__init__()
            self.lines, self.parser = {}, None

        def start(self, tag, attrs):
            element = super().start(tag, attrs)
            self.lines[id(element)] = self.parser.parser.CurrentLineNumber
            return element

    target = Lines()
    parser = DefusedXMLParser(target=target)
    target.parser = parser
    try:
        parser.feed(data)
        root = parser.close()
    except ParseError as exc:
        raise StructfaceError(f"malformed XML: {exc}", source=source,
                              line=getattr(exc, "position", (None,))[0]) from None
    except DefusedXmlException as exc:
        raise StructfaceError("refused XML: entity and DTD declarations are not allowed (they can "
                              "expand without bound or read other files)", source=source,
                              value=type(exc).__name__) from None
    return root, target.lines


def _local(tag) -> str:
    return tag.split("}")[-1] if isinstance(tag, str) else ""


def _attrs(element) -> dict:
    return {k.split("}")[-1]: v for k, v in element.attrib.items()}


def _speech(element, block: str, line, lines, unused: Counter, source: str) -> Behaviour:
    """A speech's words and its marks' places in them."""
    pieces, marks = [], []

    def walk(node, spoken: bool):
        if spoken and node.text:
            pieces.append(node.text)
        for child in node:
            name = _local(child.tag)
            if name in MARKS:
                mark = child.attrib.get(MARKS[name])
                if not mark:
                    raise StructfaceError(f"<{name}> in speech needs {MARKS[name]}",
                                          source=source, line=lines.get(id(child)))
                marks.append((mark, len("".join(pieces))))
            elif name in NOT_SPOKEN:
                unused[name] += 1
            else:
                walk(child, spoken or name in SPEECH_TEXT)
            if child.tail and (spoken or node is element):
                pieces.append(child.tail)

    try:
        walk(element, True)
    except RecursionError:
        raise StructfaceError("speech nested too deep", source=source, line=line) from None
    joined = "".join(pieces)
    text = re.sub(r"\s+", " ", joined)
    # offsets into the text with its runs of white space made single
    squeezed = [(name, len(re.sub(r"\s+", " ", joined[:offset]))) for name, offset in marks]
    lead = len(text) - len(text.lstrip())
    text = text.strip()
    return Behaviour("speech", element.attrib.get("id") or "speech", block, _attrs(element),
                     line, text, tuple((n, max(0, min(o - lead, len(text)))) for n, o in squeezed))


# ---------------------------------------------------------------------------------- timing

def schedule(document: Document, spoken: Mapping[str, Spoken]) -> dict:
    """Every behaviour's sync points in seconds: {(block, id): {sync: time}}; ``spoken`` gives
    each speech's duration and marks (by its id)."""
    times: dict = {}
    unknown_marks: list = []
    by_id = {}
    for block in document.blocks:
        for b in block.behaviours:
            by_id.setdefault(b.id, b)
            by_id[(block.id, b.id)] = b
    latest_end = 0.0
    for block in document.blocks:
        start = latest_end if block.append else 0.0
        pending = list(block.behaviours)
        while pending:
            progress = False
            for b in list(pending):
                known = _known_points(b, block, start, times, by_id, spoken, unknown_marks)
                if known is None:
                    continue
                times[(block.id, b.id)] = _complete(b, known, start, spoken)
                pending.remove(b)
                progress = True
            if not progress:
                b = pending[0]
                raise StructfaceError(f"{b.kind} {b.id}: its timing refers to what is not "
                                      f"in the file, or round in a circle", source=document.source,
                                      line=b.line, value=_first_reference(b))
        ends = [t["end"] for (blk, _), t in times.items() if blk == block.id]
        latest_end = max([latest_end, *ends])
    if unknown_marks:
        warnings.warn(StructfaceWarning(
            f"{document.source}: sync references to marks the speech does not have, timed at "
            f"its start: {', '.join(sorted(set(unknown_marks)))}"))
    return times


def _sync_attributes(b: Behaviour) -> dict:
    points = dict(SYNC[_family(b.kind)])
    out = {}
    for key, value in b.attrs.items():
        name = ALIASES.get(key, key) if _family(b.kind) == "face" else key
        if name in points:
            out[name] = value
    if b.kind == "wait" and "duration" in b.attrs:
        out.setdefault("start", "0")
    return out


def _family(kind: str) -> str:
    if kind in FACE:
        return "face"
    if kind in HEAD:
        return "head"
    if kind in GAZE:
        return "gaze"
    return kind if kind in SYNC else "other"


def _known_points(b, block, start, times, by_id, spoken, unknown_marks):
    """The sync points the behaviour's attributes fix, in seconds, or None while one refers
    to a behaviour not yet timed."""
    known = {}
    for name, value in _sync_attributes(b).items():
        seconds = _SECONDS.match(value)
        if seconds:
            at = float(seconds["offset"].replace(" ", ""))
            if at < 0:
                raise StructfaceError(f"{b.kind} {b.id}: {name} must be a time, 0 or more",
                                      line=b.line, value=value)
            known[name] = start + at
            continue
        match = _REFERENCE.match(value)
        if not match:
            raise StructfaceError(f"{b.kind} {b.id}: {name} must be seconds or a sync "
                                  f"reference such as s1:tm2+0.5", source=None, line=b.line,
                                  value=value)
        offset = float(match["offset"].replace(" ", "")) if match["offset"] else 0.0
        parts = match["ref"].split(":")
        target_block, target, point = (parts[0], parts[1], parts[2]) if len(parts) == 3 else \
            (block.id, parts[0], parts[1])
        other = by_id.get((target_block, target)) or by_id.get(target)
        if other is None:
            raise StructfaceError(f"{b.kind} {b.id}: {name} refers to {target!r}, which the "
                                  f"file does not have", source=None, line=b.line, value=value)
        timed = times.get((other.block, other.id))
        if timed is None:
            return None
        if point in timed:
            known[name] = timed[point] + offset
        elif other.kind == "speech":
            unknown_marks.append(f"{target}:{point}")
            known[name] = timed["start"] + offset
        else:
            raise StructfaceError(f"{b.kind} {b.id}: {name} refers to {target}:{point}, a sync "
                                  f"point {other.kind} has not", source=None, line=b.line,
                                  value=value)
    return known


def _complete(b: Behaviour, known: dict, block_start: float, spoken) -> dict:
    """All of a behaviour's sync points from those given: the rest at their default places,
    stretched to fit between the given ones."""
    family = _family(b.kind)
    points = SYNC[family]
    default = dict(points)
    duration = points[-1][1]
    if family == "speech":
        duration = spoken[b.id].duration if b.id in spoken else 0.0
    elif b.kind == "wait":
        duration = _number(b, "duration", 1.0)
    elif family == "head":
        duration *= max(1.0, _repetitions(b))
    if family in ("speech", "wait"):
        default = {"start": 0.0, "end": duration}
    else:
        scale = duration / points[-1][1]
        default = {k: v * scale for k, v in default.items()}
    if "start" in known:
        start = known["start"]
    elif known:
        name = min(known, key=lambda k: list(default).index(k))
        start = known[name] - default[name]
    else:
        start = block_start
    if "end" in known:
        end = known["end"]
    else:
        later = [(default[k], t) for k, t in known.items() if k != "start"]
        end = max((t + duration - d for d, t in later), default=start + duration)
    end = max(end, start)
    span = max(end - start, 1e-6)
    out = {}
    for name, offset in default.items():
        out[name] = known.get(name, start + offset * span / max(duration, 1e-6))
    out["start"], out["end"] = start, end
    if family == "speech":
        for mark, t in spoken.get(b.id, Spoken(0.0, {}, ())).marks.items():
            out.setdefault(mark, start + t)
    return out


def _number(b: Behaviour, key: str, default: float) -> float:
    if key not in b.attrs:
        return default
    try:
        value = float(b.attrs[key])
    except ValueError:
        raise StructfaceError(f"{b.kind} {b.id}: {key} must be a number", line=b.line,
                              value=b.attrs[key]) from None
    if not math.isfinite(value):
        raise StructfaceError(f"{b.kind} {b.id}: {key} must be finite", line=b.line,
                              value=b.attrs[key])
    return value


def _repetitions(b: Behaviour) -> float:
    """A head movement's repetitions: BML's ``repetition``, SmartBody's ``repeats``, or 1."""
    return _number(b, "repetition", _number(b, "repeats", 1.0))


def _first_reference(b: Behaviour):
    refs = [v for v in _sync_attributes(b).values() if ":" in v]
    return refs[0] if refs else None


# ---------------------------------------------------------------------------------- events

@lru_cache(maxsize=1)
def lexicon() -> dict:
    from structface.yamlio import load_yaml, read_text
    data = load_yaml(read_text(LEXICON), source=str(LEXICON))
    return {"face": {k.upper(): v for k, v in data["faceLexeme"].items()},
            "head": {k.upper(): v for k, v in data["head"].items()},
            "viewer": {t.lower() for t in data["viewer_targets"]}}


def face_events(document: Document, times: dict, catalog, notes: Counter) -> list[dict]:
    """The raw AU events (``animate.script`` event objects) of the face, head and gaze
    behaviours; what cannot be shown is counted in ``notes``."""
    end_of_all = max((t["end"] for t in times.values()), default=0.0)
    events = []
    for block in document.blocks:
        for b in block.behaviours:
            t = times[(block.id, b.id)]
            family = _family(b.kind)
            if family == "face":
                events += _face(b, t, catalog, notes, end_of_all)
            elif family == "head":
                events += _head(b, t, notes, end_of_all)
            elif family == "gaze":
                events += _gaze(b, t, notes, end_of_all, _next_gaze(block, b, times))
    return events


def _terms(b: Behaviour, catalog, notes: Counter) -> list[tuple[int, str | None, float]]:
    """(au, side, share of the amount) for a face behaviour."""
    from structface.model.facs import parse_facs

    if b.kind == "faceFacs" or (b.kind == "face" and b.attrs.get("type", "").lower() == "facs"):
        raw = b.attrs.get("au", "")
        match = re.fullmatch(r"\s*(\d{1,3})(?:_(left|right))?\s*", raw, re.IGNORECASE)
        if not match:
            raise StructfaceError(f"{b.kind} {b.id}: au must be an AU number (SmartBody's "
                                  f"1_left, 1_right too)", line=b.line, value=raw)
        au = int(match[1])
        if au >= 100:                     # SmartBody's own face units, not FACS codes
            notes[f"SmartBody face unit {au} (not a FACS action unit)"] += 1
            return []
        side = {"left": "L", "right": "R"}.get((match[2] or "").lower())
        named = b.attrs.get("side", "BOTH").upper()
        if named not in SIDES:
            raise StructfaceError(f"{b.kind} {b.id}: side must be BOTH, LEFT or RIGHT",
                                  line=b.line, value=b.attrs.get("side"))
        return [(au, side or SIDES[named], 1.0)]
    lexeme = b.attrs.get("lexeme", "").upper()
    facs = lexicon()["face"].get(lexeme)
    if facs is None:
        notes[f"face lexeme {b.attrs.get('lexeme', '')!r}"] += 1
        return []
    return [(term.au, term.side, catalog.letters[term.letter] if term.letter else 1.0)
            for term in parse_facs(facs, catalog)]


def _face(b: Behaviour, t: dict, catalog, notes: Counter, end_of_all: float) -> list[dict]:
    amount = _amount(b, notes)
    end = end_of_all if b.kind == "faceShift" else t["end"]
    start = t["start"]
    apex = min(max(t["attackPeak"], start), end)
    release = end if b.kind == "faceShift" else min(max(t["relax"], apex), end)
    return [_event(au, side, amount * share, start, apex, release, end, b)
            for au, side, share in _terms(b, catalog, notes)]


def _amount(b: Behaviour, notes: Counter, default: float = 1.0) -> float:
    amount = _number(b, "amount", default)
    if amount > 1.0 or amount < 0.0:
        notes[f"amount {b.attrs['amount']} (0-1; taken as {min(max(amount, 0.0), 1.0):g})"] += 1
    return min(max(amount, 0.0), 1.0)


def _head(b: Behaviour, t: dict, notes: Counter, end_of_all: float) -> list[dict]:
    lexeme = (b.attrs.get("lexeme") or b.attrs.get("type") or "").upper()
    if b.kind == "headDirectionShift":
        notes["headDirectionShift (targets are not in the scene: kept straight ahead)"] += 1
        return []
    moves = lexicon()["head"].get(lexeme)
    if moves is None:
        notes[f"head lexeme {lexeme or '(none)'!r}"] += 1
        return []
    amount = _amount(b, notes, HEAD_AMOUNT)
    repeats = max(1, int(round(_repetitions(b))))
    start, end = t["start"], t["end"]
    steps = repeats * len(moves)
    piece = (end - start) / steps
    events = []
    for k in range(steps):
        au = int(moves[k % len(moves)])
        s = start + k * piece
        events.append(_event(au, None, amount, s, s + 0.5 * piece, s + 0.5 * piece, s + piece, b))
    return events


def _next_gaze(block: Block, b: Behaviour, times: dict) -> float | None:
    """When the block's next gaze after ``b`` begins (a gaze with no end holds until then)."""
    later = [times[(block.id, o.id)]["start"] for o in block.behaviours
             if o.kind in GAZE and o is not b and
             times[(block.id, o.id)]["start"] > times[(block.id, b.id)]["start"]]
    return min(later) if later else None


def _gaze(b: Behaviour, t: dict, notes: Counter, end_of_all: float, following) -> list[dict]:
    target = b.attrs.get("target", "")
    if target and target.lower() not in lexicon()["viewer"]:
        notes[f"gaze target {target!r} (not in the scene: looked at straight ahead)"] += 1
    angle = _number(b, "offsetAngle", _number(b, "angle", 0.0))
    direction = b.attrs.get("offsetDirection", "RIGHT").upper()
    if direction not in DIRECTIONS:
        raise StructfaceError(f"{b.kind} {b.id}: offsetDirection must be one of "
                              f"{', '.join(DIRECTIONS)}", line=b.line, value=direction)
    if abs(angle) < 1e-9:
        return []
    dx, dy = DIRECTIONS[direction]
    norm = math.hypot(dx, dy)
    influence = b.attrs.get("influence", b.attrs.get("joint-range", "EYES")).upper()
    head_share = HEAD_SHARE if influence not in ("EYES", "") else 0.0
    explicit_end = "end" in b.attrs or "relax" in b.attrs
    end = t["end"] if explicit_end else (following if following is not None else end_of_all)
    if b.kind == "gazeShift":
        end = end_of_all
    start, ready = t["start"], min(t["ready"], end)
    relax = max(ready, end - 0.2) if end > ready + 0.2 else end
    events = []
    for axis, amount in (("x", dx / norm), ("y", dy / norm)):
        degrees = abs(angle * amount)
        if degrees < 1e-9:
            continue
        au = (62 if amount > 0 else 61) if axis == "x" else (63 if amount > 0 else 64)
        eyes = min(1.0, degrees * (1 - head_share) / EYES_E[axis])
        events.append(_event(au, None, eyes, start, ready, relax, end, b))
        if head_share:
            events.append(_event(au - 10, None, min(1.0, degrees * head_share / HEAD_E[au]),
                                 start, ready, relax, end, b))
    return events


def _event(au, side, intensity, start, apex, release, end, b: Behaviour) -> dict:
    """An event object; what a reference puts before the script's start (a gaze ready at
    0.0 and so begun 0.2 s before) starts at 0."""
    start, apex, release, end = (max(0.0, float(t)) for t in (start, apex, release, end))
    return {"au": au, "side": side, "intensity": round(float(intensity), 6),
            "start": start, "apex": apex, "release": release, "end": end,
            "source": f"bml:{b.id}"}


# ---------------------------------------------------------------------------------- reading

def script_from_bml(document: Document, catalog, *, speak: Callable | None = None,
                    seed: int = 0):
    """(the AU script, each speech's Spoken and start) of a parsed document; ``speak(text,
    marks, speech_id)`` synthesises a speech (required where the document has one). A document with nothing to
    show is refused."""
    from structface.animate.script import AUScript, parse_event

    spoken = {}
    for s in document.speeches:
        if speak is None:
            raise StructfaceError("the BML speaks: its speech is synthesised by `structface "
                                  "animate` or api.bml", source=document.source, line=s.line)
        if not s.text:
            raise StructfaceError(f"speech {s.id} has no words", source=document.source,
                                  line=s.line)
        spoken[s.id] = speak(s.text, s.marks, s.id)
    try:
        times = schedule(document, spoken)
        notes: Counter = Counter()
        raw = face_events(document, times, catalog, notes)
    except StructfaceError as exc:
        raise exc.at(source=document.source) from None
    _report(document, notes)
    events = [parse_event(r, catalog, document.source, None, i) for i, r in enumerate(raw)]
    starts = {}
    for s in document.speeches:
        at = times[(s.block, s.id)]["start"]
        starts[s.id] = at
        events += [_shifted(e, at) for e in spoken[s.id].events]
    if not events:
        raise StructfaceError("no face, head or gaze behaviour to show", source=document.source)
    duration = max([0.1, *(times[k]["end"] for k in times), *(e.end for e in events)])
    meta = {"source": "bml", "speeches": {k: round(v, 4) for k, v in starts.items()}}
    script = AUScript(tuple(events), float(duration), seed, None, meta)
    return script, {k: (spoken[k], starts[k]) for k in spoken}


def _shifted(event, by: float):
    import dataclasses
    if event.keyframes:
        return dataclasses.replace(event, keyframes=tuple((t + by, v) for t, v in event.keyframes))
    return dataclasses.replace(event, start=event.start + by, apex=event.apex + by,
                               release=event.release + by, end=event.end + by)


def _report(document: Document, notes: Counter) -> None:
    """One warning line each: what is not a face behaviour; what is understood but not
    realised; what the face cannot show."""
    def listed(counts) -> str:
        return ", ".join(f"{name} x{count}" if count > 1 else name
                         for name, count in sorted(counts.items()))

    if document.skipped:
        warnings.warn(StructfaceWarning(f"{document.source}: not face behaviours, skipped: "
                                        f"{listed(document.skipped)}"))
    if document.unused:
        warnings.warn(StructfaceWarning(f"{document.source}: read but not realised: "
                                        f"{listed(document.unused)}"))
    if notes:
        warnings.warn(StructfaceWarning(f"{document.source}: not shown: {listed(notes)}"))


def read_document(path: Path) -> Document:
    try:
        data = Path(path).read_bytes()
    except FileNotFoundError:
        raise StructfaceError("file not found", source=str(path)) from None
    except OSError as exc:
        raise StructfaceError(f"cannot read the file: {exc.strerror}", source=str(path)) from None
    return parse_document(data, source=str(path))


def _read(path: Path, *, catalog, speak: Callable | None = None):
    return script_from_bml(read_document(path), catalog, speak=speak)[0]


FORMATS = (Format("bml", (".xml", ".bml"), "script",
                  "BML 1.0 (AsapRealizer, Greta, SmartBody): face, head, gaze, speech",
                  read=_read),)
