"""Mutations of valid inputs for the fuzz tests: what hand-written and machine-written files look
like when they go wrong (truncated, lines lost, doubled or pasted thousands of times, numbers
turned into NaN, inf, huge or negative values, junk, deep brackets or YAML aliases pasted in,
another encoding)."""

from __future__ import annotations

import re

from hypothesis import strategies as st

NUMBER = re.compile(rb"-?\d+(\.\d+)?([eE][-+]?\d+)?")
WORD = re.compile(rb"[A-Za-z_][A-Za-z_\-]*")
NASTY_NUMBERS = [b"NaN", b"nan", b"inf", b"-inf", b"Infinity", b"1e308", b"1e999", b"-1", b"-0",
                 b"0", b"99999999999999999999", b"-1e-320", b"", b"1.2.3", b"0x1F", b"true",
                 b"null", b"[]", b"{}", b'"7"']
JUNK = [b"\x00", b"\xff\xfe", b"\xef\xbb\xbf", b"\t", b"\r\n", b"{", b"}", b"[", b"]", b":", b",",
        b'"', b"'", b"#", b"<", b">", b"&", b"--", b"+", b"@", b"%", b"\\", b"\xc3\x28",
        "é".encode("utf-8"), "鬼".encode("utf-8"), b"- ", b"  ", b"\n\n"]


def _lines(data: bytes) -> list[bytes]:
    return data.split(b"\n")


@st.composite
def mutation(draw, data: bytes) -> bytes:
    """One to four edits of ``data``."""
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["truncate", "drop-line", "double-line", "swap-lines",
                                     "number", "word", "junk", "flip-byte", "encoding",
                                     "repeat-line", "nest", "alias"]))
        data = _edit(draw, kind, data)
    return data


def _edit(draw, kind: str, data: bytes) -> bytes:
    if not data:
        return draw(st.binary(max_size=64))
    if kind == "truncate":
        return data[:draw(st.integers(0, len(data) - 1))]
    if kind in ("drop-line", "double-line", "swap-lines"):
        lines = _lines(data)
        i = draw(st.integers(0, len(lines) - 1))
        if kind == "drop-line":
            del lines[i]
        elif kind == "double-line":
            lines.insert(i, lines[i])
        else:
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        return b"\n".join(lines)
    if kind in ("number", "word"):
        matches = list((NUMBER if kind == "number" else WORD).finditer(data))
        if not matches:
            return data
        m = draw(st.sampled_from(matches))
        new = draw(st.sampled_from(NASTY_NUMBERS)) if kind == "number" else \
            draw(st.sampled_from([b"unknown-region", b"AU99", b"", b"left-left", b"x" * 300,
                                  m.group(0) + m.group(0), m.group(0).upper()]))
        return data[:m.start()] + new + data[m.end():]
    if kind == "repeat-line":                 # a line pasted thousands of times
        lines = _lines(data)
        i = draw(st.integers(0, len(lines) - 1))
        lines[i:i + 1] = [lines[i]] * draw(st.sampled_from([200, 3000]))
        return b"\n".join(lines)
    if kind == "nest":                        # brackets inside brackets, past any stack
        at = draw(st.integers(0, len(data)))
        opening, closing = draw(st.sampled_from([(b"[", b"]"), (b"{", b"}"), (b"(", b")"),
                                                 (b"<a>", b"</a>")]))
        depth = draw(st.sampled_from([50, 2000]))
        return data[:at] + opening * depth + closing * depth + data[at:]
    if kind == "alias":                       # YAML anchors and aliases (a billion laughs)
        at = draw(st.integers(0, len(data)))
        return data[:at] + draw(st.sampled_from([b"&a ", b"*a", b"x: &a [1, 2]\ny: [*a, *a]\n"])) \
            + data[at:]
    if kind == "junk":
        at = draw(st.integers(0, len(data)))
        return data[:at] + draw(st.sampled_from(JUNK)) + data[at:]
    if kind == "flip-byte":
        at = draw(st.integers(0, len(data) - 1))
        return data[:at] + bytes([data[at] ^ draw(st.integers(1, 255))]) + data[at + 1:]
    # another encoding: the text as UTF-16 or Latin-1 (with a non-ASCII letter in it)
    text = data.decode("utf-8", errors="replace") + " café"
    return text.encode(draw(st.sampled_from(["utf-16", "latin-1", "utf-32"])), errors="replace")


def inputs(valid: bytes):
    """Valid bytes, their mutations, or random bytes."""
    return st.one_of(st.just(valid), mutation(valid), st.binary(max_size=256))
