"""The library: what the command line, the studio and batch are built on.

>>> from structface import api
>>> p = api.pose("1+2+5B+26")                    # the region solve and the landmarks
>>> p.displacement("left-brow-medial")           # mm, head frame
>>> smile = api.pose("6+12+25", face="head-5000")  # ... and a face's mesh
>>> api.write("smile.png", smile)                # or .obj, .ply (see `structface formats`)
>>> anim = api.animate("examples/smile-and-blink.json", face="head-5000")
>>> api.write("smile.mp4", anim)
>>> speech, script = api.say("Julia prefers popcorn.", emotion="happiness")
>>> api.write("julia.mp4", api.animate(script, face="head-5000"), audio=speech)
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from types import MappingProxyType
from typing import Mapping, Sequence

import numpy as np

from structface import __version__
from structface.errors import StructfaceError
from structface.geometry.builtin import DEFAULT_FACE
from structface.geometry.skin import bind_points, skin
from structface.model.load import Model, face_frame, load_model
from structface.model.descriptions import Check, check_au
from structface.model.facs import AUTerm, format_facs, parse_facs, validate_terms
from structface.model.regions import landmark_region
from structface.solve.ual import Action, RegionState, Rejection, initialise, resolve_terms

__all__ = ["Pose", "face", "pose", "solve", "render", "animate", "say", "surface", "write",
           "write_frames", "face_frame", "load_model", "FRAME"]

FRAME = ("right-handed, millimetres; origin midway between the pupils on the corneal plane; "
         "+x toward the subject's left, +y up, +z out of the face")


@dataclass(frozen=True)
class Pose:
    """A resolved face for one FACS event. The UAL, the AU description checks and the
    landmarks are worked out when first asked for: a live face needs only the deformed mesh."""

    model: Model
    terms: tuple[AUTerm, ...]
    state: RegionState
    face: object = None                     # the Face deformed, if any
    deformed: object = None                 # its Deformed vertices and surface attributes

    @property
    def facs(self) -> str:
        return format_facs(self.terms, self.model.aus)

    @cached_property
    def _ual(self) -> tuple[tuple[Action, ...], tuple[Rejection, ...]]:
        m = self.model
        return initialise(self.terms, regions=m.regions, macros=m.macros, catalog=m.aus)

    @property
    def actions(self) -> tuple[Action, ...]:
        """The Unapplied Action List the terms make (every primitive action, scaled)."""
        return self._ual[0]

    @property
    def rejected(self) -> tuple[Rejection, ...]:
        """The actions refused: a primitive the region cannot take."""
        return self._ual[1]

    @cached_property
    def checks(self) -> tuple[Check, ...]:
        """Each AU's description predicates and mandatory clause, checked on the region state
        in the model's own frame."""
        homes, _ = face_frame(self.model)
        own = self.face is None or _same_homes(self.face.homes, homes)
        state = self.state if own else solve(self.terms, model=self.model)[0]
        return tuple(_check(self.terms, state, self.model))

    @cached_property
    def landmarks(self) -> Mapping[str, np.ndarray]:
        """World positions (head pose applied), mm: the model's landmarks skinned by the
        regions, and a face's own landmark vertices where it has them."""
        homes, pivots = _homes_of(self.face, self.model)
        names, _, world = _landmarks(self.model, self.state, homes, pivots)
        named = {n: world[i] for i, n in enumerate(names)}
        if self.deformed is not None:
            for name, vertex in self.face.mesh.landmarks.items():
                named[name] = self.deformed.vertices[vertex]
        return MappingProxyType(named)

    @cached_property
    def ibug68(self) -> np.ndarray:
        """(68, 3): the iBUG 68-point landmarks."""
        return np.array([self.landmarks[n] for n in self.model.landmarks.ibug68])

    def displacement(self, region: str) -> np.ndarray:
        """A region's displacement (mm), or a group's mean (``lower-lip-red-central``: both of
        its bands)."""
        members = self.model.regions.members(region)
        if members is None:
            raise StructfaceError("unknown region or group", value=region)
        rows = [self.state.index(m) for m in members]
        return np.asarray(self.state.displacement[rows].mean(axis=0))

    def to_json(self) -> dict:
        return pose_to_json(self)

    def __repr__(self) -> str:
        moved = int(np.count_nonzero(np.linalg.norm(self.state.displacement, axis=1) >= 0.05))
        on = f" on {self.face.name}" if self.face is not None else ""
        failed = sum(not c.ok for c in self.checks)
        return (f"<Pose {self.facs}{on}: {moved} regions moved"
                + (f", {failed} AU checks failed" if failed else "") + ">")


def face(spec=None, *, landmarks=None, model: Model | None = None):
    """A built-in face by name (``structface faces``; default DEFAULT_FACE, ``person``) or a
    user's mesh file (.obj, .ply, .glb) with its landmark file (``landmarks``, default
    MESH.landmarks.json beside it), bound to the model's regions; a user's mesh keeps its own
    frame and units for exports. A Face passes through."""
    from structface import exchange
    from structface.geometry.face import Face
    from structface.geometry.builtin import get_face, is_builtin

    if isinstance(spec, Face):
        return spec
    model = model or load_model()
    if spec is not None and not is_builtin(str(spec)) and \
            Path(spec).suffix.lower() in exchange.suffixes("mesh", "read"):
        return _user_face(Path(spec), landmarks, model)
    return get_face(None if spec is None else str(spec), model, landmarks)


def _user_face(path: Path, landmarks, model: Model):
    """A user's mesh file with its landmark file, bound to the regions."""
    import dataclasses

    from structface import exchange
    from structface.exchange.landmarkfile import read_landmark_file
    from structface.geometry.meshparts import dress_for, mesh_parts, without_overlays
    from structface.geometry.userface import coloured_skin, default_landmark_path, user_face

    mesh = exchange.read(path, "mesh")
    vertices, triangles, colours = mesh.vertices, mesh.triangles, mesh.colours
    materials, appearance = mesh.triangle_material, mesh.appearance
    if mesh.material_names:
        keep = without_overlays(triangles, materials, mesh.material_names, str(path))
        triangles, materials = triangles[keep], materials[keep]
        appearance = appearance.kept(keep) if appearance is not None else None
    landmark_path = Path(landmarks) if landmarks else default_landmark_path(path)
    if landmarks is None and not landmark_path.exists():
        from structface.fit.autolandmarks import find_landmarks
        given = find_landmarks(vertices, triangles, colours, model.landmarks.ibug68, str(path))
        source = f"{path} (landmarks found in a render)"
    else:
        given = read_landmark_file(landmark_path, vertices, model.landmarks)
        source = str(landmark_path)
    parts = None if not mesh.material_names else \
        mesh_parts(vertices, triangles, materials, mesh.material_names, given)
    dress = None if colours is None else coloured_skin(colours)
    if parts is not None:                  # eyes, teeth and mouth named by its materials
        given, triangles = {**parts.landmarks, **given}, parts.triangles
        dress = dress_for(parts, colours)
    face = user_face(path.stem, vertices, triangles, given, model, source=source, dress=dress)
    return dataclasses.replace(face, appearance=appearance)


_as_face = face          # for functions whose ``face`` parameter hides the function


def _terms(expression, model: Model) -> tuple[AUTerm, ...]:
    if isinstance(expression, str):
        return parse_facs(expression, model.aus)
    try:
        terms = tuple(expression)
    except TypeError:
        raise StructfaceError("an expression is a FACS string or a sequence of AUTerm values",
                              value=expression) from None
    return validate_terms(terms, model.aus)


def solve(expression, *, model: Model | None = None) -> tuple[RegionState, tuple, tuple, tuple]:
    """Resolve an event: (state, UAL actions, rejected actions, terms)."""
    model = model or load_model()
    terms = _terms(expression, model)
    state, actions, rejected = resolve_terms(terms, model, *face_frame(model))
    return state, actions, rejected, terms


SOLVERS = ("frames", "reference")


def pose(expression: str | Sequence[AUTerm], *, model: Model | None = None,
         strict: bool = False, face=None, solver: str = "frames") -> Pose:
    """Pose a face for a FACS event (``"0"`` is neutral).

    Without ``face`` only the region solve and the landmarks are computed; with a face (a
    built-in face's name, a mesh file or a Face, see ``face``) its mesh is deformed too, and
    the landmarks are its vertices. With ``strict=True`` an AU whose description predicates or
    mandatory clause fail on the result raises StructfaceError instead of being reported in
    ``checks``. The event is solved as one frame of the frames solver (``solve.frames``,
    compiled kernels); ``solver="reference"`` runs the paper's resolver and the NumPy
    deformation instead, the reference the tests hold the frames solver to: the same result
    within rounding, 30 times slower, but with nothing to compile (a single pose from a fresh
    install: the command line's ``pose``).
    """
    if solver not in SOLVERS:
        raise StructfaceError(f"the solver is {' or '.join(SOLVERS)}", value=solver)
    model = model or load_model()
    if face is not None:
        face = _as_face(face, model=model)
    terms = _terms(expression, model)
    homes, pivots = _homes_of(face, model)
    if solver == "frames":
        state, deformed = _posed_by_frames(terms, model, face, homes, pivots)
    else:
        state = resolve_terms(terms, model, homes, pivots)[0]
        deformed = None
        if face is not None:
            from structface.geometry.face import deform
            deformed = deform(face, state, model)
    result = Pose(model, terms, state, face, deformed)
    if strict:
        failed = [c for c in result.checks if not c.ok]
        if failed:
            raise StructfaceError("; ".join(_describe_failure(c) for c in failed),
                                  source="AU descriptions " + model.descriptions.source)
    return result


def _posed_by_frames(terms, model: Model, face, homes, pivots) -> tuple:
    """(state, deformed face or None) as one frame of the frames solver and the batch
    deformation."""
    from structface.solve.frames import solver_for

    solver = solver_for(model, homes, pivots)
    arrays = solver.solve(solver.intensities([terms], model.aus))
    state = solver.states(arrays)[0]
    if face is None:
        return state, None
    from structface.geometry.face import Deformed, deform_sequence
    one = deform_sequence(face, arrays, model)
    return state, Deformed(one.vertices[0], one.wrinkle[0], one.wrinkle_angle[0], one.shade[0])


def _homes_of(face, model: Model) -> tuple[dict, dict]:
    """The region homes and pivots a pose is solved about: the face's, else the model's."""
    if face is not None:
        return dict(face.homes), dict(face.pivots)
    return face_frame(model)


def _same_homes(a, b) -> bool:
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def animate(script, *, face=DEFAULT_FACE, fps: float = 30.0, model: Model | None = None):
    """An Animation of an AU script (an AUScript, or a script file: .json, OpenFace .csv, BML)
    on a face (a name, a mesh file or a Face; None for the region states alone) at ``fps``:
    keyframes resolved by the region solve; frames made, smoothed and in-betweened as they
    are asked for."""
    from structface.animate.animation import animate as make
    from structface.animate.script import AUScript

    model = model or load_model()
    if not isinstance(script, AUScript):
        script = load_script(script, model=model)[1]
    return make(script, model=model, face=None if face is None else _as_face(face, model=model),
                fps=fps)


def say(text: str | None = None, *, emotion: str = "neutral", rate: str = "normal",
        audio=None, textgrid=None, transcript: str | None = None, phones: str | None = None,
        seed: int = 0, pad: float | None = None, model: Model | None = None,
        voice: str = "en-us", recogniser: str | None = None):
    """(speech, script): ``text`` spoken by espeak-ng, or a recording (``audio``) with its
    ``textgrid`` or ``transcript``, or alone (its phones recognised offline), with an emotion
    (a name or a blend such as ``happiness:0.6+surprise:0.4``) and a rate (slow, normal,
    fast); the speech (an Utterance: its phones, words, samples) and the timed AU script the
    behaviour rules make of it, with ``pad`` seconds of rest before and after (default 0.8;
    the audio and times include them, and a recording begins ``pad`` seconds into the
    script); ``voice`` is
    espeak-ng's (``voices()``: de, fr, es, ...; other languages' phones shape the lips through
    the IPA table; a transcript is aligned in it). A recording alone is heard by
    ``recogniser``: "phones" (the default: PocketSphinx's phones checked by the acoustic
    classifier) or "acoustic" (the classifier alone, which knows no language). The viseme and
    behaviour tables are the model's."""
    import dataclasses
    import math

    from structface.behaviour.rules import script_for
    from structface.speech.utterance import DEFAULT_PAD_S, MAX_PAD_S, padded

    tables = (model or load_model()).tables
    pad = DEFAULT_PAD_S if pad is None else pad
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2 ** 63:
        raise StructfaceError("the seed is a whole number, 0 or more", value=seed)
    tables.emotion(emotion)              # refuses unknown emotions and bad blends first
    if isinstance(pad, bool) or not isinstance(pad, (int, float)) or not math.isfinite(pad) \
            or not 0.0 <= pad <= MAX_PAD_S:
        raise StructfaceError(f"the pad is seconds from 0 to {MAX_PAD_S:g}", value=pad)
    spoken = _utterance(text, audio, textgrid, transcript, emotion, rate, phones, tables, voice,
                        recogniser)
    speech = padded(spoken, pad, pad)
    name = str(audio) if audio else None
    script = script_for(speech, emotion=emotion, seed=seed, audio=name, tables=tables)
    if name:
        script = dataclasses.replace(script, audio_offset=float(pad))
    return speech, script


def voices() -> list[tuple[str, str, str]]:
    """espeak-ng's voices: (the name to pass as ``voice``, the language, its file)."""
    from structface.speech.espeak import voices as listed
    return listed()


def voice_variants() -> tuple[str, ...]:
    """espeak-ng's voice variants, each taken after a voice's name: ``en-us+f3``."""
    from structface.speech.espeak import variants
    return variants()


@dataclass(frozen=True)
class Sound:
    """A sound track: int16 samples at ``rate`` Hz (what the MP4 writer takes as ``audio``)."""

    audio: np.ndarray
    rate: int


def bml(path, *, emotion: str = "neutral", seed: int = 0, model: Model | None = None,
        audio=None):
    """(sound, script) of a BML file (AsapRealizer, Greta, SmartBody): its face, head and gaze
    behaviours, and its speech spoken by espeak-ng with the lips and behaviour rules of `say`
    (``emotion``), each at the time its sync references give; the sound is None where nothing
    is spoken. ``audio`` gives recordings of speeches: a path, for a file's one speech, or a
    mapping of speech ids to paths (the others are spoken by espeak-ng); a recorded speech's
    text is its transcript, aligned to the recording, and its marks fall on the recording's
    words. What is not shown is listed in warnings."""
    from structface.behaviour.rules import script_for
    from structface.exchange.bml import Spoken, read_document, script_from_bml
    from structface.speech import front

    model = model or load_model()
    tables = model.tables
    document = read_document(Path(path))
    recordings = _recordings_of(document, audio, path)

    def speak(text, marks, speech_id=None):
        if speech_id in recordings:
            utterance, times = front.from_transcript_marked(recordings[speech_id], text, marks)
        else:
            utterance, times = front.from_text_marked(
                text, marks, **_speaking(tables, emotion, "normal"), tables=tables)
        events = script_for(utterance, emotion=emotion, seed=seed, tables=tables).events
        return Spoken(utterance.duration, times, events, utterance)

    script, spoken = script_from_bml(document, model.aus, speak=speak, seed=seed)
    return _mixed(spoken, script.duration), script


def _recordings_of(document, audio, path) -> dict:
    """Speech id -> recording: ``audio`` a path for the document's one speech, or a mapping
    of ids (each one of its speeches) to paths."""
    if audio is None:
        return {}
    said = ", ".join(s.id for s in document.speeches) or "none"
    if not isinstance(audio, Mapping):
        if len(document.speeches) != 1:
            raise StructfaceError(
                f"a recording (audio) stands for a BML file's one speech; this file has "
                f"{len(document.speeches)} ({said}): give each as ID=FILE", source=str(path))
        return {document.speeches[0].id: Path(audio)}
    ids = {s.id for s in document.speeches}
    for speech_id in audio:
        if speech_id not in ids:
            raise StructfaceError(f"a recording names a speech the file does not have (it has "
                                  f"{said})", source=str(path), value=speech_id)
    return {k: Path(v) for k, v in audio.items()}


def _mixed(spoken: dict, duration: float) -> Sound | None:
    """The speeches' sounds, each from its start, in one track as long as the script, at the
    highest of their sample rates (recordings may differ)."""
    from structface.exchange.wav import resampled_int16

    if not spoken:
        return None
    rate = max(speech.utterance.rate for speech, _ in spoken.values())
    track = np.zeros(int(round(duration * rate)) + 1, dtype=np.int32)
    for speech, start in spoken.values():
        samples = resampled_int16(speech.utterance.audio, speech.utterance.rate,
                                  rate).astype(np.int32)
        at = int(round(start * rate))
        end = min(len(track), at + len(samples))
        track[at:end] += samples[:end - at]
    return Sound(np.clip(track, -32768, 32767).astype(np.int16), rate)


def load_script(path, *, model: Model | None = None, emotion: str = "neutral",
                tracker: Mapping | None = None, speech_audio=None):
    """(sound or None, AUScript) of a script file: BML speaks (``bml``; ``speech_audio``, a
    recording of its speech), the others are read; ``tracker`` holds a tracker CSV's options
    (OpenFace's ``on_lost``, ``face_id``, ``keep_time``, ``au_scale``; ARKit's
    ``keep_time``)."""
    from structface import exchange

    model = model or load_model()
    name = exchange.find(path, "script", mode="read").name
    if name == "bml":
        return bml(path, emotion=emotion, model=model, audio=speech_audio)
    # the tracker readers (OpenFace's CSV, ARKit's JSON through ours) take the options they use
    options = dict(tracker or {}) if name in ("openface", "script") else {}
    return None, exchange.read(path, "script", catalog=model.aus, **options)


def _speaking(tables, emotion: str, rate: str) -> dict:
    """espeak-ng's rate (words a minute), pitch and pitch range for an emotion's voice at a
    speech rate (slow, normal, fast)."""
    from structface.speech.espeak import RATES

    voice = tables.emotion(emotion)["voice"]
    return {"rate": int(round(RATES[rate] * voice["rate"])), "pitch": int(voice["pitch"]),
            "pitch_range": int(voice["range"])}


def _utterance(text, audio, textgrid, transcript, emotion: str, rate: str, phones, tables,
               voice_name: str = "en-us", recogniser: str | None = None):
    """The speech, from text or from a recording with its alignment."""
    import dataclasses

    from structface.speech import front
    from structface.speech.espeak import RATES

    if rate not in RATES:
        raise StructfaceError(f"the rate is {', '.join(RATES)}", value=rate)
    if recogniser is not None and (audio is None or textgrid is not None or
                                   transcript is not None):
        raise StructfaceError("a recogniser goes with a recording alone (audio without a "
                              "textgrid or transcript)")
    if audio is None:
        if textgrid is not None or transcript is not None:
            raise StructfaceError("a textgrid or transcript goes with a recording (audio)")
        if phones is not None:
            raise StructfaceError("a phone set (phones) goes with a textgrid")
        if text is None or not text.strip():
            raise StructfaceError("there is no text to say", value=text)
        spoken = front.from_text(text, **_speaking(tables, emotion, rate), tables=tables,
                                 voice=voice_name)
        if not spoken.words:
            raise StructfaceError("the text has no words to speak", value=text)
        return dataclasses.replace(spoken, speech_rate=rate)
    if text:
        raise StructfaceError("give text or a recording (audio), not both")
    if textgrid is not None and transcript is not None:
        raise StructfaceError("give a textgrid or a transcript, not both")
    if phones is not None and textgrid is None:
        raise StructfaceError("a phone set (phones) goes with a textgrid")
    if transcript is not None:
        return front.from_transcript(Path(audio), transcript, rate=rate, voice=voice_name)
    if textgrid is None:
        return front.from_audio(Path(audio), rate=rate, recogniser=recogniser or "phones",
                                tables=tables)              # its phones recognised
    return front.from_recording(Path(audio), Path(textgrid), rate=rate, phones=phones,
                                tables=tables)


def render(p: Pose, settings=None):
    """An sRGB image (h, w, 3) of a posed face (``pose(..., face=...)``)."""
    from structface.render import RenderSettings, get_renderer
    from structface.render.base import Scene

    if p.deformed is None:
        raise StructfaceError("rendering needs a face: pose(..., face=\"head-5000\")")
    from structface.geometry.face import creases

    mesh, d = p.face.mesh, p.deformed
    scene = Scene(d.vertices, mesh.triangles, mesh.colors, mesh.material, d.wrinkle,
                  d.wrinkle_angle, d.shade, mesh.cull_mask(), creases(p.face, p.model))
    return get_renderer().render(scene, settings or RenderSettings())


def surface(p: Pose, *, materials: bool = True):
    """The posed mesh as a file holds it (``exchange.Surface``): in the face's own frame and
    units (a user's mesh's; a built-in head's is the head frame, in mm)."""
    from structface.exchange import Surface

    if p.deformed is None:
        raise StructfaceError("a mesh needs a face: pose(..., face=\"head-5000\")")
    mesh = p.face.mesh
    vertices = p.face.own(p.deformed.vertices)
    return Surface(vertices, mesh.triangles, mesh.colors,
                   mesh.material if materials else None,
                   f"structface {p.facs} on {mesh.name}",
                   p.face.appearance if materials else None, p.face.frame is None)


def write(path, result, *, settings=None, **options) -> None:
    """Write ``result`` to ``path`` in the format its suffix names (``structface formats``):
    a Pose as an image (rendered with ``settings``) or a mesh (in its face's own frame and
    units); an Animation as a video (``settings``), glTF, or as its script's formats; an
    AUScript as a script format; an Utterance as audio. ``options`` go to the format (``fps``
    and ``catalog`` for AU curves, ``audio`` and ``frames`` for video)."""
    from structface import exchange
    from structface.animate.animation import Animation
    from structface.animate.script import AUScript

    if isinstance(result, Pose):
        chosen = exchange.find(path, ("still", "mesh"))
        value = render(result, settings) if chosen.kind == "still" else surface(result)
        chosen.write(Path(path), value, **options)
    elif isinstance(result, Animation):
        chosen = exchange.find(path, ("animation", "script"))
        if chosen.kind == "script":
            chosen.write(Path(path), result.script, **{"catalog": result.model.aus,
                                                       "fps": result.fps, **options})
        else:
            chosen.write(Path(path), result, settings=settings, **options)
    elif isinstance(result, AUScript):              # AU curves: the built-in catalogue, 30 fps
        exchange.write(path, result, "script", **{"catalog": load_model().aus, "fps": 30.0,
                                                  **options})
    else:
        exchange.write(path, result, "audio", **options)


def write_frames(folder, animation, suffix: str = ".obj", *, settings=None,
                 frames=None) -> None:
    """Each frame of ``animation`` a file in the new folder ``folder`` (made whole in a
    temporary sibling, then renamed): images (``suffix`` .png, rendered with ``settings``, or
    ``frames`` already rendered) or meshes (.obj, sharing one materials.mtl, or .ply; in the
    face's own frame and units)."""
    import shutil

    from structface import exchange
    from structface.atomic import temporary_path

    chosen = exchange.find(f"frame{suffix}", ("still", "mesh"))
    folder = Path(folder)
    temp = temporary_path(folder, folder=True)
    try:
        if chosen.kind == "still":
            from structface.render.frames import rendered_frames
            images = frames if frames is not None else rendered_frames(animation, settings)
            for i, image in enumerate(images):
                chosen.write(temp / f"frame_{i:05d}{suffix}", image)
        else:
            from structface.exchange import Surface
            mesh = animation.face.mesh
            for block in animation.blocks():
                for row, vertices in enumerate(block.vertices):
                    i = block.first + row
                    own = animation.face.own(vertices)
                    chosen.write(temp / f"frame_{i:05d}{suffix}", Surface(
                        own, mesh.triangles, mesh.colors, mesh.material,
                        f"structface frame {i} t={animation.times[i]:.3f}s",
                        animation.face.appearance, animation.face.frame is None),
                        library="materials.mtl")
        if folder.exists():
            folder.rmdir()
        temp.rename(folder)
    except StructfaceError as exc:
        shutil.rmtree(temp, ignore_errors=True)
        if exc.source and exc.source.startswith(str(temp)):      # said of the final folder
            raise StructfaceError(exc.reason, source=str(folder / Path(exc.source).name),
                                  line=exc.line, value=exc.value) from None
        raise
    except BaseException:
        shutil.rmtree(temp, ignore_errors=True)
        raise


def _describe_failure(check: Check) -> str:
    where = f"AU{check.au}" + (f" ({check.side})" if check.side else "")
    parts = []
    if check.violated:
        parts.append("predicates " + ", ".join(check.violated) + " do not hold")
    if not check.mandatory_met:
        parts.append("its mandatory clause is not met (too weak to be visible?)")
    return f"{where}: " + " and ".join(parts)


def _check(terms, state, model: Model) -> list[Check]:
    checks = []
    for term in terms:
        description = model.descriptions.get(term.au)
        if description is None or term.side == "U":
            continue
        if not description.sided:
            checks.append(check_au(description, None, state, model.regions))
            continue
        sides = {"L": ("left",), "R": ("right",)}.get(term.side, ("left", "right"))
        checks.extend(check_au(description, side, state, model.regions) for side in sides)
    return checks


def _landmarks(model: Model, state: RegionState, homes: dict, pivots: dict):
    from structface.geometry.face import head_pose

    names, points, binding, shares = _landmark_binding(model, homes)
    local = skin(points, binding, state, model.regions, pivots)
    return names, local, head_pose(local, shares, state, model, pivots)


_LANDMARK_BINDINGS: dict = {}


def _landmark_binding(model: Model, homes: dict) -> tuple:
    """The model's landmark points bound to their regions about ``homes``, with their shares of
    the head's pose (kept per model and homes: binding costs more than skinning)."""
    from structface.geometry.face import label_shares
    from structface.solve.frames import homes_key

    key = homes_key(model, homes)
    kept = _LANDMARK_BINDINGS.get(key)
    if kept is None or kept[0] is not model:
        names = model.landmarks.names
        points = model.landmarks.positions()
        regions = [landmark_region(model.landmarks.landmarks[n], model.regions.regions)
                   for n in names]
        binding = bind_points(points, regions, model.regions, homes)
        labels = np.array([model.regions.names.index(r) for r in regions])
        kept = (model, (names, points, binding, label_shares(labels, model)))
        if len(_LANDMARK_BINDINGS) > 8:
            _LANDMARK_BINDINGS.clear()
        _LANDMARK_BINDINGS[key] = kept
    return kept[1]


def _num(value: float) -> float:
    value = round(float(value), 4)
    return 0.0 if value == 0 else value


def _vec(values) -> list[float]:
    return [_num(v) for v in values]


def pose_to_json(p: Pose) -> dict:
    """The JSON form printed by ``structface pose --json``."""
    model, state = p.model, p.state
    regions = model.regions.regions
    out = {
        "structface": __version__,
        "expression": p.facs,
        "aus": [{"au": t.au, "side": t.side, "intensity": _num(t.intensity(model.aus)),
                 "letter": t.letter or (model.aus.letter_for(t.value) if t.value is not None
                                        else None),
                 "name": model.aus.aus[t.au].name} for t in p.terms],
        "units": "mm",
        "frame": FRAME,
        "regions": {n: _vec(state.displacement[i]) for i, n in enumerate(state.names)},
        "wrinkles": {n: _num(state.wrinkle[i]) for i, n in enumerate(state.names)
                     if regions[n].wrinkle_capacity > 0},
        "lines": {n: _num(state.line[i]) for i, n in enumerate(state.names)
                  if regions[n].line_capacity > 0},
        "furrows": {n: _num(state.furrow[i]) for i, n in enumerate(state.names)
                    if regions[n].is_furrow},
        "rigid": {n: {"rotation_deg": _vec(state.rotation[i]),
                      "translation_mm": _vec(state.translation[i])}
                  for i, n in enumerate(state.names) if regions[n].is_rigid},
        "landmarks": {"ibug68": [_vec(v) for v in p.ibug68],
                      **{n: _vec(v) for n, v in p.landmarks.items()}},
        "checks": [{"au": c.au, "side": c.side, "present": list(c.present),
                    "violated": list(c.violated), "mandatory_met": c.mandatory_met, "ok": c.ok}
                   for c in p.checks],
        "clipped": [n for i, n in enumerate(state.names) if state.clipped[i]],
        "rejected": [{"region": r.region, "action": r.action, "macro": r.source,
                      "reason": r.reason} for r in p.rejected],
    }
    return out
