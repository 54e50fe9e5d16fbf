"""A face from one photograph: ``structface fit PHOTO -o NAME.face/``.

MediaPipe Face Mesh finds the photo's 478 landmarks (x, y and its relative depth); each lies
at a known point of the scan head (data/ict/mediapipe478.npz, tools/derive_mediapipe478.py),
which moves linearly with ICT-FaceKit's identity modes and, near rest, with our AUs (their
displacements on the neutral scan head, one pose each). The head pose (a similarity), the
identity weights (with a N(0, 1) prior) and the photo's expression (AU intensities 0-1) are
solved together, alternating the pose and a bounded linear least squares, so that a smiling
photo gives a neutral face and its smile as AUs. The photo is then projected onto the fitted
face as posed, vertex by vertex (the renderer shades by vertex): seen skin takes the photo's
colour, skin turned away or hidden takes the skin colour the photo shows most, and the eyes,
teeth and mouth stay ours.

The face is written as NAME.face/ (geometry/fitted.py). Needs the fit extra (MediaPipe)."""

from __future__ import annotations

import functools
import json
import shutil
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from structface.errors import StructfaceError, StructfaceWarning

MIN_FACE_PX = 128               # the landmarks' box, corner to corner
EXPRESSION_AUS = (1, 2, 4, 5, 6, 7, 9, 10, 12, 15, 17, 20, 23, 25, 26, 43)
# a landmark's error per coordinate, the prior's weight: at 1.5 mm (MediaPipe's own scatter)
# the astronaut's weights ran to the bounds (RMS 1.64, 9 of 40 at +-3), at 4 mm RMS 1.01
# for 0.1 px more landmark error: its errors against our points are not independent
NOISE_MM = 4.0
DEPTH_WEIGHT = 0.5              # MediaPipe's depths count half its x and y
ROUNDS = 8
SEEN_COSINE = (0.25, 0.6)       # skin facing the camera this much is fully the photo's
HAIR_ABOVE = 0.6                # face heights over the face's landmarks taken as its hair
SMOOTHING = 12                  # rounds of averaging the seen weights over the mesh


@dataclass(frozen=True)
class Fit:
    weights: np.ndarray          # identity modes' weights
    expression: dict             # AU -> intensity 0-1, the photo's
    rms_px: float                # the fitted landmarks' distance from the photo's (x, y)
    face_px: float
    colours: np.ndarray          # (n, 3) linear albedo per vertex (skin: the photo's)
    seen: np.ndarray             # (n,) 0-1
    skin: str                    # the seen skin's median colour, hex (lit)
    hair: str | None             # the photo's hair colour over the forehead, hex (lit)
    faces_found: int
    texture: np.ndarray | None = None    # (h, w, 3) linear albedo of the skin, in its layout


def read_photo(path: Path) -> np.ndarray:
    from PIL import Image, UnidentifiedImageError

    path = Path(path)
    if not path.is_file():
        raise StructfaceError("file not found", source=str(path))
    try:
        with Image.open(path) as image:
            image.load()
            return np.asarray(image.convert("RGB"))
    except (UnidentifiedImageError, OSError, ValueError) as exc:
        raise StructfaceError(f"not an image this can read ({exc}); a photo is a PNG, JPEG, "
                              f"WebP, TIFF or BMP", source=str(path)) from None


def photo_landmarks(image: np.ndarray, source: str, face_index: int | None = None):
    """The chosen face's 478 landmarks (pixels, MediaPipe's depth) and how many faces there
    were: the largest, or ``face_index`` (0: the largest) among them by size."""
    from structface.fit import autolandmarks

    if not autolandmarks.available():
        raise StructfaceError(f"fitting a photo needs the fit extra: "
                              f"{autolandmarks.FIT_EXTRA.split(': ', 1)[1]}", source=source)
    faces = autolandmarks.detect_all(image)
    if not faces:
        raise StructfaceError("no face found in the photo", source=source)
    faces.sort(key=lambda p: -np.ptp(p[:, 0]) * np.ptp(p[:, 1]))
    index = 0 if face_index is None else face_index
    if not 0 <= index < len(faces):
        raise StructfaceError(f"the photo has {len(faces)} face(s); --face-index is 0 (the "
                              f"largest) to {len(faces) - 1}", source=source, value=face_index)
    if len(faces) > 1 and face_index is None:
        warnings.warn(StructfaceWarning(f"{source}: {len(faces)} faces; fitted the largest "
                                        f"(--face-index 1 to {len(faces) - 1} picks another)"))
    chosen = faces[index]
    size = float(np.hypot(np.ptp(chosen[:, 0]), np.ptp(chosen[:, 1])))
    if size < MIN_FACE_PX:
        raise StructfaceError(f"the face is {size:.0f} px across (its landmarks' box, corner to "
                              f"corner); a fit needs at least {MIN_FACE_PX}", source=source)
    return chosen, len(faces), size


def fit_photo(path: Path, model, *, face_index: int | None = None) -> Fit:
    """The identity, pose and expression of the face in the photo at ``path``, and its
    colours on the fitted face."""
    from scipy.optimize import lsq_linear
    from structface.geometry.userface import umeyama

    image = read_photo(path)
    found, count, size = photo_landmarks(image, str(path), face_index)
    target = found * np.array([1.0, -1.0, -1.0])         # x right, y up, z toward the camera
    basis = _basis(model)
    use = (basis.flags & 3) == 0                       # not the outline, not an iris
    rows = np.tile(np.array([1.0, 1.0, DEPTH_WEIGHT]), use.sum())
    modes, aus = len(basis.identity), len(basis.expression)
    columns = np.concatenate([basis.identity, basis.expression])[:, use].reshape(modes + aus, -1).T
    prior = np.hstack([np.eye(modes) * NOISE_MM, np.zeros((modes, aus))])
    solution = np.zeros(modes + aus)
    for _ in range(ROUNDS):
        points = basis.rest + np.tensordot(solution, np.concatenate([basis.identity,
                                                                     basis.expression]), 1)
        pose = umeyama(points[use], target[use])
        wanted = pose.to_mesh(target)
        result = lsq_linear(np.vstack([columns * rows[:, None], prior]),
                            np.concatenate([((wanted - basis.rest)[use]).ravel() * rows,
                                            np.zeros(modes)]),
                            bounds=(np.r_[np.full(modes, -3.0), np.zeros(aus)],
                                    np.r_[np.full(modes, 3.0), np.ones(aus)]))
        solution = result.x
    weights, intensities = solution[:modes], solution[modes:]
    expression = _scorable({au: float(round(i, 3)) for au, i in zip(EXPRESSION_AUS, intensities)
                            if i > 0.05}, model)
    colours, seen, skin, hair, rms, texture = _colours(image, target, weights, expression,
                                                       model)
    return Fit(weights, expression, rms, size, colours, seen, skin, hair, count, texture)


def _scorable(expression: dict, model) -> dict:
    """``expression`` without the weaker of each pair FACS scores as mutually exclusive (the
    solve may find both: the astronaut's 5 with a little 43)."""
    out = dict(expression)
    for rule in model.aus.exclusions:
        first, second = rule.first.au, rule.second.au
        if first in out and second in out:
            del out[first if out[first] < out[second] else second]
    return out


@dataclass(frozen=True)
class _Basis:
    rest: np.ndarray             # (478, 3) the landmarks' points on the neutral head (head frame)
    identity: np.ndarray         # (modes, 478, 3) per unit weight
    expression: np.ndarray       # (AUs, 478, 3) per AU at E
    flags: np.ndarray            # (478,) 1: the outline, 2: an iris, 4: the lips' inner contour


def _basis(model) -> _Basis:
    """The basis for ``model`` (made once per model: 16 poses of the scan head)."""
    kept = _BASES.get(id(model))
    if kept is None or kept[0] is not model:
        _BASES.clear()
        kept = _BASES[id(model)] = (model, _made_basis(model))
    return kept[1]


_BASES: dict = {}


def _made_basis(model) -> _Basis:
    from structface.geometry import person, scanhead
    from structface.geometry.builtin import get_face
    from structface.geometry.userface import umeyama

    face = get_face("person", model)
    scan, _ = scanhead._scan()
    frame = umeyama(scan, face.mesh.vertices[:len(scan)])    # the scan's frame to the head frame
    steps, scales = scanhead._modes()
    count = person.mode_count()
    linear = frame.scale * frame.rotation
    modes = np.einsum("kij,lj->kil", steps[:count] * (scales[:count, None, None] * scanhead.CM),
                      linear)
    sample = functools.partial(_at_landmarks, triangles=face.mesh.triangles)
    rest = sample(face.mesh.vertices)
    identity = np.array([sample(m) for m in modes])
    expression = np.array([sample(_posed(face, f"{au}E", model)) - rest
                           for au in EXPRESSION_AUS])
    return _Basis(rest, identity, expression, _correspondence()["flags"])


def _at_landmarks(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """MediaPipe's 478 landmarks' points on the scan head whose vertices are ``points``."""
    table = _correspondence()
    return np.einsum("mk,mkj->mj", table["weights"], points[triangles[table["triangle"]]])


@functools.lru_cache(maxsize=1)
def _correspondence() -> dict:
    path = Path(__file__).parents[1] / "data" / "ict" / "mediapipe478.npz"
    with np.load(path) as data:
        return {key: data[key] for key in data.files}


def _colours(image, target, weights, expression, model):
    """The photo's colours on the fitted face as posed, each vertex's weight of them, the seen
    skin's median (hex), the fitted landmarks' RMS distance from the photo's (px), and the
    skin's texture (``_texture``)."""
    from structface.geometry import person
    from structface.geometry.scanhead import colours_for, scan_face, scan_points
    from structface.geometry.kernels import vertex_normals
    from structface.geometry.userface import umeyama
    from structface.colour import linear

    face = scan_face(model, person.Person(weights=tuple(float(w) for w in weights)))
    facs = "+".join(f"{au}:{5 * i:.2f}" for au, i in expression.items()) or "0"
    posed = _posed(face, facs, model)
    points = _at_landmarks(posed, face.mesh.triangles)
    use = (_correspondence()["flags"] & 3) == 0
    pose = umeyama(points[use], target[use])
    seen_points = pose.to_head(points)
    rms = float(np.sqrt(np.mean(np.sum((seen_points[use, :2] - target[use, :2]) ** 2, axis=1))))
    projected = pose.to_head(posed)
    normals = vertex_normals(posed, face.mesh.triangles) @ pose.rotation.T
    facing = np.clip((normals[:, 2] - SEEN_COSINE[0]) / (SEEN_COSINE[1] - SEEN_COSINE[0]), 0, 1)
    skin = face.mesh.part_mask("skin")
    region = _face_region(target[:, :2], projected[:, :2]) * \
        (1.0 - _inside(target[_correspondence()["flags"] & 4 > 0, :2], projected[:, :2]))
    seen = _smoothed(facing * _unhidden(projected, image.shape[:2]) * region,
                     face.mesh.triangles) * skin
    photo = linear(image.astype(float) / 255.0)
    sampled = _bilinear(photo, projected[:, 0], -projected[:, 1])
    lit_gain = person.lit_gain()
    well = (seen > 0.9) & _face_region(target[:, :2], projected[:, :2], above=0.0).astype(bool)
    median = np.median(sampled[well], axis=0) if well.any() else person.skin_albedo(5) * lit_gain
    hex_colour = _hex(median)
    hair = _hair(sampled, seen, projected, target)
    base = colours_for(face, person.Person(weights=tuple(float(w) for w in weights),
                                           skin=hex_colour, hair=hair), model)
    colours = np.where(skin[:, None], seen[:, None] * sampled / lit_gain +
                       (1 - seen[:, None]) * base, base)
    own = scan_points()                 # the scan's points: its grown hairs are dressed anew
    texture = _texture(photo, face, projected, seen, base, lit_gain)
    return colours[:own], seen[:own], hex_colour, hair, rms, texture


# the skin's texture: both of its tiles side by side, each this many texels square [design:
# a face photographed 1,000 px across fills about half of one]
TEXTURE_TILE = 1024


def _texture(photo, face, projected, seen, base, lit_gain) -> np.ndarray:
    """The photo laid on the fitted face's skin in the scan's texture layout (linear albedo,
    TEXTURE_TILE high and twice as wide): each texel of a skin triangle the photo where its
    point is seen (weighted as the vertices are), the skin's own colour where not; the texels
    between the layout's islands, the nearest island's (so that filtering at an island's edge
    takes no stray colour)."""
    from scipy.ndimage import distance_transform_edt
    from structface.geometry.scanhead import _arrays, scan_points, skin_texture_coordinates

    corners = skin_texture_coordinates(face.mesh.vertices[:scan_points()], _arrays())
    laid = ~np.isnan(corners).any(axis=(1, 2))
    vertex = face.mesh.triangles[:len(corners)][laid]
    values = np.concatenate([projected[:, :2], seen[:, None], base], axis=1)[vertex]
    height, width = TEXTURE_TILE, 2 * TEXTURE_TILE
    texel = corners[laid] * [width, -height] + [0.0, height]     # x right, y down the image
    out, filled = _rasterised(texel, values, (height, width))
    nearest = distance_transform_edt(~filled, return_distances=False, return_indices=True)
    out = out[nearest[0], nearest[1]]
    sampled = _bilinear(photo, out[..., 0].ravel(), -out[..., 1].ravel()).reshape(height, width,
                                                                                   3)
    weight = np.clip(out[..., 2:3], 0.0, 1.0)
    return np.clip(weight * sampled / lit_gain + (1.0 - weight) * out[..., 3:6], 0.0, 1.0)


# texels tested at once by ``_rasterised`` (its work arrays: about 80 bytes a texel, 84 MB)
RASTER_BLOCK = 1 << 20


def _rasterised(corners: np.ndarray, values: np.ndarray, shape) -> tuple:
    """Triangles (t, 3, 2: x, y in texels) drawn into an image of ``shape`` with their
    corners' ``values`` (t, 3, k) interpolated: the image and which texels a triangle
    covers (each texel's centre inside it; where several do, the last). Every texel of each
    triangle's box at once, a block of triangles at a time (a loop over the triangles took
    2.5 s of a fit's 10)."""
    height, width = shape
    out = np.zeros((height * width, values.shape[2]))
    filled = np.zeros(height * width, bool)
    low = np.clip(np.floor(corners.min(axis=1) - 0.5).astype(int), 0, [width - 1, height - 1])
    high = np.clip(np.ceil(corners.max(axis=1) - 0.5).astype(int), 0, [width - 1, height - 1])
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    across = high[:, 0] - low[:, 0] + 1
    counts = np.where(np.abs(area) < 1e-12, 0, across * (high[:, 1] - low[:, 1] + 1))
    ends = np.cumsum(counts)
    first = 0
    while first < len(corners):
        last = max(int(np.searchsorted(ends, ends[first] - counts[first] + RASTER_BLOCK,
                                       side="right")), first + 1)
        tri = np.repeat(np.arange(first, last), counts[first:last])
        offset = np.arange(len(tri)) - np.repeat(ends[first:last] - counts[first:last] -
                                                 (ends[first] - counts[first]),
                                                 counts[first:last])
        xs = low[tri, 0] + offset % across[tri]
        ys = low[tri, 1] + offset // across[tri]
        px, py = xs + 0.5 - a[tri, 0], ys + 0.5 - a[tri, 1]
        wb = (px * (c[tri, 1] - a[tri, 1]) - (c[tri, 0] - a[tri, 0]) * py) / area[tri]
        wc = ((b[tri, 0] - a[tri, 0]) * py - px * (b[tri, 1] - a[tri, 1])) / area[tri]
        wa = 1.0 - wb - wc
        inside = np.flatnonzero((wa >= 0) & (wb >= 0) & (wc >= 0))
        # the last triangle at each texel wins, as when they were drawn one after another
        texels, from_end = np.unique((ys[inside] * width + xs[inside])[::-1], return_index=True)
        kept = inside[len(inside) - 1 - from_end]
        t = tri[kept]
        out[texels] = (wa[kept, None] * values[t, 0] + wb[kept, None] * values[t, 1] +
                       wc[kept, None] * values[t, 2])
        filled[texels] = True
        first = last
    return out.reshape(height, width, -1), filled.reshape(height, width)


def _hair(sampled: np.ndarray, seen: np.ndarray, projected: np.ndarray, target: np.ndarray
          ) -> str | None:
    """The photo's colour over the forehead's top (hex, lit), for the scalp it does not show;
    None where it shows too little of it."""
    top = target[:, 1].max()
    band = (seen > 0.5) & (projected[:, 1] > top + 0.1 * np.ptp(target[:, 1]))
    if band.sum() < 20:
        return None
    return _hex(np.median(sampled[band], axis=0))


def _smoothed(values: np.ndarray, triangles: np.ndarray, rounds: int = SMOOTHING) -> np.ndarray:
    """``values`` averaged with their neighbours' ``rounds`` times, held to at most 0.5 above
    each value (a hidden point never becomes wholly the photo's): the depth test by splatting
    flickers where the skin turns away, and left the photo there in patches."""
    import scipy.sparse as sp

    n = len(values)
    edges = np.vstack([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    adjacency = sp.coo_matrix((np.ones(2 * len(edges)), (np.r_[edges[:, 0], edges[:, 1]],
                                                          np.r_[edges[:, 1], edges[:, 0]])),
                              shape=(n, n)).tocsr()
    adjacency.data[:] = 1.0
    mean = sp.diags(1.0 / np.maximum(np.asarray(adjacency.sum(axis=1)).ravel(), 1)) @ adjacency
    out = values.astype(float)
    for _ in range(rounds):
        out = 0.5 * out + 0.5 * (mean @ out)
    return np.minimum(out, np.clip(values + 0.5, 0, 1))


def _inside(outline: np.ndarray, points: np.ndarray) -> np.ndarray:
    """1 for ``points`` inside the convex hull of ``outline`` (the photo's open mouth, between
    its lips' inner contour: its teeth and dark inside laid on the lips' inner points left a
    white line and a painted smile on the neutral face), else 0."""
    from scipy.spatial import Delaunay
    return (Delaunay(outline).find_simplex(points) >= 0).astype(float)


def _face_region(landmarks: np.ndarray, points: np.ndarray, above: float = HAIR_ABOVE
                 ) -> np.ndarray:
    """1 for ``points`` (x, y up) inside the face's landmarks or the band ``above`` face
    heights over them (its hair), else 0: below the chin and beside the face a photo shows
    clothes, a collar, the background."""
    from scipy.spatial import Delaunay

    height = np.ptp(landmarks[:, 1])
    outline = np.vstack([landmarks, landmarks + [0.0, above * height]])
    return (Delaunay(outline).find_simplex(points) >= 0).astype(float)


def _posed(face, facs: str, model) -> np.ndarray:
    """``face``'s vertices posed for the FACS string ``facs`` (the reference resolver)."""
    from structface.geometry.face import deform
    from structface.model.facs import parse_facs
    from structface.solve.ual import resolve_terms

    state = resolve_terms(parse_facs(facs, model.aus), model, dict(face.homes),
                          dict(face.pivots))[0]
    return deform(face, state, model).vertices


def _unhidden(points: np.ndarray, shape, cell: float = 3.0, slack: float = 4.0) -> np.ndarray:
    """1 where a point is the nearest to the camera in its cell of ``cell`` pixels (within
    ``slack`` pixels of depth), else 0: a depth test by splatting the vertices."""
    x, y = points[:, 0] / cell, -points[:, 1] / cell
    keys = np.floor(x).astype(np.int64) * 100003 + np.floor(y).astype(np.int64)
    order = np.argsort(keys)
    nearest = np.full(len(points), -np.inf)
    unique, start = np.unique(keys[order], return_index=True)
    front = np.maximum.reduceat(points[order, 2], start)
    nearest[order] = np.repeat(front, np.diff(np.r_[start, len(order)]))
    inside = (points[:, 0] >= 0) & (-points[:, 1] >= 0) & (points[:, 0] < shape[1]) & \
        (-points[:, 1] < shape[0])
    return ((points[:, 2] >= nearest - slack) & inside).astype(float)


def _bilinear(image: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    from scipy.ndimage import map_coordinates
    return np.stack([map_coordinates(image[..., c], [y - 0.5, x - 0.5], order=1, mode="nearest")
                     for c in range(3)], axis=-1)


def _hex(linear: np.ndarray) -> str:
    """A linear colour as the six hex digits of its sRGB."""
    from structface.colour import srgb
    return "".join(f"{int(round(255 * v)):02x}" for v in srgb(np.clip(linear, 0.0, 1.0)))


def write_face(folder: Path, fit: Fit, photo: Path, *, eyes: str | None, hair: str | None
               ) -> None:
    """NAME.face/: written whole or not at all."""
    from structface.atomic import temporary_path
    from structface.geometry import fitted

    folder = Path(folder)
    if folder.exists() and not (folder / "face.json").is_file():
        raise StructfaceError("exists and is not a fitted face; choose another name",
                              source=str(folder))
    temp = temporary_path(folder, folder=True)
    try:
        temp.mkdir(parents=True, exist_ok=True)
        (temp / "face.json").write_text(json.dumps({
            "format": fitted.FORMAT, "photo": Path(photo).name, "identity": [round(float(w), 5)
                                                                      for w in fit.weights],
            "skin": fit.skin, "eyes": eyes, "hair": hair or fit.hair,
            "expression_in_photo": {str(k): v for k, v in fit.expression.items()},
            "fit": {"landmark_rms_px": round(fit.rms_px, 2), "face_px": round(fit.face_px, 1),
                    "faces_in_photo": fit.faces_found}}, indent=1) + "\n")
        np.savez_compressed(temp / "colours.npz", colours=fit.colours.astype(np.float32),
                            seen=fit.seen.astype(np.float16))
        if fit.texture is not None:
            _write_texture(temp / fitted.TEXTURE, fit.texture)
        if folder.exists():
            shutil.rmtree(folder)
        temp.rename(folder)
    except BaseException:
        shutil.rmtree(temp, ignore_errors=True)
        raise


def _write_texture(path: Path, texture: np.ndarray) -> None:
    """The texture (linear) as an sRGB JPEG."""
    from PIL import Image
    from structface.colour import srgb

    pixels = np.round(srgb(np.clip(texture, 0.0, 1.0)) * 255).astype(np.uint8)
    Image.fromarray(pixels).save(path, quality=92)
