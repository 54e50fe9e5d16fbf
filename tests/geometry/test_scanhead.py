"""The scan-derived head (geometry.scanhead): ICT-FaceKit Light's neutral mesh as `person`."""

import numpy as np
import pytest

from structface import api
from structface.cli import main
from structface.geometry.builtin import get_face
from structface.geometry.mesh import (MATERIAL_EYE, MATERIAL_HAIR, MATERIAL_MOUTH, MATERIAL_SKIN,
                                      MATERIAL_TEETH)
from structface.render import RenderSettings
from structface.render.base import project


@pytest.fixture(scope="module")
def person(model):
    return get_face("person", model)


def test_the_scan_head_is_bound_with_its_parts_and_materials(person):
    mesh = person.mesh
    # the scan's 24,591 points and their triangles, its corneas cut, then the hairs, the iris
    # caps (of their eyeballs) and the lacrimal fluid grown on it
    hairs = mesh.part_mask("lashes") | mesh.part_mask("brow-hairs")
    fluid = mesh.part_mask("lacrimal-fluid")
    caps = mesh.part_mask("left-eyeball") | mesh.part_mask("right-eyeball")
    caps[:24591] = False
    assert (~(hairs | caps | fluid)).sum() == 24591 and not (hairs | fluid)[:24591].any()
    assert caps.sum() == 2 * 15 * 64
    assert mesh.points == 29957 and len(mesh.triangles) == 53296
    expected = {"skin": MATERIAL_SKIN, "mouth": MATERIAL_MOUTH, "upper-teeth": MATERIAL_TEETH,
                "lower-teeth": MATERIAL_TEETH, "left-eyeball": MATERIAL_EYE,
                "right-eyeball": MATERIAL_EYE, "upper-gums": MATERIAL_MOUTH,
                "lower-gums": MATERIAL_MOUTH, "lashes": MATERIAL_HAIR, "brow-hairs": MATERIAL_HAIR}
    for part, material in expected.items():
        members = mesh.part_mask(part)
        assert members.sum() > 300 and (mesh.material[members] == material).all(), part
    # the left eye is the subject's left: +x, as the head frame's landmarks have it
    left = mesh.vertices[:24591][mesh.part_mask("left-eyeball")[:24591]].mean(axis=0)
    centre = person.landmark_positions["left-eyeball-centre"]
    assert left[0] > 20 and abs(left - centre)[:2].max() < 1.0 and abs(left - centre)[2] < 4.0
    assert person.frame is None                    # exports in the head frame, as any head


def test_its_68_landmarks_are_ict_s_documented_vertices(person, model):
    from structface.geometry.scanhead import CM, _arrays
    arrays = _arrays()
    names = model.landmarks.ibug68
    tip, chin = arrays["ibug68"][30], arrays["ibug68"][8]
    assert person.mesh.landmarks[names[30]] == tip and person.mesh.landmarks[names[8]] == chin
    # a similarity: distances keep their ratios
    scan = arrays["vertices"].astype(float) * CM
    ours = person.mesh.vertices
    ratio = np.linalg.norm(ours[tip] - ours[chin]) / np.linalg.norm(scan[tip] - scan[chin])
    other = np.linalg.norm(ours[0] - ours[5000]) / np.linalg.norm(scan[0] - scan[5000])
    assert ratio == pytest.approx(other, rel=1e-6)


def test_a_smile_moves_the_scan_head_as_it_moves_the_generated_one(person, model):
    """6+12+25: the mouth corners go up and out, the lips part; the teeth and eyeballs keep
    their shape (rigid parts)."""
    pose = api.pose("6E+12E+25", model=model, face=person)
    moved = pose.deformed.vertices - person.mesh.vertices
    for side, outward in (("left", 1), ("right", -1)):
        corner = person.mesh.landmarks[f"{side}-mouth-corner"]
        assert moved[corner, 1] > 2.0 and outward * moved[corner, 0] > 1.0
    teeth = person.mesh.part_mask("upper-teeth")
    spread = np.ptp(moved[teeth], axis=0)
    assert spread.max() < 1e-6                         # the upper teeth move with the skull
    pose = api.pose("0", model=model, face=person)
    assert np.abs(pose.deformed.vertices - person.mesh.vertices).max() < 1e-6


def test_its_eyes_and_teeth_render_with_their_own_colours(person, model):
    """Front, 25+26E: a dark pupil (beside the cornea's highlight) inside a brown iris on a
    light sclera at each pupil landmark, and light teeth between the lips."""
    settings = RenderSettings(width=512, height=512)
    pose = api.pose("25+26E", model=model, face=person)
    image = api.render(pose, settings).astype(int)
    for side in ("left", "right"):
        pupil_at = person.landmark_positions[f"{side}-pupil"]
        x, y = np.round(project([pupil_at], settings)[0]).astype(int)
        pupil = image[y - 3:y + 4, x - 3:x + 4].reshape(-1, 3).min(axis=0)
        iris = image[y - 1:y + 2, x + 5:x + 8].mean(axis=(0, 1))
        sclera = image[y - 1:y + 2, x + 16:x + 19].mean(axis=(0, 1))
        assert pupil.mean() < 60, (side, pupil)
        assert 50 < iris.mean() < 140 and iris[0] > iris[2] + 20, (side, iris)
        assert sclera.mean() > 150, (side, sclera)
    lip = pose.deformed.vertices[[person.mesh.landmarks["inner-upper-lip-mid"]]]
    x, y = np.round(project(lip, settings)[0]).astype(int)
    teeth = image[y + 1:y + 5, x - 6:x + 7].reshape(-1, 3)
    assert (teeth.mean(axis=1) > 150).sum() > 10


def _luminance(pixels):
    return np.asarray(pixels, dtype=float).reshape(-1, 3).mean(axis=1)


def _edge_off_circle(luminance, centre, dark_below):
    """Where the dark disc about ``centre`` (its pixels under ``dark_below``) ends along 48
    rays, and how far those points lie from the circle that fits them best: (radius, RMS,
    worst), pixels."""
    ends = []
    for angle in np.linspace(0, 2 * np.pi, 48, endpoint=False):
        steps = np.arange(0, 15, 0.25)
        xs, ys = centre[0] + steps * np.cos(angle), centre[1] + steps * np.sin(angle)
        values = luminance[np.round(ys).astype(int), np.round(xs).astype(int)]
        dark = np.flatnonzero(values < dark_below)
        ends.append((xs[dark.max()], ys[dark.max()]))
    ends = np.array(ends)
    solution = np.linalg.lstsq(np.c_[2 * ends, np.ones(len(ends))], (ends ** 2).sum(axis=1),
                               rcond=None)[0]
    middle = solution[:2]
    radius = np.sqrt(solution[2] + middle @ middle)
    off = np.linalg.norm(ends - middle, axis=1) - radius
    return radius, np.sqrt(np.mean(off ** 2)), np.abs(off).max()


def test_its_pupils_are_round(person, model):
    """ICT colours its iris at its vertices, a few dozen round the pupil, and at 1024 px the
    pupil was a ragged star (its edge 0.75 and 1.15 px RMS off a circle, 2.1 and 4.3 px at
    worst); the iris caps' rings follow the pupil's edge (0.26-0.28, at worst 0.6)."""
    settings = RenderSettings(width=1024, height=1024)
    luminance = _luminance(api.render(api.pose("0", model=model, face=person), settings)
                           ).reshape(1024, 1024)
    for side in ("left", "right"):
        centre = project([person.landmark_positions[f"{side}-pupil"]], settings)[0]
        radius, rms, worst = _edge_off_circle(luminance, centre, 45)
        assert 6.0 < radius < 11.0 and rms < 0.45 and worst < 1.2, (side, radius, rms, worst)


def test_its_iris_caps_turn_with_the_eyes(person, model):
    """Looking left (61), each iris cap (the eyeball's points after the scan's) turns rigidly
    with ICT's eyeball, about its centre, by the same rotation."""
    pose = api.pose("61E", model=model, face=person)
    for side in ("left", "right"):
        centre = person.landmark_positions[f"{side}-eyeball-centre"]
        ball = person.mesh.part_mask(f"{side}-eyeball")
        cap = ball.copy()
        cap[:24591], ball[24591:] = False, False
        turns = []
        for members in (cap, ball):
            before = person.mesh.vertices[members] - centre
            after = pose.deformed.vertices[members] - centre
            turn = np.linalg.lstsq(before, after, rcond=None)[0]
            assert np.abs(after - before @ turn).max() < 0.05, side
            assert np.abs(after - before).max() > 1.0, side
            turns.append(turn)
        assert cap.sum() == 15 * 64 and np.abs(turns[0] - turns[1]).max() < 0.01


def test_its_pupils_are_dark_through_and_through(person, model):
    """ICT's iris has a hole at the pupil: the inner ball's far side, painted sclera, showed
    through it as a white disc in a dark ring in every eye (its centre's pixels about 230 at
    1024 px). Its far half is the pupil's dark now."""
    settings = RenderSettings(width=1024, height=1024)
    image = api.render(api.pose("0", model=model, face=person), settings)
    for side in ("left", "right"):
        x, y = np.round(project([person.landmark_positions[f"{side}-pupil"]],
                                settings)[0]).astype(int)
        centre = _luminance(image[y - 2:y + 3, x - 2:x + 3])
        assert centre.mean() < 70, (side, centre.mean())


def test_its_hair_edge_behind_the_temples_is_soft_not_stairs(model):
    """Behind the temples the scan's points lie 8-12 mm apart and the painted hair's edge,
    sharp over 4 mm, drew stairs of whole triangles (black hair on light skin: across 1% of
    the edges there the colour jumped by 0.74 of its range); averaged with its neighbours'
    it fades (0.23)."""
    face = get_face("person:4?skin=3&hair=black", model)
    v, t, colours = face.mesh.vertices, face.mesh.triangles, face.mesh.colors
    skin = face.mesh.part_mask("skin")
    edges = np.vstack([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    edges = edges[skin[edges].all(axis=1)]
    behind = (v[edges, 2] < -45).all(axis=1) & (v[edges, 1] > 0).all(axis=1)
    jump = np.abs(colours[edges[behind, 0]] - colours[edges[behind, 1]]).max(axis=1)
    assert behind.sum() > 1000 and np.percentile(jump, 99) < 0.4


def test_its_lips_meet_at_rest(person, model):
    """ICT's neutral lips stand 0.8 mm apart and its teeth showed between them as a white
    line in every neutral face (blue channel up to 202 about the stomion, where the lips'
    pinks reach 140); sealed, the line between the lips is the lips' own crease."""
    settings = RenderSettings(width=512, height=512)
    image = api.render(api.pose("0", model=model, face=person), settings).astype(int)
    marks = person.mesh.landmarks
    stomion = person.mesh.vertices[[marks["inner-upper-lip-mid"], marks["inner-lower-lip-mid"]]]
    x, y = np.round(project(stomion, settings).mean(axis=0)).astype(int)
    between = image[y - 2:y + 3, x - 15:x + 16].reshape(-1, 3)
    assert between[:, 2].max() < 160, between[:, 2].max()


def test_no_nostril_is_painted_on_its_upper_lip(person, model):
    """The generated head's painted nostrils, warped onto the scan, lay as two dark smudges
    on the upper lip under its own nostrils (the darkest skin there was 0.45 of the cheeks')."""
    marks, v = person.mesh.landmarks, person.mesh.vertices
    base, lip = v[marks[model.landmarks.ibug68[33]]], v[marks[model.landmarks.ibug68[51]]]
    skin = person.mesh.part_mask("skin")
    below = skin & (np.abs(v[:, 0]) < 12) & (v[:, 1] < base[1] - 1) & (v[:, 1] > lip[1] + 2) \
        & (v[:, 2] > lip[2] - 6)
    colours = person.mesh.colors
    assert _luminance(colours[below]).min() > 0.8 * np.median(_luminance(colours[skin]))


def test_its_open_mouth_shows_the_lower_teeth_and_the_gums_follow_them(person, model):
    """ICT's gums and tongue are one part: grown into the lips' regions as skin they stood
    before the lower teeth as a pink slab whenever the mouth opened. Each gum point follows
    its nearest teeth now, the lower with the jaw: at 25+27 the lower teeth show."""
    from scipy.spatial import cKDTree

    from structface.geometry.scanhead import _arrays
    arrays = _arrays()
    parts = [str(p) for p in arrays["parts"]]
    of = np.asarray(arrays["part"])
    v = person.mesh.vertices
    gums = np.flatnonzero(of == parts.index("gums-and-tongue"))
    lower, upper = (np.flatnonzero(of == parts.index(f"{k}-teeth")) for k in ("lower", "upper"))
    nearer_lower = cKDTree(v[lower]).query(v[gums])[0] < cKDTree(v[upper]).query(v[gums])[0]
    posed = api.pose("26E", model=model, face=person).deformed.vertices
    assert (v[lower, 1] - posed[lower, 1]).mean() > 3.0
    # the lower gums move as the lower teeth's rigid figure does, the upper not at all
    a, b = v[lower] - v[lower].mean(axis=0), posed[lower] - posed[lower].mean(axis=0)
    u, _, wt = np.linalg.svd(a.T @ b)
    turn = (u @ wt).T
    moved = (v[gums[nearer_lower]] - v[lower].mean(axis=0)) @ turn.T + posed[lower].mean(axis=0)
    assert np.abs(moved - posed[gums[nearer_lower]]).max() < 1e-3
    assert np.abs(posed[gums[~nearer_lower]] - v[gums[~nearer_lower]]).max() < 1e-6
    settings = RenderSettings(width=512, height=512)
    pose = api.pose("25+27", model=model, face=person)
    image = api.render(pose, settings)
    teeth = pose.deformed.vertices[person.mesh.part_mask("lower-teeth")]
    front = teeth[teeth[:, 2] > np.percentile(teeth[:, 2], 97)]
    at = np.round(project(front, settings)).astype(int)
    seen = _luminance(image[at[:, 1], at[:, 0]])
    assert np.median(seen) > 150, np.median(seen)


def test_person_is_a_face_everywhere_a_face_is_taken(tmp_path):
    out = tmp_path / "smile.png"
    assert main(["pose", "6+12", "--face", "person", "-o", str(out), "--size", "64x64",
                 "-q"]) == 0
    assert out.stat().st_size > 1000


def _strand_roots(mesh, part, corners):
    """The first point of each strand of ``part`` (strands of ``corners`` points)."""
    return np.flatnonzero(mesh.part_mask(part))[::corners]


def test_its_lashes_grow_on_the_lids_edges_and_its_brows_hairs_on_the_brows(person, model):
    """ICT's lash cards are left out (alpha-textured); the scan grows strands as the generated
    heads do: the upper lashes rooted along the lid's edge (its landmarks' line), the brows'
    hairs on the skin over the brows; the lashes go down with the closing lid and the hairs
    up with the raised brow."""
    from structface.geometry.binding import _segment_distance
    from structface.geometry.head import LASH_CORNERS

    mesh, marks = person.mesh, person.landmark_positions
    roots = _strand_roots(mesh, "lashes", LASH_CORNERS)
    assert len(roots) == 2 * (70 + 32)
    lid = np.array([marks[f"left-{m}"] for m in ("eye-inner-corner", "upper-lid-inner",
                                                  "upper-lid-mid", "upper-lid-outer",
                                                  "eye-outer-corner")])
    upper_left = roots[:70]                        # the left eye's upper lid's come first
    assert _segment_distance(mesh.vertices[upper_left], lid).max() < 2.0
    spread = mesh.vertices[upper_left, 0]
    assert spread.min() < lid[1, 0] and spread.max() > lid[3, 0]    # corner to corner
    hairs = mesh.part_mask("brow-hairs")
    left_hairs = mesh.vertices[hairs & (mesh.vertices[:, 0] > 0)]
    brow = np.array([marks[f"left-brow-{m}"] for m in ("head", "inner-mid", "peak",
                                                        "outer-mid", "tail")])
    assert np.median(_segment_distance(left_hairs, brow)) < 4.0
    closed = api.pose("43E", model=model, face=person).deformed.vertices
    fall = (mesh.vertices[upper_left] - closed[upper_left])[:, 1]
    assert np.median(fall) > 4.0
    raised = api.pose("1E+2E", model=model, face=person).deformed.vertices
    rise = (raised - mesh.vertices)[:, 1]
    skin_at_brow = np.flatnonzero(mesh.part_mask("skin"))[
        _segment_distance(mesh.vertices[mesh.part_mask("skin")], brow) < 3.0]
    skin_at_brow = skin_at_brow[mesh.vertices[skin_at_brow, 0] > 0]
    assert np.median(rise[hairs & (mesh.vertices[:, 0] > 0)]) == \
        pytest.approx(np.median(rise[skin_at_brow]), abs=1.0)
    assert np.median(rise[skin_at_brow]) > 3.0


def test_inside_its_mouth_the_light_falls_off(person):
    """Drawn as lit as the lips, the palate and throat stood as a lit pink wall behind an open
    mouth's teeth, and the lips' inner faces (they touch at rest; the mouth's corners stretch
    them into view as it opens) as pink curtains beside the teeth: the lips are darker toward
    the line where they meet, and the mouth's inside by its depth."""
    from structface.geometry import head
    from structface.geometry.scanhead import UPPER_INNER, _arrays

    mesh = person.mesh
    marks = mesh.vertices[np.asarray(_arrays()["ibug68"])]
    upper = marks[list(UPPER_INNER)]
    x, y, z = mesh.vertices.T
    seam_y = np.interp(x, upper[:, 0], upper[:, 1])
    depth = np.interp(x, upper[:, 0], upper[:, 2]) - z
    skin = mesh.part_mask("skin") & (np.abs(x) < 0.7 * marks[54, 0])
    red = mesh.colors[:, 0]
    on_seam = skin & (np.abs(y - seam_y) < 0.4) & (depth > -2)
    lip_front = skin & (y - seam_y > 4) & (y - seam_y < 6) & (depth < -1)
    assert on_seam.sum() > 20 and lip_front.sum() > 20
    assert np.median(red[on_seam]) < 0.5 * np.median(red[lip_front])
    throat = mesh.part_mask("upper-gums") & (depth > 20)
    assert throat.sum() > 100 and np.median(red[throat]) < 0.35 * head.GUM[0]


def test_its_back_teeth_are_in_the_mouth_s_shade(person, model):
    """Lit as the incisors, the far side's row of teeth of an open mouth seen at three-quarters
    stood as a white chip in the dark cavity (fear at E): the teeth darken with their depth
    behind their arch's front, so that those the cheeks shade are grey, the front ones white."""
    import dataclasses

    from structface.geometry.face import creases
    from structface.render import get_renderer
    from structface.render.base import Scene

    settings = RenderSettings(width=512, height=512, view="three-quarter")
    d = api.pose("1E+2E+4E+5E+20E+26E", model=model, face=person).deformed
    mesh = person.mesh
    marks = np.zeros_like(mesh.colors)             # the teeth over 16 mm back white, all else black
    for part in ("upper-teeth", "lower-teeth"):
        teeth = np.flatnonzero(mesh.part_mask(part))
        marks[teeth[mesh.vertices[teeth, 2].max() - mesh.vertices[teeth, 2] > 16.0]] = 1.0
    marked = get_renderer().render(Scene(d.vertices, mesh.triangles, marks, mesh.material,
                                         d.wrinkle, d.wrinkle_angle, d.shade, mesh.cull_mask(),
                                         creases(person, model)),
                                   dataclasses.replace(settings, background=(0, 0, 0)))
    deep = _luminance(marked) > 200
    assert deep.sum() > 30, deep.sum()                 # the far side's back teeth are in view
    shown = _luminance(api.render(api.pose("1E+2E+4E+5E+20E+26E", model=model, face=person),
                                  settings))
    assert np.median(shown[deep]) < 135, np.median(shown[deep])    # 219 when lit as the front
    front = RenderSettings(width=512, height=512)
    smile = api.pose("6E+12E+25", model=model, face=person)
    image = api.render(smile, front)
    lip = smile.deformed.vertices[[mesh.landmarks["inner-upper-lip-mid"]]]
    x, y = np.round(project(lip, front)[0]).astype(int)
    assert np.median(_luminance(image[y + 1:y + 5, x - 6:x + 7])) > 150     # the incisors white


def test_its_lips_inner_faces_go_with_their_own_lips(person, model):
    """The closed lips put the upper and lower lips' landmarks at one point: nearest alone,
    both lateral ones fell on one vertex, the lower lip's inner regions grew over the upper
    lip's inner face, and an open mouth hung that face down with the jaw in torn curtains
    beside the teeth (66 skin triangles turned over at 26E). Each takes a vertex of its own
    lip's surface now."""
    from structface.geometry.kernels import vertex_normals

    mesh = person.mesh
    up = vertex_normals(mesh.vertices, mesh.triangles)[:, 1]
    for side in ("left", "right"):
        for where in ("", "-lateral"):
            upper = mesh.landmarks[f"{side}-inner-upper-lip{where}"]
            lower = mesh.landmarks[f"{side}-inner-lower-lip{where}"]
            assert upper != lower and up[upper] < 0 < up[lower], (side, where)
    triangles = mesh.triangles[mesh.part_mask("skin")[mesh.triangles].all(axis=1)]

    def normals(v):
        n = np.cross(v[triangles[:, 1]] - v[triangles[:, 0]], v[triangles[:, 2]] - v[triangles[:, 0]])
        return n / np.linalg.norm(n, axis=1, keepdims=True)

    for facs, most in (("26E", 5), ("22E+25", 0), ("25", 0)):
        posed = api.pose(facs, model=model, face=person).deformed.vertices
        turned = int(((normals(mesh.vertices) * normals(posed)).sum(axis=1) < 0).sum())
        assert turned <= most, (facs, turned)


def test_its_lower_lids_inner_rims_stay_tucked_in_a_smile(person, model):
    """The lower lid's inner rim (the first ring of skin from the eye socket) lies inside the
    eyeball's shell at rest. Risen in a smile, the lid was pushed out to the cornea's reach,
    the rim with it, flush with the lid's front (the third ring): a dark band over the eye
    under the iris (under the pupil, the rim out to 15.1 mm from the eye's centre, the front
    at 14.8). The rim keeps its depth under the reach while the eye is open (14.5, 14.6)."""
    from structface.geometry.scanhead import _about_socket, _arrays
    arrays = _arrays()
    rings = [np.zeros(person.mesh.points, bool) for _ in range(3)]
    for k, ring in enumerate(rings):
        ring[:24591] = _about_socket(arrays, k + 1)
    rim, front = rings[0], rings[2] & ~rings[1]
    rest = person.mesh.vertices
    for facs in ("6E+12E", "6C+12C"):
        moved = api.pose(facs, model=model, face=person).deformed.vertices
        for side in ("left", "right"):
            centre = person.landmark_positions[f"{side}-eyeball-centre"]
            pupil = person.landmark_positions[f"{side}-pupil"]
            under = (np.abs(rest[:, 0] - pupil[0]) < 3.0) & (rest[:, 1] < pupil[1])
            depth = np.linalg.norm(moved - centre, axis=1)
            assert (under & rim).sum() >= 2 and (under & front).sum() >= 2
            assert depth[under & rim].max() < depth[under & front].min(), (facs, side)


def test_its_inner_corners_are_pink_and_its_lower_lids_wet(person, model):
    """ICT's lacrimal fluid, left out as a clear overlay, left the white of the eye running
    dry into each inner corner, skin beside it (a millimetre out from the corner: 246, 195,
    170). Its lower lids' film and corner lakes, drawn as wet tissue, make the corners pink
    (226, 177, 172); the film is the eye's material and follows the lower lid as a smile
    raises it."""
    settings = RenderSettings(width=1024, height=1024)
    image = api.render(api.pose("0", model=model, face=person), settings).astype(int)
    fluid = person.mesh.part_mask("lacrimal-fluid")
    points = person.mesh.vertices[fluid]
    assert (person.mesh.material[fluid] == MATERIAL_EYE).all()
    for on_side in (points[:, 0] > 0, points[:, 0] < 0):
        inner = points[on_side][np.argmin(np.abs(points[on_side, 0]))]
        lake = inner + [np.sign(inner[0]) * 1.0, 0.0, 0.0]
        x, y = np.round(project([lake], settings)[0]).astype(int)
        r, g, b = image[y - 1:y + 2, x - 1:x + 2].reshape(-1, 3).mean(axis=0)
        assert r > g + 25 and g - b < 12, (r, g, b)     # pink, not skin (g - b 24-25)
    smile = api.pose("6E+12E", model=model, face=person).deformed.vertices[fluid]
    lower = points[:, 1] < person.landmark_positions["left-pupil"][1] - 3.0
    assert (smile[lower, 1] - points[lower, 1]).mean() > 1.5


def test_a_blink_closes_to_the_outer_corners(person, model):
    """In a blink the scan's lower lid goes down a little toward the outer corner (1.5 mm),
    and with the upper lid held 1 mm past the lower's rest margin a sliver of eyeball showed
    at each outer corner (the upper edge stopped up to 1.3 mm above the lower); allowed 2 mm
    there (1 at the inner corner, where more folded the lid), it closed but for the corner
    itself (0.64 mm), seen from the side; allowed 3 mm at the corner, 0.4."""
    from structface.geometry.scanhead import _arrays, _lid_edges
    edges = _lid_edges(person.mesh.vertices, _arrays())
    closed = api.pose("43E", model=model, face=person).deformed.vertices
    for side in ("left", "right"):
        upper = closed[edges[f"{side}-upper-lid"][-4:]]
        lower = closed[edges[f"{side}-lower-lid"]]
        order = np.argsort(lower[:, 0])
        below = np.interp(upper[:, 0], lower[order, 0], lower[order, 1])
        assert (upper[:, 1] - below).max() < 0.45, (side, upper[:, 1] - below)


def test_its_lower_lids_inner_margins_stay_whole_in_a_smile(person, model):
    """The lower lid's furrow ran over the scan's thin inner margin, and its groove, cut along
    the normals there, lifted the rim (the first ring from the eye socket) out past the lid's
    edge (the second) by up to 0.77 mm in 6E+12E: a dark wedge under the inner side of each
    iris. The margins are in no furrow; the rim stays behind the edge (within 0.2 mm)."""
    from structface.geometry.scanhead import LASH_RINGS, _about_socket, _arrays
    arrays = _arrays()
    margin = _about_socket(arrays, LASH_RINGS)
    assert (person.binding.furrow_region[:24591][margin] == -1).all()
    rim, edge = (np.zeros(person.mesh.points, bool) for _ in range(2))
    rim[:24591] = _about_socket(arrays, 1)
    edge[:24591] = _about_socket(arrays, 2) & ~_about_socket(arrays, 1)
    rest = person.mesh.vertices
    moved = api.pose("6E+12E", model=model, face=person).deformed.vertices
    for side in ("left", "right"):
        centre = person.landmark_positions[f"{side}-eyeball-centre"]
        pupil = person.landmark_positions[f"{side}-pupil"]
        inner = (rest[:, 1] < centre[1]) & ((rest[:, 0] > 0) == (side == "left")) & \
            (np.abs(rest[:, 0]) < abs(pupil[0]))
        depth = np.linalg.norm(moved - centre, axis=1)
        edges = np.flatnonzero(edge & inner)
        for i in np.flatnonzero(rim & inner):
            near = edges[np.abs(rest[edges, 0] - rest[i, 0]) < 1.5]
            if len(near):
                assert depth[i] - depth[near].max() < 0.2, (side, rest[i])
