"""Contact sheets in docs/aus/: every AU at C and E (front and three-quarter), the six emotion
prototypes at half and full intensity (front, three-quarter, profile), and the head positions 51-58 at C and E
with the whole head and neck in view (front, three-quarter, profile), on the default face,
each tile labelled. Run after a change to how the face moves or looks, and look at them:

    python tools/make_contact_sheets.py [--face head-30000] [--out docs/aus]
        [--before OLD-emotions.jpg --compare NAME.jpg]
        [--before-positions OLD-positions.jpg --compare-positions NAME.jpg]

With --before (an emotions sheet from an earlier version, e.g. `git show REV:docs/aus/
emotions.jpg > old.jpg`), it also writes a before/after sheet: per emotion, the C and E
fronts and the E three-quarter view, each old beside new. With --before-positions (an
earlier head-positions sheet), the same for the head positions at E, in all three views.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from PIL import Image, ImageDraw

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from structface import api  # noqa: E402
from structface.geometry.builtin import DEFAULT_FACE, get_face  # noqa: E402
from structface.model.load import load_model  # noqa: E402
from structface.render import RenderSettings  # noqa: E402
from structface.render.base import project  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TILE = 192                      # pixels of each tile (rendered at twice, then cropped)
COLUMNS = 8
# the six emotions' posed prototypes (behaviour.yaml's `posed`, what a batch's `emotion:` entry
# shows at intensity 1), at half intensity (about C) and whole (about E)
EMOTIONS = ("happiness", "sadness", "fear", "anger", "surprise", "disgust")


def prototypes(model) -> dict[str, tuple]:
    """Each emotion's posed prototype at intensity 0.5 and 1: (label, AU terms) each, the
    label a FACS string (its letters the bands the intensities fall in)."""
    import dataclasses

    from structface.model.facs import format_facs
    from structface.model.tables import posed, table_terms, tables

    out = {}
    for name in EMOTIONS:
        whole = table_terms(posed(tables().emotion(name)))
        out[name] = tuple((format_facs(terms, model.aus), terms) for terms in (
            [dataclasses.replace(t, value=t.value * 0.5) for t in whole], whole))
    return out


def au_terms(model) -> list[str]:
    """Each AU as a term: both sides where it has that form, else its left side or top lip."""
    out = []
    for au, info in sorted(model.aus.aus.items()):
        out.append(f"{'' if info.bilateral else 'L' if info.unilateral else 'T'}{au}")
    return out


POSITIONS_DISTANCE_MM = 950     # the camera's distance for the head positions: head and neck


def tile(pose, view: str, label: str) -> Image.Image:
    """The face (its 68 iBUG points' box, with a margin, squared), with its label."""
    size = 3 * TILE
    settings = RenderSettings(width=size, height=size, view=view)
    image = api.render(pose, settings)
    points = project(pose.ibug68, settings)
    centre = (points.min(axis=0) + points.max(axis=0)) / 2
    half = 0.72 * float((points.max(axis=0) - points.min(axis=0)).max())
    left, top = (centre - half).astype(int)
    side = int(2 * half)
    box = (max(left, 0), max(top, 0), min(left + side, size), min(top + side, size))
    crop = Image.fromarray(image).crop(box).resize((TILE, TILE), Image.LANCZOS)
    ImageDraw.Draw(crop).text((4, 3), label, fill=(20, 20, 20))
    return crop


def whole_tile(pose, view: str, label: str) -> Image.Image:
    """The whole head and neck from farther off, with its label."""
    settings = RenderSettings(width=2 * TILE, height=2 * TILE, view=view,
                              distance_mm=POSITIONS_DISTANCE_MM)
    image = Image.fromarray(api.render(pose, settings)).resize((TILE, TILE), Image.LANCZOS)
    ImageDraw.Draw(image).text((4, 3), label, fill=(20, 20, 20))
    return image


def sheet(tiles: list[Image.Image], path: Path, columns: int = COLUMNS) -> None:
    rows = (len(tiles) + columns - 1) // columns
    out = Image.new("RGB", (columns * TILE, rows * TILE), (255, 255, 255))
    for i, t in enumerate(tiles):
        out.paste(t, ((i % columns) * TILE, (i // columns) * TILE))
    path.parent.mkdir(parents=True, exist_ok=True)
    out.save(path, quality=88, optimize=True)       # JPEG: a PNG of smooth renders is 6x larger
    print(path, f"{len(tiles)} tiles")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--face", default=DEFAULT_FACE)
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "aus")
    parser.add_argument("--before", type=Path, help="an earlier emotions sheet to compare with")
    parser.add_argument("--compare", default="before-after.jpg",
                        help="the before/after sheet's file name in --out")
    parser.add_argument("--before-positions", type=Path,
                        help="an earlier head-positions sheet to compare with")
    parser.add_argument("--compare-positions", default="before-after-positions.jpg",
                        help="the head positions' before/after sheet's file name in --out")
    args = parser.parse_args(argv)
    model = load_model()
    face = get_face(args.face, model)
    for view in ("front", "three-quarter"):
        tiles = [tile(api.pose("0", model=model, face=face), view, "neutral")]
        for term in au_terms(model):
            for letter in "CE":
                expr = term + letter
                tiles.append(tile(api.pose(expr, model=model, face=face), view, expr))
        sheet(tiles, args.out / f"aus-{view}.jpg")
    tiles = []
    for name, shown in prototypes(model).items():
        for label, terms in shown:
            posed = api.pose(terms, model=model, face=face)
            for view in ("front", "three-quarter", "profile"):
                tiles.append(tile(posed, view, f"{name} {label}" if view == "front" else view))
    sheet(tiles, args.out / "emotions.jpg", columns=6)
    tiles = []
    for au in range(51, 59):
        for letter in "CE":
            posed = api.pose(f"{au}{letter}", model=model, face=face)
            for view in ("front", "three-quarter", "profile"):
                tiles.append(whole_tile(posed, view, f"{au}{letter}" if view == "front" else view))
    sheet(tiles, args.out / "head-positions.jpg", columns=6)
    if args.before:
        compare(Image.open(args.before), Image.open(args.out / "emotions.jpg"),
                args.out / args.compare)
    if args.before_positions:
        compare(Image.open(args.before_positions), Image.open(args.out / "head-positions.jpg"),
                args.out / args.compare_positions, rows=range(8), columns=(3, 4, 5))


def compare(before: Image.Image, after: Image.Image, path: Path, *,
            rows=range(len(EMOTIONS)), columns=(0, 3, 4)) -> None:
    """Per row of two sheets of six columns (by default the emotions': C front, E front, E
    three-quarter), those columns' tiles, each old then new, labelled."""
    tiles = []
    for row in rows:
        for column in columns:
            for label, source in (("before", before), ("after", after)):
                box = (column * TILE, row * TILE, (column + 1) * TILE, (row + 1) * TILE)
                t = source.crop(box)
                ImageDraw.Draw(t).text((4, TILE - 14), label, fill=(20, 20, 20))
                tiles.append(t)
    sheet(tiles, path, columns=6)


if __name__ == "__main__":
    main()
