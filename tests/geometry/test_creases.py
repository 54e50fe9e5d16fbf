"""The crease field and the skin's surface detail (geometry.creases): wrinkles, lines, pores."""

from __future__ import annotations

import numpy as np
import pytest

from structface import api
from structface.errors import StructfaceError
from structface.geometry.builtin import get_face
from structface.geometry.face import creases
from structface.model.landmarks import load_landmarks
from structface.model.regions import load_regions
from structface.render import RenderSettings


def _region_points(face, model, name):
    index = list(model.regions.regions).index(name)
    return np.flatnonzero(face.binding.labels == index)


def _mean_pores(face, model, name):
    return float(creases(face, model)[_region_points(face, model, name), 8].mean())


def _nose_close_up(face, model, field, size=384):
    """The nose seen from 200 mm off the face's centre: a pixel is about 0.14 mm at its tip, a
    pore's cell 6 pixels."""
    from structface.render import get_renderer
    from structface.render.base import Scene
    mesh = face.mesh
    n = mesh.points
    scene = Scene(mesh.vertices, mesh.triangles, mesh.colors, mesh.material, np.zeros(n),
                  np.zeros(n), np.zeros(n), mesh.cull_mask(), field)
    settings = RenderSettings(width=size, height=size, view="front", distance_mm=200.0)
    image = get_renderer().render(scene, settings).astype(float)
    return image[size // 3: 2 * size // 3, size // 3: 2 * size // 3]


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


def test_forehead_creases_arch_with_the_brows(model):
    """Along one height the crease coordinate changes (the lines follow the brows' arch): a
    straight field at angle 0 would keep it constant."""
    face = get_face("head-30000", model)
    field = creases(face, model)
    v = face.mesh.vertices
    band = (np.abs(v[:, 1] - 45.0) < 1.0) & (v[:, 2] > -20) & (field[:, 3] > 0)
    band &= np.isin(np.arange(len(v)), np.concatenate(
        [_region_points(face, model, n) for n in ("forehead-central", "left-forehead-medial",
                                                  "left-forehead-lateral")]))
    assert band.sum() > 20
    order = np.argsort(v[band, 0])
    coordinate = field[band, 0][order]
    assert coordinate.max() - coordinate.min() > 0.5      # half a spacing at least


def test_crows_feet_fan_out_from_the_eye_corner(model):
    face = get_face("head-30000", model)
    field = creases(face, model)
    mine = _region_points(face, model, "left-eye-outer-canthus")
    directions = np.degrees(np.arctan2(field[mine, 2], field[mine, 1]))
    assert np.ptp(directions) > 60


def test_a_few_forehead_lines_show_at_1_and_2(model):
    """Down the forehead's middle, raised brows darken a few separate lines, not stripes every
    few millimetres (the old ripple drew one every 3.2 mm: 12 across the forehead)."""
    face = get_face("head-30000", model)
    settings = RenderSettings(width=512, height=512)
    lum = lambda expr: api.render(api.pose(expr, model=model, face=face), settings).mean(axis=2)
    raised, rest = lum("1E+2E"), lum("1B+2B")
    column = (raised[40:150, 250:262] - rest[40:150, 250:262]).mean(axis=1)
    dark = column < -4.0
    lines = np.count_nonzero(dark[1:] & ~dark[:-1]) + int(dark[0])
    assert 2 <= lines <= 5


def test_a_crease_with_two_layouts_is_refused(tmp_path, data_copy):
    path = data_copy / "regions.yaml"
    text = path.read_text()
    old = "crease: {spacing: 3.5, around: eye-outer-corner}"
    assert old in text
    path.write_text(text.replace(old, "crease: {spacing: 3.5, around: eye-outer-corner, angle: 10}"))
    with pytest.raises(StructfaceError) as err:
        load_regions(path, landmarks=load_landmarks(None))
    assert "one of along, around, meridians, rings, angle" in str(err.value) and err.value.line is not None


def test_pores_are_deepest_on_the_nose_and_absent_under_the_hair(model):
    face = get_face("head-5000", model)
    nose, lips = _mean_pores(face, model, "nose-tip"), _mean_pores(face, model, "lower-lip-red-central-outer")
    assert nose > 0.9 and lips < 0.2
    assert _mean_pores(face, model, "scalp") < 0.05


def test_pores_show_close_up_and_fade_where_a_pixel_is_coarser(model):
    """Close up, the pores roughen the nose's skin (its brightness varies more from pixel to
    pixel); at the standard 512-pixel view they are not drawn, rather than aliasing."""
    face = get_face("head-30000", model)
    field = creases(face, model)
    smooth = field.copy()
    smooth[:, 8] = 0.0
    rough = lambda image: float(np.abs(np.diff(image.mean(axis=-1), axis=1)).mean())
    assert rough(_nose_close_up(face, model, field)) > 1.5 * rough(_nose_close_up(face, model, smooth))
    pose = api.pose("0", model=model, face=face)
    standard = api.render(pose, RenderSettings(width=512, height=512))
    from structface.render import get_renderer
    from structface.render.base import Scene
    d = pose.deformed
    plain = get_renderer().render(Scene(d.vertices, face.mesh.triangles, face.mesh.colors,
                                        face.mesh.material, d.wrinkle, d.wrinkle_angle, d.shade,
                                        face.mesh.cull_mask(), smooth),
                                  RenderSettings(width=512, height=512))
    assert np.array_equal(standard, plain)


def test_pores_out_of_range_are_refused(data_copy):
    path = data_copy / "regions.yaml"
    text = path.read_text()
    assert "    pores: 1.0\n" in text
    path.write_text(text.replace("    pores: 1.0\n", "    pores: 1.5\n", 1))
    with pytest.raises(StructfaceError) as err:
        load_regions(path, landmarks=load_landmarks(None))
    assert "pores must be at most 1" in str(err.value) and err.value.line is not None
