"""numba's ``njit`` for structface's kernels, and which cache they are kept in.

A wheel built here carries its kernels compiled ahead (``structface.precompile``) in numba's
cache beside the modules, with a stamp naming the NumPy they were compiled against. numba
checks the source, its own version and the CPU before it uses a cached kernel, but not NumPy's
version; under another NumPy (the ``fit`` extra wants NumPy 1 where the build had 2) those
kernels are passed over for a cache of their own under the user's cache folder.
"""

from __future__ import annotations

from pathlib import Path

import numpy
from numba import config, njit

from structface import user_cache_folder

STAMP = Path(__file__).with_name("compiled-kernels.txt")


def stamp_text() -> str:
    """The stamp for kernels compiled under this NumPy."""
    return f"numpy {numpy.__version__}\n"


def _pass_over_stale() -> None:
    if config.CACHE_DIR or not STAMP.exists():
        return
    try:
        fresh = STAMP.read_text() == stamp_text()
    except OSError:
        return
    if not fresh:
        config.CACHE_DIR = str(user_cache_folder() / "structface-numba" /
                               f"numpy-{numpy.__version__}")


_pass_over_stale()

__all__ = ["njit"]
