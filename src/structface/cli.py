"""The structface command line: parses, validates, wires. The library does the work.

Exit codes: 0 success; 1 bad input (a data file, FACS string or path the user gave); 2 wrong usage
(unknown option, missing argument); 3 an AU failed its description check under ``--strict``.
"""

from __future__ import annotations

import contextlib
import json
import shutil
import sys
import warnings
from pathlib import Path
from typing import Optional

import typer

from structface import __version__
from structface.errors import StructfaceError

EXIT_INPUT = 1
EXIT_STRICT = 3
EXIT_ITEMS_FAILED = 4

app = typer.Typer(
    name="structface",
    help="Structure-based animation of the human face (after Platt et al., 1991).\n\n"
         "Examples:\n\n"
         "  structface pose 1+2+5B+26 --json\n\n"
         "  structface pose R12A+L14 --json --regions my_regions.yaml\n\n"
         "  structface export-data my-model/",
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
)

RegionsOpt = typer.Option(None, "--regions", help="Region database (YAML) to use instead of the "
                          "built-in one.", dir_okay=False)
ActionsOpt = typer.Option(None, "--actions", help="Action macro file to use instead of the "
                          "built-in one.", dir_okay=False)
DescriptionsOpt = typer.Option(None, "--descriptions", help="AU description file (paper Figure 7 "
                               "format).", dir_okay=False)
AusOpt = typer.Option(None, "--aus", help="AU catalogue (YAML).", dir_okay=False)
LandmarksOpt = typer.Option(None, "--landmarks", help="Landmark catalogue (YAML).", dir_okay=False)
VisemesOpt = typer.Option(None, "--visemes", help="Viseme table (YAML) to use instead of the "
                          "built-in one.", dir_okay=False)
BehaviourOpt = typer.Option(None, "--behaviour", help="Behaviour table (YAML) to use instead "
                            "of the built-in one.", dir_okay=False)


def _version(value: bool):
    if value:
        typer.echo(f"structface {__version__}")
        raise typer.Exit()


@app.callback()
def main_options(version: bool = typer.Option(False, "--version", callback=_version,
                                              is_eager=True, help="Print the version and exit.")):
    """structface command line."""


def _model(regions, actions, descriptions, aus, landmarks, visemes=None, behaviour=None):
    from structface.model.bundle import load_model
    return load_model(regions=regions, actions=actions, descriptions=descriptions, aus=aus,
                      landmarks=landmarks, visemes=visemes, behaviour=behaviour)


FaceOpt = typer.Option(None, "--face", help="A built-in face (see `structface faces`) or a mesh "
                       "file (.obj, .ply, .glb) with a landmark file.")
FaceLandmarksOpt = typer.Option(None, "--face-landmarks", help="Landmark file (JSON) for a --face "
                                "mesh; default: MESH.landmarks.json beside it.", dir_okay=False)


ViewOpt = typer.Option("front", "--view", help="front, three-quarter or profile (images).")
SizeOpt = typer.Option("512x512", "--size", help="Image size WIDTHxHEIGHT.")
BackgroundOpt = typer.Option("eef0f2", "--background", help="Background colour, hex.")
QuietOpt = typer.Option(False, "--quiet", "-q", help="No progress bar.")


def _size(text: str) -> tuple[int, int]:
    try:
        w, _, h = text.lower().partition("x")
        width, height = int(w), int(h or w)
    except ValueError:
        raise StructfaceError("--size is WIDTHxHEIGHT or one number, e.g. 512x512",
                              value=text) from None
    return width, height


def _settings(size: str, view: str, background: str, chosen=None):
    """Render settings from the options, checked (and by the output's format, if it has a
    check: an MP4's size must be even)."""
    from structface.render import RenderSettings

    width, height = _size(size)
    settings = RenderSettings(width=width, height=height, view=view,
                              background=_background(background)).checked()
    if chosen is not None and chosen.check is not None:
        chosen.check(settings)
    return settings


def _background(text: str) -> tuple[float, float, float]:
    value = text.strip().lstrip("#")
    if len(value) != 6 or any(c not in "0123456789abcdefABCDEF" for c in value):
        raise StructfaceError("--background is a hex colour such as eef0f2", value=text)
    return tuple(int(value[i:i + 2], 16) / 255.0 for i in (0, 2, 4))


@app.command()
def faces(as_json: bool = typer.Option(False, "--json", help="Print a JSON list."),
          all_sets: bool = typer.Option(False, "--all", help="Also the coarse point sets "
                                        "(head-400, head-1200) of the paper's 400 -> 1,200 "
                                        "swap.")):
    """List the built-in faces with their point and triangle counts.

    Example:

      structface faces --json
    """
    from structface.geometry.faces import describe_faces

    listing = describe_faces(point_sets=all_sets)
    if as_json:
        typer.echo(json.dumps([{k: f[k] for k in ("name", "points", "triangles", "point_set")}
                               for f in listing], indent=1))
        return
    for f in listing:
        mark = "  (default)" if f["default"] else "  (point set, not a face to look at)" \
            if f["point_set"] else ""
        typer.echo(f"{f['name']:<13} {f['points']:>7} points {f['triangles']:>7} triangles{mark}")


@app.command()
def formats(as_json: bool = typer.Option(False, "--json", help="Print a JSON list.")):
    """List the file formats structface reads and writes, by suffix (an output's suffix picks
    its format).

    Example:

      structface formats
    """
    from structface import exchange

    listing = [{"name": f.name, "suffixes": list(f.suffixes), "kind": f.kind,
                "read": f.read is not None, "write": f.write is not None,
                "description": f.description}
               for f in sorted(exchange.formats(), key=lambda f: exchange.KINDS.index(f.kind))]
    if as_json:
        typer.echo(json.dumps(listing, indent=1))
        return
    for f in listing:
        modes = "/".join(m for m in ("read", "write") if f[m])
        typer.echo(f"{' '.join(f['suffixes']):<16} {f['kind']:<10} {modes:<11} "
                   f"{f['description']}")


@app.command()
def pose(
    expression: str = typer.Argument(..., help="A FACS event, e.g. 1+2+5B+26, R12A+L14, 12@0.4, "
                                     "or 0 for neutral."),
    as_json: bool = typer.Option(False, "--json", help="Print the full result as JSON."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Write the posed face: "
                                          "an image (.png) or a mesh (.obj, .ply); see "
                                          "`structface formats`.", dir_okay=False),
    face: Optional[str] = FaceOpt,
    face_landmarks: Optional[Path] = FaceLandmarksOpt,
    view: str = ViewOpt,
    size: str = SizeOpt,
    background: str = BackgroundOpt,
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing but errors (with -o)."),
    strict: bool = typer.Option(False, "--strict", help="Fail (exit 3) when an AU's description "
                                "predicates or mandatory clause do not hold."),
    regions: Optional[Path] = RegionsOpt,
    actions: Optional[Path] = ActionsOpt,
    descriptions: Optional[Path] = DescriptionsOpt,
    aus: Optional[Path] = AusOpt,
    landmarks: Optional[Path] = LandmarksOpt,
):
    """Pose the face for a FACS event and report region displacements and landmarks.

    Examples:

      structface pose 1+2+5B+26 --json

      structface pose 6+12+25 --json | jq '.regions["left-lip-corner"]'
    """
    from structface import api

    settings = chosen = None
    if output is not None:
        from structface import exchange
        chosen = exchange.output(output, ("still", "mesh"))
        if chosen.renders:
            settings = _settings(size, view, background, chosen)
    model = _model(regions, actions, descriptions, aus, landmarks)
    from structface import firstrun
    from structface.geometry.faces import STILL_FACE, get_face
    from structface.model.facs import parse_facs

    terms = parse_facs(expression, model.aus)     # mistakes first, before anything is prepared
    if face is None and settings is not None:
        face = STILL_FACE                        # stills get the fine head; meshes the default
    meshed = face is not None or output is not None
    the_face = _user_face(face, model, face_landmarks) if meshed else None
    groups = ((firstrun.POSE,) if meshed else ()) + \
        ((firstrun.RENDER,) if settings is not None else ())
    with _preparing(face, *groups, quiet=quiet, head=meshed and the_face is None):
        if meshed and the_face is None:
            the_face = get_face(face, model, face_landmarks)
        result = api.pose(terms, model=model, face=the_face)
        if output is not None:
            api.write(output, result, settings=settings)
    failed = [c for c in result.checks if not c.ok]
    if as_json:
        typer.echo(json.dumps(result.to_json(), indent=1))
    elif output is not None:
        _done(output, quiet)
    else:
        _print_summary(result)
    for term in result.terms:
        if term.side == "U" and not quiet:
            typer.echo(f"warning: U{term.au}: one side, unspecified: parsed, not applied "
                       f"(write L{term.au} or R{term.au} to move it)", err=True)
    for check in failed:
        if not quiet:
            typer.echo(f"warning: {api._describe_failure(check)}", err=True)
    if strict and failed:
        raise typer.Exit(EXIT_STRICT)


def _print_summary(result) -> None:
    from rich.console import Console
    from rich.table import Table

    import numpy as np

    console = Console()
    model = result.model
    table = Table(title=f"structface pose {result.facs}", show_lines=False)
    for column in ("region", "dx", "dy", "dz", "|d| mm"):
        table.add_column(column, justify="right" if column != "region" else "left")
    state = result.state
    moved = [(n, state.displacement[i]) for i, n in enumerate(state.names)
             if np.linalg.norm(state.displacement[i]) >= 0.05]
    for name, d in sorted(moved, key=lambda item: -np.linalg.norm(item[1])):
        table.add_row(name, *(f"{v:+.2f}" for v in d), f"{np.linalg.norm(d):.2f}")
    console.print(table)
    furrows = {n: state.furrow[i] for i, n in enumerate(state.names) if abs(state.furrow[i]) > 0.05}
    if furrows:
        console.print("furrows (mm deeper): " + ", ".join(f"{n} {v:+.2f}" for n, v in furrows.items()))
    rigid = {n: state.rotation[i] for i, n in enumerate(state.names)
             if model.regions.regions[n].is_rigid and np.abs(state.rotation[i]).max() > 0.01}
    if rigid:
        console.print("rotations (deg about x, y, z): " + ", ".join(
            f"{n} [{', '.join(f'{v:+.1f}' for v in r)}]" for n, r in rigid.items()))
    if not moved:
        console.print("neutral face: no region moves")


@app.command()
def animate(
    script: Path = typer.Argument(..., help="An AU script (.json), OpenFace CSV (.csv) or BML "
                                  "(.xml, .bml).", dir_okay=False),
    output: Path = typer.Option(..., "-o", "--output", help="out.mp4, out.glb, or a script "
                                "format (.json, .csv AU curves, .tsv and .rhubarb.json mouth "
                                "cues; `structface formats`), or a folder (a name without a "
                                "suffix) for frames (see --frames)."),
    fps: float = typer.Option(30.0, "--fps", help="Frames per second."),
    face: Optional[str] = FaceOpt,
    face_landmarks: Optional[Path] = FaceLandmarksOpt,
    frames_format: str = typer.Option("obj", "--frames", help="Frame files for a folder output: "
                                      "obj, ply or png."),
    view: str = ViewOpt,
    size: str = SizeOpt,
    background: str = BackgroundOpt,
    audio: Optional[Path] = typer.Option(None, "--audio", help="Audio for the MP4 (default: the "
                                         "script's `audio`).", dir_okay=False),
    quiet: bool = QuietOpt,
    regions: Optional[Path] = RegionsOpt,
    actions: Optional[Path] = ActionsOpt,
    descriptions: Optional[Path] = DescriptionsOpt,
    aus: Optional[Path] = AusOpt,
    landmarks: Optional[Path] = LandmarksOpt,
):
    """Animate an AU script: keyframes resolved by the region solve, smoothed, in-betweened.

    Examples:

      structface animate smile.json -o smile.mp4 --fps 30 --size 640x640

      structface animate smile.json -o smile.glb --face head-30000

      structface animate openface.csv -o frames/ --frames png
    """
    from structface import api, exchange
    from structface.exchange.video import check_fps

    check_fps(fps)
    folder = not output.suffix
    if folder:
        kinds = [s[1:] for s in exchange.suffixes(("still", "mesh"))]
        if frames_format.lower() not in kinds:
            raise StructfaceError(f"--frames is {', '.join(kinds)}", value=frames_format)
        chosen = exchange.find(f"frame.{frames_format}", ("still", "mesh"))
        if output.exists() and (not output.is_dir() or any(output.iterdir())):
            raise StructfaceError("the output folder must be new or empty", source=str(output))
        if not output.parent.is_dir():
            raise StructfaceError("the output's parent folder does not exist",
                                  source=str(output.parent))
    else:
        chosen = exchange.output(output, ("animation", "script"))
    settings = _settings(size, view, background, chosen) if chosen.renders else None
    model = _model(regions, actions, descriptions, aus, landmarks)
    the_script = exchange.read(script, "script", catalog=model.aus)
    if chosen.kind == "script":
        api.write(output, the_script, catalog=model.aus, fps=fps)
        _done(output, quiet)
        return
    if audio is None and the_script.audio and chosen.sound:
        audio = (script.parent / the_script.audio)
    animation = _animated(the_script, face, face_landmarks, model, fps,
                                 rendering=settings is not None, video=chosen.sound,
                                 quiet=quiet)
    if folder:
        _write_frames(animation, output, chosen, settings, quiet)
    else:
        frames = _rendered(animation, settings, quiet) if settings is not None else None
        api.write(output, animation, settings=settings, frames=frames, audio=audio,
                  audio_offset=the_script.audio_offset)
    _done(output, quiet)


def _animated(script, face, landmarks, model, fps: float, *, rendering: bool, video: bool,
              quiet: bool):
    """The animation of ``script`` on ``face``, a first run announced."""
    from structface import firstrun
    from structface.animate.animation import animate
    from structface.geometry.faces import get_face

    the_face = _user_face(face, model, landmarks)
    groups = (firstrun.POSE, firstrun.ANIMATE) + ((firstrun.RENDER,) if rendering else ()) + \
        ((firstrun.VIDEO,) if video else ())
    with _preparing(face, *groups, quiet=quiet, head=the_face is None):
        if the_face is None:
            the_face = get_face(face, model, landmarks)
        animation = animate(script, model=model, face=the_face, fps=fps)
        animation.span(0, 1)                 # the solve and skinning kernels, before the bar
    return animation


def _user_face(face, model, landmarks):
    """A user's mesh, loaded (and checked) before anything is prepared; None for a built-in
    head, which ``_preparing`` announces."""
    from structface import api
    from structface.geometry.faces import face_names, get_face
    if face is None or face in face_names():
        if landmarks is not None:
            get_face(face, model, landmarks)          # refuses --face-landmarks for a head
        return None
    return api.face(face, landmarks=landmarks, model=model)


@contextlib.contextmanager
def _preparing(face, *groups, quiet: bool, head: bool = True):
    """Say what a first run prepares (one line on stderr) and, on a terminal, keep a spinner
    with the time going while it does; nothing on later runs."""
    from structface.firstrun import notice

    line = None if quiet else notice(face if isinstance(face, str) else None, *groups,
                                     head=head)
    if line is None:
        yield
        return
    typer.echo(line, err=True)
    if not sys.stderr.isatty():
        yield
        return
    from rich.console import Console

    with Console(stderr=True).status(line):
        yield


def _done(output: Path, quiet: bool) -> None:
    if not quiet:
        typer.echo(f"wrote {output}")


def _rendered(animation, settings, quiet: bool):
    from structface.render.frames import rendered_frames

    frames = rendered_frames(animation, settings)
    if quiet or not sys.stderr.isatty():          # nor rich's import (0.05 s)
        yield from frames
        return
    from rich.progress import Progress

    from structface.firstrun import RENDER, kernels_to_compile

    first = "preparing the renderer (once)" if kernels_to_compile(RENDER) else "rendering"
    with Progress(transient=True) as progress:
        task = progress.add_task(first, total=animation.frames)
        for image in frames:
            yield image
            progress.update(task, advance=1, description="rendering")


def _write_frames(animation, output: Path, chosen, settings, quiet: bool) -> None:
    from structface import api
    frames = _rendered(animation, settings, quiet) if chosen.renders else None
    api.write_frames(output, animation, chosen.suffixes[0], settings=settings, frames=frames)


@app.command()
def say(
    text: Optional[str] = typer.Argument(None, help="What to say (or use --audio)."),
    output: Path = typer.Option(..., "-o", "--output", help="out.mp4 (video with the speech), "
                                "out.glb, out.wav (the speech), or a script format (.json the "
                                "AU script, .csv, .tsv, .rhubarb.json; `structface formats`)."),
    emotion: str = typer.Option("neutral", "--emotion", help="An emotion of the behaviour "
                                "table (neutral, happiness, sadness, fear, anger, surprise, "
                                "disgust), with a weight (sadness:0.4) or a blend such as "
                                "happiness:0.6+surprise:0.4 (weights 0-1)."),
    rate: str = typer.Option("normal", "--rate", help="slow, normal or fast."),
    audio: Optional[Path] = typer.Option(None, "--audio", help="A recording (16-bit PCM WAV).",
                                         dir_okay=False),
    textgrid: Optional[Path] = typer.Option(None, "--textgrid", help="Its Praat TextGrid with "
                                            "words and phones tiers.", dir_okay=False),
    transcript: Optional[str] = typer.Option(None, "--transcript", help="Its transcript."),
    phones: Optional[str] = typer.Option(None, "--phones", help="The TextGrid's phone set: "
                                         "arpabet, ipa, xsampa or espeak (default: detected "
                                         "from its labels)."),
    script_out: Optional[Path] = typer.Option(None, "--script-out", help="Also write the AU "
                                              "script (.json, or another script format).",
                                              dir_okay=False),
    seed: int = typer.Option(0, "--seed", help="Seed for blinks and head motion."),
    pad: Optional[float] = typer.Option(None, "--pad", help="Seconds of stillness before and "
                                        "after the speech, so the clip starts and ends at "
                                        "rest (default 0.8: the mouth closes, the "
                                        "phrase-end blink finishes and the face settles)."),
    fps: float = typer.Option(30.0, "--fps"),
    face: Optional[str] = FaceOpt,
    face_landmarks: Optional[Path] = FaceLandmarksOpt,
    view: str = ViewOpt,
    size: str = SizeOpt,
    background: str = BackgroundOpt,
    quiet: bool = QuietOpt,
    visemes: Optional[Path] = VisemesOpt,
    behaviour: Optional[Path] = BehaviourOpt,
):
    """Say an utterance with an emotion: speech, a timed AU script from the behaviour rules, and
    the talking face with the sound in sync.

    Examples:

      structface say "Julia prefers popcorn." --emotion happiness --rate slow -o julia.mp4

      structface say --audio x.wav --textgrid x.TextGrid -o x.mp4 --script-out x.json

      structface say --audio x.wav --transcript "Julia prefers popcorn." -o x.mp4
    """
    import tempfile

    from structface import api, exchange
    from structface.exchange.video import check_fps

    chosen = exchange.output(output, ("animation", "script", "audio"))
    if script_out is not None:
        exchange.output(script_out, "script")
    check_fps(fps)
    settings = _settings(size, view, background, chosen) if chosen.renders else None
    model = _model(None, None, None, None, None, visemes, behaviour)
    utterance, script = api.say(text, audio=audio, textgrid=textgrid, transcript=transcript,
                                phones=phones, emotion=emotion, rate=rate, seed=seed, pad=pad,
                                model=model)
    if script_out is not None:
        api.write(script_out, script, catalog=model.aus, fps=fps)
    if chosen.kind != "animation":
        api.write(output, script if chosen.kind == "script" else utterance, catalog=model.aus,
                  fps=fps)
        _done(output, quiet)
        return
    animation = _animated(script, face, face_landmarks, model, fps,
                                 rendering=settings is not None, video=chosen.sound,
                                 quiet=quiet)
    if chosen.sound:
        with tempfile.TemporaryDirectory() as folder:
            sound = Path(folder) / "speech.wav"          # the speech with its lead-in and tail
            api.write(sound, utterance)
            frames = _rendered(animation, settings, quiet) if settings is not None else None
            api.write(output, animation, settings=settings, frames=frames,
                      audio=sound)
    else:
        api.write(output, animation, settings=settings)
        sound = output.with_suffix(".wav")
        if audio is not None and sound.resolve() == Path(audio).resolve():
            sound = output.with_suffix(".speech.wav")       # never over the recording
        api.write(sound, utterance)
        if not quiet:
            typer.echo(f"wrote {sound} ({output.suffix} has no audio track: play it beside "
                       f"{output.name})")
    _done(output, quiet)


@app.command()
def serve(
    host: str = typer.Option("127.0.0.1", "--host", help="Address to bind (local only by "
                             "default; 0.0.0.0 exposes the studio to your network)."),
    port: int = typer.Option(8765, "--port", help="Port."),
    output: Optional[Path] = typer.Option(None, "--output", help="Folder for downloads (default: "
                                          "a new temporary folder).", file_okay=False),
):
    """Start the local web studio and print its address.

    Example:

      structface serve --port 8765
    """
    if not 1 <= port <= 65535:
        raise StructfaceError("--port must be 1-65535", value=port)
    from structface import firstrun
    from structface.studio.server import serve as run_server
    line = firstrun.notice(None, firstrun.POSE, firstrun.ANIMATE, firstrun.RENDER)
    if line:
        typer.echo(line.replace("later runs start in seconds", "the page's first pose and "
                                "animation wait for it"), err=True)
    run_server(host, port, output=output,
               ready=lambda url: typer.echo(f"structface studio: {url}", nl=True) or sys.stdout.flush())


@app.command()
def batch(
    spec: Path = typer.Argument(..., help="The batch spec (YAML: faces, expressions, "
                                "intensities, views, sizes, formats).", dir_okay=False),
    output: Path = typer.Option(..., "-o", "--output", help="Folder for the files, the "
                                "manifest (CSV and JSON) and the contact sheet.", file_okay=False),
    workers: Optional[int] = typer.Option(None, "--workers", help="Local worker processes "
                                          "(default: one per core)."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="A Dask scheduler, "
                                            "tcp://HOST:PORT, to run the items on."),
    retries: int = typer.Option(1, "--retries", help="Tries again for an item that fails."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar or summary."),
):
    """Make a stimulus set: every combination (or listed item) of a spec, as files with a
    manifest saying exactly what each shows. A second run skips what is already complete.

    Examples:

      structface batch examples/stimuli.yaml -o stimuli/

      structface batch stimuli.yaml -o /shared/stimuli --scheduler tcp://10.0.0.5:8786
    """
    from rich.progress import Progress

    from structface.batch.runner import run_batch
    from structface.batch.spec import load_spec

    if workers is not None and not 1 <= workers <= 256:
        raise StructfaceError("--workers must be 1-256", value=workers)
    if not 0 <= retries <= 10:
        raise StructfaceError("--retries must be 0-10", value=retries)
    if scheduler is not None and not scheduler.startswith(("tcp://", "tls://", "inproc://")):
        raise StructfaceError("--scheduler is an address such as tcp://HOST:8786",
                              value=scheduler)
    if output.exists() and not output.is_dir():
        raise StructfaceError("the output must be a folder", source=str(output))
    if not output.parent.is_dir():
        raise StructfaceError("the output's parent folder does not exist",
                              source=str(output.parent))
    the_spec = load_spec(spec)
    with Progress(transient=True, disable=quiet or not sys.stderr.isatty()) as bar:
        task = bar.add_task("batch", total=len(the_spec.items))
        outcome = run_batch(the_spec, output, workers=workers, scheduler=scheduler,
                            retries=retries, progress=lambda done, _: bar.update(task,
                                                                                 completed=done))
    if not quiet:
        typer.echo(f"{output}: {outcome.made} made, {outcome.skipped} already complete, "
                   f"{outcome.failed} failed; manifest.csv, manifest.json, contact-sheet.png")
    for row in outcome.rows:
        if row["status"] != "ok":
            typer.echo(f"failed: {row['file']}: {row['error']}", err=True)
    if outcome.failed:
        raise typer.Exit(EXIT_ITEMS_FAILED)


@app.command("export-data")
def export_data(
    folder: Path = typer.Argument(..., help="Folder to write the built-in data files into."),
    force: bool = typer.Option(False, "--force", help="Overwrite files that already exist."),
):
    """Write the built-in data files to FOLDER (regions, actions, AU descriptions and catalogue,
    landmarks, visemes, behaviour), to edit and pass back with --regions, --actions,
    --descriptions, --aus, --landmarks, --visemes and --behaviour."""
    from structface.model.bundle import DATA_FILES
    from structface.model.landmarks import default_path

    if folder.exists() and not folder.is_dir():
        raise StructfaceError("exists and is not a folder", source=str(folder))
    clashes = [name for name in DATA_FILES if (folder / name).exists()]
    if clashes and not force:
        raise StructfaceError("would overwrite " + ", ".join(clashes) + " (use --force)",
                              source=str(folder))
    folder.mkdir(parents=True, exist_ok=True)
    for name in DATA_FILES:
        shutil.copyfile(default_path(name), folder / name)
        typer.echo(str(folder / name))


def _one_line_summaries() -> None:
    """Each command's summary in `structface --help` is its docstring's first paragraph as one
    line: typer's rich help keeps the docstring's line breaks there ("and" / "the talking
    face ...")."""
    import inspect

    for info in app.registered_commands:
        if info.short_help is None and info.callback is not None and info.callback.__doc__:
            first = inspect.cleandoc(info.callback.__doc__).split("\n\n")[0]
            info.short_help = " ".join(first.split())


_one_line_summaries()


_default_showwarning = warnings.showwarning


def _print_warning(message, category, filename, lineno, file=None, line=None):
    """StructfaceWarnings as one ``warning:`` line each; others as Python prints them."""
    from structface.errors import StructfaceWarning

    if issubclass(category, StructfaceWarning):
        typer.echo(f"warning: {message}", err=True)
    else:
        _default_showwarning(message, category, filename, lineno, file, line)


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; user mistakes print one line to stderr and exit non-zero, never a traceback."""
    with warnings.catch_warnings():
        warnings.showwarning = _print_warning
        return _run(argv)


def _run(argv: list[str] | None) -> int:
    try:
        result = app(args=argv, standalone_mode=False)
        if isinstance(result, int):
            return result
    except StructfaceError as exc:
        typer.echo(f"error: {exc}", err=True)
        return EXIT_INPUT
    except typer.Exit as exc:
        return exc.exit_code
    except (typer.Abort, KeyboardInterrupt):
        typer.echo("interrupted; no output was written", err=True)
        return 130
    except Exception as exc:  # usage errors of (typer's own copy of) click
        if hasattr(exc, "show") and isinstance(getattr(exc, "exit_code", None), int):
            exc.show()
            return exc.exit_code
        raise
    return 0


def entry() -> None:
    import gc
    import signal

    # the collector's default pace (a collection every 700 net allocations) suits programs of
    # short-lived objects; a command is mostly the imports of numba and scipy, which live to
    # the end: `say` ran 366 collections at that pace (0.13 s). Less often, not never.
    gc.set_threshold(50_000, 20, 100)

    def stop(signum, _frame):          # unwind, so that temporary outputs are removed
        raise SystemExit(128 + signum)

    signal.signal(signal.SIGTERM, stop)
    if hasattr(signal, "SIGHUP"):
        signal.signal(signal.SIGHUP, stop)
    code = main()
    # the interpreter's last collections walk every object numba made (0.1-0.2 s here);
    # nothing needs finalising then, so spare them
    gc.freeze()
    sys.exit(code)
