"""Invariants of the region solve, checked on generated events (hypothesis)."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import mirrored
from strategies import MODEL, bilateral_codes, events
from structface import api
from structface.model.directions import axis_limits, rotation_limits
from structface.model.facs import AUTerm
from structface.model.macros import expand
from structface.solve.ual import macro_names


def _macros(term):
    return macro_names(term, MODEL.macros)

SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
TOL = 1e-9


def _state(terms):
    return api.solve(terms, model=MODEL)[0]


def _limits():
    out = {}
    for name, region in MODEL.regions.regions.items():
        out[name] = axis_limits(region.max_motion, region.side)
    return out


LIMITS = _limits()


@SETTINGS
@given(events())
def test_clipping_is_never_exceeded(terms):
    state = _state(terms)
    for i, name in enumerate(state.names):
        region = MODEL.regions.regions[name]
        low, high = LIMITS[name]
        own = state.translation[i] if region.is_rigid else state.own[i]
        assert np.all(own >= low - TOL) and np.all(own <= high + TOL), name
        if region.is_rigid:
            rlow, rhigh = rotation_limits(region.rigid.max_rotation, region.side)
            assert np.all(state.rotation[i] >= rlow - TOL) and np.all(state.rotation[i] <= rhigh + TOL)
        if region.is_furrow:
            assert -region.furrow.max_flatten - TOL <= state.furrow[i] <= region.furrow.max_depth + TOL
        assert 0.0 <= state.wrinkle[i] <= 1.0 and 0.0 <= state.line[i] <= 1.0


@SETTINGS
@given(events())
def test_below_every_limit_the_solve_is_linear_in_intensity(terms):
    """Without clipping, gated lines, curves or rotations (rotation is not linear in its angle)
    the solve scales exactly with intensity."""
    half = [AUTerm(t.au, t.side, None, t.intensity(MODEL.aus) / 2) for t in terms]
    full, halved = _state(terms), _state(half)
    gated = any(p.above > 0 for t in terms for name in _macros(t)
                for p in expand(MODEL.macros, name, MODEL.regions))
    curved = any(MODEL.aus.aus[t.au].curve for t in terms)
    turned = bool(np.any(full.rotation))
    if full.clipped.any() or gated or curved or turned:
        return
    assert np.allclose(halved.displacement, full.displacement / 2, atol=1e-9)


TURNS = {51, 52, 55, 56, 61, 62}   # turning or tilting toward one side: symmetric by no means


@SETTINGS
@given(st.sampled_from([c for c in bilateral_codes if c not in TURNS]), st.floats(0.0, 1.0))
def test_a_bilateral_au_is_mirror_symmetric(code, intensity):
    state = _state([AUTerm(code, None, None, intensity)])
    index = {n: i for i, n in enumerate(state.names)}
    for name, i in index.items():
        d = state.displacement[i]
        if name.startswith("left-"):
            twin = state.displacement[index["right-" + name[5:]]]
            assert np.allclose(d, mirrored(twin), atol=1e-9), name
            assert abs(state.furrow[i] - state.furrow[index["right-" + name[5:]]]) < 1e-9
        elif not name.startswith("right-"):
            assert abs(d[0]) < 1e-9, name


@SETTINGS
@given(events(), st.randoms(use_true_random=False))
def test_concurrent_application_is_order_independent(terms, rnd):
    shuffled = list(terms)
    rnd.shuffle(shuffled)
    a, b = _state(terms), _state(shuffled)
    for field in ("displacement", "rotation", "wrinkle", "line", "furrow"):
        assert np.allclose(getattr(a, field), getattr(b, field), atol=1e-9), field


@SETTINGS
@given(events())
def test_zero_intensity_is_the_neutral_face(terms):
    zeroed = [AUTerm(t.au, t.side, None, 0.0) for t in terms]
    state = _state(zeroed)
    for field in ("displacement", "rotation", "wrinkle", "line", "furrow"):
        assert not np.any(getattr(state, field)), field
    assert not np.any(_state([]).displacement)


def _clipped(state) -> bool:
    return bool(state.clipped.any())


@SETTINGS
@given(st.sampled_from(sorted(MODEL.aus.aus)), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_monotone_in_intensity_until_the_clip(code, s1, s2):
    from strategies import sides_for
    low, high = sorted((s1, s2))
    side = sides_for(code)[0]
    weak = _state([AUTerm(code, side, None, low)])
    strong = _state([AUTerm(code, side, None, high)])
    if _clipped(strong):
        return
    grow = np.linalg.norm(strong.displacement, axis=1) - np.linalg.norm(weak.displacement, axis=1)
    assert np.all(grow >= -1e-9)
    assert np.all(np.abs(strong.rotation) >= np.abs(weak.rotation) - 1e-9)
    assert np.all(strong.wrinkle >= weak.wrinkle - 1e-9)


def test_every_au_moves_the_face():
    from strategies import sides_for
    for code in sorted(MODEL.aus.aus):
        state = _state([AUTerm(code, sides_for(code)[0], "E", None)])
        moved = (np.abs(state.displacement).max() + np.abs(state.rotation).max()
                 + state.wrinkle.max() + state.line.max() + np.abs(state.furrow).max())
        assert moved > 0.1, code
