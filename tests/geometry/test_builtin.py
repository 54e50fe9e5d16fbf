"""The built-in faces by name (geometry.builtin) and their stored counts."""

import pytest

from structface.errors import StructfaceError
from structface.geometry.builtin import get_face


def test_unknown_face_name(model):
    with pytest.raises(StructfaceError, match="built-in faces"):
        get_face("head-7", model)


@pytest.mark.parametrize("name", ["head-400", "head-1200", "head-5000", "head-30000"])
def test_the_stored_face_counts_are_the_heads_counts(name):
    from structface.geometry.builtin import stored_faces
    from structface.geometry.head import build_head
    mesh = build_head(name)
    stored = stored_faces()[name]
    assert (stored["points"], stored["triangles"]) == (mesh.points, len(mesh.triangles))
