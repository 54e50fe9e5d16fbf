"""The studio's server: a thin FastAPI layer over the library; the page (static/) draws with WebGL.

Every deformation comes from the library's region solve; the page only draws the vertices it is
sent. The server binds 127.0.0.1 unless told otherwise, answers only to its own address
(``guard``), serves only its own static files and its output folder, and checks every parameter.
Long work (animations, speech, exports) runs beside quick poses, within limits on frames times
points and on the memory all running jobs may take; old outputs are swept away.
"""

from __future__ import annotations

import base64
import contextlib
import json
import tempfile
import threading
import time
import uuid
from pathlib import Path

import numpy as np
from fastapi import Body, FastAPI, HTTPException, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel, Field
from starlette.exceptions import HTTPException as StarletteHTTPException

from structface import __version__, api, exchange
from structface.errors import StructfaceError
from structface.geometry.builtin import DEFAULT_FACE
from structface.model.tables import tables
from structface.render.base import DISTANCE_RANGE, PITCH_RANGE, YAW_RANGE
from structface.studio.guard import Guard

STATIC = Path(__file__).parent / "static"
MAX_TEXT = 600
MAX_SCRIPT_BYTES = 512 * 1024
MAX_DURATION = 30.0
MAX_IMAGE = 2048
# frames x points one request may make: 324 MB of float32 points, so that the default face
# (person, 29,957 points with its lashes, brows' hairs, iris caps and lacrimal fluid) animates
# for the whole MAX_DURATION at 30 fps (head-30000: 22.3 s; head-100000: 7.7 s). One GLB of
# 30 s on head-100000 once took 9.8 GB.
MAX_FRAME_POINTS = 27_000_000
MAX_JOBS_BYTES = 1536 * 1024 * 1024   # what all running long jobs together may hold
BYTES_PER_FRAME_POINT = 60            # an animation answer per frame and point, estimated:
                                      # float32 points (12), their base64 (16), its copies in
                                      # the JSON answer (2 x 16)
SPEECH_CHARS_PER_S = 20.0             # faster than espeak's fast rate: a floor on duration
OUTPUT_MAX_AGE_S = 3600.0
OUTPUT_MAX_BYTES = 512 * 1024 * 1024


class PoseRequest(BaseModel):
    facs: str = Field("0", max_length=400)
    face: str = Field(DEFAULT_FACE, max_length=40)


class SayRequest(BaseModel):
    text: str = Field(..., min_length=1, max_length=MAX_TEXT)
    emotion: str = Field("neutral", max_length=80)
    rate: str = Field("normal", max_length=10)
    voice: str = Field("en-us", max_length=60)
    face: str = Field(DEFAULT_FACE, max_length=40)
    seed: int = Field(0, ge=0, le=2 ** 31)
    fps: float = Field(30.0, ge=1, le=60)


class RenderRequest(PoseRequest):
    view: str = Field("front", max_length=20)
    size: int = Field(512, ge=16, le=MAX_IMAGE)
    yaw: float | None = Field(None, ge=YAW_RANGE[0], le=YAW_RANGE[1])
    pitch: float = Field(0.0, ge=PITCH_RANGE[0], le=PITCH_RANGE[1])
    distance: float | None = Field(None, ge=DISTANCE_RANGE[0], le=DISTANCE_RANGE[1])


def _b64(array: np.ndarray, dtype) -> str:
    return base64.b64encode(np.ascontiguousarray(array, dtype=dtype).tobytes()).decode("ascii")


class JobBudget:
    """Memory that the running long jobs have reserved; a job that would take the total past
    the budget is refused at once (503) instead of queueing behind the others."""

    def __init__(self, limit: int):
        self.limit, self.used, self._lock = limit, 0, threading.Lock()

    @contextlib.contextmanager
    def reserve(self, nbytes: int):
        with self._lock:
            if self.used + nbytes > self.limit:
                raise HTTPException(503, "the studio is busy with other long jobs; try again "
                                         "in a moment", headers={"Retry-After": "5"})
            self.used += nbytes
        try:
            yield
        finally:
            with self._lock:
                self.used -= nbytes


def sweep_outputs(folder: Path, *, max_age: float = OUTPUT_MAX_AGE_S,
                  max_bytes: int = OUTPUT_MAX_BYTES, now: float | None = None) -> list[Path]:
    """Remove outputs older than ``max_age`` seconds, then the oldest until the rest fit in
    ``max_bytes``; returns what was removed."""
    now = time.time() if now is None else now
    files = []
    for path in folder.iterdir():
        with contextlib.suppress(OSError):
            if path.is_file() and not path.name.startswith("."):
                info = path.stat()
                files.append((info.st_mtime, info.st_size, path))
    files.sort()
    removed, total = [], sum(size for _, size, _ in files)
    for mtime, size, path in files:
        if now - mtime > max_age or total > max_bytes:
            with contextlib.suppress(OSError):
                path.unlink()
                removed.append(path)
                total -= size
    return removed


def _fitted_faces(folders) -> dict:
    """The studio's name (the folder's own: ``astronaut.face``) of each fitted face given
    (``structface fit``'s NAME.face/ folders), each read first: a damaged one is named."""
    from structface.geometry.builtin import face_names
    from structface.geometry.fitted import is_fitted, read_face

    named = {}
    for folder in folders:
        folder = Path(folder)
        if not is_fitted(str(folder)):
            raise StructfaceError("not a fitted face (a folder with face.json, from "
                                  "`structface fit`)", source=str(folder))
        read_face(folder)
        if folder.name in named or folder.name in face_names():
            raise StructfaceError("two faces have this name in the studio; rename a folder",
                                  source=str(folder), value=folder.name)
        named[folder.name] = folder
    return named


def create_app(*, output: Path | None = None, host: str = "127.0.0.1", faces=()):
    """The studio's ASGI app, answering to ``host`` (the address it is served on) and
    localhost; ``faces``: fitted faces' folders, offered in its picker by their names."""
    from structface.animate.animation import animate
    from structface.animate.script import parse_script
    from structface.geometry.builtin import describe_faces, get_face, is_builtin
    from structface.geometry.fitted import is_fitted
    from structface.geometry.person import how_to, is_person
    from structface.geometry.scanhead import NAME as SCAN_HEAD
    from structface.model.load import load_model
    from structface.render import RenderSettings
    from structface.api import say

    model = load_model()
    out_dir = Path(output) if output else Path(tempfile.mkdtemp(prefix="structface-studio-"))
    out_dir.mkdir(parents=True, exist_ok=True)
    speech_lock = threading.Lock()       # espeak keeps global state: one synthesis at a time
    budget = JobBudget(MAX_JOBS_BYTES)
    fitted = _fitted_faces(faces)
    described = describe_faces(point_sets=True)
    points_of = {f["name"]: f["points"] for f in described}
    scan = next(f for f in described if f["name"] == SCAN_HEAD)
    listed = [f for f in described if not f["point_set"]] + \
        [{**scan, "name": name, "fitted": str(folder), "default": False}
         for name, folder in fitted.items()]
    app = FastAPI(title="structface studio", version=__version__, docs_url=None, redoc_url=None)
    app.add_middleware(Guard, bound=host)

    @app.exception_handler(StructfaceError)
    async def user_error(request: Request, exc: StructfaceError):
        return JSONResponse({"error": str(exc)}, status_code=400)

    @app.exception_handler(RequestValidationError)
    async def invalid_request(request: Request, exc: RequestValidationError):
        # the offending input is not echoed: it may not even be JSON (NaN, Infinity, bad bytes)
        problems = [f"{'.'.join(str(p) for p in e.get('loc', ()))}: {e.get('msg', 'invalid')}"
                    for e in exc.errors()]
        return JSONResponse({"error": "; ".join(problems) or "invalid request",
                             "detail": problems}, status_code=422)

    @app.exception_handler(StarletteHTTPException)
    async def refused(request: Request, exc: StarletteHTTPException):
        return JSONResponse({"error": exc.detail}, status_code=exc.status_code,
                            headers=getattr(exc, "headers", None))

    def known(name) -> str:
        """A face the studio offers, as the library names it: a built-in face's name or a
        fitted face's folder (a malformed person: StructfaceError, answered 400). A folder
        it was not given is not read."""
        if isinstance(name, str) and name in fitted:
            return str(fitted[name])
        if not isinstance(name, str) or is_fitted(name) or not is_builtin(name):
            raise HTTPException(422, f"unknown face {name!r}; faces: "
                                     f"{', '.join([*points_of, *fitted])} or person:SEED")
        return name

    def points_in(name: str) -> int:
        return points_of.get(SCAN_HEAD if is_person(name) or name in fitted else name, 0)

    def face_of(name: str):
        return get_face(known(name), model)

    def check_size(name: str, seconds: float, fps: float, what: str) -> int:
        """Refuse work of more frames x points than a request may make (before doing any);
        the bytes it will hold at most."""
        if seconds > MAX_DURATION:
            raise HTTPException(413, f"{what} are limited to {MAX_DURATION:g} s")
        frames = int(seconds * fps) + 1
        points = points_in(name)
        if frames * points > MAX_FRAME_POINTS:
            longest = MAX_FRAME_POINTS / max(points, 1) / fps
            raise HTTPException(413, f"{what} on {name} are limited to {longest:.1f} s at "
                                     f"{fps:g} fps ({frames} frames x {points} points asked; "
                                     f"choose a smaller face or a shorter one)")
        return frames * points * BYTES_PER_FRAME_POINT

    def written(name: str) -> dict:
        sweep_outputs(out_dir)
        return {"url": f"/files/{name}"}

    @app.get("/")
    def index():
        return FileResponse(STATIC / "index.html")

    app.mount("/static", StaticFiles(directory=STATIC), name="static")

    @app.get("/api/model")
    def describe():
        regions = model.regions
        tree = _tree(regions)
        return {
            "version": __version__,
            "aus": [{"au": code, "name": info.name, "kind": info.kind,
                     "unilateral": info.unilateral, "bilateral": info.bilateral,
                     "lips": info.lips} for code, info in sorted(model.aus.aus.items())],
            "letters": dict(model.aus.letters),
            # the emotions the behaviour table knows, each as its posed prototype
            "emotions": list(tables().emotions),
            "prototypes": {name: _display(name, model) for name in tables().emotions},
            # what an animation can be downloaded as (the format registry's suffixes)
            "animation_formats": list(_names(("animation", "script"))),
            "faces": listed,
            # espeak-ng's voices for the say box: the name it takes, the language
            "voices": [[name, language] for name, language, _ in api.voices()],
            "people": how_to(),
            "regions": [{"name": n, "type": r.type, "side": r.side,
                         "max_motion": dict(r.max_motion), "furrow": r.is_furrow,
                         "rigid": r.is_rigid,
                         "connections": sorted({c.target for c in regions.outgoing(n)
                                                if c.kind != "part"})}
                        for n, r in regions.regions.items()],
            "tree": tree,
        }

    @app.get("/api/face/{name}")
    def face_mesh(name: str):
        from structface.geometry.face import creases
        from structface.geometry.mesh import CULL_SKIN
        from structface.render.raster import shading_constants

        face = face_of(name)
        mesh = face.mesh
        closed = np.zeros(mesh.points, dtype=np.uint8)     # on the closed skin: its inside shows
        closed[mesh.triangles[mesh.cull_mask() == CULL_SKIN].ravel()] = 1
        field = creases(face, model)
        return {"name": name, "points": mesh.points, "triangles": int(len(mesh.triangles)),
                "vertices": _b64(mesh.vertices, "<f4"), "indices": _b64(mesh.triangles, "<u4"),
                "colors": _b64(mesh.colors, "<f4"), "labels": _b64(face.binding.labels, "<u2"),
                "material": _b64(mesh.material, "<u1"), "cull": _b64(mesh.cull_mask(), "<i1"),
                "closed": _b64(closed, "<u1"), "creases": _b64(field, "<f4"),
                "crease_columns": int(field.shape[1]), "shading": shading_constants()}

    @app.post("/api/pose")
    def pose(request: PoseRequest):
        face = face_of(request.face)
        posed = api.pose(request.facs, model=model, face=face)
        body = posed.to_json()
        return {"facs": posed.facs, "aus": body["aus"], "regions": body["regions"],
                "furrows": body["furrows"], "checks": body["checks"],
                "vertices": _b64(posed.deformed.vertices, "<f4"),
                "wrinkle": _b64(posed.deformed.wrinkle, "<f4"),
                "shade": _b64(posed.deformed.shade, "<f4"),
                "wrinkle_angle": _b64(posed.deformed.wrinkle_angle, "<f4")}

    def _frames(animation, audio_url=None):
        """Every frame's points (float32, made block by block) and each AU channel's value per
        frame, for the page to play and to set its sliders by."""
        points = animation.face.mesh.points
        vertices = np.empty((animation.frames, points, 3), np.float32)
        surface = np.empty((animation.frames, points, 2), np.uint8)  # wrinkle, shade, 0-255
        for block in animation.blocks():
            vertices[block.first:block.first + len(block)] = block.vertices
            surface[block.first:block.first + len(block)] = np.round(255 * np.clip(
                np.stack([block.wrinkle, block.shade], axis=-1), 0, 1))
        channels = {f"{side or ''}{au}": _b64(curve, "<f4")
                    for (au, side), curve in animation.script.values(animation.times).items()}
        return {"fps": animation.fps, "frames": animation.frames,
                "duration": float(animation.script.duration),
                "vertices": _b64(vertices, "<f4"), "surface": _b64(surface, "u1"),
                "channels": channels, "audio": audio_url,
                "script": animation.script.to_json()}

    @app.post("/api/say")
    def speak(request: SayRequest):
        known(request.face)
        from structface.speech.utterance import DEFAULT_PAD_S
        floor = len(request.text) / SPEECH_CHARS_PER_S + 2 * DEFAULT_PAD_S
        nbytes = check_size(request.face, floor, request.fps, "utterances")
        with budget.reserve(nbytes):
            with speech_lock:
                utterance, script = say(text=request.text, emotion=request.emotion,
                                        rate=request.rate, seed=request.seed,
                                        voice=request.voice)
            actual = check_size(request.face, script.duration, request.fps, "utterances")
            with budget.reserve(max(0, actual - nbytes)):     # the speech ran longer
                animation = animate(script, model=model, face=face_of(request.face),
                                    fps=request.fps)
                name = f"say-{uuid.uuid4().hex[:12]}"
                api.write(out_dir / f"{name}.wav", utterance)
                api.write(out_dir / f"{name}.json", script)
                sweep_outputs(out_dir)
                body = _frames(animation, f"/files/{name}.wav")
        body["files"] = {"json": f"/files/{name}.json", "wav": f"/files/{name}.wav"}
        return body

    @app.post("/api/animate")
    async def play(request: Request):
        raw = await request.body()
        if len(raw) > MAX_SCRIPT_BYTES:
            raise HTTPException(413, "scripts are limited to 512 KB")
        name = known(request.query_params.get("face", DEFAULT_FACE))
        script = parse_script(raw.decode("utf-8", "replace"), model.aus, source="uploaded script")
        nbytes = check_size(name, script.duration, 30.0, "animations")
        from starlette.concurrency import run_in_threadpool

        def work():
            with budget.reserve(nbytes):
                return _frames(animate(script, model=model, face=face_of(name), fps=30.0))
        return await run_in_threadpool(work)

    @app.post("/api/render")
    def render(request: RenderRequest):
        face = face_of(request.face)
        settings = RenderSettings(width=request.size, height=request.size, view=request.view,
                                  yaw_deg=request.yaw, pitch_deg=request.pitch,
                                  distance_mm=request.distance).checked()
        name = f"pose-{uuid.uuid4().hex[:12]}.png"
        api.write(out_dir / name, api.pose(request.facs, model=model, face=face),
                  settings=settings)
        return written(name)

    @app.post("/api/export")
    def export(request: PoseRequest, kind: str = "obj"):
        kinds = _names(("mesh",))
        if kind not in kinds:
            raise HTTPException(422, f"kind is {' or '.join(kinds)}")
        face = face_of(request.face)
        posed = api.pose(request.facs, model=model, face=face)
        name = f"pose-{uuid.uuid4().hex[:12]}.{kind}"
        # one download: an OBJ without its MTL; a glTF holds its materials itself
        exchange.write(out_dir / name,
                       api.surface(posed, materials=kind in ("glb", "gltf")), "mesh")
        return written(name)

    @app.post("/api/export-animation")
    def export_animation(kind: str = "mp4", body: dict = Body(...)):
        kinds = _names(("animation", "script"))
        if kind not in kinds:
            raise HTTPException(422, f"kind is {', '.join(kinds)}")
        chosen = exchange.find(f"anim.{kind}", ("animation", "script"))
        raw = json.dumps(body.get("script", {}))
        face_name = known(body.get("face", DEFAULT_FACE))
        script = parse_script(raw, model.aus, source="studio script")
        nbytes = check_size(face_name, script.duration, 30.0, "animations")
        name = f"anim-{uuid.uuid4().hex[:12]}.{kind}"
        target = out_dir / name
        if chosen.kind == "script":
            api.write(target, script, catalog=model.aus, fps=30.0)
            return written(name)
        # a video streams its frames: it holds a block of them, not all
        nbytes = min(nbytes, 64 * BYTES_PER_FRAME_POINT * points_in(face_name)) \
            if chosen.renders else nbytes
        audio = body.get("audio")
        audio_path = None
        if chosen.sound and audio is not None:
            audio_path = _inside(out_dir, audio[len("/files/"):]) \
                if isinstance(audio, str) and audio.startswith("/files/") else None
            if audio_path is None:
                raise HTTPException(400, "the audio is a /files/ address of a file the studio "
                                    "wrote (a say's WAV)")
        with budget.reserve(nbytes):
            animation = animate(script, model=model, face=face_of(face_name), fps=30.0)
            api.write(target, animation, settings=RenderSettings(width=512, height=512),
                      audio=audio_path)
        return written(name)

    @app.get("/files/{name}")
    def files(name: str):
        path = _inside(out_dir, name)
        if path is None or not path.is_file():
            raise HTTPException(404, "no such file")
        return FileResponse(path)

    app.state.output = out_dir
    app.state.budget = budget
    return app


def _display(emotion: str, model) -> str:
    """An emotion's posed prototype (behaviour.yaml) as a FACS string ("0" for none)."""
    from structface.model.facs import format_facs
    from structface.model.tables import posed, table_terms
    return format_facs(table_terms(posed(tables().emotion(emotion))), model.aus) or "0"


def _names(kinds) -> tuple[str, ...]:
    """The download kinds (suffixes without the dot) of the registry's formats of ``kinds``."""
    return tuple(suffix[1:] for suffix in exchange.suffixes(kinds))


def _inside(folder: Path, name: str) -> Path | None:
    """A file directly inside ``folder`` (no separators, no traversal, no control characters:
    a NUL made the path unusable and the request end in HTTP 500), or None."""
    if not name or "/" in name or "\\" in name or name.startswith(".") or ".." in name \
            or any(ord(c) < 32 for c in name):
        return None
    path = (folder / name).resolve()
    return path if path.parent == folder.resolve() else None


def _tree(regions) -> dict:
    """The instanced hierarchy as nested {name, children | region}."""
    children: dict[str, list[str]] = {}
    roots: list[str] = []
    for region in regions.regions.values():
        chain = list(region.groups) + [region.name]
        for parent, child in zip([None] + chain[:-1], chain):
            bucket = roots if parent is None else children.setdefault(parent, [])
            if child not in bucket:
                bucket.append(child)

    def node(name):
        return {"name": name, "children": [node(c) for c in children.get(name, [])]}

    return {"name": "face", "children": [node(r) for r in roots]}


def serve(host: str = "127.0.0.1", port: int = 8765, *, output: Path | None = None,
          ready=None, faces=()) -> None:
    import socket

    import uvicorn

    with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as probe:
        try:
            probe.bind((host, port))
        except OSError as exc:
            raise StructfaceError(f"cannot listen on {host}:{port}: {exc.strerror}",
                                  value=port) from None
    from structface.studio.guard import GuardedH11

    app = create_app(output=output, host=host, faces=faces)
    config = uvicorn.Config(app, host=host, port=port, log_level="warning", http=GuardedH11,
                            timeout_keep_alive=5)
    url = f"http://{host}:{port}/"

    class Server(uvicorn.Server):
        async def startup(self, sockets=None):          # say where only once it listens
            await super().startup(sockets=sockets)
            if ready is not None and self.started:
                ready(url)

    Server(config).run()
