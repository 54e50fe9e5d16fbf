"""The frames solver (solve.frames) held to the reference resolver (solve.ual)."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from structface import api
from structface.solve.frames import FrameSolver
from structface.solve.ual import initialise, resolve

from strategies import MODEL, events

FIELDS = ("displacement", "own", "carried", "rotation", "translation", "wrinkle", "line",
          "furrow", "clipped")


@pytest.fixture(scope="module")
def solver():
    homes, pivots = api.face_frame(MODEL)
    return FrameSolver(MODEL.regions, MODEL.macros, MODEL.aus, homes, pivots)


def reference(terms):
    homes, pivots = api.face_frame(MODEL)
    actions, _ = initialise(terms, regions=MODEL.regions, macros=MODEL.macros, catalog=MODEL.aus)
    return resolve(actions, regions=MODEL.regions, homes=homes, pivots=pivots)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.filter_too_much])
@given(events(max_size=6))
def test_batch_equals_the_reference_resolver(solver, terms):
    arrays = solver.solve(solver.intensities([terms], MODEL.aus))
    expected = reference(terms)
    for field in FIELDS:
        assert np.allclose(arrays[field][0], getattr(expected, field), atol=1e-9), field
    busy = np.abs(expected.wrinkle) > 0
    assert np.allclose(arrays["wrinkle_angle"][0][busy], expected.wrinkle_angle[busy])


def test_many_frames_at_once(solver):
    frames = [api._terms(text, MODEL) for text in ("0", "1+2+5B+26", "6+12+25", "R12A+L14",
                                                     "43E", "51C+61B", "9+10+17", "4+7+23")]
    arrays = solver.solve(solver.intensities(frames, MODEL.aus))
    for f, terms in enumerate(frames):
        assert np.allclose(arrays["displacement"][f], reference(terms).displacement, atol=1e-9)


def test_lagged_keyframes_keep_their_carried_part_fitting_the_figures():
    """The animation's lag changes displacement and the figures' pose together; what the
    figures carry (which the skinning applies vertex by vertex) is made to fit the lagged pose
    again, and the own part is the rest."""
    from structface.animate.script import AUEvent, AUScript
    from structface.animate.timeline import solve_keyframes
    from structface.solve.frames import solver_for

    homes, pivots = api.face_frame(MODEL)
    script = AUScript((AUEvent(26, None, intensity=1.0, start=0.1, apex=0.25, release=0.45,
                               end=0.55),
                       AUEvent(61, None, intensity=0.8, start=0.2, apex=0.3, release=0.5,
                               end=0.6)), 0.9)
    keys = solve_keyframes(script, MODEL, homes, pivots)
    arrays = keys.arrays
    solver = solver_for(MODEL, homes, pivots)
    assert np.abs(arrays["carried"]).max() > 1.0
    assert np.allclose(arrays["carried"], solver.carried(arrays["rotation"],
                                                          arrays["translation"]), atol=1e-12)
    assert np.allclose(arrays["own"] + arrays["carried"], arrays["displacement"], atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10 ** 6))
def test_compiled_figure_motion_equals_the_reference_rigid_transform(seed):
    from structface.solve.kernels import figure_motions
    from structface.solve.ual import glide_table, rigid_transform
    rng = np.random.default_rng(seed)
    homes, pivots = api.face_frame(MODEL)
    names = MODEL.regions.names
    rigid = [i for i, n in enumerate(names) if MODEL.regions.regions[n].is_rigid]
    table = (np.array([pivots.get(n, (0.0, 0.0, 0.0)) for n in names], dtype=float),
             *glide_table(MODEL.regions, names))
    rotation = np.zeros((3, len(names), 3))
    translation = np.zeros((3, len(names), 3))
    rotation[:, rigid] = rng.uniform(-30, 30, (3, len(rigid), 3))
    translation[:, rigid] = rng.uniform(-5, 5, (3, len(rigid), 3))
    rotation[0] = translation[0] = 0.0              # a frame where nothing moves
    share = rng.uniform(0.2, 1.0)
    matrices, offsets, moving = figure_motions(rotation, translation, np.array(rigid),
                                               np.full(len(rigid), share), *table)
    points = rng.uniform(-80, 80, (5, 3))
    assert not moving[0].any() and moving[1:].all()
    for f in range(3):
        for g, i in enumerate(rigid):
            region = MODEL.regions.regions[names[i]]
            expected = rigid_transform(region, pivots[names[i]], rotation[f, i] * share,
                                       translation[f, i] * share, points)
            assert np.allclose(points @ matrices[f, g].T + offsets[f, g], expected, atol=1e-9)


def test_the_region_database_lists_the_carries_the_solver_uses(solver):
    """Geometry reads what the rigid figures carry from the region database, without building
    a frames solver: the same groups and factors as the solver's."""
    listed = {r: (t.tolist(), u.tolist(), d.tolist()) for r, t, u, d in MODEL.regions.carries()}
    for r, _, targets, up, down in solver.carry_groups:
        assert listed[r] == (targets.tolist(), up.tolist(), down.tolist())
