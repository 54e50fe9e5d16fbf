"""Reading YAML data files with line numbers kept, so that errors can point at the bad line;
JSON text, with every way it can fail turned into our error."""

from __future__ import annotations

import json
from pathlib import Path

import yaml

from structface.errors import StructfaceError


class LineDict(dict):
    """A dict that remembers the 1-based line of itself and of each of its keys."""

    line: int = 0
    key_lines: dict

    def line_of(self, key) -> int:
        return self.key_lines.get(key, self.line)


class LineList(list):
    """A list that remembers the 1-based line of itself and of each item."""

    line: int = 0
    item_lines: list

    def line_of(self, index: int) -> int:
        return self.item_lines[index] if index < len(self.item_lines) else self.line


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """The safe loader, on libyaml's parser where PyYAML has it (4x faster on the model)."""


def _construct_mapping(loader: _Loader, node: yaml.MappingNode) -> LineDict:
    loader.flatten_mapping(node)
    result = LineDict()
    result.line = node.start_mark.line + 1
    result.key_lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, (str, int, float, bool)) or key is None:
            raise StructfaceError("mapping keys must be plain names", line=key_node.start_mark.line + 1,
                                  value=key)
        if key in result:
            raise StructfaceError("duplicate key", line=key_node.start_mark.line + 1, value=key)
        result[key] = loader.construct_object(value_node, deep=True)
        result.key_lines[key] = key_node.start_mark.line + 1
    return result


def _construct_sequence(loader: _Loader, node: yaml.SequenceNode) -> LineList:
    result = LineList(loader.construct_object(child, deep=True) for child in node.value)
    result.line = node.start_mark.line + 1
    result.item_lines = [child.start_mark.line + 1 for child in node.value]
    return result


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)


# A data file (regions, actions, AU table, landmarks, ...) over this many bytes is not a face
# model: the largest built-in one is 33 KB. YAML nested deeper than MAX_NESTING is refused too
# (the region hierarchy goes 15 deep; 300 brackets overflowed the parser's stack).
MAX_DATA_BYTES = 4 * 1024 * 1024
MAX_NESTING = 64


def read_text(path: Path, *, max_bytes: int | None = None) -> str:
    """Read a UTF-8 text file, turning OS and encoding failures into :class:`StructfaceError`;
    with ``max_bytes``, a larger file is refused before it is read."""
    try:
        size = Path(path).stat().st_size if max_bytes is not None else 0
        if max_bytes is not None and size > max_bytes:
            raise StructfaceError(f"the file is {size:,} bytes; a data file may have at most "
                                  f"{max_bytes:,}", source=str(path))
        raw = Path(path).read_bytes()
    except FileNotFoundError:
        raise StructfaceError("file not found", source=str(path)) from None
    except IsADirectoryError:
        raise StructfaceError("expected a file, found a folder", source=str(path)) from None
    except OSError as exc:
        raise StructfaceError(f"cannot read: {exc.strerror}", source=str(path)) from None
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise StructfaceError("the file is UTF-16 text; save it as UTF-8", source=str(path))
    try:
        text = raw.decode("utf-8-sig")           # a byte-order mark, as some editors write, is fine
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise StructfaceError(f"not UTF-8 text (byte {exc.start})", source=str(path),
                              line=line) from None
    return text.replace("\r\n", "\n")


def load_yaml(text: str, *, source: str) -> LineDict:
    """Parse YAML text whose top level is a mapping; every mapping and list keeps its lines.
    Anchors and aliases are refused (a 28 KB file of aliases expanded past 4 GB) and so is
    nesting over MAX_NESTING deep."""
    try:
        _check_events(text, source)
        data = yaml.load(text, Loader=_Loader)  # noqa: S506 - SafeLoader subclass
    except StructfaceError as exc:
        raise exc.at(source=source) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        raise StructfaceError(f"malformed YAML: {exc.problem or exc.context}", source=source,
                              line=line) from None
    except yaml.YAMLError as exc:
        raise StructfaceError(f"malformed YAML: {exc}", source=source) from None
    if not isinstance(data, LineDict):
        raise StructfaceError("the file must hold a mapping at its top level", source=source, line=1)
    return data


def _check_events(text: str, source: str) -> None:
    depth = 0
    for event in yaml.parse(text, Loader=_Loader):
        line = event.start_mark.line + 1 if event.start_mark is not None else None
        if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None):
            name = ("*" if isinstance(event, yaml.AliasEvent) else "&") + str(event.anchor)
            raise StructfaceError("YAML anchors and aliases (& and *) are not allowed; write the "
                                  "value out", source=source, line=line, value=name)
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > MAX_NESTING:
                raise StructfaceError(f"lists and mappings nested over {MAX_NESTING} deep",
                                      source=source, line=line)
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1


def load_json(text: str, *, source: str):
    """Parse JSON, turning every way it can fail into :class:`StructfaceError` (Python's parser
    raises RecursionError past about a thousand brackets and ValueError for an integer of over
    4,300 digits, besides its own error)."""
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise StructfaceError(f"malformed JSON: {exc.msg}", source=source, line=exc.lineno) \
            from None
    except RecursionError:
        raise StructfaceError("the JSON is nested too deep", source=source) from None
    except ValueError:
        raise StructfaceError("a number in the JSON has over 4,300 digits", source=source) \
            from None


def load_data_file(path, default: Path, *, format_tag: str, keys: set[str], what: str
                   ) -> tuple[str, LineDict]:
    """Open a YAML data file (the built-in ``default`` when ``path`` is None), check its keys and
    its ``format:`` tag; return its source name and contents."""
    from structface import validate

    path = Path(path) if path is not None else default
    source = str(path)
    data = load_yaml(read_text(path, max_bytes=MAX_DATA_BYTES), source=source)
    validate.known_keys(data, keys | {"format"}, what=what, source=source)
    if data.get("format") != format_tag:
        raise StructfaceError(f"expected `format: {format_tag}`", source=source,
                              line=data.line_of("format"), value=data.get("format"))
    return source, data
