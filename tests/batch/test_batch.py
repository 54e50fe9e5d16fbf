"""Stimulus sets (batch): specs, local and Dask runs, retries."""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path

import pytest

from structface.batch.runner import run_batch
from structface.batch.spec import load_spec
from structface.cli import main
from structface.errors import StructfaceError

SPEC = """format: structface-batch/1
seed: 11
faces: [head-400]
expressions:
  - {name: surprise, facs: 1+2+5B+26}
  - {name: smile, emotion: happiness}
  - {name: blink, script: blink.json}
intensities: {from: 0.5, to: 1.0, steps: 2}
views: [front, profile]
sizes: [48x48]
formats: [png, obj, json]
"""


BLINK = {"format": "structface-script/1", "duration": 0.6, "events": [
    {"au": 45, "side": None, "intensity": 1.0, "start": 0.1, "apex": 0.2, "release": 0.3,
     "end": 0.45, "source": "user"}]}


@pytest.fixture
def spec(tmp_path):
    (tmp_path / "blink.json").write_text(json.dumps(BLINK))
    (tmp_path / "spec.yaml").write_text(SPEC)
    return load_spec(tmp_path / "spec.yaml")


def _files(folder: Path) -> dict:
    """Every file's checksum, the manifests and the contact sheet included."""
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest()
            for p in folder.iterdir() if p.is_file()}


def _rows(folder: Path) -> list:
    return json.loads((folder / "manifest.json").read_text())["files"]


def test_the_spec_expands_to_the_files_it_describes(spec):
    formats = sorted({(i.expression.name, i.format) for i in spec.items})
    assert ("blink", "json") in formats and ("blink", "png") not in formats
    # 2 stills x 2 intensities x (2 views of png + obj + json) + blink x 2 intensities x json
    assert len(spec.items) == 2 * 2 * 4 + 2
    assert len({i.file for i in spec.items}) == len(spec.items)
    assert len({i.seed for i in spec.items}) == len(spec.items)


@pytest.mark.slow
def test_a_dask_cluster_makes_what_a_local_run_makes(spec, tmp_path):
    distributed = pytest.importorskip("distributed")
    local, cluster_out = tmp_path / "local", tmp_path / "dask"
    done = run_batch(spec, local, workers=2)
    assert done.made == len(spec.items) and done.failed == 0
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        remote = run_batch(spec, cluster_out, scheduler=cluster.scheduler_address)
    assert remote.made == len(spec.items)
    assert _files(local) == _files(cluster_out)          # manifests, files, contact sheet
    assert _rows(local) == _rows(cluster_out)
    rows = _rows(local)
    surprise = next(r for r in rows if r["expression"] == "surprise" and r["intensity"] == 0.5)
    assert surprise["facs"] == "1B+2B+5A+26B" and surprise["aus"]["5"] == pytest.approx(0.125)
    assert all(len(r["sha256"]) == 64 and r["version"] and r["seed"] for r in rows)
    csv_lines = (local / "manifest.csv").read_text().splitlines()
    assert len(csv_lines) == len(rows) + 1 and csv_lines[0].startswith("file,status,face")
    from PIL import Image
    with Image.open(local / "contact-sheet.png") as sheet:
        assert sheet.width > 300 and sheet.height > 100


@pytest.mark.slow
def test_forked_spawned_and_in_process_workers_make_the_same_files(spec, tmp_path,
                                                                  monkeypatch):
    import structface.batch.runner as runner
    made = {}
    for method in ("fork", "spawn"):
        monkeypatch.setattr(runner, "_start_method", lambda: method)
        made[method] = run_batch(spec, tmp_path / method, workers=2)
    made["one"] = run_batch(spec, tmp_path / "one", workers=1)
    assert all(m.made == len(spec.items) and m.failed == 0 for m in made.values())
    assert _files(tmp_path / "fork") == _files(tmp_path / "spawn") == _files(tmp_path / "one")


def test_workers_fork_only_beside_idle_sharing_threads(monkeypatch):
    """A fork copies a process with its threads' locks as they are: beside a thread at work
    of its own the workers are spawned; beside none but the idle sharing pools, forked."""
    import threading

    import numpy as np

    from structface import sharing
    from structface.batch import runner

    sharing.together(lambda k: np.zeros(1), 2, 2)        # a pool's threads exist, idle
    pool_threads = [t for t in threading.enumerate() if sharing.idle(t)]
    assert pool_threads
    monkeypatch.setattr(threading, "enumerate",
                        lambda: [threading.current_thread(), *pool_threads])
    assert runner._start_method() == "fork"
    gate = threading.Event()
    busy = threading.Thread(target=gate.wait, name="busy")
    busy.start()
    try:
        monkeypatch.setattr(threading, "enumerate",
                            lambda: [threading.current_thread(), *pool_threads, busy])
        assert runner._start_method() == "spawn"
    finally:
        gate.set()
        busy.join()


def test_an_emotion_still_is_its_posed_prototype_scaled_by_intensity(spec, tmp_path):
    """A psychologist's `emotion: happiness` at intensity 1 is the full prototype (6E+12E with
    the lips apart), not the light display held under speech (6C+12C, a smile that hardly
    reads); 0.5 halves every AU."""
    smiles = [i for i in spec.items if i.expression.name == "smile" and i.format == "json"]
    run_batch(dataclasses.replace(spec, items=tuple(smiles)), tmp_path / "out", workers=1)
    shown = {r["intensity"]: r for r in _rows(tmp_path / "out")}
    assert shown[1.0]["facs"] == "6E+12E+25C" and shown[1.0]["aus"]["12"] == 1.0
    assert shown[0.5]["facs"] == "6C+12C+25B" and shown[0.5]["aus"]["25"] == 0.25


def test_a_second_run_skips_what_is_complete_and_redoes_what_is_not(spec, tmp_path):
    out = tmp_path / "out"
    first = run_batch(spec, out, workers=1)
    assert first.made == len(spec.items)
    again = run_batch(spec, out, workers=1)
    assert (again.made, again.skipped) == (0, len(spec.items))
    victim = first.rows[0]["file"]
    (out / victim).write_bytes(b"damaged")
    (out / first.rows[1]["file"]).unlink()
    third = run_batch(spec, out, workers=1)
    assert (third.made, third.skipped) == (2, len(spec.items) - 2)
    assert hashlib.sha256((out / victim).read_bytes()).hexdigest() == first.rows[0]["sha256"]


def test_a_run_sweeps_what_a_killed_run_left_half_written(spec, tmp_path):
    """The output folder and its thumbnails are swept once as a run starts (each file's write
    no longer lists the folder): a killed run's temporary files go."""
    out = tmp_path / "out"
    run_batch(dataclasses.replace(spec, items=spec.items[:2]), out, workers=1)
    left = [out / ".a.png.999999999.abcd1234.part.png",
            out / ".thumbs" / ".a.png.png.999999999.abcd1234.part.png"]
    for path in left:
        path.write_bytes(b"half")
    run_batch(dataclasses.replace(spec, items=spec.items[:3]), out, workers=1)
    assert not any(path.exists() for path in left)


def test_a_failing_item_is_retried_then_reported_without_stopping_the_rest(spec, tmp_path,
                                                                           monkeypatch):
    import structface.batch.work as work

    real = work._still
    tries: dict = {}

    def flaky(item):
        if item.expression.name == "smile" and item.format == "obj":
            raise StructfaceError("the renderer ran out of patience")
        if item.expression.name == "surprise" and item.format == "obj":
            tries[item.key] = tries.get(item.key, 0) + 1
            if tries[item.key] == 1:
                raise RuntimeError("a passing hiccup")
        return real(item)

    monkeypatch.setattr(work, "_still", flaky)
    outcome = run_batch(spec, tmp_path / "out", workers=1, retries=1)
    failed = [r for r in outcome.rows if r["status"] != "ok"]
    assert {r["expression"] for r in failed} == {"smile"} and len(failed) == 2
    assert all(r["attempts"] == 2 and "patience" in r["error"] for r in failed)
    hiccup = [r for r in outcome.rows if r["expression"] == "surprise" and r["format"] == "obj"]
    assert all(r["status"] == "ok" and r["attempts"] == 2 for r in hiccup)
    assert outcome.made == len(spec.items) - 2
    assert not any((tmp_path / "out" / r["file"]).exists() for r in failed)


def test_batch_on_the_command_line(spec, tmp_path, capsys):
    code = main(["batch", str(tmp_path / "spec.yaml"), "-o", str(tmp_path / "cli"),
                 "--workers", "1"])
    assert code == 0
    assert f"{len(spec.items)} made" in capsys.readouterr().out
    assert main(["batch", str(tmp_path / "spec.yaml"), "-o", str(tmp_path / "cli")]) == 0
    assert "0 made" in capsys.readouterr().out


@pytest.mark.parametrize("change, message", [
    (("1+2+5B+26", "26+27"), "exclusive"),
    (("emotion: happiness", "emotion: glee"), "unknown emotion"),
    (("formats: [png, obj, json]", "formats: [mp4]"), "none of the formats suits"),
    (("views: [front, profile]", "views: [front, above]"), "views are"),
    (("steps: 2", "steps: 0"), "1 to 1000 steps"),
    (("faces: [head-400]", "faces: [head-4]"), "unknown face"),
    (("faces: [head-400]", "faces: [person:5-2]"), "from the lower seed to the higher"),
    (("faces: [head-400]", "faces: [person:1-3, person:2]"), "names a person twice"),
    (("faces: [head-400]", "faces: [person:1-3?skin=11]"), "Monk scale"),
    (("seed: 11", "seed: -1"), "seed must be"),
    (("sizes: [48x48]\nformats: [png, obj, json]", "sizes: [48x47]\nformats: [png, mp4]"),
     "an MP4 needs an even width and height"),
])
def test_bad_specs_are_refused_before_any_work(tmp_path, capsys, change, message):
    (tmp_path / "blink.json").write_text(json.dumps(BLINK))
    (tmp_path / "spec.yaml").write_text(SPEC.replace(*change))
    code = main(["batch", str(tmp_path / "spec.yaml"), "-o", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 1 and message in err and "spec.yaml" in err, err
    assert not (tmp_path / "out").exists()


def test_a_range_of_people_crosses_identities_with_expressions(tmp_path, capsys):
    """`faces: [person:1-3]`: three people, each at each expression, named by their spec."""
    (tmp_path / "spec.yaml").write_text("""format: structface-batch/1
faces: [person:1-3?skin=5]
expressions:
  - {name: smile, facs: 6+12+25}
views: [front]
sizes: [64x64]
formats: [png]
""")
    spec = load_spec(tmp_path / "spec.yaml")
    assert [i.face for i in spec.items] == ["person:1?skin=5", "person:2?skin=5",
                                            "person:3?skin=5"]
    assert main(["batch", str(tmp_path / "spec.yaml"), "-o", str(tmp_path / "out")]) == 0
    rows = _rows(tmp_path / "out")
    assert sorted(r["face"] for r in rows) == [i.face for i in spec.items]
    images = {r["face"]: (tmp_path / "out" / r["file"]).read_bytes() for r in rows}
    assert len(set(images.values())) == 3                 # three different faces
    assert all(r["file"].startswith("person-") and "?" not in r["file"] for r in rows)
