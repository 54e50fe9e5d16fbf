"""Running a batch: items on local worker processes or a Dask cluster, files written whole into
the output folder as they come back, a manifest (CSV and JSON) of every file, resumable, and a
contact sheet of the set."""

from __future__ import annotations

import csv
import io
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from structface import __version__
from structface.batch.spec import BatchSpec, Item
from structface.errors import StructfaceError
from structface.atomic import atomic_output, sweep_folder

MANIFEST = "manifest"
THUMBS = ".thumbs"
SHEET = "contact-sheet.png"
COLUMNS = ("file", "status", "face", "points", "expression", "kind", "input", "emotion",
           "intensity", "view", "size", "format", "facs", "aus", "seed", "version", "sha256",
           "bytes", "attempts", "error")


@dataclass(frozen=True)
class Outcome:
    made: int
    skipped: int
    failed: int
    rows: tuple


def run_batch(spec: BatchSpec, out: Path, *, workers: int | None = None,
              scheduler: str | None = None, retries: int = 1, progress=None) -> Outcome:
    """Make every item of ``spec`` not already complete in ``out``."""
    out = Path(out)
    previous = _previous_rows(out)
    rows = {}
    todo = []
    for item in spec.items:
        old = previous.get(item.file)
        if old is not None and _complete(out, item, old):
            rows[item.file] = old
        else:
            todo.append(item)
    skipped = len(rows)
    if progress:
        progress(skipped, len(spec.items))
    attempts = {item.file: 0 for item in todo}
    last_write = time.monotonic()
    with _executor(workers, scheduler) as submit:
        (out / THUMBS).mkdir(parents=True, exist_ok=True)     # once the workers are there
        for folder in (out, out / THUMBS):      # killed runs' leftovers, once, not per file
            sweep_folder(folder)
        pending = list(todo)
        while pending:
            retry = []
            for item, result in submit(pending):
                attempts[item.file] += 1
                if "error" in result and attempts[item.file] <= retries:
                    retry.append(item)
                    continue
                rows[item.file] = _store(out, item, result, attempts[item.file])
                if progress:
                    progress(len(rows), len(spec.items))
                if time.monotonic() - last_write > 2.0:
                    _write_manifest(out, spec, rows)
                    last_write = time.monotonic()
            pending = retry
    ordered = [rows[item.file] for item in spec.items]
    _write_manifest(out, spec, rows)
    contact_sheet(out, spec, rows)
    failed = sum(1 for r in ordered if r["status"] != "ok")
    return Outcome(len(todo) - failed, skipped, failed, tuple(ordered))


def _store(out: Path, item: Item, result: dict, attempts: int) -> dict:
    row = {**item.to_json(), "file": item.file, "attempts": attempts, "version": __version__}
    if "error" in result:
        return {**row, "status": "failed", "error": result["error"]}
    with atomic_output(out / item.file, sweep=False) as handle:
        handle.write(result["data"])
    with atomic_output(out / THUMBS / f"{item.file}.png", sweep=False) as handle:
        handle.write(result["thumb"])
    return {**row, "status": "ok", "error": "",
            **{k: result[k] for k in ("facs", "aus", "points", "sha256", "bytes")}}


def _complete(out: Path, item: Item, row: dict) -> bool:
    """A file counts as done when its row says ok, its inputs are the same and its bytes are
    the ones the row's checksum names."""
    import hashlib

    path = out / item.file
    if row.get("status") != "ok" or row.get("version") != __version__ or not path.is_file():
        return False
    if not (out / THUMBS / f"{item.file}.png").is_file():
        return False
    return hashlib.sha256(path.read_bytes()).hexdigest() == row.get("sha256")


def _previous_rows(out: Path) -> dict:
    path = out / f"{MANIFEST}.json"
    if not path.is_file():
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        return {row["file"]: row for row in data["files"]}
    except (ValueError, KeyError, TypeError):
        raise StructfaceError("the output folder's manifest is damaged; move it away to start "
                              "over", source=str(path)) from None


def _write_manifest(out: Path, spec: BatchSpec, rows: dict) -> None:
    ordered = [rows[item.file] for item in spec.items if item.file in rows]
    document = {"format": "structface-manifest/1", "spec": spec.source, "seed": spec.seed,
                "version": __version__, "files": ordered}
    with atomic_output(out / f"{MANIFEST}.json", "w") as handle:
        handle.write(json.dumps(document, indent=1) + "\n")
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=COLUMNS, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    for row in ordered:
        writer.writerow({k: json.dumps(v) if isinstance(v, dict) else v
                         for k, v in row.items()})
    with atomic_output(out / f"{MANIFEST}.csv", "w") as handle:
        handle.write(text.getvalue())


class _executor:
    """A context whose value maps a list of items to (item, result) pairs as they finish: local
    worker processes, or a Dask cluster."""

    def __init__(self, workers: int | None, scheduler: str | None):
        self.workers = workers or os.cpu_count() or 1
        self.scheduler = scheduler

    def __enter__(self):
        from structface.batch.work import make

        if self.scheduler is not None:
            try:
                from distributed import Client, as_completed
            except ImportError:
                raise StructfaceError("--scheduler needs dask.distributed: pip install "
                                      "'structface[cluster]'") from None
            try:
                self.client = Client(self.scheduler, timeout=10)
            except (OSError, TimeoutError, ValueError) as exc:
                raise StructfaceError(f"cannot reach the Dask scheduler: {exc}",
                                      value=self.scheduler) from None

            return lambda items: _finished({self.client.submit(make, item, pure=False): item
                                            for item in items}, as_completed)
        if self.workers == 1:
            return lambda items: ((item, make(item)) for item in items)
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor, as_completed as done

        threads = max(1, (os.cpu_count() or 1) // self.workers)
        self.pool = ProcessPoolExecutor(self.workers,
                                        mp_context=multiprocessing.get_context(_start_method()),
                                        initializer=_share_cores, initargs=(threads,))

        return lambda items: _finished({self.pool.submit(make, item): item for item in items},
                                       done)

    def __exit__(self, *exc):
        if getattr(self, "pool", None) is not None:
            self.pool.shutdown(cancel_futures=True)
        if getattr(self, "client", None) is not None:
            self.client.close()
        return False


def _finished(futures: dict, as_completed):
    """(item, result) pairs as the futures finish; a lost task or a dead worker becomes the
    item's error."""
    for future in as_completed(futures):
        try:
            result = future.result()
        except Exception as exc:
            result = {"error": f"{type(exc).__name__}: {exc}"}
        yield futures[future], result


def _start_method() -> str:
    """How the local workers start: forked where that is safe, on Linux from a process whose
    other threads, if any, are ``sharing``'s idle ones (the command line's), so that they begin
    with its modules imported (160 stills on 2 workers: 2.4 s instead of 4.0-4.5, against
    4.4-5.4 s on one); spawned, a fresh interpreter each, elsewhere (a fork of a process with
    busy threads can inherit a lock one of them held)."""
    import sys
    import threading

    from structface import sharing

    others = [t for t in threading.enumerate() if t is not threading.current_thread()]
    if sys.platform.startswith("linux") and all(sharing.idle(t) for t in others):
        return "fork"
    return "spawn"


def _share_cores(threads: int) -> None:
    """Each local worker's renderer gets its share of the cores, not all of them."""
    from structface import sharing
    sharing.set_threads(min(threads, sharing.threads()))


def contact_sheet(out: Path, spec: BatchSpec, rows: dict, *, columns: int | None = None) -> Path:
    """One PNG of every file's thumbnail with a short label; failed items show as red tiles."""
    import math

    from PIL import Image, ImageDraw

    from structface.batch.work import THUMB

    items = spec.items
    columns = columns or max(1, min(12, math.ceil(math.sqrt(len(items) * 1.4))))
    label = 26
    tile_w, tile_h = THUMB + 8, THUMB + label + 8
    sheet = Image.new("RGB", (columns * tile_w, math.ceil(len(items) / columns) * tile_h),
                      (250, 250, 248))
    draw = ImageDraw.Draw(sheet)
    for i, item in enumerate(items):
        x, y = (i % columns) * tile_w + 4, (i // columns) * tile_h + 4
        row = rows.get(item.file, {})
        thumb = out / THUMBS / f"{item.file}.png"
        if row.get("status") == "ok" and thumb.is_file():
            with Image.open(thumb) as picture:
                sheet.paste(picture.convert("RGB"), (x, y))
        else:
            draw.rectangle([x, y, x + THUMB - 1, y + THUMB - 1], fill=(190, 40, 40))
            draw.text((x + 6, y + THUMB // 2 - 6), "failed", fill=(255, 255, 255))
        text = f"{item.expression.name} {item.intensity:g}"
        draw.text((x, y + THUMB + 2), text[:20], fill=(30, 30, 30))
        shown = f"{item.format} {item.view}" if item.size != "-" else item.format
        draw.text((x, y + THUMB + 13), f"{item.face[:10]} {shown}"[:22], fill=(110, 110, 110))
    path = out / SHEET
    with atomic_output(path) as handle:
        # zlib's fastest level: a sheet of 160 stills in 0.2 s instead of 0.44 at the default
        # level (6), 18% larger; at its end the run waits on this encoding alone
        sheet.save(handle, format="PNG", compress_level=1)
    return path
