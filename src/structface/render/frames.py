"""An animation's frames as scenes and as images (the renderer's side of ``animate``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from structface.animate.animation import Animation, Frames


def frame_scene(animation: Animation, index: int):
    """The scene of one frame."""
    return _scene(animation, animation.span(index, index + 1), 0)


def _scene(animation: Animation, block: Frames, row: int):
    from structface.geometry.face import creases
    from structface.render.base import Scene

    mesh = animation.face.mesh
    return Scene(block.vertices[row], mesh.triangles, mesh.colors, mesh.material,
                 block.wrinkle[row], block.wrinkle_angle[row], block.shade[row], mesh.cull_mask(),
                 creases(animation.face, animation.model))


def frame_scenes(animation: Animation):
    """Every frame's scene in order, made block by block."""
    for block in animation.blocks():
        for row in range(len(block)):
            yield _scene(animation, block, row)


def rendered_frames(animation: Animation, settings):
    """The animation's frames as sRGB images, in order (``render.base.render_sequence``)."""
    from structface.render.base import render_sequence

    return render_sequence(frame_scenes(animation), animation.frames, settings)
