"""Outputs are whole or absent: write to a temporary file in the target folder, then rename."""

from __future__ import annotations

import contextlib
import errno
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


def check_folder_writable(folder: Path) -> None:
    """Refuse, before any work, a folder that cannot be written or made (its nearest existing
    ancestor not writable): a frames folder, export-data or a batch into a read-only place died
    with a traceback (the frames after all the work)."""
    existing = Path(folder)
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not os.access(existing, os.W_OK):
        raise StructfaceError("the output folder is not writable", source=str(existing))


PART = ".part"


def temporary_path(path: Path, *, folder: bool = False, sweep: bool = True) -> Path:
    """A new hidden file (or folder) beside ``path`` for its contents while they are written:
    ``.NAME.PID.RANDOM.part`` (with ``path``'s suffix after it, for tools that need one). Leftovers
    of runs that were killed outright (their process is gone) are swept away first, unless
    ``sweep`` is false (a writer of many files that swept their folder once, ``sweep_folder``)."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    if sweep:
        sweep_leftovers(path)
    prefix, suffix = f".{_stem(path)}.{os.getpid()}.", PART + path.suffix
    umask = os.umask(0)
    os.umask(umask)
    if folder:
        made = tempfile.mkdtemp(prefix=prefix, suffix=PART, dir=parent)
        os.chmod(made, 0o777 & ~umask)     # mkdtemp makes it 0700; a folder of frames is not
        return Path(made)                  # private
    fd, temp = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=parent)
    os.close(fd)
    os.chmod(temp, 0o666 & ~umask)         # as an ordinary new file would be
    return Path(temp)


STEM_BYTES = 160        # a temporary name holds this much of the final name at most


def _stem(path: Path) -> str:
    """The final name as the temporary name holds it: a long one (a legal 254-character name
    made a temporary name past the 255-byte limit) cut short, with a hash of it after."""
    name = path.name
    if len(name.encode()) <= STEM_BYTES:
        return name
    import hashlib
    short = name
    while len(short.encode()) > STEM_BYTES - 9:
        short = short[:-1]
    return f"{short}~{hashlib.sha1(name.encode()).hexdigest()[:8]}"


def sweep_leftovers(path: Path) -> list[Path]:
    """Remove the temporary files of earlier writes of ``path`` whose process no longer runs."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    removed = []
    stem = _stem(path)
    for old in parent.glob(f".{glob.escape(stem)}.*.*{PART}*"):
        pid = old.name[len(stem) + 2:].split(".", 1)[0]
        if pid.isdigit() and _removed_if_dead(old, int(pid)):
            removed.append(old)
    return removed


def sweep_folder(folder: Path) -> list[Path]:
    """Remove every temporary file or folder in ``folder`` whose writing process no longer
    runs: once for a writer of many files (sweeping per file listed the folder at each, a
    cost that grew with the square of a batch's size)."""
    import re

    # as temporary_path names them: .STEM.PID.RANDOM.part[.SUFFIX], RANDOM being mkstemp's
    made = re.compile(r"\.(.+)\.(\d+)\.([a-z0-9_]{8})" + re.escape(PART) + r"(\..*)?")
    removed = []
    for old in Path(folder).glob(f".*{PART}*"):
        match = made.fullmatch(old.name)
        if match is not None and _removed_if_dead(old, int(match[2])):
            removed.append(old)
    return removed


def _removed_if_dead(leftover: Path, pid: int) -> bool:
    """Remove a temporary file or folder if process ``pid``, its writer, no longer runs."""
    if _running(pid):
        return False
    if leftover.is_dir():
        shutil.rmtree(leftover, ignore_errors=True)
    else:
        with contextlib.suppress(FileNotFoundError):
            leftover.unlink()
    return True


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@contextlib.contextmanager
def atomic_path(path: Path, *, sweep: bool = True):
    """Yield a temporary path to write ``path``'s contents to (by any means, e.g. ffmpeg); on
    success it replaces ``path`` in one step, on failure or interruption it vanishes.
    ``sweep``: as ``temporary_path``'s."""
    path = Path(path)
    temp = temporary_path(path, sweep=sweep)
    try:
        yield temp
        os.replace(temp, path)
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temp)
        if isinstance(exc, OSError) and exc.errno in DISK_ERRORS:
            # a full disk, a file-size limit or a quota: said of the output, not of a source
            # file or of nothing (it came as a traceback from every writer)
            raise StructfaceError(f"cannot be written: {exc.strerror}", source=str(path)) \
                from None
        raise


DISK_ERRORS = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS, errno.EIO}


@contextlib.contextmanager
def atomic_output(path: Path, mode: str = "wb", *, sweep: bool = True):
    """Yield a file object; on success it replaces ``path`` in one step, on failure it vanishes.
    ``sweep``: as ``temporary_path``'s."""
    with atomic_path(path, sweep=sweep) as temp, open(temp, mode) as handle:
        yield handle
