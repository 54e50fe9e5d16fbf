"""Kernels compiled ahead (``precompile``, run by the wheel's build) and the cache they are read
from (``compiled``): the first commands after an install compile nothing; kernels compiled
under another NumPy are passed over."""

import json
import os
import shutil
import subprocess
import sys
from importlib.metadata import distribution
from pathlib import Path

import numpy
import pytest
from numba import config

import structface
from structface import compiled

PACKAGE = Path(structface.__file__).parent
KERNEL_MODULES = ("geometry/kernels", "render/raster", "solve/kernels", "animate/timeline",
                  "animate/spline", "exchange/_yuv")
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "smile-and-blink.json"


@pytest.fixture
def no_cache_dir(monkeypatch, tmp_path):
    monkeypatch.setattr(config, "CACHE_DIR", "")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "home-cache"))
    monkeypatch.setattr(compiled, "STAMP", tmp_path / "compiled-kernels.txt")
    return tmp_path


def test_kernels_compiled_under_another_numpy_are_passed_over(no_cache_dir):
    compiled.STAMP.write_text("numpy 1.0.0\n")
    compiled._pass_over_stale()
    assert config.CACHE_DIR == str(no_cache_dir / "home-cache" / "structface-numba" /
                                   f"numpy-{numpy.__version__}")


def test_kernels_compiled_under_this_numpy_or_none_keep_the_modules_cache(no_cache_dir):
    compiled._pass_over_stale()                       # no stamp: a source checkout
    assert config.CACHE_DIR == ""
    compiled.STAMP.write_text(compiled.stamp_text())
    compiled._pass_over_stale()
    assert config.CACHE_DIR == ""


def test_a_cache_folder_the_user_chose_is_kept(no_cache_dir, monkeypatch):
    monkeypatch.setattr(config, "CACHE_DIR", str(no_cache_dir / "mine"))
    compiled.STAMP.write_text("numpy 1.0.0\n")
    compiled._pass_over_stale()
    assert config.CACHE_DIR == str(no_cache_dir / "mine")


def _editable() -> bool:
    text = distribution("structface").read_text("direct_url.json") or "{}"
    return json.loads(text).get("dir_info", {}).get("editable", False)


@pytest.mark.skipif(_editable(), reason="an editable install compiles into the checkout")
def test_the_installed_package_carries_its_kernels_compiled():
    assert compiled.STAMP.read_text() == compiled.stamp_text()
    for module in KERNEL_MODULES:
        folder = PACKAGE / Path(module).parent / "__pycache__"
        assert list(folder.glob(Path(module).name + ".*.nbi")), module


def _cached(package: Path) -> set:
    return {p.relative_to(package) for p in package.rglob("*.nb[ic]")}


@pytest.mark.slow
def test_after_precompiling_the_first_commands_compile_nothing(tmp_path):
    package = tmp_path / "lib" / "structface"
    shutil.copytree(PACKAGE, package,
                    ignore=shutil.ignore_patterns("*.nbi", "*.nbc", "*.pyc", "compiled-kernels.txt"))
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(PYTHONPATH=str(package.parent), PYTHONDONTWRITEBYTECODE="1",
               STRUCTFACE_CACHE=str(tmp_path / "faces"))
    made = subprocess.run([sys.executable, "-m", "structface.precompile"], env=env,
                          capture_output=True, text=True)
    assert made.returncode == 0, made.stderr
    assert (package / "compiled-kernels.txt").read_text() == compiled.stamp_text()
    before = _cached(package)
    assert {str(p.parent.parent / p.name.split(".")[0]) for p in before} >= set(KERNEL_MODULES)
    commands = [["pose", "1+2+5B+26", "-o", "surprise.png"],
                ["animate", str(EXAMPLE), "-o", "smile.mp4"],
                ["say", "Good morning, how are you?", "--emotion", "happiness", "-o", "s.mp4"],
                ["pose", "6+12+25", "--face", "person:3", "-o", "p3.png"],
                ["animate", str(EXAMPLE), "--face", "head-5000", "-o", "generated.mp4"]]
    for command in commands:
        run = subprocess.run([sys.executable, "-m", "structface", *command], env=env,
                             cwd=tmp_path, capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        assert (tmp_path / command[-1]).stat().st_size > 1000
        assert "preparing the face kernels" not in run.stderr
    assert _cached(package) == before
