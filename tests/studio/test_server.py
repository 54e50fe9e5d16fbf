"""The studio (studio.server), through its HTTP API and in a browser."""

import base64
import io
import json
import os
import shutil
import socket
import threading
import time
from pathlib import Path
from urllib.parse import quote

import numpy as np
import pytest
from fastapi.testclient import TestClient  # noqa: E402

from structface.studio.server import create_app  # noqa: E402

from conftest import EXAMPLE


@pytest.fixture(scope="module")
def app(tmp_path_factory):
    return create_app(output=tmp_path_factory.mktemp("studio"))


@pytest.fixture(scope="module")
def client(app):
    return TestClient(app, base_url="http://127.0.0.1:8765")


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def live(app):
    import uvicorn

    from structface.studio.guard import GuardedH11
    port = _free_port()
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning",
                                           http=GuardedH11, timeout_keep_alive=5))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    while not server.started:
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}/"
    server.should_exit = True
    thread.join(timeout=10)


LONG_SCRIPT = {"format": "structface-script/1", "duration": 12.0, "events": [
    {"au": 12, "intensity": 0.8, "start": 0.5, "apex": 1.5, "release": 10.0, "end": 11.0},
    {"au": 26, "keyframes": [[0.0, 0.0], [3.0, 0.6], [6.0, 0.0], [9.0, 0.6], [12.0, 0.0]]}]}


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def _assert_drawn_as_rendered(page, png, texture=False):
    """The canvas as drawn against the renderer's PNG of the same view: within 6 levels a
    channel over the face (the page's own simple shading once differed by 19); with
    ``texture``, as rough from pixel to pixel within 15% (the pores)."""
    from PIL import Image
    drawn = page.evaluate("() => document.getElementById('view').toDataURL()")
    drawn = np.asarray(Image.open(io.BytesIO(base64.b64decode(drawn.split(",")[1])))
                       .convert("RGB"), dtype=float)
    rendered = np.asarray(png.convert("RGB"), dtype=float)
    face = np.abs(rendered - rendered[0, 0]).sum(axis=2) > 10
    assert face.mean() > 0.2
    assert np.abs(drawn - rendered)[face].mean() < 6.0
    if texture:
        inside = face[:, 1:] & face[:, :-1]
        rough = lambda image: np.abs(np.diff(image.mean(axis=2), axis=1))[inside].mean()
        assert abs(rough(drawn) / rough(rendered) - 1.0) < 0.15


def _status(page, prefix, timeout=60000):
    page.wait_for_function(
        f"document.getElementById('status').textContent.startsWith({json.dumps(prefix)})",
        timeout=timeout)


def _changed(page, before, tries=20) -> bool:
    """Whether the canvas comes to differ from ``before`` (a screenshot) within a few frames:
    on a loaded machine the compositor can hand back the previous frame once."""
    for _ in range(tries):
        if page.locator("#view").screenshot() != before:
            return True
        page.wait_for_timeout(250)
    return False


def _slider(page, key):
    return float(page.eval_on_selector(f'input[data-key="{key}"]', "e => e.value"))


def test_the_page_and_its_own_scripts(client):
    page = client.get("/")
    assert page.status_code == 200 and "structface studio" in page.text
    script = client.get("/static/studio.js")
    assert script.status_code == 200 and 'getContext("webgl"' in script.text
    # works offline: nothing is loaded from elsewhere
    for text in (page.text, script.text, client.get("/static/studio.css").text):
        assert "http://" not in text and "https://" not in text
    # and the icon a browser asks for is the page's own
    icon = client.get("/static/icon.svg")
    assert icon.status_code == 200 and icon.headers["content-type"].startswith("image/svg")


def test_model_and_face(client):
    model = client.get("/api/model").json()
    assert {a["au"] for a in model["aus"]} >= {1, 2, 12, 26, 45, 51, 61}
    assert model["tree"]["children"]
    # an emotion button poses the posed prototype, not the light display held under speech
    assert model["prototypes"]["happiness"] == "6E+12E+25C"
    assert model["prototypes"]["neutral"] == "0"
    face = client.get("/api/face/head-400").json()
    assert face["points"] > 300 and face["vertices"]
    # the page draws as the renderer does: the mouth's cavity a lining seen only from within
    cull = np.frombuffer(base64.b64decode(face["cull"]), np.int8)
    assert len(cull) == face["triangles"] and set(np.unique(cull)) == {0, 1, 2}


def test_a_person_is_a_face_the_studio_serves_and_poses(client):
    spec = "person:3?skin=8&eyes=blue"
    face = client.get(f"/api/face/{quote(spec, safe='')}")
    assert face.status_code == 200 and face.json()["points"] == 29957
    posed = client.post("/api/pose", json={"facs": "6+12", "face": spec})
    assert posed.status_code == 200 and posed.json()["facs"] == "6+12"
    bad = client.get(f"/api/face/{quote('person:3?skin=12', safe='')}")
    assert bad.status_code == 400 and "Monk scale" in bad.json()["error"]
    unknown = client.post("/api/pose", json={"facs": "6", "face": "persona"})
    assert unknown.status_code == 422 and "person:SEED" in unknown.json()["error"]


def _fitted_folder(folder):
    """A fitted face's folder as `structface fit` writes one: here person 5's shape, in the
    colours person 5 wears (the fit needs MediaPipe, which this environment lacks)."""
    from structface.geometry import person, scanhead
    from structface.model.load import load_model
    folder.mkdir()
    who = person.parse("person:5")
    (folder / "face.json").write_text(json.dumps({
        "format": "structface-face/1", "identity": [float(w) for w in person.weights_of(who)],
        "skin": "a07e56", "eyes": "green", "hair": "3b2a20"}))
    model = load_model()
    from structface.geometry.builtin import get_face
    colours = scanhead.colours_for(get_face("person:5", model), who, model)
    np.savez(folder / "colours.npz",
             colours=colours[:scanhead.scan_points()].astype(np.float32))
    return folder


def test_a_fitted_face_given_to_the_studio_is_in_its_picker(tmp_path):
    """`structface serve --face astronaut.face`: the picker lists it by its folder's name, its
    mesh is served and it poses; a folder it was not given is not read, and a folder that is
    no fitted face is refused at the start."""
    folder = _fitted_folder(tmp_path / "sitter.face")
    app = create_app(output=tmp_path / "out", faces=[folder])
    client = TestClient(app, base_url="http://127.0.0.1:8765")
    listed = {f["name"]: f for f in client.get("/api/model").json()["faces"]}
    assert listed["sitter.face"]["points"] == listed["person"]["points"] == 29957
    assert listed["sitter.face"]["fitted"] == str(folder)
    # the page opens on the one face marked default: the scan head, not a fitted copy of it
    assert [name for name, f in listed.items() if f["default"]] == ["person"]
    face = client.get("/api/face/sitter.face")
    assert face.status_code == 200 and face.json()["points"] == 29957
    posed = client.post("/api/pose", json={"facs": "6+12", "face": "sitter.face"})
    assert posed.status_code == 200
    import tempfile
    short = Path(tempfile.mkdtemp(prefix="f", dir="/tmp"))      # a path the request may carry
    try:
        other = _fitted_folder(short / "o.face")
        refused = client.post("/api/pose", json={"facs": "6", "face": str(other)})
        assert refused.status_code == 422 and "sitter.face" in refused.json()["error"]
    finally:
        shutil.rmtree(short)
    from structface.errors import StructfaceError
    with pytest.raises(StructfaceError, match="not a fitted face"):
        create_app(output=tmp_path / "out2", faces=[tmp_path])


def test_pose_comes_from_the_library(client):
    from structface import api
    body = client.post("/api/pose", json={"facs": "1+2+5B+26", "face": "head-400"}).json()
    assert body["facs"] == "1+2+5B+26"
    expected = api.pose("1+2+5B+26").to_json()["regions"]["left-brow-medial"]
    assert body["regions"]["left-brow-medial"] == expected


def test_bad_requests_get_clear_4xx_and_the_server_keeps_serving(client):
    assert client.post("/api/pose", json={"facs": "26+27"}).status_code == 400
    assert "exclusive" in client.post("/api/pose", json={"facs": "26+27"}).json()["error"]
    assert client.post("/api/pose", json={"facs": "1", "face": "../etc"}).status_code == 422
    assert client.post("/api/pose", json={"facs": "x" * 1000}).status_code == 422
    assert client.post("/api/render", json={"facs": "1", "size": 100000}).status_code == 422
    assert client.get("/files/..%2F..%2Fetc%2Fpasswd").status_code == 404
    assert client.get("/files/.hidden").status_code == 404
    assert client.get("/static/../server.py").status_code == 404
    assert client.post("/api/say", json={"text": "hi", "emotion": "boredom"}).status_code == 400
    assert client.post("/api/pose", json={"facs": "12"}).status_code == 200


def test_the_say_box_speaks_in_the_voice_chosen(client):
    """The studio's say box offers espeak-ng's voices; German text in the German voice is
    spoken with its phones (the script's words are the text's), a voice not there is 400."""
    import urllib.parse
    model = client.get("/api/model").json()
    names = [name for name, _ in model["voices"]]
    assert {"en-us", "de", "fr-fr", "en-gb"} <= set(names)
    said = client.post("/api/say", json={"text": "Guten Morgen, wie geht es dir?",
                                          "voice": "de", "face": "head-400"})
    assert said.status_code == 200, said.text
    script = client.get(urllib.parse.urlparse(said.json()["files"]["json"]).path).json()
    assert [w["text"] for w in script["words"]][:2] == ["Guten", "Morgen"]
    german = [p["symbol"] for p in script["phones"]]
    english = client.post("/api/say", json={"text": "Guten Morgen, wie geht es dir?",
                                            "face": "head-400"})
    script = client.get(urllib.parse.urlparse(english.json()["files"]["json"]).path).json()
    assert german != [p["symbol"] for p in script["phones"]]
    refused = client.post("/api/say", json={"text": "hallo", "voice": "xx-none"})
    assert refused.status_code == 400 and "no such voice" in refused.json()["error"]


def test_a_nul_in_a_file_name_or_the_audio_is_refused_not_a_server_error(client):
    """A NUL in a /files/ name, or in the audio an export names, made the path unusable: HTTP
    500. An audio that is not a file the studio wrote was silently left out."""
    assert client.get("/files/a%00b.wav").status_code == 404
    script = {"format": "structface-script/1", "duration": 0.5, "events": []}
    for audio in ("/files/a\x00b.wav", "/files/../x.wav", "elsewhere.wav", 5):
        answer = client.post("/api/export-animation?kind=mp4",
                             json={"script": script, "face": "head-400", "audio": audio})
        assert answer.status_code == 400, audio
        assert "a file the studio wrote" in answer.json()["error"]


def test_downloads(client):
    png = client.post("/api/render", json={"facs": "12", "face": "head-400", "size": 64}).json()
    assert client.get(png["url"]).content[:4] == b"\x89PNG"
    obj = client.post("/api/export?kind=obj", json={"facs": "12", "face": "head-400"}).json()
    assert client.get(obj["url"]).text.startswith("# structface")
    glb = client.post("/api/export?kind=glb", json={"facs": "12", "face": "head-400"}).json()
    body = client.get(glb["url"]).content
    assert body[:4] == b"glTF"
    import struct
    length = struct.unpack_from("<I", body, 12)[0]
    document = json.loads(body[20:20 + length])
    assert {"skin", "eye", "teeth"} <= {m["name"] for m in document["materials"]}


def test_a_script_plays_through_the_api(client):
    """Every /api/animate once answered 422 ("query.request: Field required")."""
    body = client.post("/api/animate?face=head-400", content=EXAMPLE.read_bytes())
    assert body.status_code == 200, body.text
    data = body.json()
    assert data["frames"] == 90 and data["fps"] == 30
    points = client.get("/api/face/head-400").json()["points"]
    vertices = np.frombuffer(base64.b64decode(data["vertices"]), "<f4").reshape(90, points, 3)
    assert np.abs(vertices[45] - vertices[0]).max() > 1.0           # the face moves
    twelve = np.frombuffer(base64.b64decode(data["channels"]["12"]), "<f4")
    assert len(twelve) == 90 and twelve.max() == pytest.approx(0.8, abs=0.01)


@pytest.mark.parametrize("host", ["evil.example", "evil.example:8765", "127.0.0.1.nip.io",
                                  "localhost.evil.example", ""])
def test_a_foreign_host_is_refused(app, host):
    """A DNS-rebinding page reaches the studio under its own name: refuse it."""
    client = TestClient(app, base_url="http://127.0.0.1:8765")
    for method, path in (("GET", "/api/model"), ("GET", "/"), ("POST", "/api/pose")):
        answer = client.request(method, path, headers={"host": host}, json={"facs": "12"})
        assert answer.status_code == 421, (host, path)
        assert "Host" in answer.json()["error"]
    assert client.get("/api/model", headers={"host": "localhost:8765"}).status_code == 200
    assert client.get("/api/model", headers={"host": "127.0.0.1:8765"}).status_code == 200


def test_a_request_from_another_web_page_is_refused(client):
    refused = client.post("/api/pose", json={"facs": "12"},
                          headers={"origin": "http://evil.example"})
    assert refused.status_code == 403
    assert client.post("/api/pose", json={"facs": "12"},
                       headers={"origin": "null"}).status_code == 403
    own = client.post("/api/pose", json={"facs": "12", "face": "head-400"},
                      headers={"origin": "http://127.0.0.1:8765"})
    assert own.status_code == 200


def test_a_body_over_the_cap_is_refused_before_it_is_read(client):
    big = b'{"facs": "' + b"1" * (2 * 1024 * 1024) + b'"}'
    answer = client.post("/api/pose", content=big, headers={"content-type": "application/json"})
    assert answer.status_code == 413 and "limited" in answer.json()["error"]

    def chunks():                                          # no Content-Length: chunked
        for _ in range(40):
            yield b"x" * 65536
    answer = client.post("/api/animate", content=chunks())
    assert answer.status_code == 413


def test_work_over_the_limits_is_refused_before_any_is_done(app, client):
    """A 30-s GLB on head-100000 once peaked at 9.8 GB and held the lock for everyone."""
    before = sorted(p.name for p in app.state.output.iterdir())
    script = {"format": "structface-script/1", "duration": 30.0, "events": [
        {"au": 12, "intensity": 0.8, "start": 0.5, "apex": 1.0, "release": 29.0, "end": 29.5}]}
    start = time.perf_counter()
    glb = client.post("/api/export-animation?kind=glb",
                      json={"script": script, "face": "head-100000"})
    assert glb.status_code == 413 and "head-100000" in glb.json()["error"]
    played = client.post("/api/animate?face=head-30000", content=json.dumps(script))
    assert played.status_code == 413
    said = client.post("/api/say", json={"text": "word " * 100, "face": "head-100000"})
    assert said.status_code == 413 and "limited" in said.json()["error"]
    assert time.perf_counter() - start < 2.0               # nothing was solved or rendered
    assert app.state.budget.used == 0
    assert sorted(p.name for p in app.state.output.iterdir()) == before


def test_old_outputs_are_swept_by_age_and_by_total_size(tmp_path):
    from structface.studio.server import sweep_outputs
    now = time.time()
    for i, (age, size) in enumerate([(7200, 10), (100, 400), (50, 400), (10, 400)]):
        path = tmp_path / f"f{i}.bin"
        path.write_bytes(b"x" * size)
        os.utime(path, (now - age, now - age))
    removed = sweep_outputs(tmp_path, max_age=3600, max_bytes=1000, now=now)
    assert sorted(p.name for p in removed) == ["f0.bin", "f1.bin"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f2.bin", "f3.bin"]


@pytest.mark.slow
def test_a_pose_answers_within_a_second_while_an_export_runs(app, live):
    """One global lock once made every client wait behind an export."""
    import httpx2 as httpx
    with httpx.Client(base_url=live, timeout=120) as slow:
        slow.post("api/pose", json={"facs": "12", "face": "head-5000"})   # the head, bound
        result = {}
        export = threading.Thread(target=lambda: result.update(answer=slow.post(
            "api/export-animation?kind=mp4", json={"script": LONG_SCRIPT, "face": "head-5000"})))
        export.start()
        deadline = time.monotonic() + 60
        while app.state.budget.used == 0 and time.monotonic() < deadline:
            time.sleep(0.005)                              # until the export has begun
        assert app.state.budget.used > 0
        with httpx.Client(base_url=live, timeout=1.0) as bounded:        # a 1-s client
            for facs in ("6+12", "1+2+5B+26", "4+5+7+23"):
                answer = bounded.post("api/pose", json={"facs": facs, "face": "head-5000"})
                assert answer.status_code == 200 and answer.json()["facs"] == facs
        assert app.state.budget.used > 0                   # the export was still running
        export.join(timeout=120)
    assert result["answer"].status_code == 200, result["answer"].text


def test_half_open_connections_do_not_shut_the_studio_out(live):
    """530 connections that never sent a request once made it answer 503 to everyone."""
    from urllib.parse import urlparse

    import httpx2 as httpx

    from structface.studio.guard import MAX_CONNECTIONS
    address = urlparse(live)
    idle = [socket.create_connection((address.hostname, address.port))
            for _ in range(max(530, MAX_CONNECTIONS + 60))]
    try:
        with httpx.Client(base_url=live, timeout=5.0) as client:
            answer = client.get("api/model")
        assert answer.status_code == 200
    finally:
        for connection in idle:
            connection.close()


@pytest.mark.slow
@pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed (.ci/run installs it)")
def test_the_studio_in_a_browser(live, tmp_path):
    playwright = pytest.importorskip("playwright.sync_api")
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=[
            "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--no-first-run", "--autoplay-policy=no-user-gesture-required"])
        page = browser.new_page(viewport={"width": 1400, "height": 860})
        # software WebGL on a busy 2-core machine can hold the page for tens of seconds while
        # it draws a 29,957-point person: a query waits for it rather than fail at 30 s
        page.set_default_timeout(90000)
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        # what the browser fetches for the page that the server does not have (the icon a tab
        # asks for was one: a 404 in the console of every new user); the 400s of the bad
        # input the test gives are answers, not missing files
        page.on("console", lambda m: errors.append(m.text)
                if m.type == "error" and "status of 404" in m.text else None)
        page.goto(live)
        page.wait_for_selector("body[data-ready='1']", timeout=90000)
        _status(page, "posed")
        # the picker offers faces, not the paper's coarse point sets
        offered = page.eval_on_selector_all("#face option", "os => os.map(o => o.value)")
        assert offered == ["head-5000", "head-30000", "head-100000", "person"]
        assert page.input_value("#face") == "person"              # it opens on the default
        before = page.locator("#view").screenshot()
        # move a slider: both sides follow (linked), the FACS string and the face change
        page.eval_on_selector('input[data-key="L12"]',
                              "e => { e.value = 1; e.dispatchEvent(new Event('input')); }")
        page.wait_for_function("document.getElementById('facs').value === '12E'", timeout=10000)
        _status(page, "posed 12E")
        assert _slider(page, "R12") == 1.0
        # the region tree: a group tells its regions and how far they moved, a region its state
        page.hover('#tree span[data-region="left-cheek"]')
        info = page.text_content("#region-info")
        assert info.startswith("left-cheek: a group of 3 regions") and "left-malar" in info, info
        assert float(info.split("largest displacement: ")[1].split(" mm")[0]) > 2.0, info
        page.hover('#tree span[data-region="left-malar"]')
        info = page.text_content("#region-info")
        assert info.startswith("left-malar (") and "displacement: 0.00, 2.80" in info, info
        assert _changed(page, before)
        # type a FACS string: the sliders move
        page.fill("#facs", "1+2+5B+26")
        _status(page, "posed 1+2+5B+26")
        assert _slider(page, "26") == 0.5 and _slider(page, "L5") == 0.25
        assert page.eval_on_selector('.letter[data-key="L5"]', "e => e.textContent") == "B"
        assert _slider(page, "L12") == 0.0
        # an asymmetric pose shows on both sliders, unlinked, and survives the next slider move
        page.fill("#facs", "L12C+R12A")
        _status(page, "posed L12C+R12A")
        assert (_slider(page, "L12"), _slider(page, "R12")) == (0.5, 0.1)
        assert not page.eval_on_selector('.au[data-au="12"] .link', "e => e.checked")
        page.eval_on_selector('input[data-key="L1"]',
                              "e => { e.value = 0.25; e.dispatchEvent(new Event('input')); }")
        _status(page, "posed 1B+L12C+R12A")
        assert page.input_value("#facs") == "1B+L12C+R12A"
        # a string that does not parse: the library's message under the box, nothing else moves
        for bad, message in (("1+2+99", "AU99 is not in the AU catalogue"),
                             ("12F", "letters run A (trace) to E"),
                             ("happy", "is not [side]AU[intensity]")):
            page.fill("#facs", bad)
            error = "document.getElementById('facs-error').textContent"
            page.wait_for_function(f"{error}.includes({json.dumps(message)})", timeout=10000)
            _status(page, "not posed")
            assert (_slider(page, "L1"), _slider(page, "L12"), _slider(page, "R12")) == \
                (0.25, 0.5, 0.1)
        # the PNG download renders the view and size on screen
        page.click("[data-view='three-quarter']")
        page.fill("#facs", "12E")
        _status(page, "posed 12E")
        page.click("#dl-png")
        page.wait_for_selector("#downloads a", timeout=60000)
        import io
        import urllib.request

        from PIL import Image
        url = page.eval_on_selector("#downloads a", "a => a.href")
        png = Image.open(io.BytesIO(urllib.request.urlopen(url).read()))
        assert png.size == (640, 640)
        # ... and the page shades as the renderer does: lights, materials, creases, furrows
        # (its own simple shading differed by 19 levels a channel over the face)
        _assert_drawn_as_rendered(page, png)
        # ... close up too, where the skin's pores show (the same pits in the same places)
        page.evaluate("() => { state.distance = 250; draw(); }")
        page.click("#dl-png")
        page.wait_for_function("document.querySelectorAll('#downloads a').length === 2",
                               timeout=60000)
        url = page.eval_on_selector_all("#downloads a", "links => links[1].href")
        _assert_drawn_as_rendered(page, Image.open(io.BytesIO(urllib.request.urlopen(url).read())),
                                  texture=True)
        page.evaluate("() => { state.distance = 720; draw(); }")
        # the GLB download is the posed mesh as glTF
        page.click("#dl-glb")
        page.wait_for_function("document.querySelectorAll('#downloads a').length === 3",
                               timeout=60000)
        url = page.eval_on_selector_all("#downloads a", "links => links[2].href")
        assert url.endswith(".glb") and urllib.request.urlopen(url).read()[:4] == b"glTF"
        # a script through the file chooser plays: the face changes over time
        page.set_input_files("#script-file", str(EXAMPLE))
        _status(page, "loaded smile-and-blink.json")
        page.click("#play")
        # the canvas as drawn (a screenshot goes through the compositor, which on a loaded
        # machine took longer than the rest of the playback)
        canvas = "() => document.getElementById('view').toDataURL()"
        page.wait_for_function("+document.getElementById('timeline').value >= 18", timeout=30000)
        early = page.evaluate(canvas)
        page.wait_for_function("+document.getElementById('timeline').value >= 30", timeout=30000)
        # the face drawn later differs from the early one (on a loaded machine the drawing may
        # trail the timeline: wait for it, up to the playback's own length)
        page.wait_for_function("early => document.getElementById('view').toDataURL() !== early",
                               arg=early, timeout=30000)
        _status(page, "played smile-and-blink.json", timeout=30000)
        assert page.input_value("#facs") == "0"             # the sliders follow the face
        page.screenshot(path=str(tmp_path / "studio.png"))
        # say: the talking head plays with its sound, and plays again on play
        page.fill("#say-text", "Hello there.")
        page.click("#say")
        _status(page, "playing", timeout=120000)
        assert page.eval_on_selector("#audio", "a => a.src").endswith(".wav")
        page.wait_for_function("+document.getElementById('timeline').value > 3", timeout=30000)
        _status(page, "played", timeout=30000)
        page.click("#play")
        _status(page, "playing", timeout=10000)
        page.wait_for_function("+document.getElementById('timeline').value > 3 && "
                               "+document.getElementById('timeline').value < 40", timeout=30000)
        # the spoken script downloads in every format the registry offers: Rhubarb's cues too
        offered = page.eval_on_selector_all("#animation-downloads button",
                                            "bs => bs.map(b => b.textContent)")
        assert {"MP4", "GLB", "JSON", "CSV", "TSV", "RHUBARB.JSON"} <= set(offered), offered
        links = page.eval_on_selector_all("#downloads a", "links => links.length")
        page.click("#dl-tsv")
        page.wait_for_function(f"document.querySelectorAll('#downloads a').length > {links}",
                               timeout=30000)
        url = page.eval_on_selector_all("#downloads a", "links => links[links.length - 1].href")
        cues = urllib.request.urlopen(url).read().decode().splitlines()
        assert cues[0] == "0.00\tX" and cues[-1].endswith("\tX") and len(cues) > 4
        # a person drawn from the scan head, by seed and options: loaded and posed
        before = page.locator("#view").screenshot()
        page.fill("#person", "3?skin=8&eyes=blue")
        page.dispatch_event("#person", "change")
        _status(page, "person:3?skin=8&eyes=blue: 29957 points", timeout=60000)
        assert page.input_value("#face") == "person"
        _status(page, "posed", timeout=30000)
        assert _changed(page, before)
        page.fill("#person", "3?skin=12")
        page.dispatch_event("#person", "change")
        _status(page, "skin is a tone of the Monk scale", timeout=30000)
        assert not errors, errors
        browser.close()
