"""The default backend: a z-buffer rasteriser compiled with numba, pip-only, no GPU or OpenGL.

Deferred: a set-up pass gives each triangle its planes over the sample grid (barycentrics over
depth, inverse depth); then, band by band of pixel rows, the rasteriser keeps per sample the
nearest triangle and a resolve pass shades each pixel once where its samples see one smooth
surface and per sample on silhouettes and overlaps (two-sided wrapped diffuse, Blinn-Phong
specular, rim light, wrinkle normal ripples, furrow darkening), box-filters the samples and
encodes sRGB.
"""

from __future__ import annotations

import functools
import threading
from typing import NamedTuple

import numpy as np
from structface.compiled import njit

from structface import ahead, sharing
from structface.colour import linear, srgb
from structface.geometry.kernels import accumulate_normals
from structface.geometry.mesh import CULL_LINING, CULL_SKIN, triangle_materials
from structface.render.base import Renderer, RenderSettings, Scene, view_camera

# lights in camera space (x right, y up, z toward the viewer): key from upper left, fill from
# the right, rim from behind above
KEY = np.array([-0.55, 0.55, 0.63])
FILL = np.array([0.75, 0.05, 0.66])
RIM = np.array([0.35, 0.55, -0.76])
# per material: wrap, specular strength, specular exponent, rim strength, albedo scale, and
# scatter: how much of the key light reaches past the terminator, reddened (skin's light
# scattered under the surface: shadows on skin are warm and soft, not grey)
_SURFACES = np.array([
    [0.35, 0.10, 24.0, 0.22, 1.0, 0.30],    # skin
    [0.05, 1.20, 400.0, 0.05, 1.0, 0.0],    # eye (glossy cornea)
    [0.20, 0.35, 60.0, 0.05, 1.0, 0.0],     # teeth
    [0.00, 0.02, 8.0, 0.00, 1.0, 0.0],      # mouth interior
    # hair (the lashes, the brows' hairs): a narrow wrap and no light scattered under it (as
    # skin, the lashes took the skin's reddened glow past the terminator: brown, not black),
    # a sheen along it
    [0.10, 0.30, 36.0, 0.12, 1.0, 0.0],
    [0.00, 0.00, 8.0, 0.00, 0.06, 0.0],     # the skin's inside, seen through an opening
], dtype=np.float64)
# the scattered light's extra wrap past the skin's own, and its tint
SCATTER_WRAP = np.float32(0.6)
SCATTER_TINT = np.array([1.0, 0.32, 0.16], dtype=np.float32)
INSIDE = len(_SURFACES) - 1
# as the shading pass reads them: wrap, 1 / (1 + wrap), specular strength and exponent, rim,
# albedo scale, scatter
MATERIALS = np.column_stack([_SURFACES[:, 0], 1.0 / (1.0 + _SURFACES[:, 0]),
                             _SURFACES[:, 1:]]).astype(np.float32)
SURFACE_TERMS = MATERIALS.shape[1]
# the shading pass works in single precision (eight lanes to a vector instead of four); its
# constants are float32 too, or every expression they enter is widened to double
F0, F1 = np.float32(0.0), np.float32(1.0)
AMBIENT, KEY_GAIN, FILL_GAIN = np.float32(0.22), np.float32(0.95), np.float32(0.32)
FILL_SPECULAR, RIM_OFFSET, OCCLUSION = np.float32(0.35), np.float32(0.3), np.float32(0.6)
TINY = np.float32(1e-30)
LOBE_EIGHTH = np.float32(0.125)
# neighbouring samples whose inverse depths differ by less than this fraction (about 1.4 mm at
# the standard camera distance) and that share a material belong to one smooth surface
MERGE_DEPTH = 0.002
# pixel rows per band: at 512 pixels wide and 2 x 2 samples, a band's buffers take 512 KB
BAND = 32
# samples a side of the tiles whose farthest depth tests whether a back face can show at all
TILE = 8
# a back face's nearest inverse depth, widened by this fraction before it is compared with a
# tile's farthest: the rounding of its planes at a sample stays far below it
NEAR_SLACK = 1e-6


@njit(cache=True, nogil=True, error_model="numpy")
def _setup(start, stop, sx, sy, depth, tris, cull, tri_material, att, eye, width, height,
           planes, edges, bounds, frame_material, back):
    """Per triangle: three planes over the sample grid, P0 and P1 (the first two barycentrics
    over depth) and W (inverse depth), so that at a sample centre (cx, cy) the perspective-
    correct barycentrics are P0/W, P1/W and 1 - both, and its nearest inverse depth (a
    vertex's: W is linear over the triangle); whether it faces away from the camera
    (``back``: the rasteriser draws those last, and only where they can show); where its
    edges cross each row (``_edges``); the sample rows and columns its box covers (empty where it is degenerate or
    reaches behind the camera); and its material this frame: a back face of the closed skin
    whose vertex normals also face away from the eye (``eye``, world) is its inside, drawn dark
    (``INSIDE``) where an opening shows it (past the far corner of an eye or of the open
    mouth; elsewhere the skin's front hides it); one whose normals face the eye is a fold of a
    thin triangle in skin that turns (the neck's twist), shaded as skin. Triangles start to
    stop: threads share the work by ranges."""
    for t in range(start, stop):
        i0, i1, i2 = tris[t, 0], tris[t, 1], tris[t, 2]
        x0, x1, x2 = sx[i0], sx[i1], sx[i2]
        y0, y1, y2 = sy[i0], sy[i1], sy[i2]
        area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        bounds[t, 0], bounds[t, 1] = 0, -1
        frame_material[t] = tri_material[t]
        back[t] = area > 0.0
        if cull[t] == CULL_LINING and area > 0.0:
            continue
        if cull[t] == CULL_SKIN and area > 0.0:
            facing = 0.0
            for i in (i0, i1, i2):
                facing += (att[i, NORMAL] * (eye[0] - att[i, POSITION])
                           + att[i, NORMAL + 1] * (eye[1] - att[i, POSITION + 1])
                           + att[i, NORMAL + 2] * (eye[2] - att[i, POSITION + 2]))
            if facing <= 0.0:
                frame_material[t] = INSIDE
        if depth[i0] <= 1.0 or depth[i1] <= 1.0 or depth[i2] <= 1.0 or abs(area) < 1e-12:
            continue
        inv = 1.0 / area
        w0, w1, w2 = 1.0 / depth[i0], 1.0 / depth[i1], 1.0 / depth[i2]
        a0, b0, c0 = -(y2 - y1) * inv, (x2 - x1) * inv, (x1 * y2 - x2 * y1) * inv
        a1, b1, c1 = -(y0 - y2) * inv, (x0 - x2) * inv, (x2 * y0 - x0 * y2) * inv
        planes[t, 0], planes[t, 1], planes[t, 2] = a0 * w0, b0 * w0, c0 * w0
        planes[t, 3], planes[t, 4], planes[t, 5] = a1 * w1, b1 * w1, c1 * w1
        planes[t, 6] = a0 * (w0 - w2) + a1 * (w1 - w2)
        planes[t, 7] = b0 * (w0 - w2) + b1 * (w1 - w2)
        planes[t, 8] = c0 * (w0 - w2) + c1 * (w1 - w2) + w2
        planes[t, 9] = max(w0, max(w1, w2))
        # rows and columns whose sample centres (index + 0.5) can lie inside
        ymin = max(int(np.ceil(min(y0, min(y1, y2)) - 0.5)), 0)
        ymax = min(int(np.floor(max(y0, max(y1, y2)) - 0.5)), height - 1)
        ymin, ymax = _edges(a0, b0, c0, edges, t, 0, ymin, ymax)
        ymin, ymax = _edges(a1, b1, c1, edges, t, 1, ymin, ymax)
        ymin, ymax = _edges(-a0 - a1, -b0 - b1, 1.0 - c0 - c1, edges, t, 2, ymin, ymax)
        bounds[t, 0], bounds[t, 1] = ymin, ymax
        bounds[t, 2] = max(int(np.ceil(min(x0, min(x1, x2)) - 0.5)), 0)
        bounds[t, 3] = min(int(np.floor(max(x0, max(x1, x2)) - 0.5)), width - 1)


@njit(cache=True)
def _edges(a, b, c, edges, t, k, ymin, ymax):
    """Edge k of triangle t, whose barycentric a*cx + b*cy + c must not be negative, as where
    it crosses row centre cy: the column alpha + beta*cy, stored as a lower bound on the
    columns inside (``edges[t, 2k:2k+2]``) or an upper one (``edges[t, 6+2k:8+2k]``), the
    other set to let everything through; the bounds keep a hair of slack, so that neighbours
    overlap rather than leave a crack. A row-parallel edge bounds the rows instead (the
    returned ymin, ymax), by the same test on each row as inside."""
    lo, hi = 2 * k, 6 + 2 * k
    edges[t, lo], edges[t, lo + 1], edges[t, hi], edges[t, hi + 1] = -1e30, 0.0, 1e30, 0.0
    if a > 1e-15:
        edges[t, lo], edges[t, lo + 1] = -c / a - 0.5 - 1e-7, -b / a
    elif a < -1e-15:
        edges[t, hi], edges[t, hi + 1] = -c / a - 0.5 + 1e-7, -b / a
    else:
        while ymin <= ymax and c + b * (ymin + 0.5) < 0.0:
            ymin += 1
        while ymax >= ymin and c + b * (ymax + 0.5) < 0.0:
            ymax -= 1
    return ymin, ymax


@njit(cache=True)
def _rasterise_band(planes, edges, bounds, wbuf, tid, spans, row0, height, triangles,
                    backs_from, farthest):
    """The nearest triangle per sample, by inverse depth, in sample rows row0 onward (as many
    as ``wbuf`` holds, and below ``height``), into band buffers whose row 0 is row0.
    ``spans`` holds, per buffer row, the columns the band drawn there last may have written
    (lo > hi: none): only those are cleared, and the row's new span is kept for the resolve
    pass and the next band. ``triangles`` lists the triangles that reach the band, the front
    faces first and then, from ``backs_from`` on, the back faces, each skipped where every
    tile its box reaches already holds something nearer (``farthest``, per TILE x TILE
    samples: the skin's inside and the far sides of eyes and teeth, 40% of the samples of a
    face, are almost all hidden). Skipping draws the same: the depth test would fail at every
    one of its samples."""
    width = wbuf.shape[1]
    last_row = min(height, row0 + wbuf.shape[0]) - 1
    for row in range(wbuf.shape[0]):
        for px in range(spans[row, 0], spans[row, 1] + 1):
            wbuf[row, px] = 0.0
            tid[row, px] = -1
        spans[row, 0], spans[row, 1] = width, -1
    for i in range(len(triangles)):
        if i == backs_from:
            _farthest_per_tile(wbuf, spans, farthest)
        t = triangles[i]
        ymin, ymax = max(bounds[t, 0], row0), min(bounds[t, 1], last_row)
        if i >= backs_from and ymin <= ymax and _hidden(planes[t, 9], ymin - row0,
                                                         ymax - row0, bounds[t, 2],
                                                         bounds[t, 3], farthest):
            continue
        aw, bw, cw = planes[t, 6], planes[t, 7], planes[t, 8]
        # in locals: the stores below could alias the tables as far as LLVM knows, so it would
        # load them again for every row
        left, right = float(bounds[t, 2]), float(bounds[t, 3])
        l0, l1, l2, l3, l4, l5 = edges[t, 0], edges[t, 1], edges[t, 2], edges[t, 3], \
            edges[t, 4], edges[t, 5]
        h0, h1, h2, h3, h4, h5 = edges[t, 6], edges[t, 7], edges[t, 8], edges[t, 9], \
            edges[t, 10], edges[t, 11]
        for py in range(ymin, ymax + 1):
            cy = py + 0.5
            # the span is the inside test itself; the depth test settles the overlap
            lo = max(max(left, l0 + l1 * cy), max(l2 + l3 * cy, l4 + l5 * cy))
            hi = min(min(right, h0 + h1 * cy), min(h2 + h3 * cy, h4 + h5 * cy))
            if hi < lo:
                continue
            first, last = int(np.ceil(lo)), int(np.floor(hi))
            if first > last:
                continue
            row = py - row0
            spans[row, 0], spans[row, 1] = min(spans[row, 0], first), max(spans[row, 1], last)
            w = aw * (first + 0.5) + bw * cy + cw
            for px in range(first, last + 1):
                if w > wbuf[row, px]:
                    wbuf[row, px] = w
                    tid[row, px] = t
                w += aw


@njit(cache=True)
def _farthest_per_tile(wbuf, spans, farthest):
    """Per TILE x TILE samples of the band buffer, the smallest inverse depth drawn there (0
    where a sample is empty: only tiles inside every one of their rows' spans can hold
    more)."""
    rows, width = wbuf.shape
    for tr in range(farthest.shape[0]):
        r0, r1 = tr * TILE, min((tr + 1) * TILE, rows)
        lo, hi = 0, width - 1
        for row in range(r0, r1):
            lo, hi = max(lo, spans[row, 0]), min(hi, spans[row, 1])
        inside_from, inside_to = (lo + TILE - 1) // TILE, (hi + 1) // TILE
        for tc in range(farthest.shape[1]):
            least = 0.0
            if inside_from <= tc < inside_to:
                least = 1e30
                for row in range(r0, r1):
                    for px in range(tc * TILE, (tc + 1) * TILE):
                        if wbuf[row, px] < least:
                            least = wbuf[row, px]
            farthest[tr, tc] = least


@njit(cache=True)
def _hidden(nearest, row_lo, row_hi, col_lo, col_hi, farthest):
    """Whether a triangle whose nearest inverse depth is ``nearest`` is behind what every tile
    of its box (buffer rows and sample columns) holds."""
    near = nearest * (1.0 + NEAR_SLACK)
    for tr in range(row_lo // TILE, row_hi // TILE + 1):
        for tc in range(col_lo // TILE, col_hi // TILE + 1):
            if near > farthest[tr, tc]:
                return False
    return True


# per-vertex attribute columns of the shading pass
def _turned(axis, degrees: float) -> np.ndarray:
    """The rotation matrix of ``degrees`` about ``axis`` (Rodrigues)."""
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    a = np.radians(degrees)
    cross = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.cos(a) * np.eye(3) + np.sin(a) * cross + (1 - np.cos(a)) * np.outer(k, k)


NORMAL, COLOUR, WRINKLE, SHADE, DIRECTION, POSITION, PHASE, REST, PORES = \
    0, 3, 6, 7, 8, 10, 13, 14, 17
ATTRIBUTES = 18
# a crease's groove: half its width at half depth, as a fraction of the spacing; how far it
# tilts the normal and how much it darkens, at full strength
CREASE_WIDTH, CREASE_TILT, CREASE_DARK = np.float32(0.16), np.float32(1.4), np.float32(0.4)
# pores: a pit in most cells of a lattice over the rest skin, PORE_CELL mm a cell (about 70 a
# square centimetre), whose slope tilts the normal by up to PORE_TILT and whose centre darkens
# by PORE_DARK, at a region's full `pores`. Drawn only where a cell spans more than
# PORE_PIXELS pixels, fully from twice that: finer, they would alias into speckle that
# changes from frame to frame [design, judged on renders at 1024 and 2048 pixels]
PORE_CELL, PORE_RADIUS = np.float32(0.9), np.float32(0.3)
PORE_TILT, PORE_DARK, PORE_PIXELS = np.float32(0.35), np.float32(0.15), np.float32(3.0)
# the lattice's axes: turned 37 degrees about (1, 2, 3), so that its rows line up with no view
PORE_AXES = _turned((1.0, 2.0, 3.0), 37.0).astype(np.float32)


@njit(cache=True, fastmath=True, inline="always")
def _shade_jobs(n, job_tri, job_x, job_y, planes, tris, att, tri_material, materials, key, fill,
                rim, rays, pixel, rgb, normal, view, base, extra, surface):
    """Linear RGB into ``rgb`` (3, n) for n samples (triangle, sample-grid position): two-sided
    wrapped diffuse, Blinn-Phong specular, rim light, pores (on skin, where a pore spans a few
    pixels: ``pixel`` is a pixel's width in mm at unit depth, 0 where none can), creases (a narrow groove at each
    whole number and a half of the crease coordinate, each crease its own depth), furrow
    darkening.
    The direction to the viewer is exact: back along the ray through the sample, which is
    rays[0] + rays[1] * x + rays[2] * y, normalised.
    Structure of arrays, loop by loop, so that the loops vectorise: everything the lighting
    loop reads, the material's terms too (``surface``), lies in rows indexed by job, and the
    function is inlined where its work arrays are made, so LLVM knows they alias nothing
    (not inlined, the lighting loop stayed scalar: 10.5 ms a frame instead of 9.5)."""
    for j in range(n):
        t, cx, cy = job_tri[j], job_x[j], job_y[j]
        m = tri_material[t]
        for k in range(SURFACE_TERMS):
            surface[k, j] = materials[m, k]
        i0, i1, i2 = tris[t, 0], tris[t, 1], tris[t, 2]
        z = 1.0 / (planes[t, 6] * cx + planes[t, 7] * cy + planes[t, 8])
        a = (planes[t, 0] * cx + planes[t, 1] * cy + planes[t, 2]) * z
        b = (planes[t, 3] * cx + planes[t, 4] * cy + planes[t, 5]) * z
        a, b = np.float32(a), np.float32(b)
        c = F1 - a - b
        for k in range(3):
            normal[k, j] = a * att[i0, NORMAL + k] + b * att[i1, NORMAL + k] + c * att[i2, NORMAL + k]
            base[k, j] = a * att[i0, COLOUR + k] + b * att[i1, COLOUR + k] + c * att[i2, COLOUR + k]
        for k in range(2):          # wrinkle, shade
            extra[k, j] = a * att[i0, WRINKLE + k] + b * att[i1, WRINKLE + k] + c * att[i2, WRINKLE + k]
        extra[2, j], extra[3, j] = a, b     # for the wrinkles' angle and position, if any
        extra[4, j] = z
    for j in range(n):              # unit directions to the viewer
        cx, cy = job_x[j], job_y[j]
        vx = rays[0, 0] + rays[1, 0] * cx + rays[2, 0] * cy
        vy = rays[0, 1] + rays[1, 1] * cx + rays[2, 1] * cy
        vz = rays[0, 2] + rays[1, 2] * cx + rays[2, 2] * cy
        q = F1 / np.sqrt(vx * vx + vy * vy + vz * vz)
        view[0, j], view[1, j], view[2, j] = vx * q, vy * q, vz * q
    for j in range(n):              # unit normals, turned toward the viewer
        nx, ny, nz = normal[0, j], normal[1, j], normal[2, j]
        q = F1 / np.sqrt(max(nx * nx + ny * ny + nz * nz, TINY))
        if nx * view[0, j] + ny * view[1, j] + nz * view[2, j] < F0:
            q = -q
        normal[0, j], normal[1, j], normal[2, j] = nx * q, ny * q, nz * q
    for j in range(n if pixel > F0 else 0):     # pores: their pits' slopes tilt the normal
        t = job_tri[j]
        if tri_material[t] != 0:
            continue
        i0, i1, i2 = tris[t, 0], tris[t, 1], tris[t, 2]
        a, b = extra[2, j], extra[3, j]
        c = F1 - a - b
        depth = a * att[i0, PORES] + b * att[i1, PORES] + c * att[i2, PORES]
        fade = min(max(PORE_CELL / (extra[4, j] * pixel * PORE_PIXELS) - F1, F0), F1)
        depth *= fade
        if depth <= 1e-3:
            continue
        rx = a * att[i0, REST] + b * att[i1, REST] + c * att[i2, REST]
        ry = a * att[i0, REST + 1] + b * att[i1, REST + 1] + c * att[i2, REST + 1]
        rz = a * att[i0, REST + 2] + b * att[i1, REST + 2] + c * att[i2, REST + 2]
        # in a turned lattice, whose rows line up with no view's
        px = (PORE_AXES[0, 0] * rx + PORE_AXES[0, 1] * ry + PORE_AXES[0, 2] * rz) / PORE_CELL
        py = (PORE_AXES[1, 0] * rx + PORE_AXES[1, 1] * ry + PORE_AXES[1, 2] * rz) / PORE_CELL
        pz = (PORE_AXES[2, 0] * rx + PORE_AXES[2, 1] * ry + PORE_AXES[2, 2] * rz) / PORE_CELL
        pit, ux, uy, uz = _pore(px, py, pz)
        if pit <= F0:
            continue
        gx = PORE_AXES[0, 0] * ux + PORE_AXES[1, 0] * uy + PORE_AXES[2, 0] * uz
        gy = PORE_AXES[0, 1] * ux + PORE_AXES[1, 1] * uy + PORE_AXES[2, 1] * uz
        gz = PORE_AXES[0, 2] * ux + PORE_AXES[1, 2] * uy + PORE_AXES[2, 2] * uz
        nx, ny, nz = normal[0, j], normal[1, j], normal[2, j]
        d = gx * nx + gy * ny + gz * nz
        k = PORE_TILT * depth
        nx, ny, nz = nx - k * (gx - d * nx), ny - k * (gy - d * ny), nz - k * (gz - d * nz)
        nl = np.sqrt(nx * nx + ny * ny + nz * nz)
        normal[0, j], normal[1, j], normal[2, j] = nx / nl, ny / nl, nz / nl
        extra[1, j] += PORE_DARK * depth * pit
    for j in range(n):              # creases groove the normal across their direction
        strength = extra[0, j]
        if strength <= 1e-3:
            continue
        t = job_tri[j]
        i0, i1, i2 = tris[t, 0], tris[t, 1], tris[t, 2]
        a, b = extra[2, j], extra[3, j]
        c = 1.0 - a - b
        qx = a * att[i0, DIRECTION] + b * att[i1, DIRECTION] + c * att[i2, DIRECTION]
        qy = a * att[i0, DIRECTION + 1] + b * att[i1, DIRECTION + 1] + c * att[i2, DIRECTION + 1]
        q = np.sqrt(qx * qx + qy * qy)
        if q < 1e-6:
            continue
        qx, qy = qx / q, qy / q
        phase = a * att[i0, PHASE] + b * att[i1, PHASE] + c * att[i2, PHASE]
        cell = np.floor(phase)
        sine, _ = _sin_cos_turns(cell * 0.618034)
        depth = strength * (0.6 + 0.4 * sine)              # each crease its own depth
        u = (phase - cell - 0.5) / CREASE_WIDTH
        groove = F1 / (F1 + u * u)
        groove *= groove
        nx, ny, nz = normal[0, j], normal[1, j], normal[2, j]
        d = qx * nx + qy * ny
        tx, ty, tz = qx - d * nx, qy - d * ny, -d * nz
        tl = np.sqrt(tx * tx + ty * ty + tz * tz)
        if tl > 1e-6:
            k = -CREASE_TILT * depth * u * groove / tl
            nx, ny, nz = nx + k * tx, ny + k * ty, nz + k * tz
            nl = np.sqrt(nx * nx + ny * ny + nz * nz)
            normal[0, j], normal[1, j], normal[2, j] = nx / nl, ny / nl, nz / nl
        extra[1, j] += CREASE_DARK * depth * groove
    for j in range(n):
        wrap, unwrap, spec, expo = surface[0, j], surface[1, j], surface[2, j], surface[3, j]
        rim_k = surface[4, j]
        nx, ny, nz = normal[0, j], normal[1, j], normal[2, j]
        vx, vy, vz = view[0, j], view[1, j], view[2, j]
        dk = max(F0, (nx * key[0] + ny * key[1] + nz * key[2] + wrap) * unwrap)
        df = max(F0, (nx * fill[0] + ny * fill[1] + nz * fill[2] + wrap) * unwrap)
        hx, hy, hz = key[0] + vx, key[1] + vy, key[2] + vz
        x = max(F0, (nx * hx + ny * hy + nz * hz) / np.sqrt(hx * hx + hy * hy + hz * hz))
        # x ** expo as (Schlick's stand-in for x ** (expo / 8)) ** 8: Schlick's own for the
        # whole exponent has far too broad a tail (at x = 0.9 and 24: 0.27 against 0.08),
        # a white sheen over all the skin that greyed dark skin; this one gives 0.10
        eighth = expo * LOBE_EIGHTH
        q = x / (eighth - eighth * x + x)
        q *= q
        q *= q
        sp = spec * q * q
        hx, hy, hz = fill[0] + vx, fill[1] + vy, fill[2] + vz
        x = max(F0, (nx * hx + ny * hy + nz * hz) / np.sqrt(hx * hx + hy * hy + hz * hz))
        q = x / (eighth - eighth * x + x)
        q *= q
        q *= q
        sp += FILL_SPECULAR * spec * q * q
        grazing = F1 - max(F0, nx * vx + ny * vy + nz * vz)
        rim_light = rim_k * grazing * grazing * grazing * \
            max(F0, nx * rim[0] + ny * rim[1] + nz * rim[2] + RIM_OFFSET)
        light = AMBIENT + KEY_GAIN * dk + FILL_GAIN * df
        # the key's light scattered past the terminator: a wider wrap, less what the skin's own
        # wrap already gives
        key_dot = nx * key[0] + ny * key[1] + nz * key[2]
        band = surface[6, j] * KEY_GAIN * max(F0, max(F0, (key_dot + wrap + SCATTER_WRAP) /
                                                       (F1 + wrap + SCATTER_WRAP)) - dk)
        occlusion = max(F0, F1 - OCCLUSION * min(extra[1, j], F1))
        albedo = surface[5, j]
        for k in range(3):
            rgb[k, j] = (base[k, j] * albedo * (light + band * SCATTER_TINT[k]) + sp +
                         rim_light) * occlusion


@njit(cache=True)
def _cell_hash(x, y, z):
    """A value in [0, 1) for the lattice cell (x, y, z) (whole numbers): sums and products
    of fractions, no sine, so that the studio's shader computes the same in single precision."""
    hx, hy, hz = x * 0.1031, y * 0.1030, z * 0.0973
    hx, hy, hz = hx - np.floor(hx), hy - np.floor(hy), hz - np.floor(hz)
    d = hx * (hy + 33.33) + hy * (hz + 33.33) + hz * (hx + 33.33)
    hx, hy, hz = hx + d, hy + d, hz + d
    h = (hx + hy) * hz
    return h - np.floor(h)


@njit(cache=True)
def _pore(x, y, z):
    """The pore of the lattice cell holding (x, y, z) (in cells): a ball of radius PORE_RADIUS
    about a point jittered in the cell, so that it never leaves it and one cell is all a
    sample needs; where the skin passes through a ball it is a pit, deepest (1) at the centre.
    Its depth there, and the slope of the pit's height (minus the depth squared), scaled so
    that the steepest is 1 (at a third of the ball's radius squared from the centre)."""
    cx, cy, cz = np.floor(x), np.floor(y), np.floor(z)
    jitter = 0.5 - PORE_RADIUS
    dx = x - cx - 0.5 - jitter * (2 * _cell_hash(cx, cy, cz) - 1)
    dy = y - cy - 0.5 - jitter * (2 * _cell_hash(cx + 71, cy, cz) - 1)
    dz = z - cz - 0.5 - jitter * (2 * _cell_hash(cx, cy + 71, cz) - 1)
    pit = max(0.0, 1.0 - (dx * dx + dy * dy + dz * dz) / (PORE_RADIUS * PORE_RADIUS))
    k = 2.598076 * pit / PORE_RADIUS              # 4 pit / R^2, over its peak 8 / (3^1.5 R)
    return pit, k * dx, k * dy, k * dz


@njit(cache=True)
def _sin_cos_turns(turns):
    """sin and cos of 2 pi x turns, within 2e-5, by polynomials (the wrinkles' ripple needs no
    more, and libm's two calls were most of the cost of a wrinkled sample): the fraction of a
    turn in [-1/2, 1/2], then the half angle's Taylor series, doubled."""
    half = np.pi * (turns - np.floor(turns + 0.5))        # in [-pi/2, pi/2]
    x2 = half * half
    s = half * (1.0 + x2 * (-1.0 / 6 + x2 * (1.0 / 120 + x2 * (-1.0 / 5040 + x2 / 362880))))
    c = 1.0 + x2 * (-0.5 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320
                                                                    - x2 / 3628800))))
    return 2.0 * s * c, 1.0 - 2.0 * s * s


EMPTY, ONE_SURFACE, PER_SAMPLE = 0, 1, 2


@njit(cache=True, inline="always")
def _pixel_kind(tid, wbuf, tri_material, s, y, x, merge):
    """What pixel (x, y)'s s x s samples see: nothing; one surface (one triangle, or
    neighbouring triangles of one material within ``merge`` of one inverse depth), shaded once;
    or more, shaded per sample. The default 2 x 2 samples are tested unrolled. Inlined: called,
    its array arguments' reference counting took 0.5 ms of a 13-ms frame (head-5000,
    512 x 512, one thread)."""
    if s == 2:
        t0, t1 = tid[2 * y, 2 * x], tid[2 * y, 2 * x + 1]
        t2, t3 = tid[2 * y + 1, 2 * x], tid[2 * y + 1, 2 * x + 1]
        if (t0 == t1) & (t0 == t2) & (t0 == t3):      # most pixels: no depths to compare
            return ONE_SURFACE if t0 >= 0 else EMPTY
        covered = (t0 >= 0) & (t1 >= 0) & (t2 >= 0) & (t3 >= 0)
        m0, m1 = tri_material[max(t0, 0)], tri_material[max(t1, 0)]
        m2, m3 = tri_material[max(t2, 0)], tri_material[max(t3, 0)]
        w0, w1 = np.float64(wbuf[2 * y, 2 * x]), np.float64(wbuf[2 * y, 2 * x + 1])
        w2, w3 = np.float64(wbuf[2 * y + 1, 2 * x]), np.float64(wbuf[2 * y + 1, 2 * x + 1])
        nearest, farthest = max(max(w0, w1), max(w2, w3)), min(min(w0, w1), min(w2, w3))
        merged = covered & (m0 == m1) & (m0 == m2) & (m0 == m3) & \
            (nearest - farthest < merge * nearest)
        return ONE_SURFACE if merged else PER_SAMPLE
    first = tid[y * s, x * s]
    one_triangle, covered, one_material = True, True, True
    nearest, farthest = 0.0, np.inf
    for dy in range(s):
        for dx in range(s):
            t = tid[y * s + dy, x * s + dx]
            one_triangle = one_triangle and t == first
            covered = covered and t >= 0
            one_material = one_material and tri_material[max(t, 0)] == tri_material[max(first, 0)]
            w = wbuf[y * s + dy, x * s + dx]
            nearest, farthest = max(nearest, w), min(farthest, w)
    if one_triangle:
        return ONE_SURFACE if covered else EMPTY
    if covered and one_material and nearest - farthest < merge * nearest:
        return ONE_SURFACE
    return PER_SAMPLE


@njit(cache=True, fastmath=True, nogil=True, error_model="numpy")
def _draw(task, first, backs, order, planes, edges, bounds, s, tris, att, tri_material,
          materials, key, fill, rim, rays, pixel, background, merge, lut, image, wbuf, tid,
          spans):
    """The image, band by band of pixel rows: a band's samples rasterised into the task's band
    buffers (``wbuf``, ``tid``, ``spans``: tasks x band rows x sample columns), then resolved
    while they are still in cache (whole-frame buffers, 8 MB at 512 x 512 pixels, went out to
    memory between the two passes). Each pixel comes from its s x s samples, shaded once
    where they all see one surface (one triangle, or neighbouring triangles of one material at
    nearly one depth, whose shading is continuous), per sample on silhouettes and where
    surfaces overlap; sRGB by lookup table. ``image`` comes filled with the background, which
    pixels that see nothing keep. The job lists are allocated here, not passed in: LLVM then
    knows that they alias nothing (passed in, the shading loops no longer vectorise: 16 ms a
    frame instead of 11). One task's share: bands task, task + tasks, ... (``_bin_by_band``'s
    ``first``, ``backs`` and ``order`` list each band's triangles). Threads run the tasks,
    not numba's parallel loop: compiled serial, the kernel compiles in a third of the time (7 s instead of
    21 on a fresh install here)."""
    height, width = image.shape[0], image.shape[1]
    tasks, band = wbuf.shape[0], wbuf.shape[1] // s
    bands = (height + band - 1) // band
    weight = 1.0 / (s * s)
    steps = lut.shape[0] - 1
    cap = width * s * s
    job_tri = np.empty(cap, dtype=np.int32)
    job_x, job_y = np.empty(cap, np.float32), np.empty(cap, np.float32)
    job_w = np.empty(cap)
    job_pixel = np.empty(cap, dtype=np.int32)
    rgb, normal = np.empty((3, cap), np.float32), np.empty((3, cap), np.float32)
    view, base = np.empty((3, cap), np.float32), np.empty((3, cap), np.float32)
    extra = np.empty((5, cap), np.float32)
    surface = np.empty((SURFACE_TERMS, cap), np.float32)
    uncovered = np.empty(width)     # per pixel: the share of its samples that see nothing
    band_w, band_t, band_spans = wbuf[task], tid[task], spans[task]
    farthest = np.empty(((band * s + TILE - 1) // TILE, (width * s + TILE - 1) // TILE))
    for b in range(task, bands, tasks):
        _rasterise_band(planes, edges, bounds, band_w, band_t, band_spans, b * band * s,
                        height * s, order[first[b]:first[b + 1]], backs[b] - first[b],
                        farthest)
        for y in range(b * band, min(height, (b + 1) * band)):
            ly = y - b * band               # the pixel row within the band
            n = np.int64(0)           # not the literal 0: the callees compile once, for int64
            lo, hi = band_spans[ly * s, 0], band_spans[ly * s, 1]
            for dy in range(1, s):
                lo = min(lo, band_spans[ly * s + dy, 0])
                hi = max(hi, band_spans[ly * s + dy, 1])
            for x in range(max(lo // s, 0), min(hi // s, width - 1) + 1):
                kind = _pixel_kind(band_t, band_w, tri_material, s, ly, x, merge)
                if kind == EMPTY:
                    continue
                uncovered[x] = 0.0
                if kind == ONE_SURFACE:
                    job_tri[n], job_x[n] = band_t[ly * s, x * s], (x + 0.5) * s
                    job_y[n], job_w[n], job_pixel[n] = (y + 0.5) * s, 1.0, x
                    n += 1
                    continue
                for dy in range(s):
                    for dx in range(s):
                        t = band_t[ly * s + dy, x * s + dx]
                        if t < 0:
                            uncovered[x] += weight
                        else:
                            job_tri[n], job_x[n] = t, x * s + dx + 0.5
                            job_y[n], job_w[n], job_pixel[n] = y * s + dy + 0.5, weight, x
                            n += 1
            _shade_jobs(n, job_tri, job_x, job_y, planes, tris, att, tri_material,
                        materials, key, fill, rim, rays, pixel, rgb, normal, view, base,
                        extra, surface)
            _write_pixels(n, job_pixel, job_w, rgb, uncovered, background, lut, steps,
                          image, y)


@njit(cache=True, nogil=True)
def _bin_by_band(bounds, back, rows, bands):
    """The triangles that reach each band of ``rows`` sample rows, band by band, and within
    each the front faces in order, then the back faces (``back``) in order: band b's are
    ``order[first[b]:first[b + 1]]``, its back faces from ``order[backs[b]]`` on."""
    count = np.zeros(bands + 1, dtype=np.int64)
    fronts = np.zeros(bands, dtype=np.int64)
    for t in range(bounds.shape[0]):
        if bounds[t, 0] <= bounds[t, 1]:
            for b in range(bounds[t, 0] // rows, bounds[t, 1] // rows + 1):
                count[b + 1] += 1
                fronts[b] += not back[t]
    first = np.cumsum(count)
    order = np.empty(first[-1], dtype=np.int64)
    backs = first[:-1] + fronts
    filled_front, filled_back = first[:-1].copy(), backs.copy()
    for t in range(bounds.shape[0]):
        if bounds[t, 0] <= bounds[t, 1]:
            filled = filled_back if back[t] else filled_front
            for b in range(bounds[t, 0] // rows, bounds[t, 1] // rows + 1):
                order[filled[b]] = t
                filled[b] += 1
    return first, backs, order


@njit(cache=True)
def _write_pixels(n, job_pixel, job_w, rgb, uncovered, background, lut, steps, image, y):
    """Row y's pixels that have jobs: their jobs' weighted colours (a pixel's jobs are
    consecutive) and the background over their uncovered share, encoded."""
    j = 0
    while j < n:
        x = job_pixel[j]
        r = g = b = 0.0
        while j < n and job_pixel[j] == x:
            w = job_w[j]
            r, g, b = r + w * rgb[0, j], g + w * rgb[1, j], b + w * rgb[2, j]
            j += 1
        u = uncovered[x]
        image[y, x, 0] = lut[int(min(max(r + u * background[0], 0.0), 1.0) * steps + 0.5)]
        image[y, x, 1] = lut[int(min(max(g + u * background[1], 0.0), 1.0) * steps + 0.5)]
        image[y, x, 2] = lut[int(min(max(b + u * background[2], 0.0), 1.0) * steps + 0.5)]


def _srgb_table(size: int = 4096) -> np.ndarray:
    return np.round(srgb(np.linspace(0.0, 1.0, size)) * 255.0).astype(np.uint8)


SRGB = _srgb_table()


@functools.lru_cache(maxsize=64)     # per view and sample-grid size: a studio sees many sizes
def _view(view: str, width: int, height: int, yaw: float | None = None, pitch: float = 0.0,
          distance: float | None = None):
    """The view's camera; the key, fill and rim lights' unit directions in world space; the
    focal length in samples (a Python float: numba's first look at a NumPy scalar type walks
    the ABCs' subclass registries, 0.2 s in a fresh `say` process); and the rays
    (``_rays``) over a sample grid of that size."""
    camera = view_camera(view, yaw_deg=yaw, pitch_deg=pitch, distance=distance)
    lights = tuple((camera.rotation.T @ (l / np.linalg.norm(l))).astype(np.float32)
                   for l in (KEY, FILL, RIM))
    focal = float(0.5 * height / np.tan(np.radians(camera.fov_deg) / 2))
    return camera, lights, focal, _rays(camera, focal, width, height)


@functools.lru_cache(maxsize=64)
def _linear_background(srgb: tuple) -> np.ndarray:
    return linear(np.array(srgb, dtype=np.float64))


@njit(cache=True, nogil=True)
def _project(verts, rotation, position, focal, width, height, sx, sy, depth):
    """Sample-grid coordinates and depth in front of the camera of each vertex."""
    for i in range(verts.shape[0]):
        x, y, z = verts[i, 0] - position[0], verts[i, 1] - position[1], verts[i, 2] - position[2]
        cx = rotation[0, 0] * x + rotation[0, 1] * y + rotation[0, 2] * z
        cy = rotation[1, 0] * x + rotation[1, 1] * y + rotation[1, 2] * z
        d = -(rotation[2, 0] * x + rotation[2, 1] * y + rotation[2, 2] * z)
        depth[i] = d
        safe = max(d, 1e-6)
        sx[i] = width / 2 + focal * cx / safe
        sy[i] = height / 2 - focal * cy / safe


class _Triangles(NamedTuple):
    """A frame's triangles as ``_setup`` leaves them (its arguments of the same names), the
    vertex attributes and depths."""

    tris: np.ndarray
    att: np.ndarray
    planes: np.ndarray
    edges: np.ndarray
    bounds: np.ndarray
    material: np.ndarray
    back: np.ndarray
    depth: np.ndarray


class RasterRenderer(Renderer):
    name = "raster"

    def __init__(self):
        self._local = threading.local()     # work space per thread: renders may overlap

    def render(self, scene: Scene, settings: RenderSettings) -> np.ndarray:
        settings = settings.checked()
        s = settings.supersample
        width, height = settings.width * s, settings.height * s
        camera, lights, focal, rays = _view(settings.view, width, height, settings.yaw_deg,
                                            settings.pitch_deg, settings.distance_mm)
        frame = self._triangles(scene, settings, camera, focal)
        image = self._backdrop(settings).copy()
        # a task per thread, taking every threads-th band: each makes its own job lists and
        # band buffers (16 tasks on two threads cost 0.5-1 ms a frame in hand-overs)
        tasks = sharing.threads()
        buffers = self._buffers(tasks, BAND * s, width)
        first, backs, order = _bin_by_band(frame.bounds, frame.back, BAND * s,
                                           (height // s + BAND - 1) // BAND)
        pixel = _pixel_for_pores(frame.depth, s / focal)
        background = _linear_background(tuple(settings.background))
        ahead.wait_for("draw")        # a first run's helper compiling the draw kernel
        sharing.together(lambda task: _draw(
            task, first, backs, order, frame.planes, frame.edges, frame.bounds, s, frame.tris,
            frame.att, frame.material, MATERIALS, *lights, rays, pixel, background,
            MERGE_DEPTH, SRGB, image, *buffers), tasks)
        return image

    def _triangles(self, scene: Scene, settings: RenderSettings, camera, focal: float):
        """The frame's triangles set up for the rasteriser (``_Triangles``) over the sample
        grid of ``settings`` (checked) seen by ``camera``."""
        s = settings.supersample
        width, height = settings.width * s, settings.height * s
        verts = np.ascontiguousarray(scene.vertices, dtype=np.float64)
        tris, cull, tri_material = self._topology(scene)
        work = self._work
        sx, sy, depth = (work(name, (len(verts),)) for name in ("sx", "sy", "depth"))
        _project(verts, camera.rotation, camera.position, focal, width, height, sx, sy, depth)
        planes, edges = work("planes", (len(tris), 10)), work("edges", (len(tris), 12))
        bounds = work("bounds", (len(tris), 4), np.int32)
        att = work("attributes", (len(verts), ATTRIBUTES), np.float32)
        _attributes(scene, verts, tris, att, float(settings.wrinkle_wavelength_mm))
        material = work("material", (len(tris),), np.int32)
        back = work("back", (len(tris),), np.bool_)
        sharing.in_ranges(len(tris), lambda start, stop: _setup(
            start, stop, sx, sy, depth, tris, cull, tri_material, att, camera.position, width,
            height, planes, edges, bounds, material, back))
        return _Triangles(tris, att, planes, edges, bounds, material, back, depth)

    def _topology(self, scene: Scene) -> tuple:
        """The triangles (int32), their cull flags and each triangle's material, kept between
        frames while the scene's arrays are the same read-only ones (a mesh's)."""
        sources = (scene.triangles, scene.material, scene.cull)
        cached = getattr(self._local, "topology", None)
        if cached is not None and all(a is b for a, b in zip(cached[0], sources)):
            return cached[1]
        tris = np.ascontiguousarray(scene.triangles, dtype=np.int32)
        cull = np.zeros(len(tris), dtype=np.int8) if scene.cull is None else \
            np.ascontiguousarray(scene.cull, dtype=np.int8)
        material = np.ascontiguousarray(triangle_materials(scene.material, tris), dtype=np.int32)
        topology = (tris, cull, material)
        for array in topology:        # one type for the kernels, whatever the mesh's arrays were
            array.setflags(write=False)
        if all(a is None or (isinstance(a, np.ndarray) and not a.flags.writeable)
               for a in sources):
            self._local.topology = (sources, topology)
        return topology

    def _work(self, name: str, shape: tuple, dtype=np.float64) -> np.ndarray:
        """A work array kept between frames (fresh memory each frame cost page faults: 1.4 ms
        of a 11.4-ms frame here)."""
        arrays = self._local.__dict__.setdefault("arrays", {})
        array = arrays.get(name)
        if array is None or array.shape != shape or array.dtype != dtype:
            array = arrays[name] = np.empty(shape, dtype=dtype)
        return array

    def _backdrop(self, settings: RenderSettings) -> np.ndarray:
        """An image of the background alone: each frame starts as a copy of it (a block copy;
        filling the background pixel by pixel in the resolve pass took 0.5 ms of an empty
        512 x 512 frame)."""
        key = (settings.height, settings.width, tuple(settings.background))
        cached = getattr(self._local, "backdrop", None)
        if cached is None or cached[0] != key:
            linear = np.clip(_linear_background(key[2]), 0.0, 1.0)
            colour = SRGB[np.floor(linear * (len(SRGB) - 1) + 0.5).astype(int)]
            cached = (key, np.broadcast_to(colour, key[:2] + (3,)).copy())
            self._local.backdrop = cached
        return cached[1]

    def _buffers(self, tasks: int, rows: int, width: int):
        """Each task's band buffers (inverse depth, triangle) and their rows' written spans,
        reused between bands and frames of one size (the rasteriser clears what it wrote)."""
        cached = getattr(self._local, "buffers", None)
        if cached is None or cached[0].shape != (tasks, rows, width):
            spans = np.empty((tasks, rows, 2), dtype=np.int64)
            spans[..., 0], spans[..., 1] = 0, width - 1           # all of it, the first time
            cached = (np.empty((tasks, rows, width), dtype=np.float32),
                      np.empty((tasks, rows, width), dtype=np.int32), spans)
            self._local.buffers = cached
        return cached


def compile_draw() -> None:
    """The draw kernel compiled (or loaded from numba's cache) for the types ``render`` gives
    it, by drawing nothing: a first run's helper compiles it, the longest of the renderer's
    kernels to compile (7 of 12 s), while the command compiles the others."""
    tris = np.zeros((0, 3), np.int32)
    tris.setflags(write=False)
    spans = np.empty((1, BAND, 2), dtype=np.int64)
    spans[..., 0], spans[..., 1] = 1, -1             # no columns written
    light = np.zeros(3, np.float32)
    _draw(0, np.zeros(2, np.int64), np.zeros(1, np.int64), np.zeros(0, np.int64),
          np.zeros((0, 10)), np.zeros((0, 12)),
          np.zeros((0, 4), np.int32), 1, tris, np.zeros((0, ATTRIBUTES), np.float32),
          np.zeros(0, np.int32), MATERIALS, light, light, light, np.zeros((3, 3), np.float32),
          np.float32(0.0), np.zeros(3), MERGE_DEPTH, SRGB, np.zeros((1, 1, 3), np.uint8),
          np.zeros((1, BAND, 1), np.float32), np.zeros((1, BAND, 1), np.int32), spans)


def _pixel_for_pores(depth: np.ndarray, pixel: float) -> np.float32:
    """A pixel's width in mm at unit depth, or 0 where even the nearest vertex is too far for a
    pore to span PORE_PIXELS (the shading pass then skips the pores)."""
    near = depth[depth > 1.0]
    if not len(near) or PORE_CELL / (float(near.min()) * pixel) <= PORE_PIXELS:
        return np.float32(0.0)
    return np.float32(pixel)


def _rays(camera, focal: float, width: int, height: int) -> np.ndarray:
    """(3, 3): at sample-grid position (x, y), rays[0] + rays[1] x + rays[2] y points from the
    surface seen there back to the camera (in world space, not unit length)."""
    right, up, back = camera.rotation
    return np.stack([back + right * width / (2 * focal) - up * height / (2 * focal),
                     -right / focal, up / focal]).astype(np.float32)


def _attributes(scene: Scene, verts: np.ndarray, tris: np.ndarray, att: np.ndarray,
                wavelength: float) -> None:
    """Fill ``att`` (n, ATTRIBUTES), the per-vertex inputs of the shading pass, one row per
    vertex: unit normal, colour, wrinkle strength, darkening, direction across the creases,
    position, crease coordinate. Where the scene has no crease field for a vertex
    (``scene.creases``), its creases lie straight at the wrinkle's angle, ``wavelength`` mm
    apart."""
    as_float = lambda a: np.ascontiguousarray(a, dtype=np.float64)
    creases = _NO_CREASES if scene.creases is None else as_float(scene.creases)
    _fill_attributes(verts, tris, as_float(scene.colors), as_float(scene.wrinkle),
                     as_float(scene.shade), as_float(scene.wrinkle_angle), creases,
                     wavelength, att)


_NO_CREASES = np.zeros((0, 9))


@njit(cache=True, nogil=True)
def _fill_attributes(verts, tris, colors, wrinkle, shade, angle, creases, wavelength, att):
    att[:, :] = 0.0
    accumulate_normals(verts, tris, att[:, NORMAL:NORMAL + 3])
    field = creases.shape[0] == verts.shape[0]
    for i in range(verts.shape[0]):
        for k in range(3):
            att[i, COLOUR + k] = colors[i, k]
            att[i, POSITION + k] = verts[i, k]
        att[i, WRINKLE], att[i, SHADE] = wrinkle[i], shade[i]
        if field:
            for k in range(3):
                att[i, REST + k] = creases[i, 5 + k]
            att[i, PORES] = creases[i, 8]
        if field and creases[i, 3] >= 0.0:
            att[i, WRINKLE] = min((wrinkle[i] + creases[i, 4]) * creases[i, 3], 1.0)
            att[i, DIRECTION], att[i, DIRECTION + 1] = creases[i, 1], creases[i, 2]
            att[i, PHASE] = creases[i, 0]
            continue
        # across the wrinkle (its angle is from horizontal): interpolated as a vector, so the
        # shading pass needs no sine or cosine of it
        radians = np.radians(angle[i])
        qx, qy = -np.sin(radians), np.cos(radians)
        att[i, DIRECTION], att[i, DIRECTION + 1] = qx, qy
        att[i, PHASE] = (verts[i, 0] * qx + verts[i, 1] * qy) / wavelength


def surface_finish(material: int) -> dict:
    """A material's finish for files that carry materials (OBJ's MTL, glTF): its specular
    strength and Blinn-Phong exponent, and the glTF roughness that matches the exponent
    (Beckmann alpha = sqrt(2 / (n + 2)), Walter et al. 2007; glTF's alpha is roughness^2)."""
    _, specular, exponent, _, albedo, _ = _SURFACES[material]
    return {"specular": float(specular), "exponent": float(exponent), "albedo": float(albedo),
            "roughness": float((2.0 / (exponent + 2.0)) ** 0.25)}


def shading_constants() -> dict:
    """The lights, materials and crease constants of the shading pass, for a view that draws
    the scene elsewhere (the studio's WebGL) to shade as this renderer does."""
    unit = lambda v: [float(x) for x in v / np.linalg.norm(v)]
    return {"key": unit(KEY), "fill": unit(FILL), "rim": unit(RIM),
            "ambient": float(AMBIENT), "key_gain": float(KEY_GAIN),
            "fill_gain": float(FILL_GAIN), "fill_specular": float(FILL_SPECULAR),
            "rim_offset": float(RIM_OFFSET), "occlusion": float(OCCLUSION),
            # per material: wrap, 1 / (1 + wrap), specular strength, exponent, rim, albedo,
            # scatter
            "materials": [[float(x) for x in row] for row in MATERIALS], "inside": INSIDE,
            "scatter": [float(SCATTER_WRAP)] + [float(t) for t in SCATTER_TINT],
            "crease": [float(CREASE_WIDTH), float(CREASE_TILT), float(CREASE_DARK)],
            "pores": [float(PORE_CELL), float(PORE_RADIUS), float(PORE_TILT), float(PORE_DARK),
                      float(PORE_PIXELS)],
            "pore_axes": [[float(x) for x in row] for row in PORE_AXES],
            "wavelength": RenderSettings.wrinkle_wavelength_mm}


RENDERER = RasterRenderer          # this module's backend (render.base.backends)
