"""Measured magnitudes per AU (model.measured)."""

from __future__ import annotations

import functools

import pytest

from structface import api
from structface.errors import StructfaceError
from structface.geometry.builtin import get_face
from structface.model.load import load_model
from structface.model.measured import load_targets, measure

TARGETS = load_targets()


HEADS = ("head-5000", "head-30000")


@functools.lru_cache(maxsize=None)
def _vertices(name: str, expression: str):
    model = load_model()
    face = get_face(name, model)
    return face, api.pose(expression, model=model, face=face).deformed.vertices


@pytest.mark.parametrize("name", HEADS)
@pytest.mark.parametrize("target", TARGETS, ids=lambda t: f"{t.pose}-{t.landmark}-{t.measure}")
def test_each_au_moves_as_far_as_faces_are_measured_to(name, target):
    face, rest = _vertices(name, "0")
    _, posed = _vertices(name, target.pose)
    got = measure(target, rest, posed, face)
    assert target.holds(got), f"{got:.2f}, want {target.wanted()} ({target.source})"


def test_the_targets_cite_their_sources():
    measured = [t for t in TARGETS if t.value is not None]
    assert len(measured) >= 6 and len(TARGETS) >= 20
    assert all(t.source.startswith(("[J12]", "[F15]", "[O05]", "[FACS]")) for t in TARGETS)
    assert all(t.within is not None for t in measured)


def test_a_target_without_a_source_is_refused(tmp_path):
    bad = tmp_path / "measured.yaml"
    bad.write_text("format: structface-measured/1\ntargets:\n"
                   "  - {pose: 12E, landmark: mouth-corner, measure: distance, mm: 9}\n")
    with pytest.raises(StructfaceError) as err:
        load_targets(bad)
    assert err.value.line == 3 and "source" in str(err.value)
