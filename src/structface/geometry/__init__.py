"""Geometry: point sets bound to regions, skin stretching, rigid figures."""
