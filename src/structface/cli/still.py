"""The commands about one face: `faces`, `formats` and `pose`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer

from structface.cli import EXIT_STRICT, app, options
from structface.cli.options import (BackgroundOpt, FaceLandmarksOpt, FaceOpt, SizeOpt,
                                    ViewOpt)


@app.command()
def faces(as_json: bool = typer.Option(False, "--json", help="Print a JSON list."),
          all_sets: bool = typer.Option(False, "--all", help="Also the coarse point sets "
                                        "(head-400, head-1200) of the paper's 400 -> 1,200 "
                                        "swap.")):
    """List the built-in faces with their point and triangle counts, and how to draw people
    from the scan head (person:SEED).

    Example:

      structface faces --json
    """
    from structface.geometry.builtin import describe_faces

    listing = describe_faces(point_sets=all_sets)
    if as_json:
        typer.echo(json.dumps([{k: f[k] for k in ("name", "points", "triangles", "point_set",
                                                  "default")}
                               for f in listing], indent=1))
        return
    for f in listing:
        mark = "  (default)" if f["default"] else "  (point set, not a face to look at)" \
            if f["point_set"] else ""
        typer.echo(f"{f['name']:<13} {f['points']:>7} points {f['triangles']:>7} triangles{mark}")
    from structface.geometry.person import how_to
    typer.echo(f"\npeople: {how_to()}")
    typer.echo("\nyour own: --face NAME.face/, a face fitted to a photo (structface fit PHOTO "
               "-o NAME.face/;\n  it needs pip install 'structface[fit]'), or --face "
               "MESH.obj|.ply|.glb, its landmarks given\n  (--face-landmarks, or "
               "MESH.landmarks.json beside it) or, with the fit extra, found")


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
@options.with_data_files
def pose(
    expression: str = typer.Argument(..., help="A FACS event, e.g. 1+2+5B+26, R12A+L14, 12@0.4, "
                                     "or 0 (neutral) for the neutral face."),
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
    files: dict = None,                # the data-file options (options.with_data_files)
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
            settings = options.render_settings(size, view, background, chosen)
    model = options.data_model(**files)
    from structface import firstrun
    from structface.geometry.builtin import get_face
    from structface.model.facs import parse_facs

    terms = parse_facs(expression, model.aus)     # mistakes first, before anything is prepared
    meshed = face is not None or output is not None
    the_face = options.user_face(face, model, face_landmarks) if meshed else None
    groups = ((firstrun.POSE,) if meshed else ()) + \
        ((firstrun.RENDER,) if settings is not None else ())
    with options.preparing(face, *groups, quiet=quiet, head=meshed and the_face is None):
        if meshed and the_face is None:
            the_face = get_face(face, model, face_landmarks)
        # one pose: the reference solve costs 20 ms, the frames solver's kernels seconds to
        # compile on a fresh install
        result = api.pose(terms, model=model, face=the_face, solver="reference")
        if output is not None:
            api.write(output, result, settings=settings)
    failed = [c for c in result.checks if not c.ok]
    if as_json:
        typer.echo(json.dumps(result.to_json(), indent=1))
    elif output is not None:
        options.done(output, quiet)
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


# the regions the summary's table shows, the farthest moved first: a whole expression moves
# about a hundred, which ran the table off a terminal's screen
TABLE_ROWS = 24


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
    moved = sorted(((n, state.displacement[i]) for i, n in enumerate(state.names)
                    if np.linalg.norm(state.displacement[i]) >= 0.05),
                   key=lambda item: -np.linalg.norm(item[1]))
    for name, d in moved[:TABLE_ROWS]:
        table.add_row(name, *(f"{v:+.2f}" for v in d), f"{np.linalg.norm(d):.2f}")
    console.print(table)
    if len(moved) > TABLE_ROWS:
        rest = [np.linalg.norm(d) for _, d in moved[TABLE_ROWS:]]
        console.print(f"and {len(rest)} more regions moved {min(rest):.2f}-{max(rest):.2f} mm "
                      f"(--json lists every region)")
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
def fit(
    photo: Path = typer.Argument(..., help="A photo with a face in it (PNG, JPEG, ...).",
                                 dir_okay=False),
    output: Path = typer.Option(..., "-o", "--output", help="The fitted face's folder, "
                                "NAME.face/ (then --face NAME.face/ anywhere).", file_okay=False),
    face_index: Optional[int] = typer.Option(None, "--face-index", help="With several faces "
                                             "in the photo: 0 is the largest, 1 the next."),
    eyes: Optional[str] = typer.Option(None, "--eyes", help="Eye colour (structface faces)."),
    hair: Optional[str] = typer.Option(None, "--hair", help="Hair colour (structface faces)."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing but errors."),
):
    """Fit a face to one photo: the scan head's identity, the photo's pose and expression
    solved together (a smiling photo gives a neutral face), and the photo's colours on the
    seen skin. Needs the fit extra: pip install 'structface\\[fit]'.

    Example:

      structface fit portrait.jpg -o me.face/ && structface say "Hello." --face me.face/ -o hi.mp4
    """
    from structface.geometry.person import parse
    from structface.fit.photofit import fit_photo, write_face
    from structface.model.load import load_model

    options_given = "&".join(f"{k}={v}" for k, v in (("eyes", eyes), ("hair", hair)) if v)
    parse("person" + (f"?{options_given}" if options_given else ""))     # refused before work
    result = fit_photo(photo, load_model(), face_index=face_index)
    write_face(output, result, photo, eyes=eyes, hair=hair)
    if not quiet:
        shown = "+".join(f"{au}:{5 * i:.1f}" for au, i in result.expression.items()) or "neutral"
        typer.echo(f"fitted {photo}: landmarks within {result.rms_px:.1f} px (RMS) of the "
                   f"photo's, over a face {result.face_px:.0f} px across; its expression "
                   f"{shown} (left out of the face); skin {result.skin}")
        typer.echo(f"wrote {output}")
