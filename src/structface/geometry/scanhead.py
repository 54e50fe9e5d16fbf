"""The scan-derived head: ICT-FaceKit Light's neutral mesh (USC ICT Vision and Graphics Lab, MIT
licence, data/ict/LICENSE; vendored by tools/vendor_ict.py), a head of 24,591 points registered
from light-stage scans, with its teeth, gums and tongue and eyeballs.

It is bound to the regions like any mesh with landmarks (``userface.user_face``: its 68 iBUG
landmarks are the vertex indices its README gives), in the head frame, and dressed here: each
part its material and colour (skin, lips, sclera, iris and pupil, teeth, gums, the mouth's
lining), so that nothing but skin is shaded as skin; and grown on: lashes and brows' hairs,
a cap over each iris, and ICT's lacrimal fluid where it shows. A fitted face's photo is laid
on its skin in ICT's texture layout (data/ict/uv.npz) for exports.
"""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

import numpy as np

from structface.geometry import head, person
from structface.geometry.mesh import (MATERIAL_EYE, MATERIAL_HAIR, MATERIAL_MOUTH, MATERIAL_SKIN,
                                      MATERIAL_TEETH)

NAME = "person"
DATA = Path(__file__).parents[1] / "data" / "ict" / "neutral.npz"
MODES = DATA.with_name("identity.npz")
LACRIMAL = DATA.with_name("lacrimal.npz")
SCAN_UV = DATA.with_name("uv.npz")
CM = 10.0                                   # the scan's unit, in mm
# ICT's parts (tools/vendor_ict.py) as the binding's and the renderer's
MATERIALS = {"skin": MATERIAL_SKIN, "mouth": MATERIAL_MOUTH, "socket": MATERIAL_MOUTH,
             "gums-and-tongue": MATERIAL_MOUTH, "upper-teeth": MATERIAL_TEETH,
             "lower-teeth": MATERIAL_TEETH, "eyeball": MATERIAL_EYE}
COLOURS = {"mouth": head.MOUTH, "socket": head.SOCKET, "gums-and-tongue": head.GUM,
           "upper-teeth": head.TOOTH, "lower-teeth": head.TOOTH, "eyeball": head.SCLERA}
# ICT's eye socket lines the lids' inner edges back to the eyeball: bound as its own part, it
# grows into the lids' regions and follows them (as "socket" it would be held to the skull,
# and a lower lid risen in a smile bared it, dark, over the eyeball)
PART_NAMES = {"socket": "lid-lining"}
# on the inner ball (radius about 14 mm in the scan's units), the iris's and the pupil's
# half-angles (an iris about 12 mm across, a pupil about 4.5 [recalled]), and the cornea's on
# the outer shell, cut away [design, judged on renders]
IRIS_DEGREES, PUPIL_DEGREES, CORNEA_DEGREES = 25.0, 9.0, 38.0
BACK_DEGREES = 90.0         # the inner ball's far half, seen only through the pupil


@functools.lru_cache(maxsize=1)
def _arrays() -> dict:
    with np.load(DATA) as data:
        return {key: data[key] for key in data.files}


def _in_parts(arrays: dict, *names: str) -> np.ndarray:
    """Which of the scan's points lie in ICT's parts ``names`` (as tools/vendor_ict.py names
    them)."""
    kept = [str(p) for p in arrays["parts"]]
    return np.isin(np.asarray(arrays["part"]), [kept.index(name) for name in names])


def scan_face(model, who: person.Person = person.Person()):
    """The scan head as person ``who`` (default: its own neutral head) bound to ``model``'s
    regions, in the head frame (mm)."""
    from structface.geometry.userface import user_face

    arrays = _arrays()
    weights = person.weights_of(who)
    vertices, triangles = _scan() if weights is None else _identity_scan(tuple(weights))
    names = model.landmarks.ibug68
    given = {name: vertices[index] for name, index in zip(names, arrays["ibug68"])}
    given.update(_eye_landmarks(vertices, arrays))
    face = user_face(who.name, vertices, triangles, given, model, source=str(DATA),
                     dress=functools.partial(_dress, arrays=arrays, looks=person.looks(who),
                                             catalogue=model.landmarks,
                                             own=(vertices, _lacrimal_points(weights))))
    return dataclasses.replace(face, frame=None,
                               binding=_margins_ungrooved(_lid_edges_whole(face), arrays),
                               appearance=_photo_look(who, vertices, arrays, face))


def _margins_ungrooved(binding, arrays: dict):
    """``binding`` with the lids' margins (LASH_RINGS rings of skin from the eye socket) in no
    furrow. The lower lid's furrow ran over the scan's thin inner margin, and its groove, cut
    along the normals there (down and back), lifted the rim out in front of the lid's edge in
    a smile: a dark wedge under the inner side of each iris."""
    margin = np.zeros(len(binding.labels), bool)
    margin[:scan_points()] = _about_socket(arrays, LASH_RINGS)
    region = np.where(margin, -1, binding.furrow_region)
    profile = np.where(margin, 0.0, binding.furrow_profile)
    return dataclasses.replace(binding, furrow_region=region, furrow_profile=profile)


# The scan's upper lid's edge moves wholly with its lid within LID_EDGE_MM of the line through
# the lid's landmarks, its blend returning over the next LID_EDGE_RAMP (mm). The scan's lid
# regions grow narrow: the upper lid's edge carried 63% of its lid's weight (head-5000's, 85%)
# and 29% of the fold's above, so it travelled 8.3 of the lid's 13 mm over an opening of 9.5
# and every blink left a sliver of eyeball. The scan's alone: on head-5000 the same rule left
# its lower lashes hanging below the closed lid; and on the lower lid it notched the edge of a
# lid risen in a smile.
LID_EDGE_MM, LID_EDGE_RAMP = 2.0, 4.0
LID_EDGES = {"upper-lid": ("eye-inner-corner", "upper-lid-inner", "upper-lid-mid",
                           "upper-lid-outer", "eye-outer-corner")}


def _lid_edges_whole(face):
    """``face``'s binding with its upper lids' edges their own (LID_EDGE_MM, LID_EDGE_RAMP)."""
    import scipy.sparse as sp
    from structface.geometry.binding import _segment_distance

    binding, vertices = face.binding, face.mesh.vertices
    names = face.model.regions.names
    share = np.zeros(len(vertices))
    lid = np.zeros(len(vertices), dtype=np.int64)
    for side in ("left", "right"):
        for name, marks in LID_EDGES.items():
            region = names.index(f"{side}-{name}")
            line = np.array([face.landmark_positions[f"{side}-{m}"] for m in marks])
            members = np.flatnonzero(binding.labels == region)
            distance = _segment_distance(vertices[members], line)
            share[members] = np.clip(1.0 - (distance - LID_EDGE_MM) / LID_EDGE_RAMP, 0, 1)
            lid[members] = region
    chosen = np.flatnonzero(share > 0)
    own = sp.csr_matrix((share[chosen], (chosen, lid[chosen])), shape=binding.soft.shape)
    soft = (sp.diags(1.0 - share) @ binding.soft + own).tocsr()
    return dataclasses.replace(binding, soft=soft)


def colours_for(face, who: person.Person, model) -> np.ndarray:
    """The colours person ``who`` wears on ``face``, the scan head bound as a person of the
    same shape (without binding it again), its grown hairs' included."""
    scan = face.mesh.vertices[:scan_points()]
    dressed = _dress(scan, arrays=_arrays(), looks=person.looks(who), catalogue=model.landmarks,
                     own=(scan, face.mesh.vertices[face.mesh.part_mask(LACRIMAL_PART)]))
    return np.concatenate([dressed[0], *(tint for _, _, _, tint, _ in dressed[4])])


def counts() -> tuple[int, int]:
    """The scan head's points and triangles, its lashes, brows' hairs, iris caps and lacrimal
    fluid counted, without binding it."""
    vertices, triangles = _scan()
    grown = (head.lash_count(), head.brow_hair_count(), iris_cap_count(), lacrimal_count())
    return (len(vertices) + sum(points for points, _ in grown),
            len(triangles) + sum(faces for _, faces in grown))


def scan_points() -> int:
    """The scan's own points (before the hairs grown on it): what a fitted face's colours
    cover."""
    return len(_arrays()["vertices"])


@functools.lru_cache(maxsize=1)
def _scan() -> tuple[np.ndarray, np.ndarray]:
    """The scan's vertices (mm, its own frame) and triangles, the corneas cut (read-only:
    kept for ``counts`` and the binding alike)."""
    arrays = _arrays()
    vertices = _sealed_lips(arrays["vertices"].astype(float) * CM, arrays)
    triangles = _open_corneas(vertices, arrays["triangles"].astype(np.int64), arrays)
    for array in (vertices, triangles):
        array.setflags(write=False)
    return vertices, triangles


def _person_scan(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Person ``seed``'s vertices and triangles (``_identity_scan`` of the seed's draw)."""
    return _identity_scan(tuple(person.coefficients(seed)))


def _identity_scan(weights: tuple) -> tuple[np.ndarray, np.ndarray]:
    """The neutral scan plus its identity modes by ``weights``: vertices and triangles, its
    corneas cut."""
    arrays = _arrays()
    steps, scales = _modes()
    weights = np.asarray(weights, dtype=float)
    if len(weights) > len(steps):
        raise ValueError(f"people.yaml draws {len(weights)} modes; {MODES} holds {len(steps)}")
    offsets = _identity_offsets(weights, steps, scales)
    vertices = _sealed_lips((arrays["vertices"].astype(float) + offsets) * CM, arrays)
    return vertices, _open_corneas(vertices, arrays["triangles"].astype(np.int64), arrays)


def _identity_offsets(weights: np.ndarray, steps: np.ndarray, scales: np.ndarray) -> np.ndarray:
    """The offsets (cm) of the identity modes by ``weights``, from their int8 ``steps``
    (modes, points, 3) and each mode's step ``scales`` (the first ``len(weights)`` modes)."""
    count = len(weights)
    return np.tensordot(weights * scales[:count], steps[:count].astype(np.float32), axes=1)


# ICT's neutral lips stand apart (0.8 mm between their inner edges at the midline), and the
# teeth behind showed as a white line in every neutral face: each lip's inner edge is moved
# half the gap and LIP_OVERLAP / 2 more toward the other, the move fading over LIP_FALLOFF
# (mm) up the upper lip and down the lower, and over LIP_DEPTH into the mouth
LIP_OVERLAP, LIP_FALLOFF, LIP_DEPTH = 0.2, 3.0, 6.0
UPPER_INNER, LOWER_INNER = (60, 61, 62, 63, 64), (60, 67, 66, 65, 64)     # iBUG 68


def _sealed_lips(vertices: np.ndarray, arrays: dict) -> np.ndarray:
    """The scan (mm, its own frame: y up, z forward) with its lips closed at rest (the
    inner-lip landmarks' gap, LIP_OVERLAP, LIP_FALLOFF, LIP_DEPTH); points of the skin and the
    mouth's lining only, between the mouth's corners."""
    lips = _in_parts(arrays, "skin", "mouth")
    marks = vertices[np.asarray(arrays["ibug68"])]
    upper, lower = marks[list(UPPER_INNER)], marks[list(LOWER_INNER)]
    x = vertices[:, 0]
    inside = lips & (x > upper[0, 0]) & (x < upper[-1, 0])
    y_up = np.interp(x, upper[:, 0], upper[:, 1])
    y_low = np.interp(x, lower[:, 0], lower[:, 1])
    front = np.interp(x, upper[:, 0], upper[:, 2])
    half = np.clip(y_up - y_low, 0.0, None) / 2 + LIP_OVERLAP / 2
    middle = (y_up + y_low) / 2
    y, z = vertices[:, 1], vertices[:, 2]
    depth = np.clip(1.0 - (front - z - LIP_DEPTH / 2) / (LIP_DEPTH / 2), 0.0, 1.0)
    above = np.clip(1.0 - (y - y_up) / LIP_FALLOFF, 0.0, 1.0) * (y >= middle)
    below = np.clip(1.0 - (y_low - y) / LIP_FALLOFF, 0.0, 1.0) * (y < middle)
    move = half * (below - above) * depth * inside
    out = vertices.copy()
    out[:, 1] += move
    return out


@functools.lru_cache(maxsize=1)
def _modes() -> tuple[np.ndarray, np.ndarray]:
    """The identity modes as int8 steps (modes, points, 3) and each mode's step (cm)."""
    with np.load(MODES) as data:
        return data["steps"].astype(np.float32), data["scales"].astype(float)


def _dress(head_vertices: np.ndarray, *, arrays: dict, looks: person.Looks, catalogue,
           own: tuple) -> tuple:
    """Colours, materials, parts and part names of the scan's points in the head frame (the
    eyeballs, sockets and their sides by which side of the face they lie on; skin, hair and
    irises as ``looks`` has them), and the parts grown on it: the hairs (``_hairs``), the iris
    caps and the lacrimal fluid (``own``: the scan's points and the fluid's in the scan's own
    frame, which ``head_vertices`` is a similarity of)."""
    ict_parts = [str(p) for p in arrays["parts"]]
    part_of = np.asarray(arrays["part"], dtype=np.int64)
    x = head_vertices[:, 0]
    names, part = [], np.zeros(len(head_vertices), dtype=np.int64)
    material = np.zeros(len(head_vertices), dtype=np.int64)
    colours = np.zeros((len(head_vertices), 3))
    for code, ict in enumerate(ict_parts):
        members = part_of == code
        material[members] = MATERIALS[ict]
        colours[members] = COLOURS.get(ict, head.SKIN)
        if ict == "gums-and-tongue":             # parted by _mouth_parts
            continue
        for side, on_side in (("left", x > 0), ("right", x <= 0)) if ict in ("eyeball", "socket") \
                else ((None, np.ones(len(x), bool)),):
            name = ict if side is None else f"{side}-{PART_NAMES.get(ict, ict)}"
            names.append(name)
            part[members & on_side] = len(names) - 1
    _mouth_parts(head_vertices, arrays, part, names)
    skin = _in_parts(arrays, "skin")
    painted = _paint_coordinates(head_vertices, arrays, catalogue)
    # no painted nostrils: the scan's own are hollows the shading darkens, and the paint,
    # warped from the generated head, lay on the upper lip below them
    colours[skin] = head._skin_colours(painted[skin], looks.skin, looks.hair, nostrils=False)
    _soften_behind(colours, painted, arrays, skin)
    colours *= _mouth_shade(head_vertices, arrays)[:, None]
    head._line_lashes(painted, colours, _lid_margins(head_vertices, arrays), np.zeros(0, int))
    if looks.photo is not None:                  # a fitted face: its skin as photographed
        colours[skin] = looks.photo[skin]
    _paint_eyes(head_vertices, colours, arrays, looks)
    from structface.geometry.userface import umeyama

    scan, fluid = own
    lacrimal = umeyama(scan, head_vertices).to_head(fluid) if len(fluid) else fluid
    grown = _hairs(head_vertices, arrays, painted, looks, colours) + \
        _iris_caps(head_vertices, arrays, looks) + _lacrimal_fluid(lacrimal)
    return colours, material, part, tuple(names), grown


# ICT's lacrimal fluid: the wet film along both lids' margins, between them and the eyeball,
# and the lake at each eye's inner corner. Unreal's eye shaders draw it clear; left out, the
# lids met the white of the eye at a dry edge and the inner corners had no pink (where the
# generated heads have a caruncle). Drawn opaque as wet tissue: a pale pink with the eye's
# gloss, the caruncle's pink within CARUNCLE_MM of the inner corner [design, judged on renders]
LACRIMAL_PART = "lacrimal-fluid"
LACRIMAL_WET = np.array([0.80, 0.56, 0.52])
CARUNCLE_MM = 3.5
OUTER_CORNER_MM = 5.0       # none this near the outer corner: it showed past a closed lid there


@functools.lru_cache(maxsize=1)
def _lacrimal() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The part of ICT's lacrimal fluid grown (its lower lids' film, below the line between
    each eye's corners but for OUTER_CORNER_MM at the outer, and its inner corners' lakes,
    within CARUNCLE_MM of them: the upper lid's, dragged down by a closing lid from its ends,
    hung in shards over the closed eye's outer corner), chosen on the neutral scan so that
    every person has the same points: their neutral points (cm), triangles, identity steps
    and the steps' scales."""
    with np.load(LACRIMAL) as data:
        points, triangles = data["vertices"].astype(float), data["triangles"].astype(np.int64)
        steps, scales = data["steps"], data["scales"].astype(float)
    kept = np.zeros(len(points), bool)
    for on_side in (points[:, 0] > 0, points[:, 0] <= 0):
        ours = points[on_side]
        inner, outer = ours[np.argmin(np.abs(ours[:, 0]))], ours[np.argmax(np.abs(ours[:, 0]))]
        t = (np.abs(ours[:, 0]) - abs(inner[0])) / (abs(outer[0]) - abs(inner[0]))
        below = ours[:, 1] < inner[1] + t * (outer[1] - inner[1])
        inward = np.linalg.norm(ours - outer, axis=1) * CM > OUTER_CORNER_MM
        kept[on_side] = (below & inward) | (np.linalg.norm(ours - inner, axis=1) * CM <
                                            CARUNCLE_MM)
    triangles = triangles[kept[triangles].all(axis=1)]
    used = np.unique(triangles)
    renumber = np.full(len(points), -1)
    renumber[used] = np.arange(len(used))
    return points[used], renumber[triangles], steps[:, used], scales


def lacrimal_count() -> tuple[int, int]:
    """The points and triangles of the lacrimal fluid grown."""
    points, triangles, _, _ = _lacrimal()
    return len(points), len(triangles)


def _lacrimal_points(weights) -> np.ndarray:
    """The lacrimal fluid's points grown (mm, the scan's own frame) for the identity
    ``weights`` (None: the neutral scan's)."""
    points, _, steps, scales = _lacrimal()
    if weights is not None:
        points = points + _identity_offsets(np.asarray(weights, dtype=float), steps, scales)
    return points * CM


def _lacrimal_fluid(points: np.ndarray) -> tuple:
    """The lacrimal fluid at head-frame ``points`` as ``userface.user_face`` grows parts: wet,
    pink toward each eye's inner corner (its point nearest the midline on its side)."""
    colours = np.tile(LACRIMAL_WET, (len(points), 1))
    for on_side in (points[:, 0] > 0, points[:, 0] <= 0):
        if on_side.any():
            inner = points[on_side][np.argmin(np.abs(points[on_side, 0]))]
            near = np.clip(1.0 - np.linalg.norm(points[on_side] - inner, axis=1) / CARUNCLE_MM,
                           0.0, 1.0)[:, None]
            colours[on_side] = LACRIMAL_WET + near * (head.CARUNCLE - LACRIMAL_WET)
    return ((LACRIMAL_PART, points, _lacrimal()[1], colours, MATERIAL_EYE),)


# a fitted face's brows' hairs take the photo's colour under them, this much darker (a pixel
# of a photographed brow is hair and skin between the hairs) [design, judged on the astronaut]
PHOTO_BROW_SHADE = 0.75


# ICT's lashes are cards cut out by an alpha texture, left out (tools/vendor_ict.py): without
# lashes the scan's eyes stared from bare lids, and its brows, paint alone, read as pencil
# lines. Both are grown as the generated heads grow theirs, their strands on the scan's skin.


def _hairs(head_vertices: np.ndarray, arrays: dict, painted: np.ndarray,
           looks: person.Looks, colours: np.ndarray) -> tuple:
    """The lashes along the lids' edges and the brows' hairs over the brows the paint lays
    (painted where the canonical head has them), in the brows' colour for ``looks`` (a fitted
    face's: the photo's under each hair, ``colours``, so that they show where its brows are),
    as ``userface.user_face`` grows parts."""
    from scipy.spatial import cKDTree

    lashes, lash_triangles = head.lash_strands(head_vertices, _lid_edges(head_vertices, arrays),
                                               ordered=True)
    skin = _in_parts(arrays, "skin")
    brows, brow_triangles, shades = head.brow_hair_strands(
        _brow_surface(head_vertices, painted, skin))
    if looks.photo is None:
        brow = head._palette(looks.skin, looks.hair)[3] * shades[:, None]
    else:
        under = cKDTree(head_vertices[skin]).query(brows)[1]
        brow = colours[np.flatnonzero(skin)[under]] * (PHOTO_BROW_SHADE * shades[:, None])
    return (("lashes", lashes, lash_triangles, np.tile(head.LASH, (len(lashes), 1)),
             MATERIAL_HAIR),
            ("brow-hairs", brows, brow_triangles, brow, MATERIAL_HAIR))


def _lid_edges(vertices: np.ndarray, arrays: dict) -> dict:
    """Each lid's edge, where its lashes grow, from its inner corner out: the second ring of
    skin points from the eye socket (the first lies on the lid's inner rim, 2.5 mm up behind
    the edge and hidden: lashes rooted there came through the lid's skin above it), parted
    into the upper lid's and the lower's by the line between the eye's corners and taken in
    turn round the opening (by x, the corners' points, one above another, zigzagged)."""
    edge = np.flatnonzero(_about_socket(arrays, 2) & ~_about_socket(arrays, 1))
    out = {}
    for side in ("left", "right"):
        points = edge[(vertices[edge, 0] > 0) == (side == "left")]
        xy = vertices[points, :2]
        outward = 1.0 if side == "left" else -1.0
        first, last = xy[np.argmin(outward * xy[:, 0])], xy[np.argmax(outward * xy[:, 0])]
        axis = (last - first) / np.linalg.norm(last - first)
        centre = (first + last) / 2
        along, up = (xy - centre) @ axis, (xy - centre) @ np.array([-axis[1], axis[0]])
        up *= outward                                   # up the face on either side
        angle = np.arctan2(up, along)                   # 0 at the outer corner
        upper = up >= 0
        out[f"{side}-upper-lid"] = list(points[upper][np.argsort(-angle[upper])])
        out[f"{side}-lower-lid"] = list(points[~upper][np.argsort(angle[~upper])])
    return out


def _brow_surface(head_vertices: np.ndarray, painted: np.ndarray, skin: np.ndarray):
    """The scan's skin about the brows as a function of the canonical head's x, y (``painted``:
    where each point is painted): (k, 2) to (k, 3) head-frame points, linear over the
    triangulation of the painted coordinates."""
    from scipy.interpolate import LinearNDInterpolator

    x, y, z = painted.T
    near = skin & (np.abs(x) > 4) & (np.abs(x) < 76) & (np.abs(y - 25) < 22) & (z > -40)
    return LinearNDInterpolator(painted[near, :2], head_vertices[near])


# Behind the temples the scan's points lie 8-12 mm apart, and the hair's painted edge, sharp
# over 4 mm, came out as stairs of whole triangles: its colours there are averaged with their
# neighbours' SOFTEN_PASSES times (painted z below SOFTEN_BEHIND mm: the face keeps its own)
SOFTEN_BEHIND, SOFTEN_PASSES = -45.0, 3


# Inside the mouth the light falls off: the lips, cheeks and teeth shade it. Drawn as lit as
# the lips, the palate and throat stood as a lit pink wall behind the teeth of an open mouth,
# and the lips' inner faces, which touch at rest and stretch into view at the corners as the
# mouth opens, as pink curtains beside the teeth. The mouth's lining, gums and tongue are
# darkened by their depth behind the inner lips' line at rest, fully lit to MOUTH_LIT mm and
# down to MOUTH_DEEP of their colour from MOUTH_DARK mm; the lips' skin by its height from
# the line where they meet, down to SEAM_DEEP of its colour on the line, fully lit from
# SEAM_MM (hidden at rest, it shades only what an opening shows) [design, judged on renders
# of 25+27 and 6+12+25+26]
MOUTH_LIT, MOUTH_DARK, MOUTH_DEEP = 1.5, 9.0, 0.3
SEAM_MM, SEAM_DEEP = 3.0, 0.35
INSIDE_MOUTH = ("mouth", "gums-and-tongue")
# The teeth by their depth behind their arch's front: the incisors and canines fully lit to
# TEETH_LIT mm, the premolars and molars, which the cheeks shade, down to TEETH_DEEP of their
# colour from TEETH_DARK mm. Lit alike, the far side's row of an open mouth seen at three-
# quarters stood as a white chip in the dark cavity [design, judged on renders of 26E and
# fear at E]
TEETH_LIT, TEETH_DARK, TEETH_DEEP = 8.0, 20.0, 0.2
TEETH = ("upper-teeth", "lower-teeth")


def _mouth_shade(vertices: np.ndarray, arrays: dict) -> np.ndarray:
    """Per point, the share of its colour the mouth's shade leaves it (``MOUTH_*``,
    ``SEAM_*``, ``TEETH_*``)."""
    marks = vertices[np.asarray(arrays["ibug68"])]
    upper = marks[list(UPPER_INNER)]
    x, y, z = vertices.T
    depth = np.interp(x, upper[:, 0], upper[:, 2]) - z
    shade = np.ones(len(vertices))
    inside = _in_parts(arrays, *INSIDE_MOUTH)
    shade[inside] = 1.0 - (1.0 - MOUTH_DEEP) * _smooth((depth[inside] - MOUTH_LIT) /
                                                       (MOUTH_DARK - MOUTH_LIT))
    for arch in TEETH:
        teeth = _in_parts(arrays, arch)
        behind = z[teeth].max() - z[teeth]
        shade[teeth] = 1.0 - (1.0 - TEETH_DEEP) * _smooth((behind - TEETH_LIT) /
                                                          (TEETH_DARK - TEETH_LIT))
    corners = marks[[48, 54], 0]                         # iBUG 68: the mouth's corners
    lips = _in_parts(arrays, "skin") & (x > corners.min() - 2.0) & \
        (x < corners.max() + 2.0) & (depth > -2.0)
    height = np.abs(y[lips] - np.interp(x[lips], upper[:, 0], upper[:, 1]))
    shade[lips] = 1.0 - (1.0 - SEAM_DEEP) * (1.0 - _smooth(height / SEAM_MM))
    return shade


def _smooth(t: np.ndarray) -> np.ndarray:
    """Smoothstep on [0, 1] (animate.script.ease's; geometry is the layer below animate)."""
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def _soften_behind(colours: np.ndarray, painted: np.ndarray, arrays: dict,
                   skin: np.ndarray) -> None:
    """``colours`` of the skin behind the temples averaged with their skin neighbours' (in
    place; SOFTEN_BEHIND, SOFTEN_PASSES)."""
    import scipy.sparse as sp

    triangles = arrays["triangles"].astype(np.int64)
    n = len(colours)
    edges = np.vstack([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    edges = edges[skin[edges].all(axis=1)]
    graph = sp.coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    graph = ((graph + graph.T) > 0).astype(float) + sp.identity(n)
    mean = sp.diags(1.0 / np.asarray(graph.sum(axis=1)).ravel()) @ graph
    behind = skin & (painted[:, 2] < SOFTEN_BEHIND)
    for _ in range(SOFTEN_PASSES):
        colours[behind] = (mean @ colours)[behind]


# ICT's mouth lining starts at the lips' inner edges: within LIP_LINING_MM of the inner-lip
# landmarks' line it is the lips' own. Its gums and tongue, one part, grew into the lips'
# regions as skin, and stood as a pink slab before the lower teeth in an open mouth (bound as
# the mouth, split at a height, the lower gums' upper edge stayed with the skull): now each
# point of them goes with the teeth nearest it, upper (the skull) or lower (the jaw).
LIP_LINING_MM = 6.0
INNER_LIP = (60, 61, 62, 63, 64, 65, 66, 67, 60)            # iBUG 68, round the mouth


def _mouth_parts(head_vertices: np.ndarray, arrays: dict, part: np.ndarray, names: list
                 ) -> None:
    """Re-part the mouth (LIP_LINING_MM): the lining near the lips as "lip-lining", the
    gums and tongue as "upper-gums" or "lower-gums" by their nearest teeth; ``part`` and
    ``names`` in place."""
    from scipy.spatial import cKDTree

    from structface.geometry.binding import _segment_distance

    lining = _in_parts(arrays, "mouth")
    contour = head_vertices[np.asarray(arrays["ibug68"])[list(INNER_LIP)]]
    near = lining & (_segment_distance(head_vertices, contour) <= LIP_LINING_MM)
    names.append("lip-lining")
    part[near] = len(names) - 1
    gums = np.flatnonzero(_in_parts(arrays, "gums-and-tongue"))
    upper = np.flatnonzero(_in_parts(arrays, "upper-teeth"))
    lower = np.flatnonzero(_in_parts(arrays, "lower-teeth"))
    to_upper = cKDTree(head_vertices[upper]).query(head_vertices[gums])[0]
    to_lower = cKDTree(head_vertices[lower]).query(head_vertices[gums])[0]
    names.extend(["upper-gums", "lower-gums"])
    part[gums[to_upper < to_lower]] = len(names) - 2
    part[gums[to_upper >= to_lower]] = len(names) - 1


LASH_RINGS = 3          # rings of skin points from the socket: the margin round to its front


def _about_socket(arrays: dict, rings: int) -> np.ndarray:
    """Which skin points lie within ``rings`` rings of the eye socket (which lines the lids'
    inner edges): 1, those of the triangles that meet it; each more, the next ring out."""
    triangles = np.asarray(arrays["triangles"], dtype=np.int64)
    ring = _in_parts(arrays, "socket")
    for _ in range(rings):
        grown = np.zeros(len(ring), bool)
        grown[triangles[ring[triangles].any(axis=1)]] = True
        ring = grown
    return ring & _in_parts(arrays, "skin")


def _lid_margins(vertices: np.ndarray, arrays: dict) -> dict:
    """Each lid's margin, as head._line_lashes darkens it: the skin points within LASH_RINGS
    of the eye socket (``_about_socket``), by side and by lid (above or below its eyeball's
    centre). Its lash cards left out (alpha-textured), the scan's lids were bare pink rims and
    its eyes stared."""
    margin = np.flatnonzero(_about_socket(arrays, LASH_RINGS))
    out = {}
    for side, (_, _, centre, _) in zip(("left", "right"), _eyes(vertices, arrays)):
        ours = margin[(vertices[margin, 0] > 0) == (side == "left")]
        above = vertices[ours, 1] > centre[1]
        out[f"{side}-upper-lid"], out[f"{side}-lower-lid"] = list(ours[above]), list(ours[~above])
    return out


def _paint_coordinates(head_vertices: np.ndarray, arrays: dict, catalogue) -> np.ndarray:
    """The scan's points carried to where the canonical head has the same features (a
    thin-plate warp from its 68 landmark vertices to the landmark catalogue's), where
    head._skin_colours paints the lips, brows, nostrils and hairline: painted at the scan's
    own head-frame points they fell where the generated head has its features, not where the
    scan has them (its brows 9 mm low: MediaPipe found them there on renders)."""
    from scipy.interpolate import RBFInterpolator

    names = catalogue.ibug68
    given = head_vertices[np.asarray(arrays["ibug68"])]
    canonical = np.array([catalogue.landmarks[n].position for n in names], dtype=float)
    warp = RBFInterpolator(given, canonical - given, kernel="thin_plate_spline", smoothing=1.0)
    return head_vertices + warp(head_vertices)


def _eyes(vertices: np.ndarray, arrays: dict):
    """Per eye (x > 0 first): its inner ball (the iris's, a sphere coloured by a texture in
    ICT's own shading), its outer shell (sclera and a clear cornea), the centre of the inner
    ball (least squares) and the unit axis through the cornea's apex (its foremost point)."""
    ball = _in_parts(arrays, "eyeball")
    inner_flag = np.asarray(arrays["iris"], bool)
    for on_side in (vertices[:, 0] > 0, vertices[:, 0] <= 0):
        inner, outer = ball & on_side & inner_flag, ball & on_side & ~inner_flag
        p = vertices[inner]
        solution = np.linalg.lstsq(np.c_[2 * p, np.ones(len(p))], (p ** 2).sum(axis=1),
                                   rcond=None)[0]
        centre = solution[:3]
        apex = vertices[outer][np.argmax(vertices[outer][:, 2])]     # both frames face +z
        axis = (apex - centre) / np.linalg.norm(apex - centre)
        yield inner, outer, centre, axis


def _eye_landmarks(vertices: np.ndarray, arrays: dict) -> dict:
    """Each eyeball's centre and pupil as the scan has them (its +x is the subject's left, as
    the head frame's): warped from the canonical head they missed ICT's eyeballs by
    millimetres, and the lids, kept outside a ball about that centre, swelled."""
    out = {}
    for side, (inner, _, centre, axis) in zip(("left", "right"), _eyes(vertices, arrays)):
        radius = np.linalg.norm(vertices[inner] - centre, axis=1).mean()
        out[f"{side}-eyeball-centre"] = centre
        out[f"{side}-pupil"] = centre + radius * axis
    return out


def _angle(points: np.ndarray, centre: np.ndarray, axis: np.ndarray) -> np.ndarray:
    d = points - centre
    return np.degrees(np.arccos(np.clip(d @ axis / np.linalg.norm(d, axis=1), -1.0, 1.0)))


def _open_corneas(vertices: np.ndarray, triangles: np.ndarray, arrays: dict) -> np.ndarray:
    """The triangles without each eye's cornea (``_uncut``)."""
    return triangles[_uncut(vertices, triangles, arrays)]


def _uncut(vertices: np.ndarray, triangles: np.ndarray, arrays: dict) -> np.ndarray:
    """Which triangles are not of an eye's cornea (the outer shell within CORNEA_DEGREES of
    its axis): it is clear, and drawn opaque it hid the iris."""
    drop = np.zeros(len(vertices), bool)
    for _, outer, centre, axis in _eyes(vertices, arrays):
        drop[outer] = _angle(vertices[outer], centre, axis) < CORNEA_DEGREES
    return ~drop[triangles].all(axis=1)


# A fitted face's photo is laid on the skin in ICT's texture layout: its skin's coordinates
# run u 0-2 (two tiles, the face's and the head's), kept side by side in one image twice as
# wide as high (u halved); the other parts keep their colours per vertex
SKIN_TILES = 2.0
SKIN_MATERIAL = "skin"


@functools.lru_cache(maxsize=1)
def _corner_uv() -> np.ndarray:
    """ICT's texture coordinates of the scan's triangles' corners (neutral.npz's order)."""
    with np.load(SCAN_UV) as data:
        return data["corner_uv"].astype(float) / float(data["steps"])


def skin_texture_coordinates(vertices: np.ndarray, arrays: dict) -> np.ndarray:
    """The corners' texture coordinates (m, 3, 2) of the scan's triangles as cut (by
    ``vertices``, the scan's points, whose corneas are cut), in the one image of the skin's
    two tiles; NaN for the triangles of the other parts."""
    triangles = np.asarray(arrays["triangles"], dtype=np.int64)
    uncut = _uncut(vertices, triangles, arrays)
    corners = _corner_uv()[uncut] / [SKIN_TILES, 1.0]
    skin = _in_parts(arrays, "skin")[triangles[uncut]].all(axis=1)
    corners[~skin] = np.nan
    return corners


def _photo_look(who: person.Person, vertices: np.ndarray, arrays: dict, face):
    """A fitted face's skin texture (its folder's, where it has one) as the face's
    Appearance, exports carry it; None for the others."""
    from structface.geometry.fitted import texture_path

    texture = texture_path(who.fitted) if who.fitted is not None else None
    if texture is None:
        return None
    from structface.geometry.look import Appearance, Material

    scan = skin_texture_coordinates(vertices, arrays)
    corners = np.full((len(face.mesh.triangles), 3, 2), np.nan)
    corners[:len(scan)] = scan
    material = np.where(~np.isnan(corners).any(axis=(1, 2)), 0, -1)
    return Appearance(corners, material, (SKIN_MATERIAL,),
                      {SKIN_MATERIAL: Material(np.ones(3), texture, 0)})


def _paint_eyes(vertices: np.ndarray, colours: np.ndarray, arrays: dict,
                looks: person.Looks) -> None:
    """The inner balls' iris and pupil about the axis (``_eye_colours``; the iris caps cover
    them), their backs (past BACK_DEGREES) the pupil's dark (ICT's iris has a hole at the
    pupil, through which the ball's far side showed as a white disc in every eye)."""
    for inner, _, centre, axis in _eyes(vertices, arrays):
        angle = _angle(vertices[inner], centre, axis)
        colours[inner] = _eye_colours(angle, looks)
        colours[np.flatnonzero(inner)[angle > BACK_DEGREES]] = head.PUPIL


def _eye_colours(angle: np.ndarray, looks: person.Looks,
                 azimuth: np.ndarray | None = None) -> np.ndarray:
    """An eye's colours by the angle from its axis (degrees): the pupil's dark, the iris
    (darker toward its rim; with ``azimuth``, the angle round the axis in radians, its radial
    streaks and the paler ring of its collarette), then sclera."""
    iris = head.IRIS if looks.iris is None else looks.iris
    outer = head.IRIS_OUTER if looks.rim is None else looks.rim
    rim = np.clip((angle - 0.7 * IRIS_DEGREES) / (0.3 * IRIS_DEGREES), 0, 1)[:, None]
    colour = iris + rim * (outer - iris)
    if azimuth is not None:
        colour = colour * _iris_texture(angle, azimuth)[:, None]
    colour = np.where((angle < IRIS_DEGREES)[:, None], colour, head.SCLERA)
    colour[angle < PUPIL_DEGREES] = head.PUPIL
    return colour


# the iris's streaks: sines round it of these many cycles (under half the cap's columns), each
# a quarter strong, seeded; its collarette this far out (degrees) [design, judged on renders]
IRIS_STREAKS, IRIS_STREAK_SEED, COLLARETTE_DEGREES = (9, 14, 23, 29), 1961, 14.0


def _iris_texture(angle: np.ndarray, azimuth: np.ndarray) -> np.ndarray:
    """A factor on the iris's colour: radial streaks, fading to nothing at the pupil and the
    rim, and a paler collarette."""
    rng = np.random.default_rng(IRIS_STREAK_SEED)
    streaks = sum(np.sin(k * azimuth + rng.uniform(0, 2 * np.pi)) / 4 for k in IRIS_STREAKS)
    radial = np.clip((angle - PUPIL_DEGREES) / (IRIS_DEGREES - PUPIL_DEGREES), 0, 1)
    return (1.0 + 0.3 * streaks * np.sin(np.pi * radial)) * \
        (1.0 + 0.3 * np.exp(-((angle - COLLARETTE_DEGREES) / 2.0) ** 2))


# ICT's iris is coloured at its vertices, a few dozen round the pupil: from 1024 px up the
# pupil showed as a ragged star and the iris's rim as a zigzag. Each eye grows a fine cap over
# it, IRIS_CAP_LIFT mm above ICT's surface and as ICT shapes it, its rings at the pupil's and
# the iris's edges (two rings a hair apart at each, so that the colour changes at a circle),
# a part of its eyeball (so turning with it). Its polar angles (degrees), columns and lift:
# [design]
IRIS_CAP_RINGS = (0.0, 4.0, 7.0, PUPIL_DEGREES - 0.05, PUPIL_DEGREES + 0.05, 12.0, 14.0, 16.5,
                  19.5, 22.5, IRIS_DEGREES - 0.3, IRIS_DEGREES + 0.3, 29.0, 34.0, 40.0)
IRIS_CAP_COLUMNS = 64
IRIS_CAP_LIFT = 0.1
IRIS_CAP_PARTS = ("left-eyeball", "right-eyeball")     # the caps are of their eyeballs


def iris_cap_count() -> tuple[int, int]:
    """The points and triangles of the two iris caps."""
    rings, columns = len(IRIS_CAP_RINGS), IRIS_CAP_COLUMNS
    return 2 * rings * columns, 2 * 2 * (rings - 1) * columns


def _iris_caps(vertices: np.ndarray, arrays: dict, looks: person.Looks) -> tuple:
    """Each eye's iris cap (IRIS_CAP_RINGS) as ``userface.user_face`` grows parts: its points
    along rays from the inner ball's centre, lifted off ICT's iris where the rays meet it
    (through ICT's hole at the pupil, at the radius of the ring's hits)."""
    from structface.geometry.mesh import uv_sphere

    triangles = np.asarray(arrays["triangles"], dtype=np.int64)
    out = []
    for name, (inner, _, centre, axis) in zip(IRIS_CAP_PARTS, _eyes(vertices, arrays)):
        local, faces, polar = uv_sphere(np.zeros(3), 1.0, 0, IRIS_CAP_COLUMNS,
                                        np.radians(IRIS_CAP_RINGS))
        directions = local @ _turning_z_to(axis).T
        near = inner[triangles].all(axis=1)
        near &= _angle(vertices[triangles[:, 0]], centre, axis) < IRIS_CAP_RINGS[-1] + 15.0
        reach = _ray_hits(centre, directions, vertices[triangles[near]])
        reach = _filled_by_ring(reach.reshape(len(IRIS_CAP_RINGS), -1)).reshape(-1)
        points = centre + directions * (reach + IRIS_CAP_LIFT)[:, None]
        azimuth = np.arctan2(local[:, 1], local[:, 0])
        out.append((name, points, faces, _eye_colours(np.degrees(polar), looks, azimuth),
                    MATERIAL_EYE))
    return tuple(out)


def _turning_z_to(axis: np.ndarray) -> np.ndarray:
    """A rotation matrix taking +z to the unit vector ``axis``."""
    z = np.array([0.0, 0.0, 1.0])
    v, c = np.cross(z, axis), float(z @ axis)
    skew = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + skew + skew @ skew / (1.0 + c)


def _ray_hits(origin: np.ndarray, directions: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """How far along each of ``directions`` (k, 3, unit) from ``origin`` it meets the
    farthest of the triangles ``corners`` (t, 3, 3); NaN where it meets none (Moller-Trumbore)."""
    a, e1, e2 = corners[:, 0], corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    p = np.cross(directions[:, None, :], e2[None])
    det = np.einsum("tj,ktj->kt", e1, p)
    inverse = np.divide(1.0, det, out=np.zeros_like(det), where=np.abs(det) > 1e-12)
    s = origin - a
    u = np.einsum("tj,ktj->kt", s, p) * inverse
    q = np.cross(s, e1)
    v = directions @ q.T * inverse
    t = np.einsum("tj,tj->t", e2, q)[None] * inverse
    hit = (inverse != 0) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    far = np.where(hit, t, -np.inf).max(axis=1)
    return np.where(np.isfinite(far), far, np.nan)


def _filled_by_ring(reach: np.ndarray) -> np.ndarray:
    """Each ring's misses (NaN) filled with the mean of its hits, a ring without any with
    the nearest ring's that has."""
    hits = ~np.isnan(reach)
    means = np.where(hits, reach, 0.0).sum(axis=1) / np.maximum(hits.sum(axis=1), 1)
    known = np.flatnonzero(hits.any(axis=1))
    means = means[known[np.abs(np.arange(len(reach))[:, None] - known[None]).argmin(axis=1)]]
    return np.where(np.isnan(reach), means[:, None], reach)
