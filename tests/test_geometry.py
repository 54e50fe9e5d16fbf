"""The default head, region binding, skin stretching, imported meshes."""

import json

import numpy as np
import pytest

from structface import api
from structface.errors import StructfaceError
from structface.exchange.meshes import read_mesh, write_mesh
from structface.geometry.builtin import describe_faces, get_face
from structface.geometry.head import build_head

SMALL = ("head-400", "head-1200", "head-5000")


def test_four_resolutions_from_about_400_to_30000_points_and_more():
    counts = {f["name"]: f["points"] for f in describe_faces(point_sets=True)}
    assert 300 <= counts["head-400"] <= 500
    assert 1000 <= counts["head-1200"] <= 1400
    assert counts["head-30000"] >= 30000
    assert len(counts) >= 4


@pytest.mark.parametrize("name", SMALL)
def test_the_head_has_its_parts(name):
    mesh = build_head(name)
    for part in ("skin", "left-eyeball", "right-eyeball", "left-caruncle", "right-caruncle",
                 "upper-teeth", "lower-teeth", "tongue", "mouth"):
        assert mesh.part_mask(part).any(), part
    assert mesh.triangles.max() < mesh.points
    assert np.all(np.isfinite(mesh.vertices))
    assert len(mesh.landmarks) > 60


def test_every_resolution_is_the_same_face():
    """Every resolution samples one surface: the outer skin lies on it, and landmark vertices
    come closer to the canonical landmarks as the resolution rises."""
    from structface.geometry.headshape import skin_sdf
    from structface.model.landmarks import load_landmarks
    catalogue = load_landmarks()
    medians = []
    for name in SMALL:
        mesh = build_head(name)
        skin = mesh.vertices[mesh.part_mask("skin")]
        on_surface = np.abs(skin_sdf(skin)) < 0.3
        assert on_surface.mean() > 0.85, name
        errors = [np.linalg.norm(mesh.vertices[v] - catalogue.landmarks[n].position)
                  for n, v in mesh.landmarks.items()]
        medians.append(np.median(errors))
    assert medians == sorted(medians, reverse=True)
    assert medians[-1] < 2.5


def test_the_eye_inner_corner_slopes_from_the_nose_and_shows_its_caruncle():
    """At the canthi's height the skin falls from the nose's side to the lids without a cliff
    (the socket alone left a 16.5 mm drop within 1 mm there, a wedge in three-quarter views),
    and the caruncle lies behind the corner of the lid opening, not in front of the skin."""
    from structface.geometry.head import EYE_INNER
    from structface.geometry.headshape import surface_point
    xs = np.arange(12.0, 23.0, 0.5)
    z = surface_point(np.column_stack([xs, np.full(len(xs), EYE_INNER[1])]))[:, 2]
    assert np.abs(np.diff(z)).max() < 4.0                  # mm per 0.5 mm across
    mesh = build_head("head-5000")
    caruncle = mesh.vertices[mesh.part_mask("left-caruncle")]
    corner = surface_point(np.array([EYE_INNER]))[0]
    assert caruncle[:, 2].max() < corner[2] - 2.0
    assert caruncle[:, 0].min() < EYE_INNER[0] < caruncle[:, 0].max()


def test_landmark_file_lies_on_the_generated_surface():
    from structface.geometry.headshape import skin_sdf
    from structface.model.landmarks import load_landmarks
    interior = ("eyeball-centre", "jaw-joint", "head-pivot", "tongue-tip", "pupil")
    for name, lm in load_landmarks().landmarks.items():
        if any(name.endswith(i) for i in interior):
            continue
        assert abs(skin_sdf(np.array([lm.position]))[0]) < 0.5, name


def test_region_displacements_agree_across_resolutions(model):
    reference = None
    for name in SMALL:
        face = get_face(name, model)
        p = api.pose("1+2+5B+12+26", model=model, face=face)
        if reference is None:
            reference = p.state.displacement
        assert np.allclose(p.state.displacement, reference)


def test_regions_cover_each_resolution(model):
    for name in SMALL:
        face = get_face(name, model)
        labels = face.binding.labels
        assert (labels >= 0).all()
        covered = {model.regions.names[i] for i in np.unique(labels)}
        skin_regions = [n for n, r in model.regions.regions.items()
                        if not r.is_rigid and not r.is_furrow and n != "tongue"]
        share = np.mean([n in covered for n in skin_regions])
        assert share > (0.9 if name == "head-400" else 0.99), (name, share)
        for region in ("left-brow-medial", "left-lip-corner", "chin-boss", "nose-tip",
                       "left-upper-lid"):
            assert region in covered, (name, region)
        # each lip's red has both its bands, but on head-400, whose lips are a few vertices
        for lip in ("upper-lip-red-central", "lower-lip-red-central"):
            bands = model.regions.members(lip)
            present = [band in covered for band in bands]
            assert any(present) if name == "head-400" else all(present), (name, lip)


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_regions_never_grow_across_a_furrow(model, name):
    """No lip region reaches the cheek's side of the nasolabial furrow, nor a cheek region
    the lip's: an edge that crosses a furrow's path is no path for a region's growth (nor for
    the skin weights' blur). On head-5000 the 3-mm strip alone let the lip corner's edges
    step over it (5-mm columns) onto the cheek."""
    face = get_face(name, model)
    names, v, labels = model.regions.names, face.mesh.vertices, face.binding.labels
    path = np.array([face.landmark_positions[f"left-{n}"] for n in
                     ("alare", "nasolabial-top", "nasolabial-mid", "nasolabial-end")])
    along = (v[:, 1] > path[-1, 1]) & (v[:, 1] < path[0, 1]) & (v[:, 2] > 0)
    furrow_x = np.interp(v[:, 1], path[::-1, 1], path[::-1, 0])
    cheek_side = along & (v[:, 0] > furrow_x + 1.5)
    lip_side = along & (v[:, 0] < furrow_x - 1.5) & (v[:, 0] > 0)
    of = lambda *regions: np.isin(labels, [names.index(f"left-{r}") for r in regions])
    assert cheek_side.sum() > 20 and lip_side.sum() > 20
    assert not np.any(cheek_side & of("upper-lip-lateral", "upper-lip-medial", "lip-corner",
                                      "upper-lip-red-lateral-outer",
                                      "upper-lip-red-lateral-inner"))
    assert not np.any(lip_side & of("infraorbital", "malar", "buccal", "lateral-cheek"))


def test_weights_are_a_partition_of_unity(model):
    face = get_face("head-1200", model)
    soft = face.binding.soft
    rigid = np.zeros(face.mesh.points)
    for _, verts, w in face.binding.rigid:
        rigid[verts] += w
    total = np.asarray(soft.sum(axis=1)).ravel() + rigid
    assert np.allclose(total, 1.0)


def test_crease_weights_are_each_vertex_own_region_blurred_within_its_smoothing(model):
    face = get_face("head-1200", model)
    crease, labels = face.binding.crease.tocsr(), face.binding.labels
    assert np.allclose(np.asarray(crease.sum(axis=1)).ravel(), 1.0)
    own = np.asarray(crease[np.arange(face.mesh.points), labels]).ravel()
    assert np.median(own) == 1.0 and own.min() > 0.0     # most vertices are wholly their own


def test_forehead_wrinkles_stay_off_the_scalp(model):
    """AU1+2 wrinkle the forehead up to the hairline; the scalp (wrinkle capacity 0) does not
    wear them, although its front follows the forehead's motion in part."""
    face = get_face("head-5000", model)
    v, names = face.mesh.vertices, model.regions.names
    wrinkle = api.pose("1+2", model=model, face=face).deformed.wrinkle
    forehead = np.isin(face.binding.labels, [names.index(n) for n in names
                                              if n.endswith("forehead-lateral")
                                              or n == "forehead-central"])
    assert wrinkle[forehead].max() > 0.2
    crown = (v[:, 1] > 90.0) & (face.mesh.part == face.mesh.part_names.index("skin"))
    assert crown.sum() > 100 and wrinkle[crown].max() == 0.0
    midline_forehead = forehead & (np.abs(v[:, 0]) < 3.0)
    assert v[midline_forehead, 1].max() < 76.0        # trichion, the hairline, is at y = 72


def test_skin_showing_a_neighbours_wrinkles_runs_them_at_its_angle(model):
    """AU4's frown lines are vertical (90 degrees) on the glabella; the glabellar furrows'
    strips beside it show them in part (their own regions have none) and run them at the
    glabella's angle, not at their own 0 (which crossed the lines within the triangles there).
    Their lower ends, beside the nose root, show its horizontal lines more (at 0 degrees)."""
    face = get_face("head-30000", model)
    names, labels = model.regions.names, face.binding.labels
    deformed = api.pose("4E", model=model, face=face).deformed
    strip = np.isin(labels, [names.index(n) for n in names if n.endswith("glabellar-furrow")])
    above_the_nose_root = face.mesh.vertices[:, 1] > 17.0
    showing = strip & above_the_nose_root & (deformed.wrinkle > 0.1)
    assert showing.sum() >= 4
    assert np.all(deformed.wrinkle_angle[showing] == 90.0)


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


@pytest.mark.parametrize("name", SMALL)
def test_the_mouth_cavity_and_tongue_turn_their_poles_to_the_sides(name):
    """The cavity's and the tongue's latitude-longitude poles (where many vertices share one
    point and the triangles fan out) lie at their left and right ends, out of sight: facing
    the viewer through the open mouth, the cavity's pole shaded as spokes and a seam down the
    middle."""
    mesh = build_head(name)
    for part in ("mouth", "tongue"):
        v = mesh.vertices[mesh.part_mask(part)]
        _, first, count = np.unique(np.round(v, 6), axis=0, return_index=True,
                                    return_counts=True)
        poles = v[first[count > 2]]
        centre_x = (v[:, 0].max() + v[:, 0].min()) / 2
        assert len(poles) == 2
        assert np.allclose(np.sort(poles[:, 0] - centre_x),
                           [v[:, 0].min() - centre_x, v[:, 0].max() - centre_x])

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


def _turned_over(rest: np.ndarray, moved: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Which triangles' normals point against their rest normals: skin folded over."""
    def normals(points):
        a, b, c = (points[triangles[:, k]] for k in range(3))
        return np.cross(b - a, c - a)
    return np.einsum("ij,ij->i", normals(rest), normals(moved)) < 0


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


def test_parted_regions_never_blend_where_a_mesh_joins_them(model):
    """A scan with closed eyes joins the lids with edges; `upper-lid // lower-lid` keeps the
    weights' blur from crossing there (without it the upper lids of a 40,962-point sphere head
    took up to a third of the lower lids' motion). On a small strip of two regions joined by
    edges, the blur mixes them unless they are parted."""
    import dataclasses

    import scipy.sparse as sp

    from structface.geometry.binding import _smooth, mesh_edges
    from structface.geometry.mesh import Mesh
    names = model.regions.names
    upper, lower = names.index("left-upper-lid"), names.index("left-lower-lid")
    columns = 8
    grid = np.array([[x, y, 0.0] for y in range(4) for x in range(columns)], dtype=float)
    triangles = np.array([t for y in range(3) for x in range(columns - 1) for t in (
        (y * columns + x, y * columns + x + 1, (y + 1) * columns + x + 1),
        (y * columns + x, (y + 1) * columns + x + 1, (y + 1) * columns + x))])
    mesh = Mesh("strip", grid * 0.5, triangles, np.ones((len(grid), 3)),
                np.zeros(len(grid), dtype=np.int64), np.zeros(len(grid), dtype=np.int64),
                ("skin",), {})
    labels = np.where(grid[:, 1] >= 2, upper, lower)
    own = sp.csr_matrix((np.ones(len(grid)), (np.arange(len(grid)), labels)),
                        shape=(len(grid), len(names)))
    rigid = np.array([model.regions.regions[n].is_rigid for n in names])
    edges = mesh_edges(triangles)
    crossing = np.zeros(len(edges), dtype=bool)
    unparted = dataclasses.replace(model.regions, connections=tuple(
        c for c in model.regions.connections if c.kind != "part"))
    (mixed,) = _smooth((own,), mesh, labels, unparted, rigid, edges, crossing)
    (kept,) = _smooth((own,), mesh, labels, model.regions, rigid, edges, crossing)
    assert mixed[labels == upper][:, lower].sum() > 0
    assert kept[labels == upper][:, lower].sum() == 0.0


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


def test_the_default_head_has_vertices_inside_its_lips(model):
    """head-5000's lip colour lies on vertices between each vermilion border and the lips'
    meeting line (it had none there: its lips were a blur)."""
    mesh = build_head("head-5000")
    v, skin = mesh.vertices, mesh.part_mask("skin")
    front = skin & (np.abs(v[:, 0]) < 6.0) & (v[:, 2] > 0)
    assert np.any(front & (v[:, 1] > -63.0) & (v[:, 1] < -59.0))      # upper vermilion
    assert np.any(front & (v[:, 1] < -69.0) & (v[:, 1] > -75.0))      # lower vermilion


@pytest.mark.parametrize("name", ["head-5000", "head-30000"])
def test_the_brows_are_hairs_from_head_to_tail(name):
    """Along each brow every 5 mm has hairs, and the skin under them is shaded (the brows were
    painted bands; on head-5000 with 4.7-mm rows, faint blotches)."""
    from structface.geometry.head import BROW, SKIN
    mesh = build_head(name)
    v = mesh.vertices
    hair, skin = mesh.part_mask("brow-hairs"), mesh.part_mask("skin")
    shaded = skin & (v[:, 2] > -30) & (v[:, 1] > 10) & (v[:, 1] < 35) & \
        (np.linalg.norm(mesh.colors - BROW, axis=1) < 0.65 * np.linalg.norm(SKIN - BROW))
    for side in (1, -1):
        x = side * v[:, 0]
        for start in range(16, 56, 5):
            inside = (x >= start) & (x < start + 5)
            assert np.count_nonzero(hair & inside) >= 3 * 8, (side, start)
            assert np.any(shaded & inside), (side, start)


def test_lashes_close_with_their_lids(model):
    """Each lash moves as the lid margin at its root: at 43E its tip comes down as far as its
    root, within a millimetre, and the upper lashes end below where they began (bound as
    islands of their own, a lash's tip, 8 mm out from the lid, followed other skin)."""
    from structface.geometry.binding import _roots
    face = get_face("head-5000", model)
    lashes = np.flatnonzero(face.mesh.part_mask("lashes"))
    roots = _roots(face.mesh, lashes)
    closed = api.pose("43E", model=model, face=face).deformed.vertices
    moved = closed - face.mesh.vertices
    assert np.linalg.norm(moved[lashes] - moved[roots], axis=1).max() < 1.0
    upper = face.mesh.vertices[roots, 1] > face.pivots["left-eyeball"][1]
    assert np.median(moved[lashes[upper], 1]) < -6.0


def _upper_lip_border(mesh, xs):
    """The height (mm) where the upper vermilion border is, at each x: going down from the
    skin above, where the lip's share of the colour, interpolated over the triangles as the
    renderer interpolates it, first passes a half."""
    from structface.geometry.head import LIP, SKIN, STOMION_Y
    v, t = mesh.vertices, mesh.triangles
    lipness = (mesh.colors - SKIN) @ (LIP - SKIN) / np.dot(LIP - SKIN, LIP - SKIN)
    near = mesh.part_mask("skin")[t].all(1) & (v[t, 2].min(1) > 0) & \
        (np.abs(v[t, 0]).max(1) < 26) & (v[t, 1].min(1) > STOMION_Y + 0.5) & \
        (v[t, 1].max(1) < STOMION_Y + 16)
    ys = np.arange(STOMION_Y + 15, STOMION_Y + 1, -0.05)
    x, y = np.meshgrid(xs, ys)
    field = np.zeros(x.shape)
    for a, b, c in t[near]:
        (x0, y0), (x1, y1), (x2, y2) = v[a, :2], v[b, :2], v[c, :2]
        det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        if abs(det) < 1e-12:
            continue
        s = ((x - x0) * (y2 - y0) - (x2 - x0) * (y - y0)) / det
        r = ((x1 - x0) * (y - y0) - (x - x0) * (y1 - y0)) / det
        inside = (s >= 0) & (r >= 0) & (s + r <= 1)
        field[inside] = ((1 - s - r) * lipness[a] + s * lipness[b] + r * lipness[c])[inside]
    return ys[np.argmax(field > 0.5, axis=0)]


@pytest.mark.parametrize("name,roughness", [("head-5000", 0.3), ("head-30000", 0.15)])
def test_the_upper_lip_border_has_no_saw_teeth(name, roughness):
    """The vermilion border is a smooth curve (the Cupid's bow included), not a saw-tooth with
    the columns' period: its height's RMS departure from a smooth fit across the mouth's
    middle 30 mm stays small (colours sampled at the vertices alone: 0.53 and 0.22 mm)."""
    xs = np.arange(-15, 15.01, 0.25)
    heights = _upper_lip_border(build_head(name), xs)
    smooth = np.polyval(np.polyfit(xs, heights, 8), xs)
    assert np.ptp(heights) > 1.0          # the border was found, bow and all
    assert np.sqrt(np.mean((heights - smooth) ** 2)) < roughness


def test_eyes_rotate_with_gaze(model):
    face = get_face("head-1200", model)
    p = api.pose("61E", model=model, face=face)
    assert p.landmarks["left-pupil"][0] - face.mesh.vertices[face.mesh.landmarks["left-pupil"]][0] > 5


def test_obj_and_ply_round_trip(tmp_path):
    mesh = build_head("head-400")
    for suffix in (".obj", ".ply"):
        path = tmp_path / f"face{suffix}"
        write_mesh(path, mesh.vertices, mesh.triangles, mesh.colors, comment="test")
        vertices, triangles = read_mesh(path)
        assert np.allclose(vertices, mesh.vertices, atol=1e-4)
        assert np.array_equal(triangles, mesh.triangles)


def test_an_imported_mesh_of_another_topology_is_animated(model, imported):
    path, to_scan = imported
    face = api.face(path, model=model)
    assert face.frame.scale == pytest.approx(1000.0, rel=0.02)
    default = get_face("head-5000", model)
    p = api.pose("12E", model=model, face=face)
    q = api.pose("12E", model=model, face=default)
    # the same region and action files drive it: region motion matches the default head's
    assert np.allclose(p.state.displacement, q.state.displacement, atol=0.5)
    rise = p.landmarks["left-mouth-corner"][1] - face.landmark_positions["left-mouth-corner"][1]
    assert rise > 3.0
    labels = {model.regions.names[i] for i in np.unique(face.binding.labels)}
    assert {"left-lip-corner", "left-brow-medial", "chin-boss"} <= labels


def test_landmark_file_mistakes_are_clear(tmp_path, model):
    mesh = build_head("head-400")
    write_mesh(tmp_path / "m.obj", mesh.vertices, mesh.triangles)
    cases = {
        "missing": None,
        "notjson": "{",
        "short": json.dumps({"ibug68": [[0, 0, 0]] * 10}),
        "badindex": json.dumps({"ibug68": [10 ** 9] * 68}),
        "badname": json.dumps({"named": {"nose-tipp": [0, 0, 0]}}),
    }
    for name, text in cases.items():
        landmarks = tmp_path / f"{name}.json"
        if text is not None:
            landmarks.write_text(text)
        with pytest.raises(StructfaceError) as info:
            api.face(tmp_path / "m.obj", landmarks=landmarks, model=model)
        assert str(landmarks) in str(info.value) or name == "missing"


def test_unknown_face_name(model):
    with pytest.raises(StructfaceError, match="built-in faces"):
        get_face("head-7", model)


def test_a_cached_binding_is_the_binding_and_follows_the_regions(tmp_path, monkeypatch, model):
    import dataclasses

    from structface.geometry import meshcache
    from structface.geometry.binding import bind_mesh

    monkeypatch.setenv("STRUCTFACE_CACHE", str(tmp_path))
    mesh = build_head("head-400")
    positions = {n: np.array(lm.position) for n, lm in model.landmarks.landmarks.items()}
    homes = model.regions.homes(positions)
    calls = []

    def bind(*args, **kwargs):
        calls.append(1)
        return bind_mesh(*args, **kwargs)

    fresh = meshcache.cached_binding(mesh, model.regions, positions, homes, True, bind)
    stored = meshcache.cached_binding(mesh, model.regions, positions, homes, True, bind)
    assert len(calls) == 1
    for name in ("labels", "furrow_region", "furrow_profile", "centroids"):
        assert np.array_equal(getattr(fresh, name), getattr(stored, name), equal_nan=True)
    for name in ("soft", "crease"):
        a, b = getattr(fresh, name), getattr(stored, name)
        assert (a != b).nnz == 0 and a.shape == b.shape
    assert [(r, v.tolist(), w.tolist()) for r, v, w in fresh.rigid] == \
        [(r, v.tolist(), w.tolist()) for r, v, w in stored.rigid]
    # other regions, or the sharp (unsmoothed) weights, are bound afresh
    meshcache.cached_binding(mesh, model.regions, positions, homes, False, bind)
    regions = dataclasses.replace(model.regions, max_hops=model.regions.max_hops + 1)
    meshcache.cached_binding(mesh, regions, positions, homes, True, bind)
    assert len(calls) == 3
    # a damaged entry is bound again
    for entry in tmp_path.glob("binding-*.npz"):
        entry.write_bytes(b"not an npz")
    again = meshcache.cached_binding(mesh, model.regions, positions, homes, True, bind)
    assert len(calls) == 4 and np.array_equal(again.labels, fresh.labels)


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
