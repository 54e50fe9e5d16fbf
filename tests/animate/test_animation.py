"""Animations (animate.animation): frames from keyframes, in blocks, streamed."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from structface.animate.animation import animate
from structface.animate.script import parse_script
from structface.geometry.builtin import get_face

from conftest import SCRIPT


@pytest.fixture(scope="module")
def small_face(model):
    return get_face("head-1200", model)


_ANIMATIONS = {}


def _streamed(model, face, script):
    if face.mesh.name not in _ANIMATIONS:
        _ANIMATIONS[face.mesh.name] = animate(script, model=model, face=face, fps=24)
    return _ANIMATIONS[face.mesh.name]


def test_an_animation_has_duration_times_fps_frames(model, small_face):
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    for fps in (10, 24):
        anim = animate(script, model=model, face=small_face, fps=fps)
        assert anim.frames == 3 * fps
        assert anim.vertices.shape == (3 * fps, small_face.mesh.points, 3)
        assert np.all(np.isfinite(anim.vertices))
    # frames at keyframe times are the (smoothed) keyframes
    keys = anim.keyframes.times
    assert np.allclose(animate(script, model=model, face=small_face, fps=20).vertices[0],
                       anim.keyed_vertices[0])
    assert len(keys) > 20


@settings(max_examples=12, deadline=None)
@given(block=st.integers(1, 40), first=st.integers(0, 71), length=st.integers(1, 72))
def test_frames_made_in_blocks_equal_the_whole_sequence(model, small_face, block, first, length):
    """Streamed frames (a block reads only the keyframes it depends on) are the whole
    sequence's, bit for bit, whatever the block size or span."""
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    anim = _streamed(model, small_face, script)
    whole = anim.vertices
    blocks = list(anim.blocks(block))
    assert [b.first for b in blocks] == list(range(0, anim.frames, block))
    for name in ("vertices", "wrinkle", "wrinkle_angle", "shade"):
        assert np.array_equal(np.concatenate([getattr(b, name) for b in blocks]),
                              getattr(anim, name)), name
    last = min(first + length, anim.frames)
    assert np.array_equal(anim.span(first, last).vertices, whole[first:last])


def test_video_frames_are_streamed_not_made_whole(model, small_face):
    """Rendering an animation's frames never holds the whole sequence's points (a long
    narration's would not fit in memory)."""
    from structface.render.base import RenderSettings
    from structface.render.frames import rendered_frames
    script = parse_script(json.dumps(SCRIPT), model.aus, source="s")
    anim = animate(script, model=model, face=small_face, fps=10)
    images = list(rendered_frames(anim, RenderSettings(width=32, height=32)))
    assert len(images) == anim.frames
    assert "_whole" not in vars(anim)
    with pytest.raises(IndexError):
        anim.span(0, anim.frames + 1)
