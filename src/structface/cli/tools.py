"""The commands around the face: the studio (`serve`), stimulus sets (`batch`) and `export-data`."""

from __future__ import annotations

import contextlib
import shutil
import sys
from pathlib import Path
from typing import List, Optional

import typer

from structface.cli import EXIT_ITEMS_FAILED, app
from structface.errors import StructfaceError


@app.command()
def serve(
    host: str = typer.Option("127.0.0.1", "--host", help="Address to bind (local only by "
                             "default; 0.0.0.0 exposes the studio to your network)."),
    port: int = typer.Option(8765, "--port", help="Port."),
    output: Optional[Path] = typer.Option(None, "--output", help="Folder for downloads (default: "
                                          "a new temporary folder).", file_okay=False),
    face: Optional[List[Path]] = typer.Option(None, "--face", help="A fitted face's folder "
                                              "(`structface fit`) for the face picker; again "
                                              "for more."),
):
    """Start the local web studio and print its address.

    Examples:

      structface serve --port 8765

      structface serve --face astronaut.face
    """
    if not 1 <= port <= 65535:
        raise StructfaceError("--port must be 1-65535", value=port)
    from structface import firstrun
    from structface.studio.server import serve as run_server
    line = firstrun.notice(None, firstrun.POSE, firstrun.ANIMATE, firstrun.RENDER)
    if line:
        typer.echo(line.replace("later runs start in seconds", "the page's first pose and "
                                "animation wait for it"), err=True)
    run_server(host, port, output=output, faces=face or (),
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

    from structface.atomic import check_folder_writable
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
    check_folder_writable(output)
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
    from structface.model.load import DATA_FILES
    from structface.model.landmarks import default_path

    from structface.atomic import atomic_path, check_folder_writable

    if folder.exists() and not folder.is_dir():
        raise StructfaceError("exists and is not a folder", source=str(folder))
    clashes = [name for name in DATA_FILES if (folder / name).exists()]
    if clashes and not force:
        raise StructfaceError("would overwrite " + ", ".join(clashes) + " (use --force)",
                              source=str(folder))
    check_folder_writable(folder)
    made = not folder.exists()
    folder.mkdir(parents=True, exist_ok=True)
    try:
        with contextlib.ExitStack() as whole:      # every file written, or none replaced
            written = [(whole.enter_context(atomic_path(folder / name)), name)
                       for name in DATA_FILES]
            for temp, name in written:
                shutil.copyfile(default_path(name), temp)
    except BaseException:
        if made:
            with contextlib.suppress(OSError):
                folder.rmdir()
        raise
    for name in DATA_FILES:
        typer.echo(str(folder / name))


