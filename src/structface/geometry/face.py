"""A face: a mesh bound to the region database, which the region solve deforms.

Post-animation (paper 7.4): skin stretching moves every vertex from the region centroids; lids are
kept outside the eyeballs; furrow strips sink by their depth; wrinkles become shading; then the
head's own rotation (AU51-58) turns everything, the neck by half.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from structface.geometry import meshcache
from structface.geometry.binding import MeshBinding, bind_mesh, mesh_edges
from structface.geometry.mesh import MATERIAL_SKIN, Mesh
from structface.model.load import Model
from structface.geometry.kernels import (LID_CLOSING, LID_REACH_RAMP, cut_grooves,
                                         deform_frames, pose_points, surface_attributes,
                                         vertex_normals)
from structface.solve.kernels import figure_motions
from structface.solve.ual import RegionState, rigid_transform

EYE_CLEARANCE = 0.35
MAX_LID_SAG = 2.0           # mm: the most a coarse lid is held off the eye for its long edges
LID_STRETCH = 1.5           # a closing lid's edges over the cornea grow to about this times rest
HEAD_FIGURE = "skull"
NECK_GROUP = "neck"
NECK_SHARE = 0.5            # the neck's share of the head's pose, for points without a mesh
# A mesh's neck takes a share of the head's pose that runs smoothly from all of it where the
# neck meets the head to none at its base (a harmonic field over the neck's vertices, eased),
# in this many steps: at 60 degrees of turn a step is 0.5 degree, 0.4 mm at the neck's side.
# (One share of 0.5 for every neck vertex tore the jaw-neck junction into a staircase.)
HEAD_SHARE_STEPS = 128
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
    for side in ("left", "right"):
        part = mesh.part_mask(f"{side}-eyeball")
        if not part.any():
            continue
        centre = np.asarray(pivots[f"{side}-eyeball"])
        radius = float(np.linalg.norm(mesh.vertices[part] - centre, axis=1).max())
        near = np.linalg.norm(mesh.vertices - centre, axis=1) < radius + 12.0
        lids = np.flatnonzero(near & mesh.part_mask("skin"))
        rest = np.linalg.norm(mesh.vertices[lids] - centre, axis=1)
        eyes.append((centre, radius, lids,
                     np.column_stack([rest, _lid_reach(longest[lids], radius)])))
    return Face(mesh, dict(landmark_positions), homes, pivots, binding, tuple(eyes),
                model=model)


def _lid_reach(longest: np.ndarray, radius: float) -> np.ndarray:
    """How far from the eye's centre each lid vertex is kept: the eyeball (cornea included),
    the clearance, and the sag of the vertex's longest edge (``longest``) as the closed lid
    stretches it, whose chord over the ball dips inward by about length^2 / (8 radius): on a
    coarse head the closed lid's long triangles otherwise let the cornea through (head-5000:
    edges stretched to 12.7 mm over the cornea, 1.6 mm of sag)."""
    sag = np.minimum((LID_STRETCH * longest) ** 2 / (8.0 * radius), MAX_LID_SAG)
    return radius + EYE_CLEARANCE + sag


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
                      share_pivots(face, model))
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
    for r, targets, up, down in model.regions.carries():
        if names[r] == HEAD_FIGURE:
            continue
        carried = soft[:, targets]
        up_share, down_share = np.asarray(carried @ up), np.asarray(carried @ down)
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
    a closed lid needs) grows from the first to the second as the point moves
    (``LID_REACH_RAMP``) or its eye's lids close (``LID_CLOSING``), so that a point that
    barely moved stays where it was.
    ``vertices`` (..., n, 3) are in the head frame, before any head turn."""
    out = np.array(vertices, dtype=float)
    rest = face.mesh.vertices
    for centre, _, lids, reach in face.eyes:
        lid = out[..., lids, :]
        far = np.abs(lid - rest[lids]).max(axis=-1)
        closing = (rest[lids, 1] - lid[..., 1]).max(axis=-1, keepdims=True)
        closing = np.clip((closing - LID_CLOSING[0]) / (LID_CLOSING[1] - LID_CLOSING[0]), 0, 1)
        grow = np.maximum(np.minimum(far / LID_REACH_RAMP, 1.0), closing)
        at_rest, full = reach[:, 0], reach[:, 1]
        radius = np.where(at_rest < full, at_rest + grow * (full - at_rest), full)
        out[..., lids, :] = _outside_sphere(lid, centre, radius[..., None])
    return out


def _outside_sphere(points, centre, radius):
    offset = points - centre
    dist = np.linalg.norm(offset, axis=-1, keepdims=True)
    return np.where(dist < radius, centre + offset / np.maximum(dist, 1e-9) * radius, points)


def _neck_ids(model: Model) -> list[int]:
    return [model.regions.names.index(n) for n in (model.regions.members(NECK_GROUP) or ())]


def label_shares(labels, model: Model) -> np.ndarray:
    """Each point's share of the head's pose by its region alone: the neck's regions
    NECK_SHARE, the rest all of it (for points that are not a mesh's, such as landmarks)."""
    return np.where(np.isin(labels, _neck_ids(model)), NECK_SHARE, 1.0)


def head_shares(face: Face, model: Model) -> np.ndarray:
    """Each vertex's share of the head's pose, in HEAD_SHARE_STEPS steps (cached per face)."""
    return face.derived("head_shares", model, _make_head_shares)


def _make_head_shares(face: Face, model: Model) -> np.ndarray:
    """1 off the neck; on it, the harmonic field over the neck's edges that is 1 where it
    meets the head and 0 at its base (its lowest NECK_BASE_MM), eased by smoothstep so that
    the bend starts and ends without a crease."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import spsolve

    labels = face.binding.labels
    neck = np.isin(labels, _neck_ids(model)) & (face.mesh.material == MATERIAL_SKIN)
    share = np.ones(len(labels))
    if not neck.any():
        return share
    y = face.mesh.vertices[:, 1]
    base = neck & (y <= y[neck].min() + NECK_BASE_MM)
    share[base] = 0.0
    free = neck & ~base
    edges = mesh_edges(face.mesh.triangles)
    n = len(labels)
    adjacency = sp.coo_matrix((np.ones(2 * len(edges)), (np.r_[edges[:, 0], edges[:, 1]],
                                                          np.r_[edges[:, 1], edges[:, 0]])),
                              shape=(n, n)).tocsr()
    laplacian = sp.diags(np.asarray(adjacency.sum(axis=1)).ravel()) - adjacency
    index = np.flatnonzero(free)
    if len(index):
        fixed = np.flatnonzero(~free)
        rhs = -laplacian[index][:, fixed] @ share[fixed]
        share[index] = spsolve(laplacian[index][:, index].tocsc(), rhs)
    eased = np.clip(share, 0.0, 1.0)
    eased = eased * eased * (3.0 - 2.0 * eased)
    return np.round(eased * HEAD_SHARE_STEPS) / HEAD_SHARE_STEPS


def share_pivots(face: Face, model: Model) -> np.ndarray:
    """(HEAD_SHARE_STEPS + 1, 3): where each share of the head's turn pivots. A slice of the
    neck turns about its own axis, and the pivot moves up to the skull's as the share grows:
    turned about the skull's pivot, the lower neck swung sideways and its long triangles
    folded over (cached per face)."""
    return face.derived("share_pivots", model, _make_share_pivots)


def _make_share_pivots(face: Face, model: Model) -> np.ndarray:
    skull = np.asarray(face.pivots[HEAD_FIGURE], dtype=float)
    pivots = np.tile(skull, (len(SHARE_LEVELS), 1))
    shares = head_shares(face, model)
    neck = shares < 1.0
    if not neck.any():
        return pivots
    points = face.mesh.vertices
    axis_z = float(points[neck, 2].mean())
    level = np.round(shares * HEAD_SHARE_STEPS).astype(np.int64)
    for k in np.unique(level[neck]):
        w = SHARE_LEVELS[k]
        own = np.array([0.0, points[level == k, 1].mean(), axis_z])
        pivots[k] = (1.0 - w) * own + w * skull
    return pivots


def head_pose(points, shares, state: RegionState, model: Model, pivots,
              share_pivots: np.ndarray | None = None) -> np.ndarray:
    """Turn points by the skull's rotation and translation (AU51-58), each by its share of it
    (``shares``: ``head_shares`` for a mesh, ``label_shares`` for other points), about the
    skull's pivot or, with ``share_pivots``, about each share's own."""
    skull = model.regions.regions.get(HEAD_FIGURE)
    if skull is None or not skull.is_rigid:
        return points
    k = state.index(HEAD_FIGURE)
    rotation, translation = np.asarray(state.rotation[k]), np.asarray(state.translation[k])
    if not rotation.any() and not translation.any():
        return points
    share = np.asarray(shares)
    out = np.empty_like(points)
    for value in np.unique(share):
        mask = share == value
        pivot = pivots[HEAD_FIGURE] if share_pivots is None else \
            share_pivots[int(round(value * HEAD_SHARE_STEPS))]
        out[mask] = rigid_transform(skull, pivot, rotation * value, translation * value,
                                    points[mask])
    return out


@dataclass(frozen=True)
class _BatchPlan:
    """What ``deform_batch`` needs of a face, as flat arrays for ``kernels.deform_frames``."""

    soft: tuple
    figures: tuple
    figure_ids: np.ndarray
    eyes: tuple
    head_class: np.ndarray
    share_pivots: np.ndarray       # (K, 3) where each share of the head's pose pivots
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
                             [np.zeros((0, 2))])),
        head_class=np.round(head_shares(face, model) * HEAD_SHARE_STEPS).astype(np.int64),
        share_pivots=share_pivots(face, model),
        motion=_frame_solver(face, model).motion_table)


def _frame_solver(face: Face, model: Model):
    """The frames solver of the face's homes (the animation that deforms in batches has it
    already): its figures' pivots and glides, for the batch plan."""
    from structface.solve.frames import solver_for
    return solver_for(model, dict(face.homes), dict(face.pivots))


SHARE_LEVELS = np.arange(HEAD_SHARE_STEPS + 1) / HEAD_SHARE_STEPS


def _head_moves(plan: _BatchPlan, head: int, rotation, translation):
    """(F, K, 3, 3) matrices, (F, K, 3) offsets and (F,) moving flags of the head's pose: each
    share of it (``head_class`` k is the share k / HEAD_SHARE_STEPS), about its own pivot."""
    matrices, offsets, moving = figure_motions(
        rotation, translation, np.full(len(SHARE_LEVELS), head), SHARE_LEVELS, *plan.motion)
    # x' = M (x - P) + P + o about the skull's pivot P; about P_k instead the offset gains
    # (I - M)(P_k - P)
    shift = plan.share_pivots - plan.motion[0][head]
    offsets = offsets + shift[None] - np.einsum("fkij,kj->fki", matrices, shift)
    return matrices, offsets, moving[:, -1]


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
                  plan.eyes, head, out.reshape(-1, 3 * frames))
    return out.transpose(1, 0, 2)


def _head(face: Face, arrays: dict, model: Model, plan: _BatchPlan) -> tuple:
    """(class per point, matrices (F, 2, 3, 3), offsets (F, 2, 3), moving (F,)): the head's pose
    per frame, in full and the neck's share, as the kernels take it."""
    names = model.regions.names
    if HEAD_FIGURE not in names:
        return _still(plan, np.shape(arrays["rotation"])[0])
    return (plan.head_class,) + _head_moves(plan, names.index(HEAD_FIGURE), *_motions(arrays))


def _motions(arrays: dict) -> tuple[np.ndarray, np.ndarray]:
    """The (F, regions, 3) rotations and translations of batch-solved states, as the kernels
    take them."""
    return tuple(np.ascontiguousarray(arrays[k], dtype=float) for k in ("rotation", "translation"))


def _still(plan: _BatchPlan, frames: int) -> tuple:
    """The head's pose in ``_head``'s form for frames where it does not move."""
    levels = len(SHARE_LEVELS)
    return (plan.head_class, np.zeros((frames, levels, 3, 3)), np.zeros((frames, levels, 3)),
            np.zeros(frames, dtype=bool))


def deform_sequence(face: Face, arrays: dict, model: Model) -> Deformed:
    """``deform`` for many region states at once (``solve.frames`` arrays, (K, regions, ...)):
    vertices (K, n, 3) (a view of point-major memory) and the surface attributes (K, n), in
    the same order of steps: skin stretching, rigid figures and lids; furrow grooves; the
    head's pose."""
    buffer = np.empty((face.mesh.points, np.shape(arrays["displacement"])[0], 3))
    deform_batch(face, arrays, model, out=buffer, pose=False)
    wrinkles, angles, groove, shade = _surface_sequence(face, arrays, model)
    flat = buffer.reshape(face.mesh.points, -1)
    cut_grooves(flat, *_groove_patch(face, model), groove, 0.6)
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
    surface_attributes(crease.indptr, crease.indices,
                       np.ascontiguousarray(crease.data, dtype=float),
                       np.ascontiguousarray(binding.labels), as_float("wrinkle"),
                       as_float("line"), as_float("wrinkle_angle"), as_float("line_angle"),
                       as_float("furrow"), np.ascontiguousarray(binding.furrow_region),
                       np.ascontiguousarray(binding.furrow_profile, dtype=float), max_depth,
                       *out)
    return tuple(out)
