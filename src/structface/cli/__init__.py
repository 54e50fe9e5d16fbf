"""The structface command line: parses, validates, prints. The library (``structface.api``)
does the work; the commands live in ``still``, ``motion`` and ``tools``, their shared options
and printing in ``options``.

Exit codes: 0 success; 1 bad input (a data file, FACS string or path the user gave); 2 wrong usage
(unknown option, missing argument); 3 an AU failed its description check under ``--strict``;
4 some items of a batch failed.
"""

from __future__ import annotations

import sys
import warnings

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


def _version(value: bool):
    if value:
        typer.echo(f"structface {__version__}")
        raise typer.Exit()


@app.callback()
def main_options(version: bool = typer.Option(False, "--version", callback=_version,
                                              is_eager=True, help="Print the version and exit.")):
    """structface command line."""


# the commands register themselves on `app`, in the order `structface --help` lists them
from structface.cli import still, motion, tools  # noqa: E402,F401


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
    except OSError as exc:      # the disk or the system refused: full, read-only, too large
        where = f"{exc.filename}: " if exc.filename else ""
        typer.echo(f"error: {where}{exc.strerror or exc}; no output was written", err=True)
        return EXIT_INPUT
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
