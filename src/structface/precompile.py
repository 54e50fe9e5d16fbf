"""Compile the kernels the commands use, ahead, into numba's cache beside the modules.

The wheel's build runs this (``setup.py``) on the modules it is about to pack, so that a fresh
install answers its first command in seconds instead of compiling about twenty kernels
(15 s of CPU) first. It runs the commands themselves on small inputs, so the cache holds the
very specialisations they use. numba keys each cached kernel by its source's hash, numba's
version and this machine's CPU: built elsewhere, or used with another numba, they are not
found and are compiled on first use as before. A stamp beside them names the NumPy they were
compiled against; under another NumPy they are not used (``structface.compiled``).

    python -m structface.precompile           # compile into the installed modules' cache
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
from pathlib import Path

# an animation with the kinds of motion a script has (events, keyframes, a blink, the head)
_SCRIPT = {
    "format": "structface-script/1", "duration": 1.0, "seed": 0,
    "events": [
        {"au": 12, "side": None, "intensity": 0.8, "start": 0.1, "apex": 0.3, "release": 0.6,
         "end": 0.8, "source": "user"},
        {"au": 1, "keyframes": [[0.0, 0.0], [0.5, 0.6], [0.9, 0.0]], "source": "user"},
        {"au": 45, "side": None, "intensity": 1.0, "start": 0.4, "apex": 0.45, "release": 0.5,
         "end": 0.6, "source": "user"},
        {"au": 51, "side": None, "intensity": 0.2, "start": 0.0, "apex": 0.5, "release": 0.7,
         "end": 1.0, "source": "user"},
    ],
}


def _commands(folder: Path) -> list[list[str]]:
    """The commands, the first of them without pixels: it compiles the deformation's and the
    animation's kernels while a helper compiles the renderer's and the encoder's beside it."""
    script = folder / "script.json"
    script.write_text(json.dumps(_SCRIPT))
    return [
        ["animate", str(script), "-o", str(folder / "animate.glb")],
        ["pose", "1+2+5B+26", "-o", str(folder / "pose.png")],
        ["animate", str(script), "-o", str(folder / "animate.mp4")],
        ["pose", "6+12", "--face", "head-5000", "-o", str(folder / "generated.png")],
    ]


def precompile() -> int:
    """Run each command once (quiet, into a temporary folder, with a temporary face cache);
    write the stamp. Returns the number of commands that failed (their kernels compile on
    first use instead)."""
    from structface.cli import main
    from structface.firstrun import RENDER, VIDEO, compile_ahead

    compile_ahead(RENDER, VIDEO)
    failed = 0
    with tempfile.TemporaryDirectory() as folder:
        os.environ["STRUCTFACE_CACHE"] = str(Path(folder) / "faces")
        for command in _commands(Path(folder)):
            if main([*command, "-q"]) != 0:
                failed += 1
                sys.stderr.write(f"structface: could not compile ahead for {command[0]}\n")
    from structface.compiled import STAMP, stamp_text
    STAMP.write_text(stamp_text())
    return failed


if __name__ == "__main__":
    sys.exit(1 if precompile() else 0)
