"""The studio: its API, and the page in headless Chromium (Debian's chromium with Playwright)."""

import shutil
import socket
import threading
import time

import pytest

fastapi = pytest.importorskip("fastapi")
from fastapi.testclient import TestClient  # noqa: E402

from structface.studio.server import create_app  # noqa: E402


@pytest.fixture(scope="module")
def app(tmp_path_factory):
    return create_app(output=tmp_path_factory.mktemp("studio"))


@pytest.fixture(scope="module")
def client(app):
    return TestClient(app)


def test_the_page_and_its_own_scripts(client):
    page = client.get("/")
    assert page.status_code == 200 and "structface studio" in page.text
    script = client.get("/static/studio.js")
    assert script.status_code == 200 and 'getContext("webgl"' in script.text
    # works offline: nothing is loaded from elsewhere
    for text in (page.text, script.text, client.get("/static/studio.css").text):
        assert "http://" not in text and "https://" not in text


def test_model_and_face(client):
    model = client.get("/api/model").json()
    assert {a["au"] for a in model["aus"]} >= {1, 2, 12, 26, 45, 51, 61}
    assert model["tree"]["children"]
    face = client.get("/api/face/head-400").json()
    assert face["points"] > 300 and face["vertices"]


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


def test_downloads(client):
    png = client.post("/api/render", json={"facs": "12", "face": "head-400", "size": 64}).json()
    assert client.get(png["url"]).content[:4] == b"\x89PNG"
    obj = client.post("/api/export?kind=obj", json={"facs": "12", "face": "head-400"}).json()
    assert client.get(obj["url"]).text.startswith("# structface")


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def live(app):
    import uvicorn
    port = _free_port()
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    while not server.started:
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}/"
    server.should_exit = True
    thread.join(timeout=10)


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed (.ci/run installs it)")
def test_the_studio_in_a_browser(live, tmp_path):
    playwright = pytest.importorskip("playwright.sync_api")
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=[
            "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--no-first-run", "--autoplay-policy=no-user-gesture-required"])
        page = browser.new_page(viewport={"width": 1400, "height": 860})
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(live)
        page.wait_for_selector("body[data-ready='1']", timeout=90000)
        page.select_option("#face", "head-400")
        page.wait_for_function("document.getElementById('status').textContent.startsWith('posed')",
                               timeout=60000)
        before = page.locator("#view").screenshot()
        # move a slider: the FACS string and the face change
        page.eval_on_selector('.au[data-au="12"] input',
                              "e => { e.value = 1; e.dispatchEvent(new Event('input')); }")
        page.wait_for_function("document.getElementById('facs').value === '12E'", timeout=10000)
        page.wait_for_function("document.getElementById('status').textContent === 'posed 12E'",
                               timeout=60000)
        after = page.locator("#view").screenshot()
        assert before != after
        # type a FACS string: the sliders move
        page.fill("#facs", "1+2+5B+26")
        page.wait_for_function(
            "document.querySelector('.au[data-au=\"26\"] input').value === '0.5'", timeout=10000)
        assert page.eval_on_selector('.au[data-au="5"] .letter', "e => e.textContent") == "B"
        page.wait_for_function("document.getElementById('status').textContent === 'posed 1+2+5B+26'",
                               timeout=60000)
        page.screenshot(path=str(tmp_path / "studio.png"))
        # say: the talking head plays, with its sound
        page.fill("#say-text", "Hello.")
        page.click("#say")
        page.wait_for_function("document.getElementById('status').textContent.startsWith('saying')",
                               timeout=120000)
        assert page.eval_on_selector("#audio", "a => a.src").endswith(".wav")
        page.wait_for_function("+document.getElementById('timeline').value > 3", timeout=30000)
        assert not errors, errors
        browser.close()
