"""What the commands share: their common options, the parsing of option values, and the
printing around long work (a first run's notice, a progress bar)."""

from __future__ import annotations

import contextlib
import sys
from pathlib import Path
from typing import Optional

import typer

from structface.errors import StructfaceError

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


DATA_FILE_OPTIONS = {"regions": RegionsOpt, "actions": ActionsOpt,
                     "descriptions": DescriptionsOpt, "aus": AusOpt, "landmarks": LandmarksOpt}


def with_data_files(command):
    """The command also takes --regions, --actions, --descriptions, --aus and --landmarks (the
    model's own data files), handed to it together as ``files``."""
    import functools
    import inspect

    signature = inspect.signature(command)
    kept = [p for p in signature.parameters.values() if p.name != "files"]
    added = [inspect.Parameter(name, inspect.Parameter.POSITIONAL_OR_KEYWORD, default=option,
                               annotation=Optional[Path])
             for name, option in DATA_FILE_OPTIONS.items()]

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        files = {name: kwargs.pop(name, None) for name in DATA_FILE_OPTIONS}
        return command(*args, files=files, **kwargs)

    wrapper.__signature__ = signature.replace(parameters=kept + added)
    wrapper.__annotations__ = {**{k: v for k, v in command.__annotations__.items()
                                  if k != "files"},
                               **{name: Optional[Path] for name in DATA_FILE_OPTIONS}}
    return wrapper


def data_model(regions, actions, descriptions, aus, landmarks, visemes=None, behaviour=None):
    from structface.model.load import load_model
    return load_model(regions=regions, actions=actions, descriptions=descriptions, aus=aus,
                      landmarks=landmarks, visemes=visemes, behaviour=behaviour)


# the default face is named in the help by hand: importing it would load the head generator
# (NumPy) for `--help` and `--version` (tests/cli/test_tools.py holds the two to one name)
FaceOpt = typer.Option(None, "--face", help="A built-in face (see `structface faces`; default "
                       "person, the scan head) or a mesh file (.obj, .ply, .glb) with a "
                       "landmark file.")
FaceLandmarksOpt = typer.Option(None, "--face-landmarks", help="Landmark file (JSON) for a --face "
                                "mesh; default: MESH.landmarks.json beside it.", dir_okay=False)


ViewOpt = typer.Option("front", "--view", help="front, three-quarter or profile (images).")
SizeOpt = typer.Option("512x512", "--size", help="Image size WIDTHxHEIGHT.")
BackgroundOpt = typer.Option("eef0f2", "--background", help="Background colour, hex.")
QuietOpt = typer.Option(False, "--quiet", "-q", help="No progress bar.")


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, _, h = text.lower().partition("x")
        width, height = int(w), int(h or w)
    except ValueError:
        raise StructfaceError("--size is WIDTHxHEIGHT or one number, e.g. 512x512",
                              value=text) from None
    return width, height


def render_settings(size: str, view: str, background: str, chosen=None):
    """Render settings from the options, checked (and by the output's format, if it has a
    check: an MP4's size must be even)."""
    from structface.render import RenderSettings

    width, height = parse_size(size)
    settings = RenderSettings(width=width, height=height, view=view,
                              background=parse_background(background)).checked()
    if chosen is not None and chosen.check is not None:
        chosen.check(settings)
    return settings


def parse_background(text: str) -> tuple[float, float, float]:
    value = text.strip().lstrip("#")
    if len(value) != 6 or any(c not in "0123456789abcdefABCDEF" for c in value):
        raise StructfaceError("--background is a hex colour such as eef0f2", value=text)
    return tuple(int(value[i:i + 2], 16) / 255.0 for i in (0, 2, 4))


def animated(script, face, landmarks, model, fps: float, *, rendering: bool, video: bool,
              quiet: bool):
    """The animation of ``script`` on ``face``, a first run announced."""
    from structface import firstrun
    from structface.animate.animation import animate
    from structface.geometry.builtin import get_face

    the_face = user_face(face, model, landmarks)
    groups = (firstrun.POSE, firstrun.ANIMATE) + ((firstrun.RENDER,) if rendering else ()) + \
        ((firstrun.VIDEO,) if video else ())
    with preparing(face, *groups, quiet=quiet, head=the_face is None):
        if the_face is None:
            the_face = get_face(face, model, landmarks)
        animation = animate(script, model=model, face=the_face, fps=fps)
        animation.span(0, 1)                 # the solve and skinning kernels, before the bar
    return animation


def user_face(face, model, landmarks):
    """A user's mesh, loaded (and checked) before anything is prepared; None for a built-in
    head, which ``_preparing`` announces."""
    from structface import api
    from structface.geometry.builtin import get_face, is_builtin
    if face is None or is_builtin(face):
        if landmarks is not None:
            get_face(face, model, landmarks)          # refuses --face-landmarks for a head
        return None
    return api.face(face, landmarks=landmarks, model=model)


@contextlib.contextmanager
def preparing(face, *groups, quiet: bool, head: bool = True):
    """Say what a first run prepares (one line on stderr) and, on a terminal, keep a spinner
    with the time going while it does; nothing on later runs."""
    from structface.firstrun import compile_ahead, notice

    compile_ahead(*groups)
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


def done(output: Path, quiet: bool) -> None:
    if not quiet:
        typer.echo(f"wrote {output}")


def rendered(animation, settings, quiet: bool):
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


