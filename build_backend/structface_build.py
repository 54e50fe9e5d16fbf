"""structface's build backend: setuptools', with the kernels compiled ahead into the wheel.

A wheel built here runs ``structface.precompile`` on the modules it packs (``setup.py``), so
that the first command after ``pip install .`` loads its kernels instead of compiling them for
15-25 s. That needs those of the package's dependencies that ``pose`` and ``animate`` import
while it builds: they are added to the wheel's build requirements, as ``pyproject.toml``
names them (so that their versions cannot drift; ``say`` compiles nothing more).
Editable installs and source distributions build as setuptools builds them.
STRUCTFACE_PRECOMPILE=0 builds without (a wheel for other machines: numba's cache is keyed
to the CPU it was compiled on, and elsewhere it is simply not used).
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

from setuptools import build_meta as _setuptools
from setuptools.build_meta import *  # noqa: F401,F403  (the other hooks unchanged)

if sys.version_info >= (3, 11):
    import tomllib
else:                                   # pragma: no cover
    import tomli as tomllib

PRECOMPILE = "STRUCTFACE_BUILD_PRECOMPILE"
# what ``pose`` and ``animate`` import (the others, the studio's and speech's, are not needed)
NEEDED = ("numpy", "numba", "scipy", "pyyaml", "pillow", "typer", "rich", "imageio-ffmpeg")


def _wanted() -> bool:
    return os.environ.get("STRUCTFACE_PRECOMPILE", "1") != "0"


def _dependencies() -> list[str]:
    """Those of the package's dependencies the precompiling needs, as pyproject.toml gives
    them."""
    project = tomllib.loads(Path("pyproject.toml").read_text(encoding="utf-8"))["project"]
    return [d for d in project["dependencies"] if re.match(r"[\w.-]+", d)[0].lower() in NEEDED]


def get_requires_for_build_wheel(config_settings=None):
    extra = _dependencies() if _wanted() else []
    return _setuptools.get_requires_for_build_wheel(config_settings) + extra


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    if _wanted():
        os.environ[PRECOMPILE] = "1"
    try:
        return _setuptools.build_wheel(wheel_directory, config_settings, metadata_directory)
    finally:
        os.environ.pop(PRECOMPILE, None)
