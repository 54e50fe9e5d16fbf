"""BML 1.0 ``faceFacs`` elements as an AU script.

``<faceFacs id="f1" au="12" side="LEFT" amount="0.6" start="0.2" attackPeak="0.6" relax="1.8"
end="2.4"/>``: side BOTH (default), LEFT or RIGHT; amount 0-1; times in seconds (sync references
to other behaviours are not resolved).
"""

from __future__ import annotations

import math
from pathlib import Path

from structface.errors import StructfaceError
from structface.exchange import Format

SIDES = {"BOTH": None, "LEFT": "L", "RIGHT": "R"}


def parse_bml(text: str, catalog, *, source: str):
    from defusedxml import ElementTree
    from defusedxml.common import DefusedXmlException
    from xml.etree.ElementTree import ParseError

    from structface.animate.script import AUScript, parse_event

    try:
        root = ElementTree.fromstring(text)
    except ParseError as exc:
        raise StructfaceError(f"malformed XML: {exc}", source=source,
                              line=getattr(exc, "position", (None,))[0]) from None
    except DefusedXmlException as exc:
        raise StructfaceError("refused XML: entity and DTD declarations are not allowed (they can "
                              "expand without bound or read other files)", source=source,
                              value=type(exc).__name__) from None
    events = []
    for index, element in enumerate(e for e in root.iter() if e.tag.split("}")[-1] == "faceFacs"):
        a = element.attrib

        def number(key, default=None):
            if key not in a:
                if default is None:
                    raise StructfaceError(f"faceFacs {a.get('id', index)} needs {key}",
                                          source=source)
                return default
            try:
                value = float(a[key])
            except ValueError:
                raise StructfaceError(f"faceFacs {a.get('id', index)}: {key} must be a number",
                                      source=source, value=a[key]) from None
            if not math.isfinite(value):
                raise StructfaceError(f"faceFacs {a.get('id', index)}: {key} must be finite",
                                      source=source, value=a[key])
            return value

        side = a.get("side", "BOTH").upper()
        if side not in SIDES:
            raise StructfaceError("faceFacs side must be BOTH, LEFT or RIGHT", source=source,
                                  value=a.get("side"))
        try:
            au = int(a.get("au", ""))
        except ValueError:
            raise StructfaceError("faceFacs au must be an AU number", source=source,
                                  value=a.get("au")) from None
        start = number("start", 0.0)
        end = number("end")
        apex = number("attackPeak", start + 0.25 * (end - start))
        relax = number("relax", end - 0.25 * (end - start))
        raw = {"au": au, "side": SIDES[side], "intensity": number("amount", 1.0), "start": start,
               "apex": apex, "release": relax, "end": end, "source": f"bml:{a.get('id', index)}"}
        events.append(parse_event(raw, catalog, source, None, index))
    if not events:
        raise StructfaceError("no faceFacs elements", source=source)
    return AUScript(tuple(events), max(e.end for e in events), 0)


def _read(path: Path, *, catalog):
    from structface.yamlio import read_text
    return parse_bml(read_text(path), catalog, source=str(path))


FORMATS = (Format("bml", (".xml", ".bml"), "script", "BML 1.0 faceFacs behaviours",
                  read=_read),)
