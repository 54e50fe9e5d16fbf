"""The command line as a whole (cli): the installed command, help, usage, first run."""

import json
import shutil
import subprocess
import sys

import pytest

from structface.cli import EXIT_INPUT, main


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.skipif(shutil.which("structface") is None, reason="the package is not installed")
def test_installed_command():
    done = subprocess.run(["structface", "pose", "1+2+5B+26", "--json"], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "ibug68" in json.loads(done.stdout)["landmarks"]
    bad = subprocess.run(["structface", "pose", "26+27"], capture_output=True, text=True,
                         timeout=120)
    assert bad.returncode == EXIT_INPUT and "Traceback" not in bad.stderr
    version = subprocess.run([sys.executable, "-m", "structface", "--version"],
                             capture_output=True, text=True, timeout=120)
    assert version.returncode == 0 and version.stdout.startswith("structface ")


def test_usage_errors_print_no_traceback(capsys):
    code, out, err = run(capsys, "pose")
    assert code == 2 and "Missing" in err and "Traceback" not in err
    code, out, err = run(capsys, "pose", "12", "--no-such-option")
    assert code == 2 and "Traceback" not in err


def test_help_lists_each_command_with_its_whole_summary(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")
    code, out, err = run(capsys, "--help")
    assert code == 0
    say_line = next(line for line in out.splitlines() if " say " in line)
    assert "behaviour rules, and the talking face with the sound in sync" in say_line


def test_help_shows_the_fit_extra_s_install_command_whole(capsys, monkeypatch):
    """Typer's rich help read [fit] as a style tag and dropped it: `structface --help` and
    `fit --help` told a new user to pip install 'structface', without the extra."""
    monkeypatch.setenv("COLUMNS", "200")
    for args in (("--help",), ("fit", "--help")):
        code, out, _ = run(capsys, *args)
        assert code == 0 and "pip install 'structface[fit]'" in out, args


@pytest.mark.slow
def test_a_first_run_compiles_the_renderer_in_a_helper_beside_the_command(tmp_path):
    """With empty caches, a still's renderer kernels come from the helper: the command loads
    them from numba's cache (NUMBA_DEBUG_CACHE says so) and saves none of its own."""
    import os
    env = dict(os.environ, STRUCTFACE_CACHE=str(tmp_path / "faces"),
               NUMBA_CACHE_DIR=str(tmp_path / "numba"), NUMBA_DEBUG_CACHE="1")
    done = subprocess.run([sys.executable, "-m", "structface", "pose", "12", "--face",
                           "head-400", "-o", str(tmp_path / "a.png"), "--size", "32x32"],
                          capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr
    draw = [line for line in done.stdout.splitlines() if "raster._draw" in line]
    assert any("data loaded" in line for line in draw), done.stdout[-2000:]
    assert not any("data saved" in line for line in draw)


@pytest.mark.slow
def test_a_first_run_says_what_it_prepares_and_a_second_says_nothing(tmp_path):
    """A fresh install compiles the kernels (its heads come shipped: nothing to build)."""
    import os
    env = dict(os.environ, STRUCTFACE_CACHE=str(tmp_path / "cache"),
               NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    command = [sys.executable, "-m", "structface", "pose", "12", "--face", "head-400",
               "-o", str(tmp_path / "a.obj")]
    first = subprocess.run(command, capture_output=True, text=True, env=env, timeout=600)
    assert first.returncode == 0, first.stderr
    assert "preparing the face kernels once (about" in first.stderr
    assert "head-400" not in first.stderr
    assert "later runs start in seconds" in first.stderr
    second = subprocess.run(command, capture_output=True, text=True, env=env, timeout=600)
    assert second.returncode == 0 and "preparing" not in second.stderr


def test_the_notice_names_the_kernels_while_they_are_not_compiled(monkeypatch):
    from structface import firstrun
    monkeypatch.setattr(firstrun, "_compiled", lambda name: False)
    monkeypatch.setattr(firstrun.os, "cpu_count", lambda: 1)
    line = firstrun.notice("head-5000", firstrun.POSE, firstrun.ANIMATE, firstrun.RENDER,
                           head=False)
    assert line.startswith("preparing the face kernels once (about 23 s)")
    monkeypatch.setattr(firstrun.os, "cpu_count", lambda: 2)     # the draw kernel's beside
    line = firstrun.notice("head-5000", firstrun.POSE, firstrun.ANIMATE, firstrun.RENDER,
                           head=False)
    assert line.startswith("preparing the face kernels once (about 16 s)")
    line = firstrun.notice("head-30000", firstrun.POSE, firstrun.RENDER, head=False)
    assert line.startswith("preparing the face kernels once (about 8 s)")
    monkeypatch.setattr(firstrun, "_compiled", lambda name: True)
    assert firstrun.notice("head-5000", firstrun.POSE, head=False) is None
