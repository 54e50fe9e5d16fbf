"""Outputs are whole or absent: write to a temporary file in the target folder, then rename."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from structface.errors import StructfaceError


def check_writable(path: Path, suffixes: tuple[str, ...]) -> Path:
    """Refuse an output path before any work starts: unknown suffix or a folder that is missing."""
    path = Path(path)
    if path.suffix.lower() not in suffixes:
        raise StructfaceError(f"output must end in {', '.join(suffixes)}", source=str(path),
                              value=path.suffix or path.name)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise StructfaceError("the output folder does not exist", source=str(folder))
    if path.is_dir():
        raise StructfaceError("the output path is a folder", source=str(path))
    if not os.access(folder, os.W_OK):
        raise StructfaceError("the output folder is not writable", source=str(folder))
    return path


@contextlib.contextmanager
def atomic_output(path: Path, mode: str = "wb"):
    """Yield a file object; on success it replaces ``path`` in one step, on failure it vanishes."""
    path = Path(path)
    fd, temp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent or ".")
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(temp, 0o666 & ~umask)         # as an ordinary new file would be
    try:
        with os.fdopen(fd, mode) as handle:
            yield handle
        os.replace(temp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temp)
        raise
