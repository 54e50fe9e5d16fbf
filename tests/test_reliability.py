"""Outputs are whole or absent (a run stopped midway leaves nothing and keeps a good file), and the
same inputs give byte-identical outputs in separate processes."""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from structface.atomic import atomic_output, sweep_leftovers
from structface.cli import main

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "smile-and-blink.json"

# runs the real command line, but stops after a few frames: says "midway" and waits, so that the
# test can signal it at a known point (no sleeps, no races)
HOLD = r"""
import sys
import structface.cli as cli
import structface.cli.options as options
import structface.exchange.images as images

def holding(frames, every):
    for i, item in enumerate(frames):
        if i == 3:
            print("midway", flush=True)
            sys.stdin.readline()
        yield item

rendered = options.rendered
options.rendered = lambda *a, **k: holding(rendered(*a, **k), 1)
sys.argv = ["structface"] + sys.argv[1:]
cli.entry()
"""


def _start(args, folder):
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    return subprocess.Popen([sys.executable, "-c", HOLD, *args], cwd=folder, env=env,
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _stop_midway(args, folder, how):
    process = _start(args, folder)
    assert process.stdout.readline().strip() == "midway", process.stderr.read()
    partial = [p.name for p in Path(folder).iterdir() if ".part" in p.name]
    assert partial, "the run had not started writing"
    process.send_signal(how)
    process.communicate(timeout=60)
    return process.returncode, partial


@pytest.mark.parametrize("how", [signal.SIGTERM, signal.SIGINT, signal.SIGKILL],
                         ids=["term", "int", "kill"])
def test_a_video_stopped_midway_leaves_no_partial_file_and_keeps_the_good_one(tmp_path, how):
    good = tmp_path / "smile.mp4"
    good.write_bytes(b"a good video from yesterday")
    code, partial = _stop_midway(["animate", str(EXAMPLE), "-o", "smile.mp4", "--face",
                                  "head-400", "--size", "64x64", "--fps", "10", "-q"],
                                 tmp_path, how)
    assert code != 0
    assert good.read_bytes() == b"a good video from yesterday"
    left = [p.name for p in tmp_path.iterdir() if p.name != "smile.mp4"]
    if how == signal.SIGKILL:                 # nothing can clean up after SIGKILL ...
        assert left == partial
        assert sweep_leftovers(good)          # ... so the next write sweeps it away
        left = [p.name for p in tmp_path.iterdir() if p.name != "smile.mp4"]
    assert left == []


# as HOLD, but midway it forks a process that holds every file the command has open (as a
# forked render worker would) and says the holder's pid
HOLD_FORKED = HOLD.replace(
    'print("midway", flush=True)',
    'import os\n'
    '            holder = os.fork()\n'
    '            if holder == 0:\n'
    '                os.read(0, 1)\n'
    '                os._exit(0)\n'
    '            print("midway", holder, flush=True)')


def _children(pid: int) -> list[int]:
    found = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        found += [int(c) for c in (task / "children").read_text().split()]
    return found


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_ffmpeg_dies_with_a_parent_killed_outright(tmp_path):
    """Killed outright while another process still held the frames' pipe, the command left
    its ffmpeg waiting on the pipe for ever."""
    import select
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    process = subprocess.Popen([sys.executable, "-c", HOLD_FORKED, "animate", str(EXAMPLE),
                                "-o", "smile.mp4", "--face", "head-400", "--size", "64x64",
                                "--fps", "10", "-q"], cwd=tmp_path, env=env,
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    said = process.stdout.readline().split()
    assert said[:1] == ["midway"], process.stderr.read()
    holder = int(said[1])
    ffmpeg = [c for c in _children(process.pid) if c != holder
              and "ffmpeg" in Path(f"/proc/{c}/cmdline").read_bytes().decode(errors="replace")]
    assert len(ffmpeg) == 1
    watch = os.pidfd_open(ffmpeg[0])
    try:
        process.kill()
        process.wait()
        ended, _, _ = select.select([watch], [], [], 30.0)
        assert ended, "ffmpeg outlived its parent"
    finally:
        os.close(watch)
        os.kill(holder, signal.SIGKILL)


def test_a_frames_folder_stopped_midway_is_not_left_behind(tmp_path):
    code, _ = _stop_midway(["animate", str(EXAMPLE), "-o", "frames", "--frames", "png",
                            "--face", "head-400", "--size", "64x64", "--fps", "10", "-q"],
                           tmp_path, signal.SIGTERM)
    assert code == 128 + signal.SIGTERM
    assert list(tmp_path.iterdir()) == []


def test_a_failing_write_keeps_the_old_file(tmp_path):
    target = tmp_path / "face.obj"
    target.write_text("v 0 0 0\n")
    with pytest.raises(RuntimeError):
        with atomic_output(target, "w") as handle:
            handle.write("v 1 1 1\n" * 1000)
            raise RuntimeError("the disk filled up")
    assert target.read_text() == "v 0 0 0\n"
    assert [p.name for p in tmp_path.iterdir()] == ["face.obj"]


def test_a_live_writers_temporary_file_is_not_swept(tmp_path):
    live = tmp_path / f".face.obj.{os.getpid()}.abc.part.obj"
    live.write_text("being written")
    dead = tmp_path / ".face.obj.999999999.abc.part.obj"
    dead.write_text("left by a killed run")
    assert sweep_leftovers(tmp_path / "face.obj") == [dead]
    assert live.exists() and not dead.exists()


def _digest(path: Path) -> str:
    if path.is_dir():
        return hashlib.sha256(b"".join(_digest(p).encode() for p in sorted(path.iterdir()))).hexdigest()
    return hashlib.sha256(path.read_bytes()).hexdigest()


RUNS = {
    "pose.png": ["pose", "1+2+5B+26", "--face", "head-1200", "--size", "128x128"],
    "pose.obj": ["pose", "6+12+25+51B", "--face", "head-1200"],
    "pose.json": None,
    "anim.glb": ["animate", str(EXAMPLE), "--face", "head-400", "--fps", "10"],
    "say.json": ["say", "Julia prefers popcorn.", "--emotion", "happiness", "--seed", "7"],
}


def _run_all(folder: Path, hash_seed: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"), PYTHONHASHSEED=hash_seed)
    out = {}
    for name, args in RUNS.items():
        if args is None:                       # JSON on standard output
            result = subprocess.run([sys.executable, "-m", "structface", "pose", "1+4+15B+54+64",
                                     "--json"], env=env, capture_output=True, check=True)
            (folder / name).write_bytes(result.stdout)
        else:
            subprocess.run([sys.executable, "-m", "structface", *args, "-o", str(folder / name),
                            "-q"], env=env, capture_output=True, check=True)
        out[name] = _digest(folder / name)
    return out


@pytest.mark.slow
def test_outputs_are_byte_identical_across_processes(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    first = _run_all(tmp_path / "a", "1")
    second = _run_all(tmp_path / "b", "2")
    assert first == second
    import json
    script = json.loads((tmp_path / "a" / "say.json").read_text())
    assert script["seed"] == 7


def _rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    raise AssertionError("no VmRSS")


LOAD_REQUESTS = 400
LOAD_CLIENTS = 200


def _pose_many(url: str, count: int, clients: int) -> list:
    import httpx2
    from concurrent.futures import ThreadPoolExecutor

    bodies = [{"facs": expr, "face": "head-400"} for expr in
              ("1+2+5B+26", "6+12+25", "R12A+L14", "4+5+7+23", "1+4+15B+54+64", "9+10+17")]
    limits = httpx2.Limits(max_connections=clients, max_keepalive_connections=clients)
    with httpx2.Client(base_url=url, timeout=120, limits=limits) as client:
        def one(i):
            answer = client.post("/api/pose", json=bodies[i % len(bodies)])
            return answer.status_code, answer.json().get("facs") if answer.is_success else answer.text
        with ThreadPoolExecutor(max_workers=clients) as pool:
            return list(pool.map(one, range(count)))


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads memory from /proc")
def test_the_studio_under_a_few_hundred_concurrent_poses(tmp_path):
    """The real server (`structface serve`) answers every request of a bounded load, and its
    memory does not grow with the number of requests."""
    pytest.importorskip("httpx2")
    import socket
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    server = subprocess.Popen([sys.executable, "-m", "structface", "serve", "--port", str(port),
                               "--output", str(tmp_path)], env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline()
        assert line.startswith("structface studio: http://127.0.0.1:"), server.stderr.read()
        url = line.split(": ", 1)[1].strip()
        warm = _pose_many(url, 60, 20)
        assert all(code == 200 for code, _ in warm), warm[:3]
        before = _rss_mb(server.pid)
        answers = _pose_many(url, LOAD_REQUESTS, LOAD_CLIENTS)
        middle = _rss_mb(server.pid)
        again = _pose_many(url, LOAD_REQUESTS, LOAD_CLIENTS)
        after = _rss_mb(server.pid)
        errors = [a for a in answers + again if a[0] != 200]
        report = os.environ.get("STRUCTFACE_LOAD_REPORT")
        if report:
            import json
            Path(report).write_text(json.dumps({
                "requests": 2 * LOAD_REQUESTS, "concurrent_clients": LOAD_CLIENTS,
                "errors": len(errors), "rss_mb_before": before, "rss_mb_after_first": middle,
                "rss_mb_after_second": after}, indent=1))
        assert errors == []
        assert {facs for _, facs in answers} >= {"1+2+5B+26", "6+12+25"}
        # no growth with requests: the second round of 400 adds (almost) nothing
        assert after - middle < 20.0, (before, middle, after)
        assert after - before < 60.0, (before, middle, after)
    finally:
        server.terminate()
        server.communicate(timeout=30)


SMILE = Path(__file__).parent.parent / "examples" / "smile-and-blink.json"


@pytest.fixture(scope="module")
def good_mp4(tmp_path_factory):
    from structface.cli import main
    folder = tmp_path_factory.mktemp("mp4")
    target = folder / "a.mp4"
    assert main(["animate", str(SMILE), "-o", str(target), "--face", "head-1200",
                 "--size", "96x96", "-q"]) == 0
    return target, target.read_bytes()


@pytest.mark.parametrize("args,fragment", [
    (["--fps", "1e-8"], "--fps must be from 1 to 240"),
    (["--fps", "1e-6"], "--fps must be from 1 to 240"),
    (["--fps", "500"], "--fps must be from 1 to 240"),
    (["--audio", "{bad}"], "ffmpeg could not encode the video"),
])
def test_a_failing_encode_keeps_the_older_mp4_byte_for_byte_and_exits_1(good_mp4, capsys,
                                                                         args, fragment):
    from structface.cli import main
    target, before = good_mp4
    bad = target.parent / "not-audio.wav"
    bad.write_text("this is not a WAV file\n")
    args = [a.replace("{bad}", str(bad)) for a in args]
    code = main(["animate", str(SMILE), "-o", str(target), "--face", "head-1200",
                 "--size", "96x96", "-q", *args])
    err = capsys.readouterr().err
    assert code == 1
    assert fragment in err and err.startswith("error:") and err.count("\n") == 1
    assert target.read_bytes() == before
    assert sorted(p.name for p in target.parent.iterdir()) == ["a.mp4", "not-audio.wav"]


def test_a_written_mp4_is_checked_whole(good_mp4):
    from structface.exchange.video import probe
    target, _ = good_mp4
    info = probe(target)
    assert info["frames"] == 90 and info["size"] == (96, 96)


@pytest.fixture
def read_only_install(tmp_path):
    """structface's sources on a read-only file system, with a read-only HOME beside them
    (a tmpfs mounted read-only; skipped where this process may not mount one)."""
    import shutil
    mount = tmp_path / "ro"
    mount.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64m", "tmpfs", str(mount)],
                      capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here (needs root or CAP_SYS_ADMIN)")
    try:
        shutil.copytree(ROOT / "src" / "structface", mount / "structface",
                        ignore=shutil.ignore_patterns("__pycache__"))
        (mount / "home").mkdir()
        subprocess.run(["mount", "-o", "remount,ro", str(mount)], check=True)
        yield mount
    finally:
        subprocess.run(["umount", str(mount)], capture_output=True)


@pytest.mark.slow
def test_a_read_only_install_with_no_writable_home_keeps_its_kernels_in_the_temp_folder(
        tmp_path, read_only_install):
    """With nowhere numba could write, every command crashed in numba's cache."""
    work = tmp_path / "work"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "XDG_"))}
    env.update(PYTHONPATH=str(read_only_install), HOME=str(read_only_install / "home"),
               TMPDIR=str(work), STRUCTFACE_CACHE=str(work / "faces"))
    done = subprocess.run([sys.executable, "-m", "structface", "pose", "12", "--face",
                           "head-400", "--size", "64x64", "-o", "x.png", "-q"], cwd=work,
                          env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert done.stderr.count("compiled kernels are kept in") == 1, done.stderr
    assert "Traceback" not in done.stderr
    assert (work / "x.png").stat().st_size > 0
    assert any((work / f"structface-numba-{os.getuid()}").iterdir())


def _mounted(folder: Path, options: str):
    folder.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(folder)],
                      capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here (needs root or CAP_SYS_ADMIN)")
    return folder


@pytest.fixture
def full_disk(tmp_path):
    """A 16 KB file system: a face's image, mesh or data files do not fit."""
    folder = _mounted(tmp_path / "full", "size=16k")
    yield folder
    subprocess.run(["umount", str(folder)], capture_output=True)


@pytest.fixture
def read_only_folder(tmp_path):
    folder = _mounted(tmp_path / "ro", "ro,size=64k")
    yield folder
    subprocess.run(["umount", str(folder)], capture_output=True)


OUTPUTS = {"image": ["pose", "12", "--face", "head-400", "--size", "512x512", "-o", "{}/x.png"],
           "mesh": ["pose", "12", "--face", "head-400", "-o", "{}/x.obj"],
           "frames": ["animate", str(EXAMPLE), "--face", "head-400", "--fps", "10", "-o",
                      "{}/frames", "--frames", "png"],
           "data": ["export-data", "{}/data"]}


@pytest.mark.parametrize("kind", sorted(OUTPUTS))
def test_a_full_disk_is_one_error_line_naming_the_output_and_leaves_nothing(full_disk, capsys,
                                                                           kind):
    """Every writer raised a traceback on a full disk (the files stayed whole: they still do),
    and export-data's message named its source file."""
    args = [a.format(full_disk) for a in OUTPUTS[kind]]
    code = main(args + ["-q"] if kind != "data" else args)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 1 and len(err) == 1, err
    assert err[0].startswith(f"error: {full_disk}/") and "No space left on device" in err[0]
    assert list(full_disk.iterdir()) == []


@pytest.mark.parametrize("kind", ["frames", "data", "batch"])
def test_a_read_only_folder_is_refused_before_any_work(read_only_folder, tmp_path, capsys,
                                                       kind):
    """A frames folder, export-data or a batch into a read-only place died with a traceback
    (the frames after all the work)."""
    spec = tmp_path / "spec.yaml"
    spec.write_text("format: structface-batch/1\nfaces: [head-400]\nexpressions:\n"
                    "  - {name: smile, facs: 12}\nviews: [front]\nsizes: [48x48]\n"
                    "formats: [png]\n")
    args = ["batch", str(spec), "-o", "{}/set", "-q"] if kind == "batch" else OUTPUTS[kind]
    code = main([a.format(read_only_folder) for a in args])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 1 and err == [f"error: {read_only_folder}: the output folder is not writable"]


def test_a_file_size_limit_is_one_error_line_and_leaves_nothing(tmp_path):
    """Under RLIMIT_FSIZE every writer raised a traceback (EFBIG: Python ignores SIGXFSZ)."""
    import resource

    def limited():
        resource.setrlimit(resource.RLIMIT_FSIZE, (8192, 8192))
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    done = subprocess.run([sys.executable, "-m", "structface", "pose", "12", "--face",
                           "head-400", "--size", "512x512", "-o", "x.png", "-q"], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=300,
                          preexec_fn=limited)
    assert done.returncode == 1, done.stderr
    assert done.stderr.strip().splitlines() == [
        "error: x.png: cannot be written: File too large"]
    assert list(tmp_path.iterdir()) == []
