"""structface's own AU script (``structface-script/1`` JSON, ``animate.script``) as a file."""

from __future__ import annotations

import json
from pathlib import Path

from structface.exchange import Format
from structface.atomic import atomic_output


def _read(path: Path, *, catalog):
    from structface.animate.script import parse_script
    from structface.yamlio import read_text
    return parse_script(read_text(path), catalog, source=str(path))


def _write(path: Path, script, **_options) -> None:
    with atomic_output(path, "w") as handle:
        handle.write(json.dumps(script.to_json(), indent=1) + "\n")


FORMATS = (Format("script", (".json",), "script", "a structface AU script", read=_read,
                  write=_write),)
