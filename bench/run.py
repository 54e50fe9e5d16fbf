"""structface benchmarks: `python bench/run.py` prints a table; `--json` prints a report.

Report keys (issue 7): `solve` (per face: points, fps_single, fps_batch, blendshape_fps_batch,
ratio_to_blendshape = our cost per frame / the blendshape's), `scaling_slope`, `render` (points,
size, fps), `say` (audio_s, wall_s, realtime_factor; `long`, a minute of speech, with its
`peak_memory_mb`), `peak_memory_mb`; and `animate` (with `mp4_512_cores_busy`);
`batch` (`runs` with 1 and 2 workers, `speedup_2_workers`); `pose_ms` (one pose warm on
head-5000: `points`, FACS string to deformed points; `image`, to a 512x512 image;
`reference_points`, the reference resolver's); `studio_ms` (`round_trip`: the studio's POST
/api/pose on 127.0.0.1, as a slider makes it); `cold` (`pose_s`, `animate_s`: the README's
first commands after a fresh install of the wheel built here, its kernels compiled ahead, with
an empty face cache, each with `..._warm_s` and `..._ratio`; `..._uncompiled_s` and its ratio:
with nothing compiled ahead, an empty numba cache; `wheel_build_s`).
Each solve, render, say and animate entry has its own `peak_memory_mb` (and the blendshape's
`blendshape_peak_memory_mb`): the process's peak resident memory while that measurement ran
(Linux's high-water mark reset before it), beside `..._before_mb`, what the process held as it
began; for `say` as a command, the command's own process. The top-level `peak_memory_mb` is
the largest of them.

"AU vector -> deformed points" is the batch region solve (solve.frames) plus skin stretching and
rigid figures (geometry.face.deform_batch), for random frames with five active AU channels. The
blendshape rig beside it is dense float32, one basis per AU channel, built from our own AU
displacements at full intensity: one matrix product per frame batch. Both stream the 1,000 frames
64 at a time into a reused output buffer, on one core (our kernels are single-threaded; BLAS is
held to one thread for `ratio_to_blendshape`; `ratio_to_blendshape_all_cores` lets BLAS use
every core).

Measured here:
  skin     per face: points, milliseconds per frame of region solve + skin stretching, and of
           skin stretching alone; `scaling_slope` is how the cost *per point* changes per
           doubling of points above 5,000 (1.0 = exactly linear; 1.2 = 20% dearer per point).
  render   frames per second of the default renderer at 512x512 and 1024x1024, per face.
  say      wall time of `say` from text to a finished 512x512, 30 fps MP4 against the duration
           of the speech, for a 10-second utterance (realtime_factor = audio_s / wall_s): as a
           command in a fresh process (`wall_s`), and in a warm process (`wall_s_in_process`).
  animate  per face: frames per second of a 3-second script turned into frames (keyframe solves,
           region dynamics, skin stretching, smoothing, in-betweening), without rendering; and
           of the whole MP4 at 512x512.
  batch    items per second of `structface batch` (issue 9) on a 160-item spec of stills, with
           1 and 2 local worker processes.
  pose_ms  one pose in a warm process, as the studio asks for it.
  cold     `pose 1+2+5B+26 -o surprise.png` and `animate examples/smile-and-blink.json -o
           smile.mp4` as fresh processes after a fresh install (and with nothing compiled
           ahead), then warm.
Each figure is the median of several runs, with min and max, on this machine.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from structface import api  # noqa: E402
from structface.geometry.face import deform  # noqa: E402
from structface.geometry.builtin import get_face  # noqa: E402
from structface.geometry.head import RESOLUTIONS  # noqa: E402
from structface.model.load import load_model  # noqa: E402
from structface.render import RenderSettings  # noqa: E402

EXPRESSION = "1+2+5B+6+12+25+26"
CHUNK = 64                                   # frames per batch call when streaming 1,000


@contextlib.contextmanager
def one_blas_thread():
    """Our solve and skinning run on one core; the blendshape's BLAS is held to one as well, so
    that the ratio compares like with like (threadpoolctl; without it, BLAS's default)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        yield
        return
    with threadpool_limits(limits=1, user_api="blas"):
        yield


def timed(fn, repeats: int) -> dict:
    fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    times = np.array(times) * 1000
    return {"median_ms": float(np.median(times)), "min_ms": float(times.min()),
            "max_ms": float(times.max())}


def _random_intensities(solver, frames, rng):
    intensity = np.zeros((frames, len(solver.channels)))
    for f in range(frames):
        active = rng.choice(len(solver.channels), 5, replace=False)
        intensity[f, active] = rng.random(5)
    return intensity


def bench_solve(model, faces, repeats, batch=1000):
    from structface.geometry.face import deform_batch
    from structface.solve.frames import solver_for

    rng = np.random.default_rng(0)
    rows = []
    for name in faces:
        face = get_face(name, model)
        solver = solver_for(model, face.homes, face.pivots)
        many = _random_intensities(solver, batch, rng)
        one = many[:1]

        def ours(intensity, out=None):
            return deform_batch(face, solver.solve(intensity), model, out=out)

        buffer = np.empty(face.mesh.points * CHUNK * 3)

        def streamed():                      # like the blendshape: CHUNK frames at a time
            for start in range(0, batch, CHUNK):
                frames = many[start:start + CHUNK]
                out = buffer[:face.mesh.points * len(frames) * 3].reshape(-1, len(frames), 3)
                _ = ours(frames, out)

        memory = {}
        with memory_peak(memory):
            single = timed(lambda: ours(one), repeats)
            batched = timed(streamed, max(1, repeats // 3))
        # the blendshape floor: one basis per AU channel from our own displacements
        eye = np.eye(len(solver.channels))
        bases = ours(eye) - face.mesh.vertices[None]
        matrix = bases.reshape(len(solver.channels), -1).T.astype(np.float32)   # (3n, C)
        weights = many.T.astype(np.float32)
        product = np.empty((matrix.shape[0], CHUNK), dtype=np.float32)

        def blend():
            for start in range(0, batch, CHUNK):
                chunk = weights[:, start:start + CHUNK]
                np.matmul(matrix, chunk, out=product[:, :chunk.shape[1]])

        with one_blas_thread(), memory_peak(memory, "blendshape_peak_memory_mb"):
            blendshape = timed(blend, max(1, repeats // 3))
        blendshape_all = timed(blend, max(1, repeats // 3))
        per_frame = batched["median_ms"] / batch
        floor = blendshape["median_ms"] / batch
        rows.append({"face": name, "points": face.mesh.points,
                     "fps_single": 1000.0 / single["median_ms"], "single": single,
                     "fps_batch": 1000.0 / per_frame, "batch": batched,
                     "blendshape_fps_batch": 1000.0 / floor, "blendshape": blendshape,
                     "ratio_to_blendshape": per_frame / floor,
                     "blendshape_fps_batch_all_cores": batch * 1000.0 / blendshape_all["median_ms"],
                     "ratio_to_blendshape_all_cores": batched["median_ms"] / blendshape_all["median_ms"],
                     **memory})
    return rows


def bench_skin(model, faces, repeats):
    rows = []
    for name in faces:
        face = get_face(name, model)
        state = api.solve(EXPRESSION, model=model)[0]
        solve = timed(lambda: api.solve(EXPRESSION, model=model), repeats)
        skin = timed(lambda: deform(face, state, model), repeats)
        rows.append({"face": name, "points": face.mesh.points, "solve": solve, "skin": skin})
    return rows


def slope(rows, key="skin"):
    big = [r for r in rows if r["points"] >= 4000]      # head-5000 and up
    if len(big) < 2:
        return None
    a, b = big[0], big[-1]
    doublings = np.log2(b["points"] / a["points"])
    per_point = (b[key]["median_ms"] / b["points"]) / (a[key]["median_ms"] / a["points"])
    return float(per_point ** (1 / doublings))


def peak_memory_mb() -> float:
    """This process's peak resident memory so far (or since the last ``memory_peak`` reset)."""
    peak = _status_mb("VmHWM")
    if peak is None:
        import resource
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return peak


def resident_mb() -> float:
    resident = _status_mb("VmRSS")
    return float("nan") if resident is None else resident


def _status_mb(field: str) -> float | None:
    """A memory figure of /proc/self/status (Linux), in MB; None elsewhere."""
    status = Path("/proc/self/status")
    for line in status.read_text().splitlines() if status.exists() else ():
        if line.startswith(field + ":"):
            return int(line.split()[1]) / 1024.0
    return None


@contextlib.contextmanager
def memory_peak(into: dict, key: str = "peak_memory_mb"):
    """The process's peak resident memory while the block runs, in MB, into ``into[key]``, and
    its resident memory as the block began into ``into[key without _mb + "_before_mb"]``: each
    measurement's own peak, since Linux's high-water mark is reset first (writing 5 to
    /proc/self/clear_refs). Elsewhere the peak is the process's so far."""
    before = resident_mb()
    try:
        Path("/proc/self/clear_refs").write_text("5")
    except OSError:
        pass
    yield
    into[key] = peak_memory_mb()
    into[key.removesuffix("_mb") + "_before_mb"] = before


def run_measured(args: list, env: dict) -> tuple[float, int, float, bytes]:
    """Wall seconds, exit status, peak resident memory (MB) and standard error of a command."""
    import os
    import subprocess
    import tempfile

    with tempfile.TemporaryFile() as errors:
        start = time.perf_counter()
        child = subprocess.Popen(args, env=env, stdout=subprocess.DEVNULL, stderr=errors)
        _, status, usage = os.wait4(child.pid, 0)
        wall = time.perf_counter() - start
        child.returncode = os.waitstatus_to_exitcode(status)
        errors.seek(0)
        return wall, child.returncode, usage.ru_maxrss / 1024.0, errors.read()


def bench_render(model, faces, sizes, repeats):
    rows = []
    for name in faces:
        face = get_face(name, model)
        posed = api.pose(EXPRESSION, model=model, face=face)
        for size in sizes:
            settings = RenderSettings(width=size, height=size)
            memory = {}
            with memory_peak(memory):
                t = timed(lambda: api.render(posed, settings), repeats)
            rows.append({"face": name, "points": face.mesh.points, "size": size,
                         "fps": 1000.0 / t["median_ms"], **t, **memory})
    return rows


def _cpu_seconds() -> float:
    """CPU seconds used so far by this process and its finished children (ffmpeg)."""
    import resource
    own, children = (resource.getrusage(who) for who in (resource.RUSAGE_SELF,
                                                          resource.RUSAGE_CHILDREN))
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def bench_animate(model, faces, repeats):
    import tempfile

    from structface.animate.animation import animate
    from structface.render.frames import rendered_frames
    from structface import exchange
    from structface.exchange.video import write_mp4

    script = exchange.read(Path(__file__).resolve().parents[1] / "examples" /
                           "smile-and-blink.json", "script", catalog=model.aus)
    rows = []
    for name in faces:
        face = get_face(name, model)
        # the keyframes solved, then every frame made (block by block, as a video streams them)
        t = timed(lambda: sum(len(b) for b in animate(script, model=model, face=face,
                                                      fps=30).blocks()),
                  max(1, repeats // 3))
        frames = int(round(script.duration * 30))
        anim = animate(script, model=model, face=face, fps=30)
        settings = RenderSettings(width=512, height=512)
        memory = {}
        with tempfile.TemporaryDirectory() as folder, memory_peak(memory):
            start, cpu = time.perf_counter(), _cpu_seconds()
            write_mp4(Path(folder) / "a.mp4", rendered_frames(anim, settings), (512, 512), 30)
            video, cpu = time.perf_counter() - start, _cpu_seconds() - cpu
        rows.append({"face": name, "points": face.mesh.points, "frames": frames,
                     "frames_fps": frames / (t["median_ms"] / 1000), **t,
                     "mp4_512_seconds": video, "mp4_512_fps": frames / video,
                     "mp4_512_cores_busy": cpu / video, **memory})
    return rows


# the "10-second utterance": 9.97 s of speech at the normal rate
SAY_TEXT = ("Julia prefers popcorn, but her brother likes salted peanuts and pretzels. They watch "
            "old films together on Friday evenings, and nobody ever agrees on the ending.")


def bench_say(model, face_name="head-5000", repeats=3):
    """`say` from text to a finished 512x512, 30 fps MP4: as a command (a fresh process: Python,
    imports and compiled-kernel loading included; one untimed run first, so that bytecode and
    kernel caches exist as they do after installation) and in a warm process (as the studio or
    a batch worker runs it), each the median of ``repeats`` runs; with the peak resident memory
    of the command's process (not counting ffmpeg, its child) and of the warm process."""
    import os
    import tempfile

    from structface.cli import main as cli

    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "say.mp4"
        script = Path(folder) / "say.json"
        args = ["say", SAY_TEXT, "-o", str(out), "--script-out", str(script), "--face",
                face_name, "--size", "512x512", "--fps", "30", "-q"]
        env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1] / "src"))
        # as an installed command runs: with its modules' bytecode (pip compiles it at install;
        # without it, every run compiles structface's sources again, 0.4-0.5 s here)
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        command_line = [sys.executable, "-m", "structface", *args]
        _run_ok("say", command_line, env)
        command, warm, command_peaks, memory = [], [], [], {}
        for _ in range(repeats):
            wall, peak = _run_ok("say", command_line, env)
            command.append(wall)
            command_peaks.append(peak)
            run = {}
            with memory_peak(run, "peak_memory_in_process_mb"):
                start = time.perf_counter()
                if cli(args) != 0:
                    raise SystemExit("say failed")
                warm.append(time.perf_counter() - start)
            if run["peak_memory_in_process_mb"] > memory.get("peak_memory_in_process_mb", 0.0):
                memory = run
        audio = json.loads(script.read_text())["duration"]
        # the long utterance (the text six times, about a minute), once, as a command
        long_args = [*command_line[:4], " ".join([SAY_TEXT] * 6), *command_line[5:]]
        long_wall, long_peak = _run_ok("say", long_args, env)
        long_audio = json.loads(script.read_text())["duration"]
    wall, warm_wall = float(np.median(command)), float(np.median(warm))
    return {"face": face_name, "audio_s": audio, "wall_s": wall, "realtime_factor": audio / wall,
            "wall_s_min": min(command), "wall_s_max": max(command),
            "wall_s_in_process": warm_wall, "realtime_factor_in_process": audio / warm_wall,
            "wall_s_in_process_min": min(warm), "wall_s_in_process_max": max(warm),
            "peak_memory_mb": max(command_peaks), **memory,
            "long": {"audio_s": long_audio, "wall_s": long_wall,
                     "realtime_factor": long_audio / long_wall, "peak_memory_mb": long_peak}}


COLD_COMMANDS = {
    "pose": ["pose", "1+2+5B+26", "-o", "{folder}/surprise.png", "-q"],
    "animate": ["animate", str(Path(__file__).resolve().parents[1] / "examples" /
                               "smile-and-blink.json"), "-o", "{folder}/smile.mp4", "-q"],
}


def bench_cold(repeats=3):
    """The README's first commands as a fresh install meets them. A wheel is built from this
    checkout as ``pip install .`` builds it (its kernels compiled ahead: ``wheel_build_s``);
    for each run it is unpacked afresh (as pip installs it, bytecode compiled) and each command
    runs in a fresh process with an empty face cache (``pose_s``, ``animate_s``), then the same
    command warm, with the face cache made (``..._warm_s``), and the ratio. ``..._uncompiled_s``
    and its ratio: the same from the source tree with an empty numba cache (a wheel built
    elsewhere, or with STRUCTFACE_PRECOMPILE=0: nothing compiled ahead)."""
    import tempfile

    root = Path(__file__).resolve().parents[1]
    out = {}
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        built = subprocess.run([sys.executable, "-m", "pip", "wheel", str(root), "--no-deps",
                                "-q", "-w", folder], capture_output=True, text=True)
        if built.returncode != 0:
            raise SystemExit("wheel build failed: " + built.stderr)
        out["wheel_build_s"] = time.perf_counter() - start
        wheel = next(Path(folder).glob("structface-*.whl"))
        for name, template in COLD_COMMANDS.items():
            args = [sys.executable, "-m", "structface",
                    *(a.format(folder=folder) for a in template)]
            cold, warm, uncompiled, warm_uncompiled = [], [], [], []
            for run in range(repeats):
                caches = Path(folder) / f"{name}{run}"
                env = _cold_env(STRUCTFACE_CACHE=str(caches / "faces"),
                                PYTHONPATH=str(_installed(wheel, caches / "site")))
                for into in (cold, warm, warm):
                    into.append(_run_ok(name, args, env)[0])
                env = _cold_env(NUMBA_CACHE_DIR=str(caches / "numba"),
                                STRUCTFACE_CACHE=str(caches / "faces-uncompiled"),
                                PYTHONPATH=str(root / "src"))
                for into in (uncompiled, warm_uncompiled, warm_uncompiled):
                    into.append(_run_ok(name, args, env)[0])
            for key, values in ((f"{name}_s", cold), (f"{name}_warm_s", warm),
                                (f"{name}_uncompiled_s", uncompiled),
                                (f"{name}_uncompiled_warm_s", warm_uncompiled)):
                out[key] = _spread(values)
            out[f"{name}_ratio"] = out[f"{name}_s"]["median"] / out[f"{name}_warm_s"]["median"]
            out[f"{name}_uncompiled_ratio"] = (out[f"{name}_uncompiled_s"]["median"] /
                                               out[f"{name}_uncompiled_warm_s"]["median"])
    return out


def _cold_env(**values) -> dict:
    """This process's environment for a cold run: Python's bytecode kept (pip compiles it at
    install), no numba cache folder but the one given."""
    import os
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONDONTWRITEBYTECODE", "NUMBA_CACHE_DIR")}
    return {**env, **values}


def _installed(wheel: Path, folder: Path) -> Path:
    """The wheel unpacked into ``folder`` with its bytecode compiled, as pip installs it."""
    import compileall
    import zipfile
    with zipfile.ZipFile(wheel) as archive:
        archive.extractall(folder)
    compileall.compile_dir(str(folder / "structface"), quiet=1)
    return folder


def _run_ok(name: str, args: list, env: dict) -> tuple[float, float]:
    """``run_measured``'s wall seconds and peak memory of a command that must succeed."""
    wall, status, peak, errors = run_measured(args, env)
    if status != 0:
        raise SystemExit(f"{name} failed: " + errors.decode(errors="replace"))
    return wall, peak


def _shown(args) -> str:
    """Command words as the README gives them: paths from the checkout's root."""
    root = Path(__file__).resolve().parents[1]
    return " ".join(str(Path(a).relative_to(root)) if a.startswith(str(root)) else a
                    for a in args)


def _spread(values) -> dict:
    return {"median": float(np.median(values)), "min": float(min(values)),
            "max": float(max(values)), "runs": len(values)}


def bench_pose_ms(model, repeats, face_name="head-5000", size=512):
    """One pose warm, as the studio makes it: FACS string to deformed points (``api.pose``:
    the frames solver for one frame and the batch deformation), and to a size x size
    anti-aliased image."""
    face = get_face(face_name, model)
    settings = RenderSettings(width=size, height=size)
    runs = max(repeats, 50)
    points = timed(lambda: api.pose(EXPRESSION, model=model, face=face), runs)
    image = timed(lambda: api.render(api.pose(EXPRESSION, model=model, face=face), settings),
                  runs)
    reference = timed(lambda: api.pose(EXPRESSION, model=model, face=face, solver="reference"),
                      repeats)
    return {"face": face_name, "points_count": face.mesh.points, "size": size, "points": points,
            "image": image, "reference_points": reference}


def bench_studio(repeats: int, face_name: str = "head-5000") -> dict:
    """The studio's slider-to-pose round trip as the page makes it: POST /api/pose with a FACS
    string to a live server on 127.0.0.1 (HTTP, the pose, its vertices encoded for WebGL and
    sent back), over one kept-alive connection; the page's draw after it is not counted."""
    import http.client
    import socket
    import threading

    import uvicorn

    from structface.studio.guard import GuardedH11
    from structface.studio.server import create_app

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    server = uvicorn.Server(uvicorn.Config(create_app(), host="127.0.0.1", port=port,
                                           log_level="warning", http=GuardedH11))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    while not server.started:
        time.sleep(0.05)
    body = json.dumps({"facs": EXPRESSION, "face": face_name})
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=60)

    def ask() -> None:
        connection.request("POST", "/api/pose", body=body,
                           headers={"Content-Type": "application/json"})
        answer = connection.getresponse()
        answer.read()
        if answer.status != 200:
            raise SystemExit(f"the studio did not pose ({answer.status})")

    try:
        round_trip = timed(ask, max(repeats, 50))
    finally:
        connection.close()
        server.should_exit = True
        thread.join(timeout=10)
    return {"face": face_name, "round_trip": round_trip}


BATCH_SPEC = """format: structface-batch/1
seed: 0
faces: [head-1200]
expressions:
  - {name: surprise, facs: 1+2+5B+26}
  - {name: smile, facs: 6+12+25}
  - {name: anger, facs: 4+5+7+23}
  - {name: sadness, emotion: sadness}
  - {name: fear, emotion: fear}
  - {name: disgust, emotion: disgust}
  - {name: brows, facs: 1+2}
  - {name: open, facs: 26E}
intensities: {from: 0.2, to: 1.0, steps: 5}
views: [front, three-quarter, profile]
sizes: [256x256]
formats: [png, obj]
"""


def bench_batch(workers=(1, 2)):
    """Items per second of `structface batch` on a 160-item spec (PNG and OBJ stills), with 1 and
    2 local worker processes (start-up included: a fresh process imports and compiles)."""
    import tempfile

    from structface.batch.runner import run_batch
    from structface.batch.spec import load_spec

    rows = []
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "spec.yaml"
        path.write_text(BATCH_SPEC)
        spec = load_spec(path)
        for count in workers:
            start = time.perf_counter()
            outcome = run_batch(spec, Path(folder) / f"out{count}", workers=count)
            wall = time.perf_counter() - start
            rows.append({"workers": count, "items": len(spec.items), "failed": outcome.failed,
                         "wall_s": wall, "items_per_s": len(spec.items) / wall})
    return rows


def batch_speedup(rows) -> float | None:
    """Items per second with 2 workers over those with 1."""
    by = {r["workers"]: r["items_per_s"] for r in rows}
    return by[2] / by[1] if 1 in by and 2 in by else None


def peaks(value):
    """Every peak memory figure in a report."""
    if isinstance(value, dict):
        for key, item in value.items():
            if key.startswith("peak_memory") and not key.endswith("before_mb"):
                yield item
            else:
                yield from peaks(item)
    elif isinstance(value, list):
        for item in value:
            yield from peaks(item)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--quick", action="store_true", help="smaller faces and fewer runs")
    parser.add_argument("--markdown", action="store_true",
                        help="print the report as Markdown (docs/benchmarks.md)")
    args = parser.parse_args(argv)
    model = load_model()
    faces = [f for f in RESOLUTIONS if not (args.quick and f == "head-100000")]
    repeats = 3 if args.quick else args.repeats
    solve = bench_solve(model, faces, repeats)
    skin = bench_skin(model, faces, repeats)
    render = bench_render(model, [f for f in faces if f in ("head-5000", "head-30000")],
                          (512, 1024), repeats)
    animation = bench_animate(model, [f for f in faces if f in ("head-5000", "head-30000")],
                              repeats)
    spoken = bench_say(model)
    batch = bench_batch()
    posed = bench_pose_ms(model, repeats)
    studio = bench_studio(repeats)
    cold = bench_cold(1 if args.quick else 3)
    report = {"machine": platform.processor() or platform.machine(),
              "solve": solve, "scaling_slope": slope(solve, "batch"),
              "render": [{"points": r["points"], "size": r["size"], "fps": r["fps"],
                          "face": r["face"], "min_ms": r["min_ms"], "max_ms": r["max_ms"],
                          "peak_memory_mb": r["peak_memory_mb"],
                          "peak_memory_before_mb": r["peak_memory_before_mb"]}
                         for r in render],
              "say": spoken, "skin": skin, "animate": animation,
              "batch": {"runs": batch, "speedup_2_workers": batch_speedup(batch)},
              "pose_ms": posed, "studio_ms": studio, "cold": cold, "expression": EXPRESSION}
    report["peak_memory_mb"] = max(peaks(report))
    if args.json:
        print(json.dumps(report, indent=1))
        return
    if args.markdown:
        print(markdown(report, repeats))
        return
    print(f"{'face':<13}{'points':>8}{'fps single':>12}{'fps batch':>11}{'blendshape':>12}"
          f"{'ratio':>7}{'all cores':>11}{'peak MB':>9}{'blend MB':>10}")
    for r in solve:
        print(f"{r['face']:<13}{r['points']:>8}{r['fps_single']:>12.0f}{r['fps_batch']:>11.0f}"
              f"{r['blendshape_fps_batch']:>12.0f}{r['ratio_to_blendshape']:>7.2f}"
              f"{r['ratio_to_blendshape_all_cores']:>11.2f}{r['peak_memory_mb']:>9.0f}"
              f"{r['blendshape_peak_memory_mb']:>10.0f}")
    print(f"batch cost per point, ratio per doubling of points above 5,000: "
          f"{report['scaling_slope']:.2f} (1.00 = linear)")
    print(f"{'face':<13}{'points':>8}{'solve ms':>10}{'skin ms':>10}   (one event, median of {repeats})")
    for r in skin:
        print(f"{r['face']:<13}{r['points']:>8}{r['solve']['median_ms']:>10.2f}"
              f"{r['skin']['median_ms']:>10.2f}")

    for r in render:
        print(f"render {r['face']:<12} {r['size']}x{r['size']}: {r['fps']:6.1f} fps "
              f"({r['min_ms']:.1f}-{r['max_ms']:.1f} ms), peak {r['peak_memory_mb']:.0f} MB")
    print(f"say {spoken['audio_s']:.1f} s of speech -> MP4 512x512 30 fps on {spoken['face']}: "
          f"{spoken['wall_s']:.2f} s as a command ({spoken['realtime_factor']:.2f}x real time), "
          f"{spoken['wall_s_in_process']:.2f} s in a warm process "
          f"({spoken['realtime_factor_in_process']:.2f}x); peak {spoken['peak_memory_mb']:.0f} MB "
          f"as a command, {spoken['peak_memory_in_process_mb']:.0f} MB warm")
    long = spoken["long"]
    print(f"say {long['audio_s']:.1f} s of speech as a command: {long['wall_s']:.2f} s "
          f"({long['realtime_factor']:.2f}x), peak {long['peak_memory_mb']:.0f} MB")
    for r in animation:
        print(f"animate {r['face']:<11} {r['frames']} frames: {r['frames_fps']:6.1f} frames/s "
              f"without rendering; MP4 512x512 {r['mp4_512_fps']:.1f} frames/s, "
              f"{r['mp4_512_cores_busy']:.2f} cores busy, peak {r['peak_memory_mb']:.0f} MB")
    print(f"one pose warm on {posed['face']}: {posed['points']['median_ms']:.2f} ms to points "
          f"({posed['points']['min_ms']:.2f}-{posed['points']['max_ms']:.2f}), "
          f"{posed['image']['median_ms']:.1f} ms to a {posed['size']}x{posed['size']} image; "
          f"the reference resolver {posed['reference_points']['median_ms']:.1f} ms")
    trip = studio["round_trip"]
    print(f"studio slider to pose on {studio['face']} (HTTP on 127.0.0.1): "
          f"{trip['median_ms']:.1f} ms ({trip['min_ms']:.1f}-{trip['max_ms']:.1f})")
    print(f"wheel built with its kernels compiled ahead in {cold['wheel_build_s']:.0f} s")
    for name in COLD_COMMANDS:
        for kind, label in (("", "fresh install"), ("_uncompiled", "nothing compiled ahead")):
            c, w = cold[f"{name}{kind}_s"], cold[f"{name}{kind}_warm_s"]
            print(f"cold {name} ({label}): {c['median']:.1f} s ({c['min']:.1f}-{c['max']:.1f}), "
                  f"warm {w['median']:.2f} s, ratio {cold[f'{name}{kind}_ratio']:.1f}")
    for r in batch:
        print(f"batch {r['items']} items (PNG 256x256 and OBJ, head-1200), {r['workers']} "
              f"worker{'s' if r['workers'] > 1 else ''}: {r['items_per_s']:.1f} items/s "
              f"({r['wall_s']:.1f} s)")
    print(f"batch speedup with 2 workers: {report['batch']['speedup_2_workers']:.2f}x")
    print(f"peak memory: {report['peak_memory_mb']:.0f} MB (the largest of the peaks above: "
          f"each the whole process's, with what it held before)")


def _machine() -> str:
    """The CPU's model name, its cores and the memory, as Linux reports them."""
    import os
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
        memory = next(int(line.split()[1]) for line in
                      Path("/proc/meminfo").read_text().splitlines()
                      if line.startswith("MemTotal"))
        memory = f", {memory / 2 ** 20:.0f} GiB"
    except (OSError, StopIteration, ValueError):
        memory = ""
    return f"{model}, {os.cpu_count()} cores{memory}; {platform.system()} {platform.release()}"


def _commit() -> str:
    import subprocess
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, check=True, cwd=Path(__file__).parent).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _table(title: str, columns: str, rows) -> list[str]:
    """A Markdown section: its heading and a table whose first column is left-aligned and the
    others right-aligned (``columns``: the header cells joined by " | ")."""
    count = len(columns.split(" | "))
    return ["", f"## {title}", "", f"| {columns} |", "|---|" + "---:|" * (count - 1)] + \
        [f"| {' | '.join(row)} |" for row in rows]


def markdown(report: dict, repeats: int) -> str:
    """The report as the Markdown page docs/benchmarks.md holds."""
    import datetime

    spoken = report["say"]
    lines = [
        "# Benchmarks", "",
        f"Made by `python bench/run.py --markdown` on {datetime.date.today().isoformat()} at "
        f"commit {_commit()}, on {_machine()}. Medians of {repeats} runs unless said, with "
        "min and max where measured; timings on a shared machine vary by 10-40% between runs, "
        "so compare only runs made by turns on one machine. `python bench/run.py` prints the "
        "same as text, `--json` as a report (its keys are described in `bench/run.py`)."]
    lines += _table("AU vector to deformed points (1,000 frames, 64 at a time, one core)",
                    "face | points | fps, one frame | fps, batch | blendshape fps | ratio | "
                    "ratio, BLAS on all cores | peak MB",
                    [[r["face"], f"{r['points']:,}", f"{r['fps_single']:,.0f}",
                      f"{r['fps_batch']:,.0f}", f"{r['blendshape_fps_batch']:,.0f}",
                      f"{r['ratio_to_blendshape']:.2f}", f"{r['ratio_to_blendshape_all_cores']:.2f}",
                      f"{r['peak_memory_mb']:.0f}"] for r in report["solve"]])
    lines += ["", f"Cost per point, ratio per doubling of points above 5,000: "
              f"{report['scaling_slope']:.2f} (1.00 is linear). The ratio is our cost per frame "
              "over a dense float32 blendshape rig's (one basis per AU channel)."]
    lines += _table("One pose (the reference resolver, then skin stretching)",
                    "face | points | solve ms | skin ms",
                    [[r["face"], f"{r['points']:,}", f"{r['solve']['median_ms']:.2f}",
                      f"{r['skin']['median_ms']:.2f}"] for r in report["skin"]])
    lines += _table("Rendering (2 x 2 samples a pixel)", "face | points | size | fps | ms (min-max)",
                    [[r["face"], f"{r['points']:,}", f"{r['size']} x {r['size']}",
                      f"{r['fps']:.1f}", f"{r['min_ms']:.1f}-{r['max_ms']:.1f}"]
                     for r in report["render"]])
    lines += ["", "## Speech to video", "",
              f"`say` of {spoken['audio_s']:.2f} s of speech to a 512 x 512, 30 fps MP4 on "
              f"{spoken['face']}: {spoken['wall_s']:.2f} s as a command "
              f"({spoken['wall_s_min']:.2f}-{spoken['wall_s_max']:.2f}; "
              f"{spoken['realtime_factor']:.2f}x real time), {spoken['wall_s_in_process']:.2f} s "
              f"in a warm process ({spoken['realtime_factor_in_process']:.2f}x); peak memory "
              f"{spoken['peak_memory_mb']:.0f} MB as a command. A long utterance, "
              f"{spoken['long']['audio_s']:.1f} s of speech: {spoken['long']['wall_s']:.2f} s "
              f"({spoken['long']['realtime_factor']:.2f}x), peak memory "
              f"{spoken['long']['peak_memory_mb']:.0f} MB."]
    lines += _table("Animation", "face | frames | frames/s without rendering | "
                    "frames/s to MP4 512 x 512 | cores busy (CPU s / wall s, ffmpeg's counted)",
                    [[r["face"], str(r["frames"]), f"{r['frames_fps']:.1f}",
                      f"{r['mp4_512_fps']:.1f}", f"{r['mp4_512_cores_busy']:.2f}"]
                     for r in report["animate"]])
    batch = report["batch"]
    lines += _table("Stimulus sets (`structface batch`)", "items | workers | items/s | wall s",
                    [[str(r["items"]), str(r["workers"]), f"{r['items_per_s']:.1f}",
                      f"{r['wall_s']:.1f}"] for r in batch["runs"]])
    lines += ["", f"Two workers: {batch['speedup_2_workers']:.2f}x the items per second of one."]
    posed, cold = report["pose_ms"], report["cold"]
    lines += _table(f"One pose, warm ({posed['face']}, {posed['points_count']:,} points)",
                    "from a FACS string to | median ms | min-max ms",
                    [[label, f"{posed[key]['median_ms']:.2f}",
                      f"{posed[key]['min_ms']:.2f}-{posed[key]['max_ms']:.2f}"]
                     for key, label in (("points", "deformed points (frames solver)"),
                                        ("image", f"a {posed['size']} x {posed['size']} image"),
                                        ("reference_points", "deformed points (reference)"))])
    trip = report["studio_ms"]["round_trip"]
    lines += _table("The studio's slider to pose (POST /api/pose on 127.0.0.1, the vertices "
                    "sent back; the page's draw not counted)",
                    "face | median ms | min-max ms",
                    [[report["studio_ms"]["face"], f"{trip['median_ms']:.1f}",
                      f"{trip['min_ms']:.1f}-{trip['max_ms']:.1f}"]])
    lines += _table("First run (a fresh install: an empty face cache; the kernels compiled "
                    "ahead into the wheel, or with nothing compiled ahead) against warm",
                    "command | install | cold s (min-max) | warm s | ratio",
                    [[f"`structface {_shown(COLD_COMMANDS[n][:2])} ...`", label,
                      f"{cold[n + k + '_s']['median']:.1f} ({cold[n + k + '_s']['min']:.1f}-"
                      f"{cold[n + k + '_s']['max']:.1f})",
                      f"{cold[n + k + '_warm_s']['median']:.2f}", f"{cold[n + k + '_ratio']:.1f}"]
                     for n in COLD_COMMANDS
                     for k, label in (("", "kernels compiled ahead"),
                                      ("_uncompiled", "nothing compiled ahead"))])
    from structface.geometry.builtin import DEFAULT_FACE
    lines += ["", f"Both commands on the default face ({DEFAULT_FACE}). "
              f"The wheel with its kernels compiled ahead built in "
              f"{cold['wheel_build_s']:.0f} s (`pip wheel .`: its build environment and the "
              "compiling)."]
    lines += ["", f"Peak memory: {report['peak_memory_mb']:.0f} MB (the largest of the "
              "measurements' peaks, each the whole process's)."]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
