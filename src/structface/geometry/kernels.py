"""The compiled per-frame deformation of ``face.deform_batch``: skin stretching, rigid figures,
lids kept outside the eyes and the head's pose, one pass over the points per frame; furrow grooves
cut along area-weighted vertex normals (which the renderer shades with too)."""

from __future__ import annotations

import numpy as np
from structface.compiled import njit

from structface.solve.kernels import motion_offset

# a lid point is kept outside the eyeball, at its rest distance from the centre while it rests,
# growing to the reach a closed lid needs (the eye, a clearance, its long edges' sag) as the
# point moves this far (mm), or as its eye's lids close (their largest downward travel, from
# the first to the second figure, mm): all at once, every AU that barely touched the lids
# pushed them up to 2.9 mm out (head-5000), so that the neutral face and 2A differed there
LID_REACH_RAMP = 2.0
LID_CLOSING = (3.0, 8.0)
# an upper lid's point goes at most this far (mm) past the lower lid's rest margin below it,
# at the inner corner and at the outer, in between by the cube of how far along the margin it
# lies (the outer corner's own), its travel easing into that limit over the last LID_KNEE
# (``face._lid_drop``)
LID_OVERLAP = (1.0, 3.0)
LID_KNEE = 0.75


@njit(cache=True, nogil=True)
def deform_frames(rest, soft, displacement, figures, figure_moves, eyes, lashes, head, out):
    """Write deformed points into ``out`` (n, 3F: each point's frames as x, y, z runs), point-major
    so that the inner loops run over a point's frames and vectorise.

    ``soft`` (indptr, indices, weights): each point's blend of region displacements (R, 3F).
    ``figures`` (start, vertices, up, down): points following rigid figures, which move by
    ``figure_moves`` (matrices (F, G, 3, 3), offsets (F, G, 3), moving (F, G)); each point
    takes, per axis, the share ``up`` (m, 3) of its figure's motion from rest where that
    motion is positive, ``down`` where it is negative. ``eyes`` (start, vertices, centres,
    reach (m, 4): rest distance, full reach, the most it may drop, its tuck)): lid points go
    down at most their drop (``eased_travel``), and those nearer an eyeball's centre than
    their reach go out to it, the reach (less the tuck while the lids are open) growing with
    how far they moved (``LID_REACH_RAMP``) or as their eye's lids close (``LID_CLOSING``).
    ``lashes`` (start, points, eye, anchors, weights): each lash turns with its lid
    (``lashes_on_lids``). ``head`` (class per point, matrices (F, K, 3, 3), offsets (F, K, 3),
    moving (F,)): the head's pose, a share of it per point class."""
    indptr, indices, weights = soft
    fig_start, fig_vertices, fig_up, fig_down = figures
    fig_matrix, fig_offset, fig_moving = figure_moves
    eye_start, eye_vertices, centres, reach = eyes
    head_class, head_matrix, head_offset, head_moving = head
    points, frames = rest.shape[0], displacement.shape[1] // 3
    late = np.zeros(points, dtype=np.bool_)        # points the figures or the lids move again
    for v in fig_vertices:
        late[v] = True
    for v in eye_vertices:
        late[v] = True
    lash_start, lash_points, lash_eye, lash_anchors, lash_weights = lashes
    for v in lash_points:
        late[v] = True
    for v in lash_anchors.ravel():        # read unturned by the lashes
        late[v] = True
    turning = _where(head_moving)
    for v in range(points):
        x, y, z = rest[v, 0], rest[v, 1], rest[v, 2]
        for j in range(0, 3 * frames, 3):
            out[v, j], out[v, j + 1], out[v, j + 2] = x, y, z
        for e in range(indptr[v], indptr[v + 1]):
            r, w = indices[e], weights[e]
            for j in range(3 * frames):
                out[v, j] += w * displacement[r, j]
        if not late[v]:
            _pose(out, v, turning, head_matrix, head_offset, head_class[v])
    for g in range(len(fig_start) - 1):
        for f in range(frames):
            if not fig_moving[f, g]:
                continue
            m, o = fig_matrix[f, g], fig_offset[f, g]
            for e in range(fig_start[g], fig_start[g + 1]):
                v = fig_vertices[e]
                for a in range(3):
                    delta = motion_offset(m, o, rest[v], a)
                    out[v, 3 * f + a] += delta * (fig_up[e, a] if delta > 0.0 else fig_down[e, a])
    for k in range(len(eye_start) - 1):
        closing = np.zeros(frames)
        for e in range(eye_start[k], eye_start[k + 1]):
            v = eye_vertices[e]
            for f in range(frames):
                travel = eased_travel(rest[v, 1] - out[v, 3 * f + 1], reach[e, 2])
                out[v, 3 * f + 1] = rest[v, 1] - travel
                closing[f] = max(closing[f], travel)
        for f in range(frames):
            closing[f] = min(max((closing[f] - LID_CLOSING[0]) /
                                 (LID_CLOSING[1] - LID_CLOSING[0]), 0.0), 1.0)
        for e in range(eye_start[k], eye_start[k + 1]):
            v = eye_vertices[e]
            for j in range(0, 3 * frames, 3):
                far = max(abs(out[v, j] - rest[v, 0]), abs(out[v, j + 1] - rest[v, 1]),
                          abs(out[v, j + 2] - rest[v, 2]))
                if far <= 0.0:
                    continue
                dx, dy, dz = (out[v, j] - centres[k, 0], out[v, j + 1] - centres[k, 1],
                              out[v, j + 2] - centres[k, 2])
                dist = np.sqrt(dx * dx + dy * dy + dz * dz)
                radius = reach[e, 1] - reach[e, 3] * (1.0 - closing[j // 3])
                if reach[e, 0] < radius:
                    grow = max(min(far / LID_REACH_RAMP, 1.0), closing[j // 3])
                    radius = reach[e, 0] + grow * (radius - reach[e, 0])
                if dist < radius:
                    scale = radius / max(dist, 1e-9)
                    out[v, j] = centres[k, 0] + dx * scale
                    out[v, j + 1] = centres[k, 1] + dy * scale
                    out[v, j + 2] = centres[k, 2] + dz * scale
    lashes_on_lids(rest, centres, lash_start, lash_points, lash_eye, lash_anchors, lash_weights,
                   out)
    for v in _where(late):
        _pose(out, v, turning, head_matrix, head_offset, head_class[v])


@njit(cache=True, nogil=True)
def lashes_on_lids(rest, centres, start, points, eye, anchors, weights, out):
    """``face._turn_lashes`` on ``out`` (n, 3F), its lids already outside the eyes: per
    strand s (its points ``points[start[s]:start[s + 1]]``), its root (the blend of its skin
    anchors) and the turn about its eye's centre (``centres``) that took the root's rest
    direction to its moved one; each point at the root plus its rest offset, turned."""
    frames = out.shape[1] // 3
    for s in range(start.shape[0] - 1):
        k = eye[s]
        x0 = y0 = z0 = 0.0
        for i in range(anchors.shape[1]):
            a, w = anchors[s, i], weights[s, i]
            x0, y0, z0 = x0 + w * rest[a, 0], y0 + w * rest[a, 1], z0 + w * rest[a, 2]
        ax, ay, az = x0 - centres[k, 0], y0 - centres[k, 1], z0 - centres[k, 2]
        q = 1.0 / np.sqrt(ax * ax + ay * ay + az * az)
        ax, ay, az = ax * q, ay * q, az * q
        for j in range(0, 3 * frames, 3):
            rx = ry = rz = 0.0
            for i in range(anchors.shape[1]):
                a, w = anchors[s, i], weights[s, i]
                rx, ry, rz = rx + w * out[a, j], ry + w * out[a, j + 1], rz + w * out[a, j + 2]
            bx, by, bz = rx - centres[k, 0], ry - centres[k, 1], rz - centres[k, 2]
            q = 1.0 / np.sqrt(bx * bx + by * by + bz * bz)
            bx, by, bz = bx * q, by * q, bz * q
            ux, uy, uz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
            c = ax * bx + ay * by + az * bz
            scale = 1.0 / (1.0 + c)          # a and b are never opposite here
            for e in range(start[s], start[s + 1]):
                v = points[e]
                ox, oy, oz = rest[v, 0] - x0, rest[v, 1] - y0, rest[v, 2] - z0
                along = (ux * ox + uy * oy + uz * oz) * scale
                out[v, j] = rx + ox * c + (uy * oz - uz * oy) + ux * along
                out[v, j + 1] = ry + oy * c + (uz * ox - ux * oz) + uy * along
                out[v, j + 2] = rz + oz * c + (ux * oy - uy * ox) + uz * along


@njit(cache=True, nogil=True)
def _where(mask):
    """The indices where ``mask`` is true, as ``np.flatnonzero`` gives them (by hand: numba
    takes half a second to compile that, and as much for a mask assigned by index)."""
    count = 0
    for value in mask:
        count += 1 if value else 0
    out = np.empty(count, dtype=np.int64)
    count = 0
    for i in range(mask.shape[0]):
        if mask[i]:
            out[count] = i
            count += 1
    return out


@njit(cache=True, nogil=True, inline="always")
def eased_travel(travel, drop):
    """A lid point's downward ``travel``, unchanged until it comes within LID_KNEE of the
    most it may drop, ``drop``, then easing into that (C1 at the knee)."""
    knee = drop - LID_KNEE
    if travel <= knee:
        return travel
    return drop - LID_KNEE * np.exp(-(travel - knee) / LID_KNEE)


@njit(cache=True, nogil=True, inline="always")
def _pose(out, v, turning, matrices, offsets, share):
    """Point v's frames turned by the head in the frames where it turns."""
    for f in turning:
        m, o, j = matrices[f, share], offsets[f, share], 3 * f
        x, y, z = out[v, j], out[v, j + 1], out[v, j + 2]
        out[v, j] = m[0, 0] * x + m[0, 1] * y + m[0, 2] * z + o[0]
        out[v, j + 1] = m[1, 0] * x + m[1, 1] * y + m[1, 2] * z + o[1]
        out[v, j + 2] = m[2, 0] * x + m[2, 1] * y + m[2, 2] * z + o[2]


@njit(cache=True, nogil=True)
def pose_points(out, head_class, matrices, offsets, moving):
    """The head's pose alone, applied in place to point-major frames ``out`` (n, 3F), as
    ``deform_frames`` applies it (for frames whose grooves were cut after skinning)."""
    turning = _where(moving)
    for v in range(out.shape[0]):
        _pose(out, v, turning, matrices, offsets, head_class[v])


@njit(cache=True, nogil=True, error_model="numpy")
def surface_attributes(first, last, indptr, indices, weights, labels, wrinkle, line,
                       wrinkle_angle, line_angle, furrow, furrow_region, furrow_profile,
                       max_depth, out_wrinkle, out_angle, out_groove, out_shade):
    """Per frame and point, (F, n) from the regions' (F, R) states: wrinkle strength (the
    crease weights' blend, ``MeshBinding.crease`` as the rows ``indptr``/``indices``/``weights``
    of a CSR matrix, of the regions' wrinkles plus 0.6 of their lines, summed as two products,
    at most 1); the angle of the wrinkle or line (whichever is stronger) of the region that
    gives the most of it (its own, ``labels``, where none does: a furrow strip beside the
    glabella shows the glabella's frown lines, and ran them across at its own angle); the
    depth of its furrow's groove (``furrow_region``, -1 for none, times ``furrow_profile``);
    and the darkening that groove gives, 0.8 at its region's ``max_depth``. Frames first to
    last - 1: threads share the frames out."""
    for f in range(first, last):
        for v in range(labels.shape[0]):
            wrinkles = lines = 0.0
            strongest, r = 0.0, labels[v]
            for j in range(indptr[v], indptr[v + 1]):
                k = indices[j]
                wrinkles += weights[j] * wrinkle[f, k]
                lines += weights[j] * (0.6 * line[f, k])
                share = weights[j] * max(wrinkle[f, k], 0.6 * line[f, k])
                if share > strongest:
                    strongest, r = share, k
            out_wrinkle[f, v] = min(max(wrinkles + lines, 0.0), 1.0)
            out_angle[f, v] = line_angle[f, r] if line[f, r] > wrinkle[f, r] else \
                wrinkle_angle[f, r]
            groove = 0.0
            if furrow_region[v] >= 0:
                groove = furrow[f, furrow_region[v]] * furrow_profile[v]
            out_groove[f, v] = groove
            out_shade[f, v] = min(max(groove / max_depth[v], 0.0), 1.0) * 0.5 \
                if groove > 0.0 else 0.0


@njit(cache=True, nogil=True, error_model="numpy")
def cut_grooves(task, tasks, out, triangles, touched, grooved, groove, scale):
    """Sink each point of point-major frames ``out`` (n, 3F) along its area-weighted unit
    normal by ``scale`` x ``groove`` (F, n) mm, in the frames that have a groove. Only the
    points ``grooved`` may have one, so only their normals are made: from ``triangles``, the
    triangles with a corner among them (in mesh order, so each normal is summed as
    ``accumulate_normals`` sums it), whose corners are ``touched``. Task ``task`` of
    ``tasks`` does a run of the frames: threads share the tasks out."""
    points, frames = out.shape[0], groove.shape[0]
    normal = np.empty((points, 3))
    for f in range(task * frames // tasks, (task + 1) * frames // tasks):
        if not _any_nonzero(groove[f]):
            continue
        j = 3 * f
        for i in touched:
            normal[i, 0] = normal[i, 1] = normal[i, 2] = 0.0
        _sum_area_normals(out[:, j:j + 3], triangles, normal)
        for i in grooved:
            depth = scale * groove[f, i]
            if depth == 0.0:
                continue
            length = np.sqrt(normal[i, 0] ** 2 + normal[i, 1] ** 2 + normal[i, 2] ** 2)
            if length > 0:
                for a in range(3):
                    out[i, j + a] -= normal[i, a] / length * depth


@njit(cache=True, nogil=True, inline="always")
def _any_nonzero(values):
    for value in values:
        if value != 0.0:
            return True
    return False


@njit(cache=True, nogil=True)
def accumulate_normals(v, t, out):
    """Adds each triangle's area-weighted normal to its corners' rows of ``out`` (n, 3), then
    makes the rows unit length."""
    _sum_area_normals(v, t, out)
    for i in range(out.shape[0]):
        length = np.sqrt(out[i, 0] ** 2 + out[i, 1] ** 2 + out[i, 2] ** 2)
        if length > 0:
            out[i, 0] /= length
            out[i, 1] /= length
            out[i, 2] /= length


@njit(cache=True, inline="always")
def _sum_area_normals(v, t, out):
    """Adds each triangle's normal, twice its area long, to its corners' rows of ``out``."""
    for k in range(t.shape[0]):
        a, b, c = t[k, 0], t[k, 1], t[k, 2]
        ux, uy, uz = v[b, 0] - v[a, 0], v[b, 1] - v[a, 1], v[b, 2] - v[a, 2]
        wx, wy, wz = v[c, 0] - v[a, 0], v[c, 1] - v[a, 1], v[c, 2] - v[a, 2]
        nx, ny, nz = uy * wz - uz * wy, uz * wx - ux * wz, ux * wy - uy * wx
        for i in (a, b, c):
            out[i, 0] += nx
            out[i, 1] += ny
            out[i, 2] += nz


def vertex_normals(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals (n, 3), unit length."""
    out = np.zeros((len(vertices), 3))
    accumulate_normals(np.ascontiguousarray(vertices, dtype=np.float64),
                        np.ascontiguousarray(triangles, dtype=np.int64), out)
    return out
