"""Outputs are whole or absent: write to a temporary file in the target folder, then rename."""

from __future__ import annotations

import contextlib
import glob
import os
import shutil
import tempfile
from pathlib import Path

from structface.errors import StructfaceError


def check_writable(path: Path) -> Path:
    """Refuse an output path before any work starts: a folder that is missing or not writable,
    or a folder where the file should be."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise StructfaceError("the output folder does not exist", source=str(folder))
    if path.is_dir():
        raise StructfaceError("the output path is a folder", source=str(path))
    if not os.access(folder, os.W_OK):
        raise StructfaceError("the output folder is not writable", source=str(folder))
    return path


PART = ".part"


def temporary_path(path: Path, *, folder: bool = False) -> Path:
    """A new hidden file (or folder) beside ``path`` for its contents while they are written:
    ``.NAME.PID.RANDOM.part`` (with ``path``'s suffix after it, for tools that need one). Leftovers
    of runs that were killed outright (their process is gone) are swept away first."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    sweep_leftovers(path)
    prefix, suffix = f".{path.name}.{os.getpid()}.", PART + path.suffix
    if folder:
        return Path(tempfile.mkdtemp(prefix=prefix, suffix=PART, dir=parent))
    fd, temp = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(temp, 0o666 & ~umask)         # as an ordinary new file would be
    return Path(temp)


def sweep_leftovers(path: Path) -> list[Path]:
    """Remove the temporary files of earlier writes of ``path`` whose process no longer runs."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    removed = []
    for old in parent.glob(f".{glob.escape(path.name)}.*.*{PART}*"):
        pid = old.name[len(path.name) + 2:].split(".", 1)[0]
        if pid.isdigit() and not _running(int(pid)):
            if old.is_dir():
                shutil.rmtree(old, ignore_errors=True)
            else:
                with contextlib.suppress(FileNotFoundError):
                    old.unlink()
            removed.append(old)
    return removed


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@contextlib.contextmanager
def atomic_path(path: Path):
    """Yield a temporary path to write ``path``'s contents to (by any means, e.g. ffmpeg); on
    success it replaces ``path`` in one step, on failure or interruption it vanishes."""
    path = Path(path)
    temp = temporary_path(path)
    try:
        yield temp
        os.replace(temp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temp)
        raise


@contextlib.contextmanager
def atomic_output(path: Path, mode: str = "wb"):
    """Yield a file object; on success it replaces ``path`` in one step, on failure it vanishes."""
    with atomic_path(path) as temp, open(temp, mode) as handle:
        yield handle
