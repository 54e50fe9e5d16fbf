"""Writing outputs whole (atomic): temporary names and folders beside the final one."""

import os

from structface.atomic import sweep_leftovers, temporary_path
from structface.cli import main

from conftest import EXAMPLE


def test_a_name_of_254_characters_is_written(tmp_path, capsys):
    """The temporary name was the final one with a dot, the process and a random part before
    it: a legal 254-character name made one past the 255-byte limit (OSError)."""
    out = tmp_path / ("a" * 250 + ".png")
    code = main(["pose", "12", "--face", "head-400", "--size", "64x64", "-o", str(out), "-q"])
    assert code == 0, capsys.readouterr().err
    assert out.stat().st_size > 0
    assert [p.name for p in tmp_path.iterdir()] == [out.name]


def test_a_long_names_leftover_is_swept_and_a_live_one_kept(tmp_path):
    target = tmp_path / ("b" * 240 + ".obj")
    live = temporary_path(target)
    dead = live.with_name(live.name.replace(f".{os.getpid()}.", ".999999999.", 1))
    dead.write_text("left by a killed run")
    assert len(live.name.encode()) <= 255
    assert sweep_leftovers(target) == [dead]
    assert live.exists() and not dead.exists()


def test_a_frames_folder_is_made_as_the_umask_says(tmp_path, capsys):
    """mkdtemp makes its folders 0700: a folder of frames came out private to its maker."""
    old = os.umask(0o022)
    try:
        out = tmp_path / "frames"
        code = main(["animate", str(EXAMPLE), "-o", str(out), "--frames", "png", "--face",
                     "head-400", "--size", "64x64", "--fps", "4", "-q"])
        assert code == 0, capsys.readouterr().err
        assert out.stat().st_mode & 0o777 == 0o755
    finally:
        os.umask(old)


def test_a_folder_is_swept_once_of_dead_writers_leftovers_only(tmp_path):
    """A batch sweeps its folders once (per file, sweeping listed the folder at each write:
    a cost that grew with the square of the batch): the files and folders a killed run left
    go; a live writer's, and hidden files that only look alike, stay."""
    from structface.atomic import sweep_folder

    live = temporary_path(tmp_path / "a.b.png")
    live_folder = temporary_path(tmp_path / "frames", folder=True)
    dead = live.with_name(live.name.replace(f".{os.getpid()}.", ".999999999.", 1))
    dead.write_text("left by a killed run")
    dead_folder = live_folder.with_name(live_folder.name.replace(f".{os.getpid()}.",
                                                                 ".999999999.", 1))
    dead_folder.mkdir()
    (dead_folder / "frame-0001.png").write_text("x")
    lookalike = tmp_path / ".notes.999999999.x.partial"
    lookalike.write_text("mine")
    assert sorted(sweep_folder(tmp_path)) == sorted([dead, dead_folder])
    assert live.exists() and live_folder.exists() and lookalike.exists()
    assert not dead.exists() and not dead_folder.exists()
