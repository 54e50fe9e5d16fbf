"""The README's first Python example runs as printed (the library as a notebook meets it)."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_the_readme_python_example_runs(tmp_path, monkeypatch):
    block = re.search(r"## The Python API\n\n```python\n(.*?)```", (ROOT / "README.md").read_text(),
                      re.DOTALL).group(1)
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    exec(compile(block, "README.md", "exec"), {})
    for name in ("smile.png", "smile.mp4", "julia.mp4"):
        assert (tmp_path / name).stat().st_size > 1000, name
