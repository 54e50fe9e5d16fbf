"""Rendering: one Renderer interface, backends imported only when chosen."""

from structface.render.base import RenderSettings, Renderer, get_renderer, view_camera

__all__ = ["RenderSettings", "Renderer", "get_renderer", "view_camera"]
