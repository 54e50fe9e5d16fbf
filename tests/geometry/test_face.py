"""Deforming a face (geometry.face): skin stretching, figures, lids, mouth, neck; in batches."""

import numpy as np
import pytest

from structface import api
from structface.geometry.builtin import get_face
from structface.solve.frames import FrameSolver

from strategies import MODEL


@pytest.fixture(scope="module")
def solver():
    homes, pivots = api.face_frame(MODEL)
    return FrameSolver(MODEL.regions, MODEL.macros, MODEL.aus, homes, pivots)


def _turned_over(rest: np.ndarray, moved: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Which triangles' normals point against their rest normals: skin folded over."""
    def normals(points):
        a, b, c = (points[triangles[:, k]] for k in range(3))
        return np.cross(b - a, c - a)
    return np.einsum("ij,ij->i", normals(rest), normals(moved)) < 0


def _slit_twins(mesh) -> list:
    """The pairs of twin vertices along the lips' meeting line (closed, at one position)."""
    from structface.geometry.head import mouth_line
    v, skin = mesh.vertices, mesh.part_mask("skin")
    on_line = skin & (np.abs(v[:, 1] - mouth_line(v[:, 0])) < 1e-6) \
        & (np.abs(v[:, 0]) <= 25.0 + 1e-9) & (v[:, 2] > 0)
    twins = {}
    for i in np.flatnonzero(on_line):
        twins.setdefault(tuple(np.round(v[i], 6)), []).append(i)
    assert all(len(ids) in (1, 2) for ids in twins.values())
    return [ids for ids in twins.values() if len(ids) == 2]


def test_what_the_jaw_carries_turns_with_it_vertex_by_vertex(model):
    """Skin the jaw carries moves as the jaw moves each of its vertices, in a share: under a
    jaw turn alone each such vertex's motion is parallel to the jaw's own motion there; not
    its regions' homes' translations blended, which beside the turning jaw creased the chin."""
    from structface.solve.ual import rigid_transform
    face = get_face("head-5000", model)
    names = model.regions.names
    p = api.pose("26E", model=model, face=face)
    jaw = names.index("jaw")
    soft = face.binding.soft.tocsr()
    still = ~np.asarray(p.state.own).any(axis=1)          # regions with no motion of their own
    only_carried = np.asarray(soft[:, ~still].sum(axis=1)).ravel() == 0
    motion = p.deformed.vertices - face.mesh.vertices
    turn = rigid_transform(model.regions.regions["jaw"], face.pivots["jaw"],
                           p.state.rotation[jaw], p.state.translation[jaw],
                           face.mesh.vertices) - face.mesh.vertices
    skin = face.mesh.part == face.mesh.part_names.index("skin")
    grooved = face.binding.furrow_region >= 0               # a furrow's groove moves them too
    moving = only_carried & skin & ~grooved & (np.linalg.norm(motion, axis=1) > 0.5)
    assert moving.sum() > 100
    sine = np.linalg.norm(np.cross(motion[moving], turn[moving]), axis=1) / (
        np.linalg.norm(motion[moving], axis=1) * np.linalg.norm(turn[moving], axis=1))
    assert sine.max() < 1e-6


def test_neutral_pose_leaves_the_mesh_unchanged(model):
    face = get_face("head-1200", model)
    p = api.pose("0", model=model, face=face)
    assert np.allclose(p.deformed.vertices, face.mesh.vertices, atol=1e-9)


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_an_au_that_barely_moves_the_lids_leaves_them_in_place(model, name):
    """Lids are kept outside the eyes by a reach that grows as they move: all at once, 2A or
    61A pushed lower-lid points that had moved 0.05 mm up to 2.9 mm out."""
    from structface.geometry.face import keep_lids_outside
    face = get_face(name, model)
    lower = [face.mesh.landmarks[f"{side}-lower-lid-{where}"] for side in ("left", "right")
             for where in ("inner", "mid", "outer")]
    for expression in ("2A", "61A", "12B", "1B+2B"):
        v = api.pose(expression, model=model, face=face).deformed.vertices
        moved = np.linalg.norm(v[lower] - face.mesh.vertices[lower], axis=1)
        assert moved.max() < 0.5, expression
    nudged = face.mesh.vertices + np.random.default_rng(1).normal(scale=0.06,
                                                                  size=face.mesh.vertices.shape)
    pushed = np.linalg.norm(keep_lids_outside(face, nudged) - nudged, axis=1)
    assert pushed.max() < 0.5


def test_lids_close_fully_over_the_eyeball(model):
    face = get_face("head-5000", model)
    p = api.pose("43E", model=model, face=face)
    for side in ("left", "right"):
        upper = p.landmarks[f"{side}-upper-lid-mid"]
        lower = p.landmarks[f"{side}-lower-lid-mid"]
        assert upper[1] <= lower[1] + 0.3
        centre = face.pivots[f"{side}-eyeball"]
        moved = face.mesh.part_mask("skin") & (np.linalg.norm(
            p.deformed.vertices - face.mesh.vertices, axis=1) > 1.0)
        near = moved & (np.linalg.norm(face.mesh.vertices - centre, axis=1) < 25)
        assert near.sum() > 10
        assert np.linalg.norm(p.deformed.vertices[near] - centre, axis=1).min() > 12.5


def test_closed_lids_cover_the_cornea_between_their_vertices_too(model):
    """A closed lid's triangles, not only its vertices, stay outside the eyeball: on the coarse
    default head their long edges dipped 1.6 mm into it and the cornea showed through."""
    face = get_face("head-5000", model)
    for expression in ("43E", "45"):
        v = api.pose(expression, model=model, face=face).deformed.vertices
        for centre, radius, lids, _ in face.eyes:
            pole = centre + np.array([0.0, 0.0, radius])
            over = np.isin(face.mesh.triangles, lids).all(axis=1)
            centroid = v[face.mesh.triangles[over]].mean(axis=1)
            close = np.linalg.norm(centroid - pole, axis=1) < 8.0
            assert close.sum() > 3
            assert np.linalg.norm(centroid[close] - centre, axis=1).min() >= radius


def test_mouth_opens_and_shows_the_interior(model):
    face = get_face("head-1200", model)
    closed = api.pose("0", model=model, face=face)
    opened = api.pose("26E", model=model, face=face)
    gap = lambda p: p.landmarks["inner-upper-lip-mid"][1] - p.landmarks["inner-lower-lip-mid"][1]
    assert gap(closed) == pytest.approx(0.0, abs=0.5)
    assert gap(opened) > 10.0
    lower_teeth = face.mesh.part_mask("lower-teeth")
    drop = (opened.deformed.vertices[lower_teeth] - face.mesh.vertices[lower_teeth])[:, 1]
    assert drop.mean() < -8.0


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_the_tongue_shows_between_the_lips(model, name):
    """At 19 (tongue show) the tongue's tip comes out through the opening, between the lips'
    inner edges (resting at most 2 mm onto the lower lip's), not through the skin: pushed
    straight forward from behind the lower lip, it came out 6 mm below the lip's inner edge,
    through the lower lip."""
    face = get_face(name, model)
    pose = api.pose("19", model=model, face=face)
    v = pose.deformed.vertices[face.mesh.part_mask("tongue")]
    tip = v[np.argmax(v[:, 2])]
    assert pose.landmarks["inner-lower-lip-mid"][1] - 2.0 <= tip[1] \
        <= pose.landmarks["inner-upper-lip-mid"][1]
    assert tip[2] >= pose.landmarks["inner-lower-lip-mid"][2] - 1.0


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_the_mouth_opens_along_one_row_doubled_between_its_corners(model, name):
    """The lips' meeting line is one skin row whose vertices are doubled between the corners:
    closed, each upper-lip vertex lies on its lower twin, the corners at +-25 mm; no triangle
    joins the two lips; and the slit opens for 26 along its whole length."""
    face = get_face(name, model)
    mesh = face.mesh
    v = mesh.vertices
    corners = mesh.landmarks["left-mouth-corner"], mesh.landmarks["right-mouth-corner"]
    assert sorted(np.round(np.abs(v[list(corners), 0]), 6)) == [25.0, 25.0]
    pairs = _slit_twins(mesh)
    assert len(pairs) >= 9
    upper, lower = {a for a, b in pairs}, {b for a, b in pairs}
    joined = np.isin(mesh.triangles, list(upper)).any(axis=1) & \
        np.isin(mesh.triangles, list(lower)).any(axis=1)
    assert not joined.any()
    opened = api.pose("26E", model=model, face=face).deformed.vertices
    middle = [(a, b) for a, b in pairs if abs(v[a, 0]) < 12.0]
    assert min(abs(opened[a, 1] - opened[b, 1]) for a, b in middle) > 8.0


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_the_open_mouth_tapers_to_its_corners_without_steps(model, name):
    """Opened (26E), the slit stays open to near the corners: at every pair of twins within
    85% of the half-width, the gap is at least a quarter of the middle's; and each lip's edge
    moves less toward the corners without a step (at most 1.2 mm per mm between neighbours).
    The lateral lips' inner edges belonged to the lip corner, which the jaw carries: the upper
    edge stepped down 4.5 mm within 1.8 mm on head-30000, and head-5000's slit did not open at
    x = +-20.4 mm; and while each vertex blended with its nearest neighbouring region alone,
    head-30000's lower edge stepped 2.6 mm within 1.8 mm where that neighbour changed."""
    face = get_face(name, model)
    mesh = face.mesh
    v = mesh.vertices
    opened = api.pose("26E", model=model, face=face).deformed.vertices
    # the upper twin is the one whose triangles lie above the line
    height, count = np.zeros(len(v)), np.zeros(len(v))
    np.add.at(height, mesh.triangles.ravel(), np.repeat(v[mesh.triangles].mean(axis=1)[:, 1], 3))
    np.add.at(count, mesh.triangles.ravel(), 1.0)
    height /= np.maximum(count, 1.0)
    rows = []
    for a, b in _slit_twins(mesh):
        up, low = (a, b) if height[a] > height[b] else (b, a)
        rows.append((v[up, 0], opened[up, 1] - v[up, 1], opened[low, 1] - v[low, 1],
                     opened[up, 1] - opened[low, 1]))
    rows.sort()
    x, upper, lower, gap = (np.array(c) for c in zip(*rows))
    middle = gap[np.argmin(np.abs(x))]
    assert np.all(gap[np.abs(x) <= 0.85 * 25.0] >= 0.25 * middle)
    for edge in (upper, lower):
        assert np.all(np.abs(np.diff(edge)) <= 1.2 * np.diff(x) + 1e-9)


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_a_smile_lifts_the_corners_obliquely_and_curves_the_lips(model, name):
    """At 6+12E the mouth corners rise and widen obliquely (40-60 degrees from horizontal;
    about 47 in filmed spontaneous smiles, Am J Orthod Dentofacial Orthop 2005;128:8-15), the
    mouth widens by at least 15%, and the lower lip's lateral point rises at least 1.5 mm more
    than its middle, so that the lips curve up toward the corners. With AU12 moving only the
    lip corner up, the lateral lips stayed level (0.1 mm) and the mouth read as stretched
    rather than smiling."""
    face = get_face(name, model)
    marks = face.mesh.landmarks
    rest = face.mesh.vertices
    moved = api.pose("6+12E", model=model, face=face).deformed.vertices - rest
    corner = moved[marks["right-mouth-corner"]]
    assert 40.0 <= np.degrees(np.arctan2(corner[1], -corner[0])) <= 60.0
    width = rest[marks["left-mouth-corner"], 0] - rest[marks["right-mouth-corner"], 0]
    assert moved[marks["left-mouth-corner"], 0] - corner[0] >= 0.15 * width
    lateral, middle = moved[marks["right-lower-lip-lateral"]], moved[marks["lower-lip-bottom"]]
    assert lateral[1] - middle[1] >= 1.5


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_the_lowered_brows_stretch_the_skin_between_them_without_cliffs(model, name):
    """At 4E (brows lowered and drawn together) no skin edge between the brows and the inner
    eye corners, the furrows' strips aside, steps by more than 1.2 mm per mm. While the skin
    weights were blurred only between regions the region graph connects, nothing blended
    across the border of two that merely touch: the medial brow (4.4 mm down) met the nose
    root (1.1 mm) in a cliff 2.1 mm per mm steep on head-30000, following the triangles'
    edges in a staircase."""
    from structface.geometry.binding import mesh_edges
    face = get_face(name, model)
    v = face.mesh.vertices
    moved = api.pose("4E", model=model, face=face).deformed.vertices - \
        api.pose("0", model=model, face=face).deformed.vertices
    furrow = np.array([model.regions.regions[n].is_furrow for n in model.regions.names])
    plain = face.mesh.part_mask("skin") & ~furrow[face.binding.labels]
    a, b = mesh_edges(face.mesh.triangles).T
    between = plain[a] & plain[b] & (np.abs(v[a, 0]) < 22) & (v[a, 1] > 5) & \
        (v[a, 1] < 35) & (v[a, 2] > 0)
    a, b = a[between], b[between]
    steps = np.linalg.norm(moved[a] - moved[b], axis=1) / np.linalg.norm(v[a] - v[b], axis=1)
    assert steps.max() <= 1.2


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_symmetric_expressions_deform_the_default_heads_symmetrically(model, name):
    """The skin grid is triangulated as its own mirror image, so a bilateral expression moves
    each skin vertex as its mirror twin moves, mirrored (within 0.01 mm). With one diagonal in
    every cell, region borders and furrow strips running one way were smooth on the right and
    zig-zagged on the left: at 6+12E one vertex in a hundred moved 1.9 mm (head-5000) and
    2.5 mm (head-30000) unlike its twin, and the smile was lopsided."""
    from scipy.spatial import cKDTree
    face = get_face(name, model)
    v = face.mesh.vertices
    tree = cKDTree(v)
    apart, twin = tree.query(v * [-1.0, 1.0, 1.0])
    alone = tree.query(v, k=2)[0][:, 1] > 1e-6          # not a lip's or lid's slit twin
    paired = face.mesh.part_mask("skin") & (apart < 1e-6) & alone & alone[twin] & (v[:, 2] > -20)
    triangles = set(map(tuple, np.sort(face.mesh.triangles, axis=1)))
    skin_triangles = face.mesh.triangles[paired[face.mesh.triangles].all(axis=1)]
    mirrored = np.sort(twin[skin_triangles], axis=1)
    assert np.mean([tuple(t) in triangles for t in mirrored]) > 0.99
    for expression in ("6+12E", "4E"):
        moved = api.pose(expression, model=model, face=face).deformed.vertices - v
        asymmetry = np.linalg.norm(moved[paired] - moved[twin[paired]] * [-1.0, 1.0, 1.0], axis=1)
        assert asymmetry.max() < 0.01, expression


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_head_turns_tilts_and_nods_bend_the_neck_without_folding_it(model, name):
    """At every head position at E (51-58), and a turn with a nod, no skin triangle folds over:
    the neck bends smoothly between the head and its base. Its share of the head's turn once
    came from a harmonic field over the mesh's edges, which ran three times as fast beside the
    front midline as on it: 158 neck triangles folded over at 55E (a dark crack under the
    jaw), 377 at 51E. Then turned about a pivot level with the ears, the neck's top swung 35 mm
    back as the head nodded down, and its front folded over (664 at 54E)."""
    face = get_face(name, model)
    skin = face.mesh.part_mask("skin")
    triangles = face.mesh.triangles[skin[face.mesh.triangles].all(axis=1)]
    for expression in [f"{au}E" for au in range(51, 59)] + ["51E+53C", "52D+54D"]:
        moved = api.pose(expression, model=model, face=face).deformed.vertices
        assert not _turned_over(face.mesh.vertices, moved, triangles).any(), expression


@pytest.mark.parametrize("name", ["head-5000", "person"])
def test_lashes_close_with_their_lids_and_turn_with_them(model, name):
    """Each lash's root comes down with the lid margin it grows on, and the lash turns with the
    lid about the eye: at 43E the upper lashes, which point up and forward at rest (about 32
    degrees above the forward direction), turn down by more than 25 degrees, each as a rigid
    strand (its length kept), and the lower lashes, whose lids barely move, by less than 5.
    Carried along by the skin alone they kept their rest direction: on the closed lid they
    stood up like a brush."""
    from structface.geometry.head import LASH_CORNERS
    face = get_face(name, model)
    rest = face.mesh.vertices
    strands = np.flatnonzero(face.mesh.part_mask("lashes")).reshape(-1, LASH_CORNERS)
    root, tip = strands[:, 0], strands[:, -1]
    upper = rest[root, 1] > face.pivots["left-eyeball"][1]

    def pitch(v):
        d = v[tip] - v[root]
        return np.degrees(np.arctan2(d[:, 1], d[:, 2]))

    assert np.median(pitch(rest)[upper]) > 20.0
    closed = api.pose("43E", model=model, face=face).deformed.vertices
    assert np.median(closed[root[upper], 1] - rest[root[upper], 1]) < -6.0
    turned = pitch(closed) - pitch(rest)
    assert np.median(turned[upper]) < -25.0
    assert np.abs(np.median(turned[~upper])) < 5.0
    length = lambda v: np.linalg.norm(v[tip] - v[root], axis=1)
    assert np.allclose(length(closed), length(rest), atol=1e-6)
    at_rest = api.pose("0", model=model, face=face).deformed.vertices
    assert np.abs(at_rest[strands] - rest[strands]).max() < 1e-6


def test_eyes_rotate_with_gaze(model):
    face = get_face("head-1200", model)
    p = api.pose("61E", model=model, face=face)
    assert p.landmarks["left-pupil"][0] - face.mesh.vertices[face.mesh.landmarks["left-pupil"]][0] > 5


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_au4_draws_the_brow_heads_together_and_down(model, name):
    face = get_face(name, model)
    rest = api.pose("0", model=model, face=face).landmarks
    gap = lambda lm: np.linalg.norm(lm["left-brow-head"] - lm["right-brow-head"])
    for expr, closer in (("4C", 2.0), ("4E", 4.0)):
        moved = api.pose(expr, model=model, face=face).landmarks
        assert gap(moved) < gap(rest) - closer, expr
        assert moved["left-brow-head"][1] < rest["left-brow-head"][1] - closer / 2, expr


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_the_duchenne_smile_raises_the_cheeks_and_lower_lids_and_parts_the_lips(model, name):
    face = get_face(name, model)
    rest = api.pose("0", model=model, face=face).landmarks
    for expr, cheek, lid in (("6C+12C", 2.0, 0.8), ("6E+12E", 4.0, 2.0)):
        smile = api.pose(expr, model=model, face=face).landmarks
        for side in ("left", "right"):
            assert smile[f"{side}-cheekbone"][1] - rest[f"{side}-cheekbone"][1] > cheek, expr
            assert smile[f"{side}-lower-lid-mid"][1] - rest[f"{side}-lower-lid-mid"][1] > lid, expr
    parted = api.pose("6D+12D+25", model=model, face=face).landmarks
    gap = parted["inner-upper-lip-mid"][1] - parted["inner-lower-lip-mid"][1]
    assert gap > 2.0


def test_a_face_knows_its_model_and_keeps_what_it_derives(model):
    """What deformation derives from a face's binding is kept on the face, for the model it was
    bound to; deforming it by another model is refused rather than mixing the two."""
    import dataclasses

    from structface.geometry.face import creases, deform
    face = get_face("head-1200", model)
    assert face.model is model
    assert creases(face, model) is creases(face, model)
    state = api.pose("12", model=model).state
    assert np.array_equal(deform(face, state).vertices, deform(face, state, model).vertices)
    other = dataclasses.replace(model)
    with pytest.raises(ValueError, match="another model"):
        deform(face, state, other)


def test_batch_skinning_equals_deform_without_grooves(solver):
    from structface.geometry.builtin import get_face
    from structface.geometry.face import deform, deform_batch
    face = get_face("head-1200", MODEL)
    frames = [api._terms(text, MODEL) for text in ("0", "6+12E", "26E+61C", "1+2+4", "54C")]
    arrays = solver.solve(solver.intensities(frames, MODEL.aus))
    batch = deform_batch(face, arrays, MODEL)
    for f, state in enumerate(solver.states(arrays)):
        if state.furrow.any():
            state = __import__("dataclasses").replace(state, furrow=np.zeros_like(state.furrow))
        assert np.allclose(batch[f], deform(face, state, MODEL).vertices, atol=1e-6), f


def test_batch_skinning_into_a_reused_buffer(solver):
    from structface.geometry.builtin import get_face
    from structface.geometry.face import deform_batch
    face = get_face("head-1200", MODEL)
    frames = [api._terms(text, MODEL) for text in ("51C+12", "26E+61C", "0")]
    arrays = solver.solve(solver.intensities(frames, MODEL.aus))
    buffer = np.full((face.mesh.points, 3, 3), np.nan)
    assert np.array_equal(deform_batch(face, arrays, MODEL, out=buffer),
                          deform_batch(face, arrays, MODEL))
    with pytest.raises(ValueError, match="shape"):
        deform_batch(face, arrays, MODEL, out=np.empty((face.mesh.points, 2, 3)))


def test_deform_sequence_equals_deform_frame_by_frame(solver):
    """Grooves, wrinkles, shading and the head's pose included: the batch is ``deform`` for many
    states at once, within rounding."""
    from structface.geometry.builtin import get_face
    from structface.geometry.face import deform, deform_sequence
    face = get_face("head-1200", MODEL)
    frames = [api._terms(text, MODEL) for text in ("0", "6+12E", "51C+61B+12C", "1+2+4",
                                                     "9+10+17+54C", "26E+43E")]
    arrays = solver.solve(solver.intensities(frames, MODEL.aus))
    batch = deform_sequence(face, arrays, MODEL)
    assert batch.vertices.shape == (len(frames), face.mesh.points, 3)
    for f, state in enumerate(solver.states(arrays)):
        one = deform(face, state, MODEL)
        assert np.allclose(batch.vertices[f], one.vertices, atol=1e-9), f
        for name in ("wrinkle", "wrinkle_angle", "shade"):
            assert np.allclose(getattr(batch, name)[f], getattr(one, name), atol=1e-12), name
    assert np.any(batch.shade[1] > 0) and np.any(batch.vertices[2] != batch.vertices[0])


def test_lids_are_kept_outside_the_eyes_in_many_frames_at_once():
    from structface.geometry.builtin import get_face
    from structface.geometry.face import keep_lids_outside
    face = get_face("head-1200", MODEL)
    rng = np.random.default_rng(4)
    frames = face.mesh.vertices + rng.normal(scale=1.5, size=(4, face.mesh.points, 3))
    together = keep_lids_outside(face, frames)
    for f in range(len(frames)):
        assert np.array_equal(together[f], keep_lids_outside(face, frames[f]))
    centre, radius, lids, reach = face.eyes[0]
    assert np.all(reach[:, 1] > radius)
    from structface.geometry.kernels import LID_REACH_RAMP
    far = np.abs(frames[:, lids] - face.mesh.vertices[lids]).max(axis=-1)
    distance = np.linalg.norm(together[:, lids] - centre, axis=-1)
    open_reach = reach[:, 1] - reach[:, 3]          # a tucked rim keeps its depth
    assert np.all((distance >= open_reach - 1e-9)[far >= LID_REACH_RAMP])
    assert np.all(distance >= np.minimum(reach[:, 0], open_reach) - 1e-9)
