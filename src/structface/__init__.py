"""structface: structure-based animation of the human face (after Platt et al., 1991)."""

from structface.errors import StructfaceError

__version__ = "0.1.0"

__all__ = ["StructfaceError", "__version__"]
