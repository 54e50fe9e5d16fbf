"""A user mesh's parts from its materials' names (data/mesh_parts.yaml): its eyeballs, teeth,
gums and tongue and mouth lining drawn and bound as the built-in heads' are (rigid eyeballs
turning about centres fitted to them, teeth with the skull and the jaw), and its transparent
overlays left out. A mesh whose materials name none of these is all skin, as before."""

from __future__ import annotations

import functools
import warnings
from typing import NamedTuple

import numpy as np

from structface.errors import StructfaceWarning
from structface.geometry.mesh import MATERIAL_EYE, MATERIAL_MOUTH, MATERIAL_SKIN, MATERIAL_TEETH

MATERIALS = {"skin": MATERIAL_SKIN, "eyeball": MATERIAL_EYE, "teeth": MATERIAL_TEETH,
             "gums-and-tongue": MATERIAL_MOUTH, "mouth": MATERIAL_MOUTH}


class Parts(NamedTuple):
    triangles: np.ndarray        # the mesh's triangles but those left out
    part: np.ndarray             # (n,) index into names
    names: tuple[str, ...]       # skin first; eyeballs and teeth by side
    material: np.ndarray         # (n,) MATERIAL_*
    landmarks: dict              # eyeball centres and pupils fitted to the eyeballs


def kind_of(material_name: str) -> str:
    """The part a material's name makes it (``skin`` when it names none)."""
    lowered = material_name.lower()
    for kind, words in _words().items():
        if any(word in lowered for word in words):
            return kind
    return "skin"


def without_overlays(triangles: np.ndarray, triangle_material: np.ndarray,
                     material_names: tuple, source: str) -> np.ndarray:
    """Which triangles to keep (a mask): all but the transparent overlays and alpha-textured
    cards (one warning names them): drawn opaque they are bands over the eyes, in the renders
    landmarks are found in as well as in ours."""
    kinds = [kind_of(n) for n in material_names]
    dropped = sorted({n for n, k in zip(material_names, kinds) if k == "left-out"})
    if not dropped:
        return np.ones(len(triangles), dtype=bool)
    warnings.warn(StructfaceWarning(f"{source}: materials left out (transparent or "
                                    f"alpha-textured, drawn as opaque bands): "
                                    f"{', '.join(dropped)}"), stacklevel=2)
    out = np.array([k == "left-out" for k in kinds] + [False])
    return ~out[np.where(triangle_material < 0, len(material_names), triangle_material)]


def mesh_parts(vertices: np.ndarray, triangles: np.ndarray, triangle_material: np.ndarray,
               material_names: tuple, given: dict) -> Parts | None:
    """The parts of a mesh (in its own frame, its overlays left out: ``without_overlays``)
    whose triangles have ``triangle_material`` (indices into ``material_names``, -1 for
    none), sided by its ``given`` landmarks (the iBUG eye and mouth corners); None when its
    materials name no part."""
    kinds = np.array([kind_of(n) for n in material_names] + ["skin"])
    triangle_kind = kinds[np.where(triangle_material < 0, len(material_names), triangle_material)]
    if set(triangle_kind) <= {"skin"}:
        return None
    vertex_kind = np.full(len(vertices), "skin", dtype=object)
    for kind in ("mouth", "gums-and-tongue", "teeth", "eyeball"):      # the last one wins
        vertex_kind[np.unique(triangles[triangle_kind == kind])] = kind
    names, part = ["skin"], np.zeros(len(vertices), dtype=np.int64)
    landmarks: dict = {}
    sides = _sides(vertices, given)
    for kind in ("eyeball", "teeth", "gums-and-tongue", "mouth"):
        members = vertex_kind == kind
        if not members.any():
            continue
        if kind == "gums-and-tongue" or kind == "mouth":
            names.append(kind)
            part[members] = len(names) - 1
            continue
        for name, on_side in sides[kind](members, triangles):
            if on_side.any():
                names.append(name)
                part[on_side] = len(names) - 1
                if kind == "eyeball":
                    landmarks.update(_eye_landmarks(vertices[on_side], name.split("-")[0],
                                                    given))
    material = np.array([MATERIALS[_kind(n)] for n in names])
    return Parts(triangles, part, tuple(names), material[part], landmarks)


def _kind(part_name: str) -> str:
    """A part's kind without its side (left-eyeball: eyeball)."""
    side, _, rest = part_name.partition("-")
    return rest if side in ("left", "right", "upper", "lower") else part_name


def _sides(vertices: np.ndarray, given: dict) -> dict:
    """Functions splitting a part's members into (name, mask) by side: eyeballs by the side of
    the face (the line from the right eye's outer corner to the left's), teeth by the side of
    the mouth (from the mouth up to between the eyes), each connected piece as one."""
    left, right = given["left-eye-outer-corner"], given["right-eye-outer-corner"]
    across = (left - right) / np.linalg.norm(left - right)
    middle = (left + right) / 2
    mouth = (given["left-mouth-corner"] + given["right-mouth-corner"]) / 2
    up = (middle - mouth) / np.linalg.norm(middle - mouth)

    def by(axis, origin, names):
        def split(members, triangles):
            piece = _pieces(members, triangles)
            centres = {p: vertices[piece == p].mean(axis=0) for p in np.unique(piece[members])}
            above = np.zeros(len(vertices), bool)
            for p, centre in centres.items():
                if (centre - origin) @ axis > 0:
                    above |= piece == p
            return ((names[0], members & above), (names[1], members & ~above))
        return split
    return {"eyeball": by(across, middle, ("left-eyeball", "right-eyeball")),
            "teeth": by(up, mouth, ("upper-teeth", "lower-teeth"))}


def _pieces(members: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Each vertex's connected piece among the triangles wholly of ``members`` (-1: none)."""
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    inside = triangles[members[triangles].all(axis=1)]
    n = len(members)
    edges = np.vstack([inside[:, [0, 1]], inside[:, [1, 2]]])
    graph = sp.coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    return np.where(members, label, -1)


def _eye_landmarks(ball: np.ndarray, side: str, given: dict) -> dict:
    """The eyeball's centre (a least-squares sphere) and its pupil (the sphere's point toward
    the middle of its eye's corners, or its front)."""
    solution = np.linalg.lstsq(np.c_[2 * ball, np.ones(len(ball))], (ball ** 2).sum(axis=1),
                               rcond=None)[0]
    centre = solution[:3]
    radius = np.sqrt(max(solution[3] + centre @ centre, 1e-12))
    corners = [given.get(f"{side}-eye-{end}-corner") for end in ("inner", "outer")]
    toward = np.mean(corners, axis=0) - centre if all(c is not None for c in corners) else \
        ball.mean(axis=0) - centre
    toward /= max(np.linalg.norm(toward), 1e-12)
    return {f"{side}-eyeball-centre": centre, f"{side}-pupil": centre + radius * toward}


@functools.lru_cache(maxsize=1)
def _words() -> dict:
    from structface.model.landmarks import default_path
    from structface.yamlio import load_data_file

    _, data = load_data_file(None, default_path("mesh_parts.yaml"),
                             format_tag="structface-mesh-parts/1", keys={"parts"},
                             what="the mesh part names")
    return {kind: tuple(str(w).lower() for w in words) for kind, words in data["parts"].items()}


def dress_for(parts: Parts, colours: np.ndarray | None):
    """A ``dress`` for userface.user_face: each part's material and name, the file's colours
    (or the built-in heads' colours for each part)."""
    from structface.geometry import head

    defaults = {"skin": head.SKIN, "eyeball": head.SCLERA, "teeth": head.TOOTH,
                "gums-and-tongue": head.GUM, "mouth": head.MOUTH}

    def dress(head_vertices: np.ndarray) -> tuple:
        if colours is not None:
            painted = np.asarray(colours, dtype=float)
        else:
            painted = np.array([defaults[_kind(n)] for n in parts.names])[parts.part]
        return painted, parts.material, parts.part, parts.names
    return dress

