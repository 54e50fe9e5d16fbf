"""A face: a mesh bound to the region database, which the region solve deforms.

Post-animation (paper 7.4): skin stretching moves every vertex from the region centroids; lids are
kept outside the eyeballs, and their lashes turn with them; furrow strips sink by their depth;
wrinkles become shading; then the head's own rotation (AU51-58) turns everything, the neck
bending between the head and its base.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from structface import sharing
from structface.geometry import meshcache
from structface.geometry.binding import (ATTACH_NEIGHBOURS, MeshBinding, _roots, bind_mesh,
                                         mesh_edges, skin_anchors)
from structface.geometry.mesh import MATERIAL_SKIN, Mesh
from structface.model.load import Model
from structface.geometry.kernels import (LID_CLOSING, LID_KNEE, LID_OVERLAP, LID_REACH_RAMP,
                                         cut_grooves,
                                         deform_frames, pose_points, surface_attributes,
                                         vertex_normals)
from structface.solve.kernels import figure_motions
from structface.solve.ual import RegionState, rigid_transform, rotation_matrix

EYE_CLEARANCE = 0.35
MAX_LID_SAG = 2.0           # mm: the most a coarse lid is held off the eye for its long edges
LID_STRETCH = 1.5           # a closing lid's edges over the cornea grow to about this times rest
HEAD_FIGURE = "skull"
NECK_GROUP = "neck"
NECK_SHARE = 0.5            # the neck's share of the head's pose, for points without a mesh
# A mesh's neck vertices lie at levels from its base (0) to where it meets the head (1), in
# this many steps, and each level takes its share of the head's pose (``NeckBend``): at 60
# degrees of turn a step is 0.5 degree, 0.4 mm at the neck's side. (One share of 0.5 for
# every neck vertex tore the jaw-neck junction into a staircase.)
HEAD_SHARE_STEPS = 128
SHARE_LEVELS = np.arange(HEAD_SHARE_STEPS + 1) / HEAD_SHARE_STEPS
NECK_BASE_MM = 3.0          # the neck's lowest vertices within this height are its fixed base


@dataclass(frozen=True)
class Face:
    """A mesh with its landmark positions, region homes and skin binding."""

    mesh: Mesh
    landmark_positions: Mapping[str, np.ndarray]
    homes: Mapping[str, np.ndarray]
    pivots: Mapping[str, np.ndarray]
    binding: MeshBinding
    eyes: tuple                      # ((centre, radius, lid vertex indices, their reach), ...)
    # a user's mesh's own frame and units (userface.Similarity: to_mesh maps the head frame
    # back to it), which its exports are written in; None for a built-in head
    frame: object = None
    model: object = None             # the Model its binding was made for
    # a user mesh's texture coordinates and materials, or a fitted face's skin texture,
    # written back on export (geometry.look.Appearance); None for others
    appearance: object = None

    def derived(self, name: str, model, make):
        """``make(self, model)``, made once per face and model and kept on the face (what the
        deformation and the renderer derive from the binding: figure shares, crease field)."""
        if self.model is not None and model is not self.model:
            raise ValueError(f"{self.name} is bound to another model")
        store = self.__dict__.setdefault("_derived", {})
        if name not in store:
            store[name] = make(self, model)
        return store[name]

    @property
    def name(self) -> str:
        return self.mesh.name

    def __repr__(self) -> str:
        return (f"<Face {self.name}: {self.mesh.points} points, {len(self.mesh.triangles)} "
                f"triangles{', its own frame' if self.frame is not None else ''}>")

    def own(self, vertices: np.ndarray) -> np.ndarray:
        """Head-frame vertices in the face's own frame and units."""
        return vertices if self.frame is None else self.frame.to_mesh(vertices)


@dataclass(frozen=True)
class Deformed:
    vertices: np.ndarray             # (n, 3) world
    wrinkle: np.ndarray              # (n,)
    wrinkle_angle: np.ndarray        # (n,)
    shade: np.ndarray                # (n,)


def make_face(mesh: Mesh, model: Model, landmark_positions: Mapping[str, np.ndarray], *,
              smooth: bool = True) -> Face:
    homes = model.regions.homes(landmark_positions)
    pivots = model.regions.pivots(landmark_positions)
    binding = meshcache.cached_binding(mesh, model.regions, landmark_positions, homes, smooth,
                                       bind_mesh)
    eyes, longest = [], _longest_edges(mesh)
    drawn = np.zeros(mesh.points, bool)
    drawn[mesh.triangles] = True
    for side in ("left", "right"):
        part = mesh.part_mask(f"{side}-eyeball") & drawn
        if not part.any():
            continue
        centre = np.asarray(pivots[f"{side}-eyeball"])
        radius = _front_radius(mesh.vertices[part], centre,
                               landmark_positions.get(f"{side}-pupil"))
        near = np.linalg.norm(mesh.vertices - centre, axis=1) < radius + 12.0
        lids = np.flatnonzero(near & mesh.part_mask("skin"))
        rest = np.linalg.norm(mesh.vertices[lids] - centre, axis=1)
        drop = _lid_drop(mesh.vertices[lids], landmark_positions, side)
        reach, tuck = _lower_lid_reach(mesh.vertices[lids], rest,
                                       _lid_reach(longest[lids], radius), mesh.vertices[part],
                                       centre, radius)
        eyes.append((centre, radius, lids, np.column_stack([rest, reach, drop, tuck])))
    return Face(mesh, dict(landmark_positions), homes, pivots, binding, tuple(eyes),
                model=model)


def _front_radius(ball: np.ndarray, centre: np.ndarray, pupil) -> float:
    """How far the eyeball (its drawn points ``ball``) reaches from ``centre`` where lids can
    cover it: its front half (toward ``pupil``; all of it without one). ICT's outer eye shell
    bulges behind (to 15.9 mm), and its cut cornea's points reached 14.7 mm in front, where
    the drawn ball reaches 13.9: a lid held outside those was pushed out 2-3 mm as soon as it
    moved, and a lower lid risen in a smile folded its margin out over the eye."""
    offsets = ball - centre
    distance = np.linalg.norm(offsets, axis=1)
    if pupil is None:
        return float(distance.max())
    front = offsets @ (np.asarray(pupil) - centre) >= 0.0
    return float(distance[front].max() if front.any() else distance.max())


def _lower_lid_reach(lids: np.ndarray, rest: np.ndarray, reach: np.ndarray, ball: np.ndarray,
                     centre: np.ndarray, radius: float) -> np.ndarray:
    """``reach``, but for lower-lid points (below the centre) over a part of the eyeball that
    lies more than LOWER_LID_SLACK inside its ``radius``: those are kept outside the ball as it
    is beneath them (within LOWER_LID_CONE), at least at rest; and each point's tuck: how far
    a lower-lid point lies inside the ball beneath it and the clearance at rest (0 for the
    others), which it keeps under its reach while its eye is open. A lower lid rises a few
    millimetres over the sclera, not over the cornea, and a scan's lower lid held out at the
    cornea's reach (ICT's: 14.4 mm, its sclera 12-13.9) rolled its margin out over the eye in
    a smile. The generated heads' eyes (sclera 12 mm, cornea 12.7) keep ``reach``."""
    ball_offsets = ball - centre
    ball_distance = np.linalg.norm(ball_offsets, axis=1)
    offsets = lids - centre
    cosines = (offsets / rest[:, None]) @ (ball_offsets / ball_distance[:, None]).T
    within = cosines > np.cos(np.radians(LOWER_LID_CONE))
    beneath = np.where(within, ball_distance, 0.0).max(axis=1)
    local = np.maximum(rest, beneath + EYE_CLEARANCE)
    below = (offsets[:, 1] < 0) & within.any(axis=1)
    lower = below & (radius - beneath > LOWER_LID_SLACK) & (local < reach)
    # its margin's inner rim, tucked under the ball's surface at rest, stays as deep under
    # the reach while the lids are open: pushed out to it with the rest of a lower lid risen
    # in a smile, a scan's rim (ICT's lies up to 1.0 mm inside) came out flush with
    # the lid's front, a dark band over the eye below the iris
    tuck = np.maximum(np.where(below, beneath + EYE_CLEARANCE - rest, 0.0), 0.0)
    return np.where(lower, local, reach), tuck


LOWER_LID_CONE = 6.0            # degrees about a lower-lid point: the ball beneath it
LOWER_LID_SLACK = 1.0           # mm


def _lid_reach(longest: np.ndarray, radius: float) -> np.ndarray:
    """How far from the eye's centre each lid vertex is kept: the eyeball (cornea included),
    the clearance, and the sag of the vertex's longest edge (``longest``) as the closed lid
    stretches it, whose chord over the ball dips inward by about length^2 / (8 radius): on a
    coarse head the closed lid's long triangles otherwise let the cornea through (head-5000:
    edges stretched to 12.7 mm over the cornea, 1.6 mm of sag)."""
    sag = np.minimum((LID_STRETCH * longest) ** 2 / (8.0 * radius), MAX_LID_SAG)
    return radius + EYE_CLEARANCE + sag


# The lower lid's rest margin, corner to corner: the line a closing upper lid meets
LOWER_MARGIN = ("eye-inner-corner", "lower-lid-inner", "lower-lid-mid", "lower-lid-outer",
                "eye-outer-corner")


def _lid_drop(points: np.ndarray, landmark_positions: Mapping[str, np.ndarray],
              side: str) -> np.ndarray:
    """How far down each lid point may travel (``kernels.LID_OVERLAP`` past the lower lid's
    rest margin below it; unlimited for points on or below that line). The upper lid moves
    as one region, its full 13 mm at a blink even beside the inner corner, where the opening
    is 2 mm high: those points went past the lower lid and folded (a dark notch and the
    caruncle standing out at every blink). Toward the outer corner the lower lid itself goes
    down a little in a blink (the scan's 1.5 mm), and 1 mm there left a sliver of eyeball; 2
    mm, growing along the margin, still left one at the corner itself, seen from the side (21
    eyeball pixels at 1024 in profile); 3 mm there, growing as the cube of the way along so
    that the rest of the lid keeps its overlap, leaves 9."""
    names = [f"{side}-{name}" for name in LOWER_MARGIN]
    if not all(n in landmark_positions for n in names):
        return np.full(len(points), np.inf)
    margin = np.array([landmark_positions[n] for n in names], dtype=float)
    inner, outer = margin[0, 0], margin[-1, 0]
    along = np.clip((points[:, 0] - inner) / (outer - inner), 0.0, 1.0)
    overlap = LID_OVERLAP[0] + along ** 3 * (LID_OVERLAP[1] - LID_OVERLAP[0])
    margin = margin[np.argsort(margin[:, 0])]
    above = points[:, 1] - np.interp(points[:, 0], margin[:, 0], margin[:, 1])
    return np.where(above > 0.0, above + overlap, np.inf)


def _longest_edges(mesh: Mesh) -> np.ndarray:
    """Per vertex, the length of its longest edge."""
    edges = mesh_edges(mesh.triangles)
    length = np.linalg.norm(mesh.vertices[edges[:, 0]] - mesh.vertices[edges[:, 1]], axis=1)
    longest = np.zeros(mesh.points)
    np.maximum.at(longest, edges[:, 0], length)
    np.maximum.at(longest, edges[:, 1], length)
    return longest


_FACES: dict = {}


def default_face(name: str, model: Model) -> Face:
    """A default head bound to ``model`` (cached per model)."""
    from structface.geometry.head import build_head

    key = (name, id(model))
    face = _FACES.get(key)
    if face is None or face.binding is None:
        positions = {n: np.array(lm.position) for n, lm in model.landmarks.landmarks.items()}
        face = make_face(build_head(name), model, positions)
        if len(_FACES) > 8:
            _FACES.clear()
        _FACES[key] = face
    return face


def deform(face: Face, state: RegionState, model: Model | None = None) -> Deformed:
    """Vertex positions for a resolved face state, and the surface attributes to render (by
    the model the face is bound to; another one is refused)."""
    model = model if model is not None else face.model
    v = face.mesh.vertices
    names = state.names
    binding = face.binding
    rotation, translation = np.asarray(state.rotation), np.asarray(state.translation)
    # the figures carry each vertex themselves (``_figure_shares``), not through its regions
    moved = v + binding.soft @ (np.asarray(state.displacement) - np.asarray(state.carried))
    for r, verts, up, down in _figure_shares(face, model):
        target = rigid_transform(model.regions.regions[names[r]], face.pivots[names[r]],
                                 rotation[r], translation[r], v[verts])
        delta = target - v[verts]
        moved[verts] += np.where(delta > 0, delta * up, delta * down)
    moved = keep_lids_outside(face, moved)
    # surface attributes from the regions' scalars, blended by the crease weights; furrows: a
    # groove along each strip, as deep as the solve says, softly edged
    one_step = {name: np.asarray(getattr(state, name))[None] for name in SURFACE_STATES}
    wrinkle, wrinkle_angle, groove, shade = (a[0] for a in _surface_sequence(face, one_step,
                                                                             model))
    if np.any(groove != 0):
        normals = vertex_normals(moved, face.mesh.triangles)
        moved -= normals * (0.6 * groove)[:, None]
    moved = head_pose(moved, head_shares(face, model), state, model, face.pivots,
                      neck_bend(face, model))
    return Deformed(moved, wrinkle, wrinkle_angle, shade)


def _figure_shares(face: Face, model: Model) -> list:
    """Per rigid figure but the head: (region index, vertices, share of its motion where that
    motion is positive (m, 3), where negative (m, 3)). The figure's own vertices take it all,
    times their weight; the regions it carries, their carry factors, blended by the skin
    weights. So carried motion moves each vertex as the figure moves that vertex, not as it
    moves the carried region's home: a chin translated as a whole beside a turning jaw creased
    the skin along their border."""
    return face.derived("shares", model, _make_figure_shares)


def _make_figure_shares(face: Face, model: Model) -> list:
    names = model.regions.names
    soft = face.binding.soft.tocsr()
    parts: dict = {}
    for r, verts, weights in face.binding.rigid:
        if names[r] != HEAD_FIGURE:
            share = np.repeat(np.asarray(weights, dtype=float)[:, None], 3, axis=1)
            parts.setdefault(r, []).append((np.asarray(verts, dtype=np.int64), share, share))
    held = head_shares(face, model)[:, None]      # what is carried fades down the neck
    for r, targets, up, down in model.regions.carries():
        if names[r] == HEAD_FIGURE:
            continue
        carried = soft[:, targets]
        up_share, down_share = held * (carried @ up), held * (carried @ down)
        verts = np.flatnonzero(up_share.any(axis=1) | down_share.any(axis=1))
        parts.setdefault(int(r), []).append((verts, up_share[verts], down_share[verts]))
    return [(r, *(np.concatenate([part[k] for part in parts[r]]) for k in range(3)))
            for r in sorted(parts)]


def creases(face: Face, model: Model) -> np.ndarray:
    """The face's crease field (``geometry.creases``), made once per face and model."""
    return face.derived("creases", model, _make_creases)


def _make_creases(face: Face, model: Model) -> np.ndarray:
    from structface.geometry.creases import crease_field
    return crease_field(face.mesh.vertices, face.binding.crease, model.regions.regions,
                        face.landmark_positions, face.mesh.colors)


def keep_lids_outside(face: Face, vertices: np.ndarray) -> np.ndarray:
    """Lids slide over the eyeballs: skin near an eye stays outside it (the cornea included).
    Each lid point's reach (``face.eyes``: its distance from the centre at rest, and the reach
    a closed lid needs, less its tuck while the eye is open) grows from the first to the
    second as the point moves (``LID_REACH_RAMP``) or its eye's lids close (``LID_CLOSING``),
    so that a point that barely moved stays where it was; then each lash turns with its lid
    (``_turn_lashes``). ``vertices`` (..., n, 3) are in the head frame, before any head
    turn."""
    out = np.array(vertices, dtype=float)
    rest = face.mesh.vertices
    for centre, _, lids, reach in face.eyes:
        lid = out[..., lids, :]
        travel = _eased_travel(rest[lids, 1] - lid[..., 1], reach[:, 2])
        lid[..., 1] = rest[lids, 1] - travel
        far = np.abs(lid - rest[lids]).max(axis=-1)
        closing = travel.max(axis=-1, keepdims=True)
        closing = np.clip((closing - LID_CLOSING[0]) / (LID_CLOSING[1] - LID_CLOSING[0]), 0, 1)
        grow = np.maximum(np.minimum(far / LID_REACH_RAMP, 1.0), closing)
        at_rest, full = reach[:, 0], reach[:, 1] - reach[:, 3] * (1.0 - closing)
        radius = np.where(at_rest < full, at_rest + grow * (full - at_rest), full)
        out[..., lids, :] = _outside_sphere(lid, centre, radius[..., None])
    _turn_lashes(face, out)
    return out


def _turn_lashes(face: Face, out: np.ndarray) -> None:
    """Each lash turned with its lid, in ``out`` (..., n, 3, its lids already outside the
    eyes): its points keep their rest offsets from its root, turned about its eye's centre as
    the lid at the root turned (from its rest direction from the centre to its moved one), and
    the root goes where the lid skin under it went. Carried along by the skin alone, a closed
    upper lid's lashes kept pointing up and forward, a brush standing on the closed lid;
    turned, they hang over the lower lid as a closed eye's do (``kernels.lashes_on_lids``
    for the batch deformation)."""
    start, points, eye, anchors, weights = _lash_plan(face, face.model)
    if not len(points):
        return
    rest = face.mesh.vertices
    centres = np.array([c for c, _, _, _ in face.eyes], dtype=float)[eye]
    strand = np.repeat(np.arange(len(eye)), np.diff(start))
    root_rest = np.einsum("sk,skd->sd", weights, rest[anchors])
    root = np.einsum("sk,...skd->...sd", weights, out[..., anchors, :])
    out[..., points, :] = root[..., strand, :] + _turned(
        (root_rest - centres)[strand], (root - centres)[..., strand, :],
        rest[points] - root_rest[strand])


def _turned(a: np.ndarray, b: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``v`` turned by the least rotation that takes direction ``a`` to ``b`` (rows; a and b
    never opposite here): with u = a x b and c = a . b of the unit directions,
    v c + u x v + u (u . v) / (1 + c)."""
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    u = np.cross(a, b)
    c = np.sum(a * b, axis=-1, keepdims=True)
    return v * c + np.cross(u, v) + u * np.sum(u * v, axis=-1, keepdims=True) / (1.0 + c)


def _lash_plan(face: Face, model: Model) -> tuple:
    return face.derived("lashes", model, _make_lash_plan)


def _make_lash_plan(face: Face, model: Model) -> tuple:
    """The lashes strand by strand: where each strand's points start (S + 1,) in the list of
    points (m,), each strand's eye (index into ``face.eyes``), and its root's skin anchors
    (S, ATTACH_NEIGHBOURS) with their inverse-distance weights, as the binding attaches the
    root; all empty for a face without lashes or eyes."""
    mesh = face.mesh
    empty = (np.zeros(1, np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64),
             np.zeros((0, ATTACH_NEIGHBOURS), np.int64), np.zeros((0, ATTACH_NEIGHBOURS)))
    if "lashes" not in mesh.part_names or not face.eyes:
        return empty
    points = np.flatnonzero(mesh.part_mask("lashes"))
    skin = np.flatnonzero(mesh.part_mask("skin"))
    if not len(points) or len(skin) < ATTACH_NEIGHBOURS:
        return empty
    from scipy.spatial import cKDTree

    roots, strand = np.unique(_roots(mesh, points), return_inverse=True)
    order = np.argsort(strand, kind="stable")
    start = np.r_[0, np.cumsum(np.bincount(strand, minlength=len(roots)))].astype(np.int64)
    nearest, weights = skin_anchors(cKDTree(mesh.vertices[skin]), mesh.vertices[roots])
    centres = np.array([c for c, _, _, _ in face.eyes], dtype=float)
    eye = np.linalg.norm(mesh.vertices[roots][:, None] - centres[None], axis=2).argmin(axis=1)
    return (start, points[order].astype(np.int64), eye.astype(np.int64),
            skin[nearest].astype(np.int64), weights)


def _eased_travel(travel: np.ndarray, drop: np.ndarray) -> np.ndarray:
    """A lid point's downward ``travel``, unchanged until it comes within LID_KNEE of its
    ``drop`` and then easing into it (``kernels.eased_travel`` for one point)."""
    knee = drop - LID_KNEE
    with np.errstate(invalid="ignore", over="ignore"):
        eased = drop - LID_KNEE * np.exp(-(travel - knee) / LID_KNEE)
    return np.where(travel > knee, eased, travel)


def _outside_sphere(points, centre, radius):
    offset = points - centre
    dist = np.linalg.norm(offset, axis=-1, keepdims=True)
    return np.where(dist < radius, centre + offset / np.maximum(dist, 1e-9) * radius, points)


def _neck_ids(model: Model) -> list[int]:
    return [model.regions.names.index(n) for n in (model.regions.members(NECK_GROUP) or ())]


def _neck_skin(face: Face, model: Model) -> np.ndarray:
    """Which of the face's vertices are the neck's skin."""
    return np.isin(face.binding.labels, _neck_ids(model)) & \
        (face.mesh.material == MATERIAL_SKIN)


def _neck_base(face: Face, neck: np.ndarray) -> np.ndarray:
    """(3,) the centre of the neck's base: on its axis (the mean of its skin's x and z), at
    the top of its lowest NECK_BASE_MM."""
    v = face.mesh.vertices
    x, z = v[neck][:, [0, 2]].mean(axis=0)
    return np.array([x, v[neck, 1].min() + NECK_BASE_MM, z])


def label_shares(labels, model: Model) -> np.ndarray:
    """Each point's share of the head's pose by its region alone: the neck's regions
    NECK_SHARE, the rest all of it (for points that are not a mesh's, such as landmarks)."""
    return np.where(np.isin(labels, _neck_ids(model)), NECK_SHARE, 1.0)


def head_shares(face: Face, model: Model) -> np.ndarray:
    """Each vertex's share of the head's pose, in HEAD_SHARE_STEPS steps (cached per face)."""
    return face.derived("head_shares", model, _make_head_shares)


def _make_head_shares(face: Face, model: Model) -> np.ndarray:
    """1 off the neck; on it, how far up the neck each vertex lies, from 0 at its base (its
    lowest NECK_BASE_MM) to 1 where it meets the head (``_neck_tops``), in HEAD_SHARE_STEPS
    steps. A harmonic field over the mesh's edges did this before: the grid's mirrored
    diagonals made it run three times as fast beside the front midline as on it, and a tilt
    turned those vertices past their neighbours (158 neck triangles folded over at 55E)."""
    neck = _neck_skin(face, model)
    share = np.ones(len(neck))
    if not neck.any():
        return share
    v = face.mesh.vertices
    x, base, z = _neck_base(face, neck)
    around = np.arctan2(v[:, 0] - x, v[:, 2] - z)
    top = _neck_tops(face, neck, around)
    height = np.clip((v[neck, 1] - base) / np.maximum(top[neck] - base, 1e-6), 0.0, 1.0)
    share[neck] = np.round(height * HEAD_SHARE_STEPS) / HEAD_SHARE_STEPS
    return share


NECK_TOP_BINS = 72           # the neck's top is found in bins of 5 degrees round its axis,
NECK_TOP_SPREAD = 12         # each lowered to the lowest within this many bins either side
                             # and then smoothed over as many: an even rim a little below the
                             # staircase of the regions' border


def _neck_tops(face: Face, neck: np.ndarray, around: np.ndarray) -> np.ndarray:
    """The height (mm) at which the neck meets the head, for each vertex at its angle round
    the neck's axis: a smooth rim no higher than the lowest neck vertex beside the head."""
    edges = mesh_edges(face.mesh.triangles)
    skin = face.mesh.material == MATERIAL_SKIN
    rim = np.zeros(len(neck), bool)
    for a, b in ((edges[:, 0], edges[:, 1]), (edges[:, 1], edges[:, 0])):
        beside = neck[a] & ~neck[b] & skin[b]
        rim[a[beside]] = True
    bins = NECK_TOP_BINS
    slot = ((around + np.pi) / (2 * np.pi) * bins).astype(int) % bins
    y = face.mesh.vertices[:, 1]
    lowest = np.full(bins, np.inf)
    np.minimum.at(lowest, slot[rim], y[rim])
    known = np.isfinite(lowest)
    centres = np.arange(bins)
    lowest = np.interp(centres, centres[known], lowest[known], period=bins)
    spread = np.arange(-NECK_TOP_SPREAD, NECK_TOP_SPREAD + 1)
    lowered = np.min([np.roll(lowest, s) for s in spread], axis=0)
    smooth = np.mean([np.roll(lowered, s) for s in spread], axis=0)
    angle = (around + np.pi) / (2 * np.pi) * bins - 0.5
    return np.interp(angle, centres, np.minimum(smooth, lowest), period=bins)


# The share of the head's turn a neck vertex takes, by how far up the neck it lies: eased
# partly by smoothstep so that the bend starts and ends softly (smoothstep alone bent the
# neck's middle 1.5 times as fast and folded it at 45 degrees of nod)
NECK_EASE = 0.25


@dataclass(frozen=True)
class NeckBend:
    """How the neck bends: each level's share of the head's turn, and the centres of the
    neck's base and top, between which its axis bends as a cubic curve."""

    turned: np.ndarray             # (HEAD_SHARE_STEPS + 1,) the head's turn at each level
    base: np.ndarray               # (3,) the centre of the neck's base
    top: np.ndarray                # (3,) the centre of the neck's top


def neck_bend(face: Face, model: Model) -> NeckBend:
    """The face's ``NeckBend`` (cached per face)."""
    return face.derived("neck_bend", model, _make_neck_bend)


def _make_neck_bend(face: Face, model: Model) -> NeckBend:
    t = SHARE_LEVELS
    turned = t + NECK_EASE * (t * t * (3.0 - 2.0 * t) - t)
    neck = _neck_skin(face, model)
    if not neck.any():
        skull = np.asarray(face.pivots[HEAD_FIGURE], dtype=float)
        return NeckBend(turned, skull, skull)
    v = face.mesh.vertices
    base = _neck_base(face, neck)
    top = neck & (head_shares(face, model) == 1.0)
    high = v[top, 1].mean() if top.any() else v[neck, 1].max()
    return NeckBend(turned, base, np.array([base[0], high, base[2]]))


def _bent(matrix: np.ndarray, offset: np.ndarray, bend: NeckBend) -> tuple:
    """(F, K, 3, 3) matrices and (F, K, 3) offsets, one per level up the neck, for the head's
    (F, 3, 3) matrices and (F, 3) offsets: each level turns by its share of the head's
    rotation (of its angle, about its axis) and its centre goes onto the neck's bent axis, a
    cubic from the base's centre, leaving straight up, to the top's centre where the head
    takes it, arriving along the head's own axis. (Each share turned about a pivot that rose
    with it, the neck sheared: its top swung back as the head nodded down, and 664 neck
    triangles folded over at 54E.)"""
    t = SHARE_LEVELS[None, :, None]
    span = bend.top - bend.base
    end = (np.einsum("fij,j->fi", matrix, bend.top) + offset)[:, None]
    end_tangent = np.einsum("fij,j->fi", matrix, span)[:, None]
    curve = (2 * t ** 3 - 3 * t ** 2 + 1) * bend.base + (t ** 3 - 2 * t ** 2 + t) * span \
        + (3 * t ** 2 - 2 * t ** 3) * end + (t ** 3 - t ** 2) * end_tangent
    axis, angle = _axis_angle(matrix)
    matrices = _rotations(axis[:, None], angle[:, None] * bend.turned[None])
    centres = bend.base + SHARE_LEVELS[:, None] * span
    return matrices, curve - np.einsum("fkij,kj->fki", matrices, centres)


def _axis_angle(matrix: np.ndarray) -> tuple:
    """(F, 3) unit axes and (F,) angles (radians) of (F, 3, 3) rotations."""
    skew = np.stack([matrix[:, 2, 1] - matrix[:, 1, 2], matrix[:, 0, 2] - matrix[:, 2, 0],
                     matrix[:, 1, 0] - matrix[:, 0, 1]], -1)
    sine = np.linalg.norm(skew, axis=-1) / 2.0
    cosine = (np.trace(matrix, axis1=1, axis2=2) - 1.0) / 2.0
    angle = np.arctan2(sine, cosine)
    axis = np.where(sine[:, None] > 1e-12, skew / np.maximum(2.0 * sine, 1e-12)[:, None],
                    [0.0, 1.0, 0.0])
    return axis, angle


def _rotations(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rodrigues: (..., 3, 3) rotations about unit axes (..., 3) by angles (...)."""
    x, y, z = axis[..., 0], axis[..., 1], axis[..., 2]
    zero = np.zeros_like(x)
    cross = np.stack([np.stack([zero, -z, y], -1), np.stack([z, zero, -x], -1),
                      np.stack([-y, x, zero], -1)], -2)
    s, c = np.sin(angle)[..., None, None], np.cos(angle)[..., None, None]
    return np.eye(3) + s * cross + (1.0 - c) * (cross @ cross)


def head_pose(points, shares, state: RegionState, model: Model, pivots,
              bend: NeckBend | None = None) -> np.ndarray:
    """Turn points by the skull's rotation and translation (AU51-58). With ``bend``,
    ``shares`` are each mesh vertex's level up the neck (``head_shares``), which the neck's
    bend moves (``_bent``); without, each point's share of the turn about the skull's pivot
    (``label_shares``, for points that are not a mesh's)."""
    skull = model.regions.regions.get(HEAD_FIGURE)
    if skull is None or not skull.is_rigid:
        return points
    k = state.index(HEAD_FIGURE)
    rotation, translation = np.asarray(state.rotation[k]), np.asarray(state.translation[k])
    if not rotation.any() and not translation.any():
        return points
    pivot = np.asarray(pivots[HEAD_FIGURE], dtype=float)
    if bend is None:
        share = np.asarray(shares)
        out = np.empty_like(points)
        for value in np.unique(share):
            mask = share == value
            out[mask] = rigid_transform(skull, pivot, rotation * value, translation * value,
                                        points[mask])
        return out
    offset = rigid_transform(skull, pivot, rotation, translation, np.zeros((1, 3)))
    matrices, offsets = (a[0] for a in _bent(rotation_matrix(rotation)[None], offset, bend))
    levels = np.round(np.asarray(shares) * HEAD_SHARE_STEPS).astype(np.int64)
    return np.einsum("nij,nj->ni", matrices[levels], points) + offsets[levels]


@dataclass(frozen=True)
class _BatchPlan:
    """What ``deform_batch`` needs of a face, as flat arrays for ``kernels.deform_frames``."""

    soft: tuple
    figures: tuple
    figure_ids: np.ndarray
    eyes: tuple
    head_class: np.ndarray
    bend: NeckBend                 # how the neck bends between the head and its base
    motion: tuple                  # (pivots (R, 3), glide start, glide rows): kernels' figures


def _batch_plan(face: Face, model: Model) -> _BatchPlan:
    return face.derived("plans", model, _make_batch_plan)


def _make_batch_plan(face: Face, model: Model) -> _BatchPlan:
    soft = face.binding.soft.tocsr()
    shares = _figure_shares(face, model)
    lids = [np.asarray(l, dtype=np.int64) for _, _, l, _ in face.eyes]
    return _BatchPlan(
        soft=(soft.indptr.astype(np.int64), soft.indices.astype(np.int64),
              soft.data.astype(float)),
        figures=(np.cumsum([0] + [len(v) for _, v, _, _ in shares]).astype(np.int64),
                 np.concatenate([v for _, v, _, _ in shares] + [np.zeros(0, dtype=np.int64)]),
                 *(np.ascontiguousarray(np.concatenate([s[k] for s in shares] +
                                                       [np.zeros((0, 3))]))
                   for k in (2, 3))),
        figure_ids=np.array([r for r, _, _, _ in shares], dtype=np.int64),
        eyes=(np.cumsum([0] + [len(l) for l in lids]).astype(np.int64),
              np.concatenate(lids + [np.zeros(0, dtype=np.int64)]),
              np.array([c for c, _, _, _ in face.eyes], dtype=float).reshape(-1, 3),
              np.concatenate([np.asarray(r, dtype=float) for _, _, _, r in face.eyes] +
                             [np.zeros((0, 4))])),
        head_class=np.round(head_shares(face, model) * HEAD_SHARE_STEPS).astype(np.int64),
        bend=neck_bend(face, model),
        motion=_frame_solver(face, model).motion_table)


def _frame_solver(face: Face, model: Model):
    """The frames solver of the face's homes (the animation that deforms in batches has it
    already): its figures' pivots and glides, for the batch plan."""
    from structface.solve.frames import solver_for
    return solver_for(model, dict(face.homes), dict(face.pivots))


def _head_moves(plan: _BatchPlan, head: int, rotation, translation):
    """(F, K, 3, 3) matrices, (F, K, 3) offsets and (F,) moving flags of the head's pose at
    each level up the neck (``head_class``), on the neck's bent axis."""
    matrix, offset, moving = figure_motions(rotation, translation, np.array([head]),
                                            np.ones(1), *plan.motion)
    return (*_bent(matrix[:, 0], offset[:, 0], plan.bend), moving[:, 0])


def deform_batch(face: Face, arrays: dict, model: Model | None = None,
                 out: np.ndarray | None = None, *, pose: bool = True):
    """Vertex positions (F, n, 3) for batch-solved region states (``solve.frames``'s
    displacement, its carried part, rotation and translation): skin stretching, rigid figures
    and what they carry, lids outside the eyes and (with ``pose``) the head's pose. Furrow
    grooves and surface shading are ``deform_sequence``'s. The result is a view of a point-major
    buffer (n, F, 3): ``out``, when given (reused across batches, it saves the allocation)."""
    model = model if model is not None else face.model
    plan = _batch_plan(face, model)
    names = model.regions.names
    rotation, translation = _motions(arrays)
    # the figures carry each vertex themselves (``_figure_shares``), not through its regions
    disp = np.asarray(arrays["displacement"], dtype=float) - arrays["carried"]
    frames = disp.shape[0]
    ids = plan.figure_ids
    figure_moves = figure_motions(rotation, translation, ids, np.ones(len(ids)), *plan.motion)
    head = _head(face, arrays, model, plan) if pose else _still(plan, frames)
    if out is None:
        out = np.empty((face.mesh.points, frames, 3))
    elif out.shape != (face.mesh.points, frames, 3) or out.dtype != float \
            or not out.flags.c_contiguous:
        raise ValueError(f"out must be a C-contiguous float64 array of shape "
                         f"{(face.mesh.points, frames, 3)}")
    per_region = np.ascontiguousarray(disp.transpose(1, 0, 2)).reshape(len(names), 3 * frames)
    deform_frames(face.mesh.vertices, plan.soft, per_region, plan.figures, figure_moves,
                  plan.eyes, _lash_plan(face, model), head, out.reshape(-1, 3 * frames))
    return out.transpose(1, 0, 2)


def _head(face: Face, arrays: dict, model: Model, plan: _BatchPlan) -> tuple:
    """(class per point, matrices (F, 2, 3, 3), offsets (F, 2, 3), moving (F,)): the head's pose
    per frame, in full and the neck's share, as the kernels take it."""
    names = model.regions.names
    frames = np.shape(arrays["rotation"])[0]
    if HEAD_FIGURE not in names:
        return _still(plan, frames)
    head = names.index(HEAD_FIGURE)
    rotation, translation = _motions(arrays)
    if not (rotation[:, head].any() or translation[:, head].any()):
        return _still(plan, frames)
    return (plan.head_class,) + _head_moves(plan, head, rotation, translation)


def _motions(arrays: dict) -> tuple[np.ndarray, np.ndarray]:
    """The (F, regions, 3) rotations and translations of batch-solved states, as the kernels
    take them."""
    return tuple(np.ascontiguousarray(arrays[k], dtype=float) for k in ("rotation", "translation"))


def _still(plan: _BatchPlan, frames: int) -> tuple:
    """The head's pose in ``_head``'s form for frames where it does not move."""
    levels = len(SHARE_LEVELS)
    return (plan.head_class, np.zeros((frames, levels, 3, 3)), np.zeros((frames, levels, 3)),
            np.zeros(frames, dtype=bool))


# runs of frames the grooves are cut in, shared out to threads (each has its normals' buffer)
GROOVE_TASKS = 8


def deform_sequence(face: Face, arrays: dict, model: Model) -> Deformed:
    """``deform`` for many region states at once (``solve.frames`` arrays, (K, regions, ...)):
    vertices (K, n, 3) (a view of point-major memory) and the surface attributes (K, n), in
    the same order of steps: skin stretching, rigid figures and lids; furrow grooves; the
    head's pose."""
    buffer = np.empty((face.mesh.points, np.shape(arrays["displacement"])[0], 3))
    deform_batch(face, arrays, model, out=buffer, pose=False)
    wrinkles, angles, groove, shade = _surface_sequence(face, arrays, model)
    flat = buffer.reshape(face.mesh.points, -1)
    patch = _groove_patch(face, model)
    # no more tasks than frames: one pose's eight hand-overs to the pool took a third of its
    # 1.2 ms
    tasks = max(1, min(GROOVE_TASKS, np.shape(arrays["displacement"])[0]))
    sharing.together(lambda task: cut_grooves(task, tasks, flat, *patch, groove, 0.6), tasks)
    head = _head(face, arrays, model, _batch_plan(face, model))
    if head[3].any():
        pose_points(flat, *head)
    # (K, n, 3) as a view of the point-major buffer: smoothing reads it in that order
    return Deformed(buffer.transpose(1, 0, 2), wrinkles, angles, shade)


def _groove_patch(face: Face, model: Model) -> tuple:
    """What ``cut_grooves`` reads of the mesh: the triangles with a corner that can have a
    groove (one on a furrow's strip), their corners, and those points."""
    return face.derived("patches", model, _make_groove_patch)


def _make_groove_patch(face: Face, model: Model) -> tuple:
    triangles = np.asarray(face.mesh.triangles, dtype=np.int64)
    grooved = face.binding.furrow_region >= 0
    patch = np.ascontiguousarray(triangles[grooved[triangles].any(axis=1)])
    return patch, np.unique(patch), np.flatnonzero(grooved)


# the region state arrays the surface attributes come from
SURFACE_STATES = ("wrinkle", "line", "wrinkle_angle", "line_angle", "furrow")


def _surface_sequence(face: Face, arrays: dict, model: Model) -> tuple:
    """Each step's (K, n) wrinkle strength, wrinkle angle, furrow groove depth and darkening
    (``geometry.kernels.surface_attributes``) from the (K, regions) ``SURFACE_STATES``."""
    binding = face.binding
    crease = binding.crease.tocsr()
    max_depth = np.array([r.furrow.max_depth if r.furrow else 1.0
                          for r in model.regions.regions.values()])[binding.furrow_region]
    steps, n = np.shape(arrays["wrinkle"])[0], face.mesh.points
    out = [np.empty((steps, n)) for _ in range(4)]
    as_float = lambda name: np.ascontiguousarray(arrays[name], dtype=np.float64)
    inputs = (crease.indptr, crease.indices, np.ascontiguousarray(crease.data, dtype=float),
              np.ascontiguousarray(binding.labels), as_float("wrinkle"), as_float("line"),
              as_float("wrinkle_angle"), as_float("line_angle"), as_float("furrow"),
              np.ascontiguousarray(binding.furrow_region),
              np.ascontiguousarray(binding.furrow_profile, dtype=float), max_depth, *out)
    sharing.in_ranges(steps, lambda first, last: surface_attributes(first, last, *inputs))
    return tuple(out)
