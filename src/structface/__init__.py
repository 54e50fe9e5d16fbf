"""structface: structure-based animation of the human face (after Platt et al., 1991)."""

import os

# The compiled kernels run on numba's OpenMP threads. GNU OpenMP keeps idle threads spinning
# by default, and between frames they would take the cores that ffmpeg encodes on (2 s of CPU
# in a 9 s `say` here); passive threads sleep instead. A value the user has set is kept.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from structface.errors import StructfaceError  # noqa: E402

__version__ = "0.1.0"

__all__ = ["StructfaceError", "__version__"]
