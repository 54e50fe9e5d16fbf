"""structface's own AU script (``structface-script/1`` JSON, ``animate.script``) as a file."""

from __future__ import annotations

import json
from pathlib import Path

from structface.errors import StructfaceError
from structface.exchange import Format
from structface.atomic import atomic_output


def _read(path: Path, *, catalog, keep_time: bool = False, **_tracker):
    """Our script, or an ARKit capture's JSON (``exchange.arkit``) by its content."""
    from structface.animate.script import parse_script
    from structface.exchange import arkit
    from structface.yamlio import load_json, read_text

    text = read_text(path)
    if '"format"' not in text[:4096]:
        try:
            data = load_json(text, source=str(path))
        except StructfaceError:
            data = None                    # parse_script says what is wrong with it
        frames = None if data is None else arkit.capture_frames(data, str(path))
        if frames is not None:
            return arkit.parse_capture_json(frames, catalog, source=str(path),
                                            keep_time=keep_time)
    return parse_script(text, catalog, source=str(path))


def _write(path: Path, script, **_options) -> None:
    with atomic_output(path, "w") as handle:
        handle.write(json.dumps(script.to_json(), indent=1) + "\n")


FORMATS = (Format("script", (".json",), "script",
                  "a structface AU script; read: ARKit JSON captures too", read=_read,
                  write=_write),)
