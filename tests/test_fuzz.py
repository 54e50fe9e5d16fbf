"""Every parser, fed valid files, mutated files and random bytes, either reads them or raises
StructfaceError naming the file (and the line, where the format has lines). Anything else is a
crash. STRUCTFACE_FUZZ_EXAMPLES sets the examples per parser (default 40);
STRUCTFACE_FUZZ_REPORT names a JSON file for the counts."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import tempfile
import tracemalloc
from collections import Counter
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import FIXTURES
from fuzz import inputs
from structface.errors import StructfaceError
from structface.model.load import load_model
from structface.model.landmarks import default_path

EXAMPLES = int(os.environ.get("STRUCTFACE_FUZZ_EXAMPLES", "40"))
MODEL = load_model()
NASTY = FIXTURES / "nasty"          # its valid speech.wav and speech.TextGrid seed the fuzz
COUNTS: Counter = Counter()
ERRORS: Counter = Counter()


def _small_face():
    from structface.geometry.builtin import get_face
    return get_face("head-400", MODEL)


BML = (b'<bml id="b1" xmlns="http://www.bml-initiative.org/bml/bml-1.0">\n'
       b'<faceFacs id="f1" au="12" side="BOTH" amount="0.8" start="0.2" attackPeak="0.6"\n'
       b' relax="1.8" end="2.4"/>\n<faceFacs id="f2" au="1" start="0" end="1"/>\n</bml>\n')


def _openface_bytes(tmp: Path) -> bytes:
    from structface import exchange
    from structface.animate.timeline import frame_times
    from structface.exchange.openface import write_openface
    script = exchange.read(Path(__file__).parents[1] / "examples" / "smile-and-blink.json",
                           "script", catalog=MODEL.aus)
    times = frame_times(1.0, 10)
    write_openface(tmp / "a.csv", times, script.values(times), MODEL.aus)
    return (tmp / "a.csv").read_bytes()


def _mesh_bytes(tmp: Path, suffix: str) -> bytes:
    from structface.exchange.meshes import write_mesh
    face = _small_face()
    write_mesh(tmp / f"m{suffix}", face.mesh.vertices, face.mesh.triangles)
    return (tmp / f"m{suffix}").read_bytes()


def _landmark_bytes() -> bytes:
    face = _small_face()
    ibug = [face.landmark_positions[n].round(3).tolist() for n in MODEL.landmarks.ibug68]
    return json.dumps({"ibug68": ibug, "named": {"nose-tip": 3}}, indent=1).encode()


def _targets():
    """(name, file suffix, valid bytes, reader of a path, has lines)."""
    with tempfile.TemporaryDirectory(prefix="structface-fuzz-") as folder:
        return _targets_made_in(Path(folder))


def _targets_made_in(tmp: Path):
    face = _small_face()
    regions, catalog = MODEL.regions, MODEL.aus
    from structface import exchange
    from structface.exchange.landmarkfile import read_landmark_file
    from structface.exchange.meshes import read_mesh
    from structface.model.aus import load_aus
    from structface.model.descriptions import load_descriptions
    from structface.model.landmarks import load_landmarks
    from structface.model.macros import load_macros
    from structface.model.regions import load_regions
    from structface.exchange.wav import read_wav
    from structface.speech.textgrid import read_textgrid
    data = lambda name: default_path(name).read_bytes()  # noqa: E731
    return [
        ("regions", ".yaml", data("regions.yaml"),
         lambda p: load_regions(p, landmarks=MODEL.landmarks), True),
        ("actions", ".macros", data("actions.macros"),
         lambda p: load_macros(p, regions=regions), True),
        ("descriptions", ".txt", data("au_descriptions.txt"),
         lambda p: load_descriptions(p, regions=regions, catalog=catalog), True),
        ("aus", ".yaml", data("aus.yaml"), load_aus, True),
        ("landmarks", ".yaml", data("landmarks.yaml"), load_landmarks, True),
        ("au-script", ".json",
         (Path(__file__).parents[1] / "examples" / "smile-and-blink.json").read_bytes(),
         lambda p: exchange.read(p, "script", catalog=catalog), True),
        ("openface-csv", ".csv", _openface_bytes(tmp),
         lambda p: exchange.read(p, "script", catalog=catalog), True),
        ("bml", ".bml", BML, lambda p: exchange.read(p, "script", catalog=catalog), True),
        ("textgrid", ".TextGrid", (NASTY / "speech.TextGrid").read_bytes(),
         lambda p: read_textgrid(p, 1.0), False),
        ("wav", ".wav", (NASTY / "speech.wav").read_bytes(), read_wav, False),
        ("obj", ".obj", _mesh_bytes(tmp, ".obj"), read_mesh, False),
        ("ply", ".ply", _mesh_bytes(tmp, ".ply"), read_mesh, False),
        ("landmark-file", ".json", _landmark_bytes(),
         lambda p: read_landmark_file(p, face.mesh.vertices, MODEL.landmarks), True),
    ]


TARGETS = _targets()


SECONDS, MEGABYTES = 20.0, 400      # what one small input may cost a reader, at most


@contextlib.contextmanager
def _bounded(seconds: float, megabytes: float):
    """Fail a read that runs past ``seconds`` (an alarm interrupts it) or whose Python and
    NumPy allocations peak past ``megabytes`` (tracemalloc): exponential or quadratic work
    from a small file hung or ran out of memory before it was bounded. The process's address
    space is held to what it has plus twice that while the read runs (``RLIMIT_AS``), so that
    a runaway allocation fails at once with MemoryError, a failure here, instead of taking
    the machine's memory before tracemalloc could say so."""
    def late(_signum, _frame):
        raise AssertionError(f"the reader ran past {seconds:g} s")
    previous = signal.signal(signal.SIGALRM, late)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    tracemalloc.start()
    try:
        with _address_space(2 * megabytes):
            yield
        peak = tracemalloc.get_traced_memory()[1] / 2 ** 20
        assert peak < megabytes, f"the reader's memory peaked at {peak:.0f} MB"
    finally:
        tracemalloc.stop()
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@contextlib.contextmanager
def _address_space(extra_megabytes: float):
    """The soft ``RLIMIT_AS`` at the process's present size plus ``extra_megabytes``, put back
    after (where the platform has no such limit, nothing is held)."""
    try:
        import resource
        soft, hard = resource.getrlimit(resource.RLIMIT_AS)
        pages = int(Path("/proc/self/statm").read_text().split()[0])
    except (ImportError, OSError, ValueError):
        yield
        return
    size = pages * os.sysconf("SC_PAGE_SIZE") + int(extra_megabytes * 2 ** 20)
    limit = size if hard == resource.RLIM_INFINITY else min(size, hard)
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


def test_the_bound_stops_a_runaway_allocation_and_lets_go_after():
    import numpy as np
    with pytest.raises(MemoryError):
        with _bounded(SECONDS, MEGABYTES):
            np.ones(3 * MEGABYTES * 2 ** 20 // 8)           # three times the bound
    assert np.ones(3 * MEGABYTES * 2 ** 20 // 8).size        # and outside it, it is fine


@pytest.fixture(scope="module", autouse=True)
def report():
    yield
    path = os.environ.get("STRUCTFACE_FUZZ_REPORT")
    if path:
        Path(path).write_text(json.dumps({"examples": dict(COUNTS), "errors": dict(ERRORS)},
                                         indent=1))


@pytest.mark.parametrize("target", TARGETS, ids=[t[0] for t in TARGETS])
@settings(max_examples=EXAMPLES, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(data=st.data())
def test_a_parser_reads_or_names_where_its_input_went_wrong(target, data):
    name, suffix, valid, read, _ = target
    content = data.draw(inputs(valid))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / f"input{suffix}"
        path.write_bytes(content)
        COUNTS[name] += 1
        try:
            with _bounded(SECONDS, MEGABYTES):
                read(path)
        except StructfaceError as exc:
            ERRORS[name] += 1
            assert exc.source is not None and Path(exc.source).name == path.name, str(exc)
            assert str(exc).startswith(str(path)), str(exc)


@pytest.mark.parametrize("target", [t for t in TARGETS if t[4]], ids=[t[0] for t in TARGETS if t[4]])
def test_a_broken_line_is_named(target, tmp_path):
    """Junk pasted into the middle of one line of a line-based file: the error names a line."""
    name, suffix, valid, read, _ = target
    lines = valid.split(b"\n")
    middle = len(lines) // 2
    cut = len(lines[middle]) // 2
    lines[middle] = lines[middle][:cut] + b' ]]} :: "' + lines[middle][cut:]
    path = tmp_path / f"input{suffix}"
    path.write_bytes(b"\n".join(lines))
    with pytest.raises(StructfaceError) as caught:
        read(path)
    assert caught.value.line is not None, str(caught.value)


FACS_ALPHABET = st.sampled_from(list("0123456789+-LRTBAUSEDC@.xé ") + ["12", "26", "99", "1e9"])


@settings(max_examples=EXAMPLES * 3, deadline=None)
@given(st.lists(FACS_ALPHABET, max_size=20).map("".join))
def test_facs_strings(text):
    from structface.model.facs import parse_facs
    COUNTS["facs"] += 1
    try:
        parse_facs(text, MODEL.aus)
    except StructfaceError as exc:
        ERRORS["facs"] += 1
        assert exc.source is not None


JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-10**12, 10**12) | st.floats(allow_nan=True) |
    st.text(max_size=30),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner,
                                                                 max_size=4),
    max_leaves=12)


@st.composite
def request_bodies(draw):
    """Studio request bodies: valid fields with wrong values, missing and extra fields."""
    base = {"facs": draw(st.sampled_from(["1+2", "12E", "26+27", "", "L99", "1" * 700])),
            "face": draw(st.sampled_from(["head-400", "head-1200", "../x", "nope", ""])),
            "size": draw(st.sampled_from([16, 64, 0, -5, 10**9, 1.5, "big"])),
            "view": draw(st.sampled_from(["front", "profile", "sideways", None])),
            "text": draw(st.sampled_from(["Hi.", "", "x" * 700, None])),
            "emotion": draw(st.sampled_from(["happiness", "happiness:2", "joy", None]))}
    body = {k: v for k, v in base.items() if draw(st.booleans())}
    for key in draw(st.lists(st.text(max_size=6), max_size=2)):
        body[key] = draw(JSON_VALUES)
    return draw(st.sampled_from([body, draw(JSON_VALUES)]))


@pytest.fixture(scope="module")
def studio(tmp_path_factory):
    pytest.importorskip("fastapi")
    from fastapi.testclient import TestClient

    from structface.studio.server import create_app
    return TestClient(create_app(output=tmp_path_factory.mktemp("fuzz-studio")),
                      raise_server_exceptions=False, base_url="http://127.0.0.1:8765")


ENDPOINTS = ["/api/pose", "/api/render", "/api/export?kind=obj", "/api/export?kind=zip",
             "/api/animate", "/api/export-animation?kind=json", "/api/say"]


@settings(max_examples=EXAMPLES * 2, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(endpoint=st.sampled_from(ENDPOINTS), body=request_bodies(), raw=st.booleans())
@pytest.mark.slow
def test_studio_request_bodies_get_answers_not_crashes(studio, endpoint, body, raw):
    COUNTS["studio"] += 1
    if endpoint == "/api/say" and isinstance(body, dict) and body.get("text") == "Hi.":
        body = dict(body, text="x" * 700)          # keep the fuzz off the speech engine
    content = json.dumps(body, allow_nan=True).encode()
    if raw:
        content = content[: max(0, len(content) - 3)] + b"\xff"
    answer = studio.post(endpoint, content=content, headers={"content-type": "application/json"})
    assert answer.status_code < 500, (endpoint, body, answer.text[:300])
    if answer.status_code >= 400:
        ERRORS["studio"] += 1
        assert answer.headers["content-type"].startswith("application/json")
    assert studio.get("/api/model").status_code == 200
