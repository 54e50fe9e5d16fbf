"""The generated heads (geometry.head, headshape): resolutions, parts, landmarks, lips, brows."""

import numpy as np
import pytest

from structface.geometry.builtin import describe_faces
from structface.geometry.head import build_head

SMALL = ("head-400", "head-1200", "head-5000")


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


def test_the_upper_lashes_fan_toward_the_outer_corner():
    """Curling straight up, the upper lashes stood over an open eye as a comb of parallel
    hairs in a front view: the outer ones' tips now lie well out from their roots, the inner
    ones' a little toward the nose (0.38 mm out at the outer quarter, before)."""
    from structface.geometry.head import lash_strands

    margin = np.column_stack([np.linspace(17, 46, 30), np.full(30, 4.0), np.linspace(4, -8, 30)])
    corners, _ = lash_strands(margin, {"left-upper-lid": list(range(30))}, ordered=True)
    strands = corners.reshape(-1, 9, 3)
    root, tip = strands[:, :2].mean(axis=1), strands[:, 8]
    order = np.argsort(root[:, 0])
    lean = (tip[:, 0] - root[:, 0])[order]
    quarter = len(order) // 4
    assert lean[-quarter:].mean() > 0.6 and lean[:quarter].mean() < 0.0
    assert (tip[:, 1] > root[:, 1] + 1.5).all()          # and still up
