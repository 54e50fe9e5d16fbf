"""The renderer (render.raster): goldens, settings, what shows in every pose and view."""

from pathlib import Path

import numpy as np
import pytest

from structface import api
from structface.errors import StructfaceError
from structface.geometry.builtin import get_face
from structface.render import RenderSettings
from structface.render.base import project

from conftest import GOLDEN

GOLDEN = GOLDEN


@pytest.fixture(scope="module")
def face1200(model):
    return get_face("head-1200", model)


@pytest.fixture(scope="module")
def face5000(model):
    return get_face("head-5000", model)


@pytest.fixture(scope="module")
def face30000(model):
    return get_face("head-30000", model)


def _with_parts_coloured(pose, parts, colour, settings):
    from structface.render import get_renderer
    from structface.render.base import Scene
    mesh, d = pose.face.mesh, pose.deformed
    colors = mesh.colors.copy()
    for part in parts:
        colors[mesh.part_mask(part)] = colour
    return get_renderer().render(Scene(d.vertices, mesh.triangles, colors, mesh.material,
                                       d.wrinkle, d.wrinkle_angle, d.shade, mesh.cull_mask()),
                                 settings).astype(int)


def _dark_at_the_inner_corners(pose, view: str) -> int:
    """Dark pixels (mean level < 90) within 25 pixels of either eye's inner corner at
    1024 x 1024, with the skin white and no hairs or lashes drawn: the skin's inside, where
    the skin folds over, or a hole's shadow."""
    from structface.render import get_renderer
    from structface.render.base import Scene
    mesh, d = pose.face.mesh, pose.deformed
    hairs = mesh.part_mask("brow-hairs") | mesh.part_mask("lashes")
    keep = ~hairs[mesh.triangles].any(axis=1)
    settings = RenderSettings(width=1024, height=1024, view=view)
    image = get_renderer().render(Scene(d.vertices, mesh.triangles[keep],
                                        np.ones_like(mesh.colors), mesh.material, d.wrinkle,
                                        d.wrinkle_angle, d.shade, mesh.cull_mask()[keep]),
                                  settings).astype(int).mean(axis=-1)
    dark = 0
    for side in ("left", "right"):
        x, y = project([pose.landmarks[f"{side}-eye-inner-corner"]], settings)[0].astype(int)
        dark += int((image[y - 25:y + 25, x - 25:x + 25] < 90).sum())
    return dark


STRANDS = ("lashes", "brow-hairs")


def _surfaces_only(pose, settings):
    """``pose`` rendered without its strands (lashes, brows' hairs), which stand off the skin
    and may well enclose a speck of background between them: the test is of the surfaces."""
    from structface.geometry.face import creases
    from structface.render import get_renderer
    from structface.render.base import Scene
    mesh, d = pose.face.mesh, pose.deformed
    strand = np.isin(mesh.part, [i for i, p in enumerate(mesh.part_names) if p in STRANDS])
    keep = ~strand[mesh.triangles[:, 0]]
    scene = Scene(d.vertices, mesh.triangles[keep], mesh.colors, mesh.material, d.wrinkle,
                  d.wrinkle_angle, d.shade, mesh.cull_mask()[keep], creases(pose.face, pose.model))
    return get_renderer().render(scene, settings)


def _background_seen_through(pose, view: str):
    """The settings of a 512 x 512 render of ``pose`` on a pure red background and the mask
    of its background pixels that the face encloses (not joined to the image's border): seen
    through the face, since the skin's inside is never drawn."""
    from scipy import ndimage
    settings = RenderSettings(width=512, height=512, view=view, background=(1.0, 0.0, 0.0))
    parts, _ = ndimage.label(np.all(_surfaces_only(pose, settings) == [255, 0, 0], axis=-1))
    border = np.concatenate([parts[0], parts[-1], parts[:, 0], parts[:, -1]])
    return settings, (parts > 0) & ~np.isin(parts, border)


def _detectors():
    cv2 = pytest.importorskip("cv2")
    root = Path(cv2.data.haarcascades)
    return cv2, [cv2.CascadeClassifier(str(root / f"haarcascade_{n}.xml"))
                 for n in ("frontalface_default", "frontalface_alt2", "profileface")]


def _every_au_at_e(model) -> list[str]:
    terms = []
    for au, info in sorted(model.aus.aus.items()):
        side = "" if info.bilateral else "L" if info.unilateral else "T"
        terms.append(f"{side}{au}E")
    return terms


PROTOTYPES = {"happiness": ("6C+12C", "6E+12E"), "sadness": ("1C+4C+15C", "1E+4E+15E"),
              "fear": ("1C+2C+4C+5C+20C+26C", "1E+2E+4E+5E+20E+26E"),
              "anger": ("4C+5C+7C+23C", "4E+5E+7D+23E"),
              "surprise": ("1C+2C+5B+26C", "1E+2E+5B+26E"), "disgust": ("9C+15C+16C", "9E+15E+16E")}


def _tooth_pixels(pose, settings) -> int:
    """Pixels that see the teeth, with the teeth drawn pure green."""
    image = _with_parts_coloured(pose, ("upper-teeth", "lower-teeth"), (0.0, 1.0, 0.0), settings)
    return int(((image[..., 1] - np.maximum(image[..., 0], image[..., 2])) > 60).sum())


@pytest.mark.parametrize("name,expr,view", [
    ("neutral-front", "0", "front"), ("26E-front", "26E", "front"),
    ("12E-three-quarter", "6+12E", "three-quarter"), ("1+2+4-profile", "1+2+4E", "profile")])
def test_renders_match_their_golden_images(model, face1200, name, expr, view):
    from PIL import Image
    expected = np.asarray(Image.open(GOLDEN / f"{name}.png").convert("RGB"), dtype=float)
    image = api.render(api.pose(expr, model=model, face=face1200),
                       RenderSettings(width=128, height=128, view=view)).astype(float)
    difference = np.abs(image - expected)
    assert difference.mean() < 1.0
    assert np.percentile(difference, 99) < 24


def test_size_background_and_antialiasing(model, face1200):
    p = api.pose("0", model=model, face=face1200)
    image = api.render(p, RenderSettings(width=160, height=96, background=(1.0, 0.0, 0.0)))
    assert image.shape == (96, 160, 3) and image.dtype == np.uint8
    assert tuple(image[0, 0]) == (255, 0, 0)
    # supersampling blends the silhouette: edge pixels take in-between values
    rough = api.render(p, RenderSettings(width=160, height=96, supersample=1))
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > len(np.unique(rough.reshape(-1, 3), axis=0))


def test_bad_render_settings_are_refused():
    with pytest.raises(StructfaceError, match="unknown view"):
        RenderSettings(view="top").checked()
    with pytest.raises(StructfaceError, match="whole number"):
        RenderSettings(width=10 ** 6).checked()


@pytest.mark.parametrize("expression", ["43E", "45E"])
def test_closed_lids_meet_at_the_inner_corners_without_folding(model, expression):
    """The upper lid moves as one region, 13 mm at a blink, even beside the inner corner where
    the opening is 2 mm high: those points went past the lower lid and the skin folded, a dark
    notch beside the caruncle at every blink (64 and 32 dark pixels here, front and
    three-quarter, on head-30000). Now a lid point eases into a stop just past the lower
    lid's margin below it."""
    pose = api.pose(expression, model=model, face=get_face("head-30000", model))
    for view in ("front", "three-quarter"):
        assert _dark_at_the_inner_corners(pose, view) <= 8, view


def test_the_mouth_interior_shows_when_it_opens(model, face5000):
    """Between the parted lips one sees the mouth's inside (its cavity, tongue and teeth,
    drawn blue here), not skin."""
    settings = RenderSettings(width=256, height=256)
    inside = ("mouth", "tongue", "upper-teeth", "lower-teeth")
    closed = api.pose("0", model=model, face=face5000)
    opened = api.pose("25+26E", model=model, face=face5000)
    between = (opened.landmarks["inner-upper-lip-mid"] + opened.landmarks["inner-lower-lip-mid"]) / 2
    x, y = project([between], settings)[0].astype(int)
    window = (slice(y - 2, y + 3), slice(x - 2, x + 3))
    blue = lambda image: (image[..., 2] - np.maximum(image[..., 0], image[..., 1]))[window]
    assert (blue(_with_parts_coloured(opened, inside, (0.0, 0.0, 1.0), settings)) > 30).all()
    assert (blue(_with_parts_coloured(closed, inside, (0.0, 0.0, 1.0), settings)) < 0).all()


@pytest.mark.parametrize("view", ["front", "three-quarter"])
def test_the_lips_sucked_in_do_not_show_the_teeth_through_the_skin(model, face30000, view):
    """At 28E (lips sucked in, mouth closed) no pixel sees the teeth. The lower gum stood
    upright 3.5 mm behind the lower lip's border, and the lip drawn back 6 mm let two patches
    of it show through the skin below the lip."""
    from structface.render.base import Scene, get_renderer
    mesh = face30000.mesh
    teeth = mesh.part_mask("upper-teeth") | mesh.part_mask("lower-teeth")
    colours = np.where(teeth[:, None], [[0.0, 1.0, 0.0]], [[1.0, 1.0, 1.0]])
    lipsuck = api.pose("28E", model=model, face=face30000).deformed
    n = mesh.points
    scene = Scene(lipsuck.vertices, mesh.triangles, colours, mesh.material, np.zeros(n),
                  np.zeros(n), np.zeros(n), mesh.cull_mask())
    image = get_renderer("raster").render(scene, RenderSettings(width=512, height=512,
                                                                 view=view)).astype(int)
    green = (image[..., 1] - np.maximum(image[..., 0], image[..., 2])) > 40
    assert not green.any()


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_the_lips_rolled_in_hide_their_red(model, name):
    """At 28E the lips roll in over the teeth and their red all but disappears from the
    front (pixels as red as the lips: red over green by more than 72 levels): each lip's
    outer band comes to the meeting line while its inner band turns into the mouth. Moved
    as one region per part, the red drew back whole and a band of it stayed in sight (0.31
    and 0.40 of the neutral lips' red pixels on head-5000 and head-30000; 0.12 and 0.10
    now)."""
    face = get_face(name, model)

    def red_pixels(expr: str) -> int:
        image = api.render(api.pose(expr, model=model, face=face),
                           RenderSettings(width=512, height=512)).astype(int)
        return int((image[..., 0] - image[..., 1] > 72).sum())

    neutral = red_pixels("0")
    assert neutral > 1000
    assert red_pixels("28E") < 0.2 * neutral


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_no_background_shows_through_the_open_mouth(model, name):
    """Through the open mouth (26E, 27E, 12+25+26, 19, 20C+26), front and three-quarter, no
    pixel sees the background: the skin's inside is never drawn, so the mouth cavity and
    the lips' inward turn must close off the head. Past the far corner, the lips' inner
    surface (5 mm deep) and the cavity (29 mm to each side) left a gap of 20-110 pixels in
    three-quarter views at 512 x 512; and the tongue pushed out (19) came through the skin
    below the lower lip."""
    face = get_face(name, model)
    marks = ("left-mouth-corner", "right-mouth-corner", "upper-lip-top", "lower-lip-bottom")
    for expr in ("26E", "27E", "12+25+26", "19", "20C+26"):
        pose = api.pose(expr, model=model, face=face)
        for view in ("front", "three-quarter"):
            settings, enclosed = _background_seen_through(pose, view)
            corners = project(np.array([pose.landmarks[m] for m in marks]), settings)
            (left, top), (right, bottom) = corners.min(axis=0) - 12, corners.max(axis=0) + 12
            mouth = enclosed[int(top):int(bottom) + 1, int(left):int(right) + 1]
            assert not mouth.any(), (expr, view, int(mouth.sum()))


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_no_background_shows_through_the_eye_corners(model, name):
    """Front (at rest, 26E, 1+2+5B, 6+12E, 4+7E) and three-quarter at rest, no pixel near an
    eye sees the background: the fissure's corners lie beyond the eyeball's outline, and
    with nothing behind them (the skin's inside is never drawn) they showed it, 3-10 pixels
    an eye in front views and 21-35 round the near eye's caruncle in three-quarter, at
    512 x 512."""
    face = get_face(name, model)
    cases = [(e, "front") for e in ("0", "26E", "1+2+5B", "6+12E", "4+7E")] + \
        [("0", "three-quarter")]
    for expr, view in cases:
        pose = api.pose(expr, model=model, face=face)
        settings, enclosed = _background_seen_through(pose, view)
        ys, xs = np.nonzero(enclosed)
        for x, y in project(np.array([pose.landmarks["left-pupil"],
                                      pose.landmarks["right-pupil"]]), settings):
            assert not np.any(np.hypot(xs - x, ys - y) < 40), (expr, view)


@pytest.mark.parametrize("expr", ["0", "1+2", "6+12", "4+7", "26"])
@pytest.mark.parametrize("view", ["front", "three-quarter", "profile"])
def test_a_face_detector_finds_the_face(model, face30000, expr, view):
    cv2, cascades = _detectors()
    settings = RenderSettings(width=384, height=384, view=view)
    p = api.pose(expr, model=model, face=face30000)
    gray = cv2.cvtColor(api.render(p, settings), cv2.COLOR_RGB2GRAY)
    # a point well inside the face whichever way it turns (the camera sees the subject's left)
    inside = project([p.landmarks[n] for n in ("nose-tip", "left-pupil", "left-mouth-corner")],
                     settings).mean(axis=0)
    found = []
    for cascade in cascades:
        for flip in (False, True):
            image = cv2.flip(gray, 1) if flip else gray
            for (x, y, w, h) in cascade.detectMultiScale(image, 1.05, 3, minSize=(60, 60)):
                if flip:
                    x = settings.width - x - w
                found.append((x, y, w, h))
    assert any(x <= inside[0] <= x + w and y <= inside[1] <= y + h
               for x, y, w, h in found), (view, expr, found, inside)


def test_frame_parallel_rendering_gives_the_serial_frames_in_order(model, face1200):
    from structface.render import get_renderer
    from structface.render.base import Scene, render_sequence
    settings = RenderSettings(width=96, height=96)
    poses = [api.pose(expr, model=model, face=face1200)
             for expr in ("0", "26E", "6+12E", "1+2+4E", "51C", "43E", "9+10", "20+25")]
    scenes = [Scene(p.deformed.vertices, face1200.mesh.triangles, face1200.mesh.colors,
                    face1200.mesh.material, p.deformed.wrinkle, p.deformed.wrinkle_angle,
                    p.deformed.shade, face1200.mesh.cull_mask()) for p in poses]
    together = list(render_sequence(scenes, len(scenes), settings))
    one_by_one = [get_renderer().render(scene, settings) for scene in scenes]
    assert len(together) == len(scenes)
    for a, b in zip(together, one_by_one):
        assert np.array_equal(a, b)
    assert len({a.tobytes() for a in together}) == len(scenes)


@pytest.mark.parametrize("threads", [1, 2])
def test_a_frame_like_the_one_before_is_not_drawn_again(model, face1200, monkeypatch, threads):
    """A face at rest for a few frames (and copies of a scene's arrays): each is the image the
    frame before had, drawn once; the sequence equals drawing every frame."""
    import dataclasses

    from structface import sharing
    from structface.render import get_renderer
    from structface.render import base
    from structface.render.raster import RasterRenderer
    settings = RenderSettings(width=64, height=64)
    rest, smile = (api.pose(e, model=model, face=face1200) for e in ("0", "6+12E"))
    scene = lambda p: base.Scene(p.deformed.vertices, face1200.mesh.triangles,
                                 face1200.mesh.colors, face1200.mesh.material,
                                 p.deformed.wrinkle, p.deformed.wrinkle_angle, p.deformed.shade,
                                 face1200.mesh.cull_mask())
    a, b = scene(rest), scene(smile)
    copied = dataclasses.replace(b, vertices=b.vertices.copy())
    scenes = [a, a, b, copied, a, b]
    drawn = []
    render = RasterRenderer.render
    monkeypatch.setattr(RasterRenderer, "render",
                        lambda self, s, st: drawn.append(1) or render(self, s, st))
    monkeypatch.setattr(sharing._LOCAL, "threads", threads, raising=False)
    images = list(base.render_sequence(scenes, len(scenes), settings))
    assert len(drawn) == 4                               # a, b, a, b: the repeats not drawn
    expected = [get_renderer().render(s, settings) for s in scenes]
    assert all(np.array_equal(x, y) for x, y in zip(images, expected))


def test_a_renderer_reused_between_frames_leaves_nothing_behind(model, face1200):
    """The rasteriser clears only what the previous frame wrote: a profile then a front view
    through one renderer must equal the front view from a fresh one."""
    from structface.render.base import Scene
    from structface.render.raster import RasterRenderer

    def scene(p):
        mesh, d = p.face.mesh, p.deformed
        return Scene(d.vertices, mesh.triangles, mesh.colors, mesh.material, d.wrinkle,
                     d.wrinkle_angle, d.shade, mesh.cull_mask())

    settings = RenderSettings(width=96, height=80)
    front = scene(api.pose("26E", model=model, face=face1200))
    profile = scene(api.pose("1+2+4E", model=model, face=face1200))
    reused = RasterRenderer()
    first = reused.render(profile, RenderSettings(width=96, height=80, view="profile"))
    again = reused.render(front, settings)
    assert np.array_equal(again, RasterRenderer().render(front, settings))
    assert not np.array_equal(first, again)


def test_the_wrinkle_ripple_sine_and_cosine_are_within_their_stated_error():
    from structface.render.raster import _sin_cos_turns

    for turns in np.linspace(-40.0, 40.0, 4001):
        sine, cosine = _sin_cos_turns(turns)
        assert abs(sine - np.sin(2 * np.pi * turns)) < 2e-5
        assert abs(cosine - np.cos(2 * np.pi * turns)) < 2e-5


@pytest.mark.slow
@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_no_background_is_enclosed_by_the_head_in_any_pose_or_view(model, name):
    """Every AU at E, the six prototypes at C and E, 10E+16E+25E+26C, and the head positions,
    front and three-quarter (and profile for 51-58), on a saturated background: no background
    pixel is enclosed by the head. The skin's inside, once never drawn, showed the background
    past the far eye's outer corner in three-quarter views (5-13 pixels in 40 poses at
    512 x 512), past the eyes' inner corners with the head down (40 at 54E), through the floor
    of the mouth at 10E+16E+25E+26C (132) and at the jaw-neck junction of a head tilt; now it
    is drawn dark, as the inside of a cavity."""
    face = get_face(name, model)
    cases = [(e, view) for e in _every_au_at_e(model) + [p for pair in PROTOTYPES.values()
                                                          for p in pair] + ["10E+16E+25E+26C"]
             for view in ("front", "three-quarter")]
    cases += [(f"{au}E", "profile") for au in range(51, 59)]
    seen = {}
    for expr, view in cases:
        if expr not in seen:
            seen[expr] = api.pose(expr, model=model, face=face)
        _, enclosed = _background_seen_through(seen[expr], view)
        assert not enclosed.any(), (expr, view, int(enclosed.sum()))


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_the_teeth_show_when_the_lips_part(model, name):
    """At 10E, 12E+25, 26 and 6D+12D+25 the teeth show between the lips (the mouth cavity's
    near wall, drawn two-sided, once hid them: 0 pixels at 12E+25 and 26); at rest they do
    not."""
    face = get_face(name, model)
    settings = RenderSettings(width=512, height=512)
    assert _tooth_pixels(api.pose("0", model=model, face=face), settings) == 0
    for expr in ("10E", "12E+25", "26", "6D+12D+25"):
        assert _tooth_pixels(api.pose(expr, model=model, face=face), settings) > 100, expr


def test_the_teeth_show_in_a_say_frame_of_an_open_vowel(model):
    from structface.animate.animation import animate
    from structface.api import say
    from structface.render import get_renderer
    from structface.render.frames import frame_scene
    face = get_face("head-5000", model)
    utterance, script = say(text="Father calls.", seed=1)
    animation = animate(script, model=model, face=face, fps=30)
    vowel = next(p for p in utterance.phones if p.symbol == "A:")        # the a of father
    index = int(round(vowel.end * 30))           # the mouth lags the sound onto the vowel
    scene = frame_scene(animation, index)
    teeth = face.mesh.part_mask("upper-teeth") | face.mesh.part_mask("lower-teeth")
    colors = face.mesh.colors.copy()
    colors[teeth] = (0.0, 1.0, 0.0)
    import dataclasses
    image = get_renderer().render(dataclasses.replace(scene, colors=colors),
                                  RenderSettings(width=512, height=512)).astype(int)
    assert ((image[..., 1] - np.maximum(image[..., 0], image[..., 2])) > 60).sum() > 50


def test_the_draw_kernel_has_one_type_for_every_mesh_and_the_helper_compiles_it(model,
                                                                                face1200):
    """A first run's helper compiles the draw kernel by drawing nothing (``compile_draw``):
    only worth it if a render then needs no other compile of it, whatever its mesh's arrays
    (a built-in head's read-only int32 triangles, a user's writable int64 ones)."""
    from structface.render.base import Scene
    from structface.render.raster import RasterRenderer, _draw, compile_draw

    compile_draw()
    known = set(_draw.signatures)
    p = api.pose("12", model=model, face=face1200)
    mesh = face1200.mesh
    for triangles in (mesh.triangles, np.array(mesh.triangles, dtype=np.int64)):
        image = RasterRenderer().render(
            Scene(p.deformed.vertices, triangles, mesh.colors, mesh.material, p.deformed.wrinkle,
                  p.deformed.wrinkle_angle, p.deformed.shade, mesh.cull_mask()),
            RenderSettings(width=48, height=48))
        assert (image != image[0, 0]).any()          # a face drawn, not the background alone
    assert set(_draw.signatures) == known and len(known) == 1


def test_the_threads_share_a_frame_as_one_thread_draws_it(model, face1200):
    """Bands and triangles shared out to threads (``_together``) give one thread's image."""
    import threading

    from structface import sharing

    p = api.pose("1+2+5B+26", model=model, face=face1200)
    settings = RenderSettings(width=160, height=160)
    shared = api.render(p, settings)
    images = []

    def alone():                    # a thread of its own, set to share with none
        sharing.set_threads(1)
        images.append(api.render(p, settings))

    worker = threading.Thread(target=alone)
    worker.start()
    worker.join()
    assert sharing.threads() > 1 and np.array_equal(shared, images[0])


@pytest.mark.parametrize("expr,view", [("6+12+25+26", "front"), ("27E", "three-quarter"),
                                       ("20E+25+26", "profile")])
def test_back_faces_skipped_behind_nearer_tiles_draw_what_drawing_them_all_draws(
        model, face5000, expr, view):
    """The rasteriser skips a back face wherever every tile of its box already holds something
    nearer: band by band, the buffers are those of drawing every back face, and most of the
    back faces (the skin's inside, the far sides of the eyes and teeth) are skipped."""
    from structface.render import raster
    from structface.render.base import Scene

    p = api.pose(expr, model=model, face=face5000)
    mesh, d = face5000.mesh, p.deformed
    settings = RenderSettings(width=256, height=256, view=view).checked()
    s, size = settings.supersample, 256 * settings.supersample
    camera, _, focal, _ = raster._view(view, size, size)
    frame = raster.RasterRenderer()._triangles(
        Scene(d.vertices, mesh.triangles, mesh.colors, mesh.material, d.wrinkle,
              d.wrinkle_angle, d.shade, mesh.cull_mask()), settings, camera, focal)
    rows = raster.BAND * s
    first, backs, order = raster._bin_by_band(frame.bounds, frame.back, rows, size // rows)
    farthest = np.empty((rows // raster.TILE, size // raster.TILE))
    skipped = considered = 0
    for b in range(size // rows):
        band = order[first[b]:first[b + 1]]
        assert not frame.back[band[:backs[b] - first[b]]].any()
        assert frame.back[band[backs[b] - first[b]:]].all()
        drawn = []
        for split in (backs[b] - first[b], len(band)):       # skipping, and drawing them all
            w, t = np.empty((rows, size), np.float32), np.empty((rows, size), np.int32)
            spans = np.empty((rows, 2), np.int64)
            spans[:, 0], spans[:, 1] = 0, size - 1
            raster._rasterise_band(frame.planes, frame.edges, frame.bounds, w, t, spans,
                                   b * rows, size, band, split, farthest)
            drawn.append((w.copy(), t.copy()))
        assert np.array_equal(drawn[0][0], drawn[1][0])
        assert np.array_equal(drawn[0][1], drawn[1][1])
        # farthest still holds the tiles after this band's front faces (the skipping pass's)
        for tri in band[backs[b] - first[b]:]:
            lo = max(frame.bounds[tri, 0], b * rows)
            hi = min(frame.bounds[tri, 1], (b + 1) * rows - 1)
            if lo <= hi:
                considered += 1
                skipped += raster._hidden(frame.planes[tri, 9], lo - b * rows, hi - b * rows,
                                          frame.bounds[tri, 2], frame.bounds[tri, 3], farthest)
    print(f"{expr} {view}: {skipped} of {considered} back faces skipped")
    assert considered > 1000 and skipped > 0.5 * considered
