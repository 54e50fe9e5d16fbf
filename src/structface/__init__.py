"""structface: structure-based animation of the human face (after Platt et al., 1991)."""

import os
from pathlib import Path

# The compiled kernels run on numba's OpenMP threads. GNU OpenMP keeps idle threads spinning
# by default, and between frames they would take the cores that ffmpeg encodes on (2 s of CPU
# in a 9 s `say` here); passive threads sleep instead. A value the user has set is kept.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")


def user_cache_folder() -> Path:
    """The user's cache folder: XDG_CACHE_HOME, else ~/.cache."""
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")


def _numba_cache() -> None:
    """Where numba can keep the compiled kernels. It writes them beside the sources, else
    under the user's cache folder; with neither writable (a read-only install and no writable
    HOME) every command crashed in numba's cache. Then a folder in the temporary directory
    serves, said in one line."""
    import sys
    import tempfile

    if "NUMBA_CACHE_DIR" in os.environ:
        return
    user = user_cache_folder() / "numba"
    if any(_can_write(place) for place in (Path(__file__).parent / "__pycache__", user)):
        return
    owner = os.getuid() if hasattr(os, "getuid") else os.environ.get("USERNAME", "user")
    fallback = Path(tempfile.gettempdir()) / f"structface-numba-{owner}"
    os.environ["NUMBA_CACHE_DIR"] = str(fallback)
    sys.stderr.write(f"warning: neither structface's folder nor {user} can be written; "
                     f"compiled kernels are kept in {fallback}\n")


def _can_write(folder) -> bool:
    import tempfile
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            return True
    except OSError:
        return False


_numba_cache()

from structface.errors import StructfaceError  # noqa: E402

__version__ = "0.1.0"

__all__ = ["StructfaceError", "__version__"]
