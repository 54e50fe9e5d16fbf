"""The default backend: a z-buffer rasteriser compiled with numba, pip-only, no GPU or OpenGL.

Deferred: a first pass keeps, per sample, the nearest triangle and its perspective-correct
barycentrics; a second pass shades each sample once (two-sided wrapped diffuse, Blinn-Phong
specular, rim light, wrinkle normal ripples, furrow darkening); supersampled samples are then
box-filtered into pixels and encoded as sRGB.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from structface.render.base import Renderer, RenderSettings, Scene, view_camera

# lights in camera space (x right, y up, z toward the viewer): key from upper left, fill from
# the right, rim from behind above
KEY = np.array([-0.55, 0.55, 0.63])
FILL = np.array([0.75, 0.05, 0.66])
RIM = np.array([0.35, 0.55, -0.76])
# per material: wrap, specular strength, specular exponent, rim strength
MATERIALS = np.array([
    [0.35, 0.10, 24.0, 0.22],    # skin
    [0.05, 1.20, 400.0, 0.05],   # eye (glossy cornea)
    [0.20, 0.35, 60.0, 0.05],    # teeth
    [0.00, 0.02, 8.0, 0.00],     # mouth interior
], dtype=np.float64)


@njit(cache=True)
def _accumulate_normals(v, t, out):
    for k in range(t.shape[0]):
        a, b, c = t[k, 0], t[k, 1], t[k, 2]
        ux, uy, uz = v[b, 0] - v[a, 0], v[b, 1] - v[a, 1], v[b, 2] - v[a, 2]
        wx, wy, wz = v[c, 0] - v[a, 0], v[c, 1] - v[a, 1], v[c, 2] - v[a, 2]
        nx, ny, nz = uy * wz - uz * wy, uz * wx - ux * wz, ux * wy - uy * wx
        for i in (a, b, c):
            out[i, 0] += nx
            out[i, 1] += ny
            out[i, 2] += nz
    for i in range(out.shape[0]):
        length = np.sqrt(out[i, 0] ** 2 + out[i, 1] ** 2 + out[i, 2] ** 2)
        if length > 0:
            out[i, 0] /= length
            out[i, 1] /= length
            out[i, 2] /= length


def vertex_normals(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals (n, 3), unit length."""
    out = np.zeros((len(vertices), 3))
    _accumulate_normals(np.ascontiguousarray(vertices, dtype=np.float64),
                        np.ascontiguousarray(triangles, dtype=np.int64), out)
    return out


@njit(cache=True, inline="always")
def _row_span(x0, y0, x1, y1, x2, y2, cy, inv, xmin, xmax):
    """The columns of row cy inside the triangle, widened by a sample on each side (the exact
    inside test still decides each sample): each barycentric is linear along the row."""
    lo, hi = float(xmin), float(xmax)
    for a, b in ((-(y2 - y1) * inv, (x1 * (y2 - cy) - x2 * (y1 - cy)) * inv),
                 (-(y0 - y2) * inv, (x2 * (y0 - cy) - x0 * (y2 - cy)) * inv),
                 (-(y1 - y0) * inv, (x0 * (y1 - cy) - x1 * (y0 - cy)) * inv)):
        if a > 1e-12:
            lo = max(lo, -b / a - 1.5)
        elif a < -1e-12:
            hi = min(hi, -b / a + 0.5)
        elif b < -1e-9:
            return 0, -1
    if hi < lo:
        return 0, -1
    return int(np.floor(lo)), int(np.ceil(hi))


@njit(cache=True, parallel=True)
def _rasterise(sx, sy, depth, tris, cull, width, height, zbuf, tid, b0, b1):
    """Depth-tested barycentrics per sample (the buffers are cleared here). Rows are split into
    bands, one per task: a band owns its rows, so the parallel tasks never write the same
    sample."""
    bands = 16
    rows_per_band = (height + bands - 1) // bands
    for band in prange(bands):
        band_lo = band * rows_per_band
        band_hi = min(height - 1, band_lo + rows_per_band - 1)
        for py in range(band_lo, band_hi + 1):            # the band clears its own rows
            for px in range(width):
                zbuf[py, px] = np.inf
                tid[py, px] = -1
        for t in range(tris.shape[0]):
            i0, i1, i2 = tris[t, 0], tris[t, 1], tris[t, 2]
            if depth[i0] <= 1.0 or depth[i1] <= 1.0 or depth[i2] <= 1.0:
                continue
            y0, y1, y2 = sy[i0], sy[i1], sy[i2]
            ymin = max(int(np.floor(min(y0, min(y1, y2)))), band_lo)
            ymax = min(int(np.ceil(max(y0, max(y1, y2)))), band_hi)
            if ymin > ymax:
                continue
            x0, x1, x2 = sx[i0], sx[i1], sx[i2]
            area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
            if abs(area) < 1e-12 or (cull[t] and area > 0.0):
                continue                  # closed skin: its back faces are never seen
            xmin = max(int(np.floor(min(x0, min(x1, x2)))), 0)
            xmax = min(int(np.ceil(max(x0, max(x1, x2)))), width - 1)
            if xmin > xmax:
                continue
            inv = 1.0 / area
            w0i, w1i, w2i = 1.0 / depth[i0], 1.0 / depth[i1], 1.0 / depth[i2]
            for py in range(ymin, ymax + 1):
                cy = py + 0.5
                lo, hi = _row_span(x0, y0, x1, y1, x2, y2, cy, inv, xmin, xmax)
                for px in range(lo, hi + 1):
                    cx = px + 0.5
                    e0 = ((x1 - cx) * (y2 - cy) - (x2 - cx) * (y1 - cy)) * inv
                    e1 = ((x2 - cx) * (y0 - cy) - (x0 - cx) * (y2 - cy)) * inv
                    e2 = 1.0 - e0 - e1
                    if e0 < 0.0 or e1 < 0.0 or e2 < 0.0:
                        continue
                    wsum = e0 * w0i + e1 * w1i + e2 * w2i
                    z = 1.0 / wsum
                    if z < zbuf[py, px]:
                        zbuf[py, px] = z
                        tid[py, px] = t
                        b0[py, px] = e0 * w0i * z
                        b1[py, px] = e1 * w1i * z


@njit(cache=True, fastmath=True, inline="always")
def _dot(ax, ay, az, bx, by, bz):
    return ax * bx + ay * by + az * bz


@njit(cache=True, fastmath=True, inline="always")
def _shade_sample(t, a, b, tris, pos, nrm, col, mat, wrk, wang, shade, cam_pos, key, fill, rim,
                  materials, wavelength, rgb):
    """Shade one sample of triangle t at barycentrics (a, b, 1 - a - b) into rgb (linear)."""
    i0, i1, i2 = tris[t, 0], tris[t, 1], tris[t, 2]
    c = 1.0 - a - b
    px_ = a * pos[i0, 0] + b * pos[i1, 0] + c * pos[i2, 0]
    py_ = a * pos[i0, 1] + b * pos[i1, 1] + c * pos[i2, 1]
    pz_ = a * pos[i0, 2] + b * pos[i1, 2] + c * pos[i2, 2]
    nx = a * nrm[i0, 0] + b * nrm[i1, 0] + c * nrm[i2, 0]
    ny = a * nrm[i0, 1] + b * nrm[i1, 1] + c * nrm[i2, 1]
    nz = a * nrm[i0, 2] + b * nrm[i1, 2] + c * nrm[i2, 2]
    m = mat[i0]
    wr = a * wrk[i0] + b * wrk[i1] + c * wrk[i2]
    sh = a * shade[i0] + b * shade[i1] + c * shade[i2]
    vx, vy, vz = cam_pos[0] - px_, cam_pos[1] - py_, cam_pos[2] - pz_
    vl = np.sqrt(vx * vx + vy * vy + vz * vz)
    vx, vy, vz = vx / vl, vy / vl, vz / vl
    nl = np.sqrt(nx * nx + ny * ny + nz * nz)
    if nl > 0:
        nx, ny, nz = nx / nl, ny / nl, nz / nl
    if _dot(nx, ny, nz, vx, vy, vz) < 0.0:
        nx, ny, nz = -nx, -ny, -nz
    if wr > 1e-3:
        ang = np.radians(a * wang[i0] + b * wang[i1] + c * wang[i2])
        qx, qy = -np.sin(ang), np.cos(ang)
        d = qx * nx + qy * ny
        tx, ty, tz = qx - d * nx, qy - d * ny, -d * nz
        tl = np.sqrt(tx * tx + ty * ty + tz * tz)
        if tl > 1e-6:
            phase = 2.0 * np.pi * (px_ * qx + py_ * qy) / wavelength
            k = 0.32 * wr * np.sin(phase) / tl
            nx, ny, nz = nx + k * tx, ny + k * ty, nz + k * tz
            nl = np.sqrt(nx * nx + ny * ny + nz * nz)
            nx, ny, nz = nx / nl, ny / nl, nz / nl
            sh = sh + 0.10 * wr * max(0.0, np.cos(phase))
    wrap, spec, expo, rim_k = materials[m, 0], materials[m, 1], materials[m, 2], materials[m, 3]
    dk = max(0.0, (_dot(nx, ny, nz, key[0], key[1], key[2]) + wrap) / (1.0 + wrap))
    df = max(0.0, (_dot(nx, ny, nz, fill[0], fill[1], fill[2]) + wrap) / (1.0 + wrap))
    hx, hy, hz = key[0] + vx, key[1] + vy, key[2] + vz
    hl = np.sqrt(hx * hx + hy * hy + hz * hz)
    x = max(0.0, _dot(nx, ny, nz, hx, hy, hz) / hl)
    sp = spec * x / (expo - expo * x + x)          # Schlick's cheap stand-in for x ** expo
    hx, hy, hz = fill[0] + vx, fill[1] + vy, fill[2] + vz
    hl = np.sqrt(hx * hx + hy * hy + hz * hz)
    x = max(0.0, _dot(nx, ny, nz, hx, hy, hz) / hl)
    sp += 0.35 * spec * x / (expo - expo * x + x)
    nv = max(0.0, _dot(nx, ny, nz, vx, vy, vz))
    rimv = rim_k * (1.0 - nv) ** 3 * max(0.0, _dot(nx, ny, nz, rim[0], rim[1], rim[2]) + 0.3)
    light = 0.22 + 0.95 * dk + 0.32 * df
    occl = max(0.0, 1.0 - 0.6 * min(sh, 1.0))
    for k in range(3):
        base = a * col[i0, k] + b * col[i1, k] + c * col[i2, k]
        rgb[k] = (base * light + sp + rimv) * occl


@njit(cache=True, parallel=True, fastmath=True)
def _shade_pixels(tid, b0, b1, s, tris, pos, nrm, col, mat, wrk, wang, shade, cam_pos, key,
                  fill, rim, materials, background, wavelength, lut, image):
    """Shade and anti-alias each pixel from its s x s samples: once where they all see the same
    triangle, per sample on edges and silhouettes; then encode sRGB through a lookup table."""
    height, width = image.shape[0], image.shape[1]
    inv = 1.0 / (s * s)
    steps = lut.shape[0] - 1
    for y in prange(height):
        rgb = np.empty(3)
        acc = np.empty(3)
        for x in range(width):
            first = tid[y * s, x * s]
            same = True
            for dy in range(s):
                for dx in range(s):
                    if tid[y * s + dy, x * s + dx] != first:
                        same = False
            if same:
                if first < 0:
                    for k in range(3):
                        acc[k] = background[k]
                else:
                    cy, cx = y * s + s // 2, x * s + s // 2
                    _shade_sample(first, b0[cy, cx], b1[cy, cx], tris, pos, nrm, col, mat, wrk,
                                  wang, shade, cam_pos, key, fill, rim, materials, wavelength,
                                  acc)
            else:
                for k in range(3):
                    acc[k] = 0.0
                for dy in range(s):
                    for dx in range(s):
                        t = tid[y * s + dy, x * s + dx]
                        if t < 0:
                            for k in range(3):
                                acc[k] += background[k] * inv
                        else:
                            _shade_sample(t, b0[y * s + dy, x * s + dx], b1[y * s + dy, x * s + dx],
                                          tris, pos, nrm, col, mat, wrk, wang, shade, cam_pos, key,
                                          fill, rim, materials, wavelength, rgb)
                            for k in range(3):
                                acc[k] += rgb[k] * inv
            for k in range(3):
                c = min(max(acc[k], 0.0), 1.0)
                image[y, x, k] = lut[int(c * steps + 0.5)]


def _srgb_table(size: int = 4096) -> np.ndarray:
    c = np.linspace(0.0, 1.0, size)
    e = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)
    return np.round(e * 255.0).astype(np.uint8)


SRGB = _srgb_table()


class RasterRenderer(Renderer):
    name = "raster"

    def render(self, scene: Scene, settings: RenderSettings) -> np.ndarray:
        settings = settings.checked()
        s = settings.supersample
        width, height = settings.width * s, settings.height * s
        camera = view_camera(settings.view)
        verts = np.ascontiguousarray(scene.vertices, dtype=np.float64)
        tris = np.ascontiguousarray(scene.triangles, dtype=np.int64)
        local = (verts - camera.position) @ camera.rotation.T
        depth = -local[:, 2]
        focal = 0.5 * height / np.tan(np.radians(camera.fov_deg) / 2)
        safe = np.where(depth > 1e-6, depth, 1e-6)
        sx = width / 2 + focal * local[:, 0] / safe
        sy = height / 2 - focal * local[:, 1] / safe
        zbuf, tid, b0, b1 = self._buffers(height, width)
        cull = scene.cull if scene.cull is not None else np.zeros(len(tris), dtype=np.bool_)
        _rasterise(sx, sy, depth, tris, np.ascontiguousarray(cull, dtype=np.bool_), width, height,
                   zbuf, tid, b0, b1)
        normals = vertex_normals(verts, tris)
        to_world = camera.rotation.T
        lights = [to_world @ (l / np.linalg.norm(l)) for l in (KEY, FILL, RIM)]
        image = np.empty((settings.height, settings.width, 3), dtype=np.uint8)
        _shade_pixels(tid, b0, b1, s, tris, verts, normals,
                      np.ascontiguousarray(scene.colors, dtype=np.float64),
                      np.ascontiguousarray(scene.material, dtype=np.int64),
                      np.ascontiguousarray(scene.wrinkle, dtype=np.float64),
                      np.ascontiguousarray(scene.wrinkle_angle, dtype=np.float64),
                      np.ascontiguousarray(scene.shade, dtype=np.float64),
                      camera.position.astype(np.float64), *lights, MATERIALS,
                      _linear(np.array(settings.background, dtype=np.float64)),
                      float(settings.wrinkle_wavelength_mm), SRGB, image)
        return image

    def _buffers(self, height: int, width: int):
        """Depth, triangle and barycentric buffers, reused between frames of one size (the
        rasteriser clears them)."""
        cached = getattr(self, "_cache", None)
        if cached is None or cached[0].shape != (height, width):
            cached = (np.empty((height, width)), np.empty((height, width), dtype=np.int64),
                      np.empty((height, width)), np.empty((height, width)))
            self._cache = cached
        return cached


def _linear(srgb: np.ndarray) -> np.ndarray:
    return np.where(srgb <= 0.04045, srgb / 12.92, ((srgb + 0.055) / 1.055) ** 2.4)
