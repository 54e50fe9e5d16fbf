"""A user mesh's colours from what its file says of them, as linear RGB per vertex: an OBJ's
`v x y z r g b` colours, or its MTL materials (`Kd`, and `map_Kd` sampled at the corners'
texture coordinates); a PLY's vertex colours; a glTF's vertex colours, or its base colour
factors (linear, as glTF defines them) times its embedded textures, sampled as an OBJ's are.
The renderer shades by vertex, so a texture is sampled at the vertices: a dense scan keeps its
detail, a coarse mesh gets its texture's colours blurred between vertices. The texture
coordinates, materials and textures are kept (``Appearance``) and written back on export.

What a file names but cannot be had (a missing library or texture, a material no library
defines) is said once as a warning, and the rest of the mesh keeps its colours."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from structface.colour import linear as _linear
from structface.errors import StructfaceError, StructfaceWarning
from structface.geometry.look import Appearance, Material  # noqa: F401  (this module's API)

MAX_TEXTURE_PIXELS = 64 * 1024 * 1024


def obj_look(path: Path, obj) -> tuple[np.ndarray | None, Appearance | None]:
    """``obj``'s (meshes.ObjFile, read from ``path``) per-vertex linear colours and its
    Appearance, each None where the file gives none; its libraries read once."""
    library = _libraries(path, obj.libraries) if obj.material_names else {}
    has_uv = not np.isnan(obj.corner_uv).all()
    appearance = Appearance(obj.corner_uv, obj.triangle_material, obj.material_names,
                            library) if obj.material_names or has_uv else None
    return obj_colours(path, obj, library), appearance


def obj_colours(path: Path, obj, library: dict | None = None) -> np.ndarray | None:
    """Per-vertex linear colours of ``obj`` (meshes.ObjFile, read from ``path``), or None when
    the file gives none; ``library``, its materials where already read."""
    if obj.vertex_colours is not None:
        colours = obj.vertex_colours
        if colours.max() > 1.0:                     # written 0-255
            colours = colours / 255.0
        return _linear(np.clip(colours, 0.0, 1.0))
    if not obj.material_names:
        return None
    library = _libraries(path, obj.libraries) if library is None else library
    missing = [n for n in obj.material_names if n not in library]
    if missing:
        _warn(path, f"materials not in its libraries, drawn in skin colour: {', '.join(missing)}")
    return look_colours(path, len(obj.vertices), obj.triangles,
                        Appearance(obj.corner_uv, obj.triangle_material, obj.material_names,
                                   library))


def look_colours(path: Path, count: int, triangles: np.ndarray,
                 look: Appearance) -> np.ndarray:
    """Per-vertex linear colours of a mesh of ``count`` vertices from its look: each corner
    its material's diffuse colour times its texture sampled at the corner's coordinates, each
    vertex the mean of its corners (a vertex without a material's corner: the skin's)."""
    corner = np.full(look.corner_uv.shape[:2] + (3,), np.nan)
    for index, name in enumerate(look.names):
        material = look.library.get(name)
        if material is None:
            continue
        faces = look.triangle_material == index
        corner[faces] = material.diffuse
        image = _texture(path, material, name)
        if image is not None:
            uv = look.corner_uv[faces]
            has = ~np.isnan(uv).any(axis=-1)
            sampled = corner[faces]
            sampled[has] = material.diffuse * _sample(image, uv[has])
            corner[faces] = sampled
    return _per_vertex(count, triangles, corner)


def gltf_look(pieces) -> Appearance | None:
    """The look of a glTF's primitives (trimesh meshes, in the order their vertices are
    joined): their texture coordinates per corner and their materials (base colour factor and
    texture; one without a name is named ``material-K``), or None where they have neither."""
    corners, material, names, library = [], [], [], {}
    for piece in pieces:
        faces = np.asarray(piece.faces, dtype=np.int64)
        visual = getattr(piece, "visual", None)
        uv = getattr(visual, "uv", None) if getattr(visual, "kind", None) == "texture" else None
        if uv is not None and len(uv) == len(piece.vertices):
            corners.append(np.asarray(uv, dtype=float)[faces])
        else:
            corners.append(np.full(faces.shape + (2,), np.nan))
        found = getattr(visual, "material", None)
        if found is None or not hasattr(found, "baseColorFactor"):
            material.append(np.full(len(faces), -1))
            continue
        name = found.name or f"material-{len(names)}"
        if name not in library:
            factor = found.baseColorFactor
            diffuse = np.ones(3) if factor is None else \
                np.clip(np.asarray(factor, dtype=float)[:3] / 255.0, 0.0, 1.0)
            library[name] = Material(diffuse, None, 0, found.baseColorTexture)
            names.append(name)
        material.append(np.full(len(faces), names.index(name)))
    if not corners:
        return None
    corner_uv = np.concatenate(corners)
    if not names and np.isnan(corner_uv).all():
        return None
    return Appearance(corner_uv, np.concatenate(material).astype(np.int64), tuple(names),
                      library)


def trimesh_colours(loaded) -> np.ndarray | None:
    """Per-vertex linear colours of a mesh trimesh read (PLY vertex colours, glTF base colour
    and texture), or None when the file gives none."""
    visual = getattr(loaded, "visual", None)
    kind = getattr(visual, "kind", None)
    if kind is None:
        return None
    if kind == "texture":
        try:
            visual = visual.to_color()
        except Exception:                 # trimesh raises many types for odd materials
            return None
    colours = np.asarray(getattr(visual, "vertex_colors", []), dtype=float)
    if colours.ndim == 1 and len(colours) >= 3:          # one colour (a material's, no UVs)
        colours = np.tile(colours, (len(loaded.vertices), 1))
    if colours.ndim != 2 or len(colours) != len(loaded.vertices) or colours.shape[1] < 3:
        return None
    return _linear(colours[:, :3] / 255.0)


def read_mtl(path: Path) -> dict[str, Material]:
    """The materials of an MTL library: each `newmtl` with its `Kd` (default white) and
    `map_Kd` (options such as `-s` skipped; the file name is the last field). A `Kd` that is
    not three numbers is named with its line."""
    source = str(path)
    out: dict[str, Material] = {}
    name, diffuse, texture, start = None, np.ones(3), None, 0

    def close():
        if name is not None:
            out[name] = Material(diffuse, texture, start)

    for number, line in enumerate(path.read_bytes().decode("latin-1").splitlines(), 1):
        fields = line.split()
        if not fields or fields[0].startswith("#"):
            continue
        key = fields[0]
        if key == "newmtl":
            close()
            name, diffuse, texture, start = " ".join(fields[1:]), np.ones(3), None, number
        elif key == "Kd" and name is not None:
            try:
                values = [float(v) for v in fields[1:4]]
            except ValueError:
                values = []
            if len(values) == 1:
                values *= 3
            if len(values) != 3 or not all(np.isfinite(values)):
                raise StructfaceError("Kd is three numbers 0-1", source=source, line=number,
                                      value=line.strip())
            diffuse = np.clip(np.array(values), 0.0, 1.0)
        elif key == "map_Kd" and name is not None and len(fields) > 1:
            texture = path.parent / fields[-1].replace("\\", "/")
    close()
    return out


def _libraries(path: Path, libraries) -> dict[str, Material]:
    out: dict[str, Material] = {}
    for name, line in libraries:
        library = path.parent / name
        if not library.is_file():
            _warn(path, f"line {line}: its materials library is not there: {name}")
            continue
        for material, value in read_mtl(library).items():
            out.setdefault(material, value)
    return out


def _texture(path: Path, material: Material, name: str) -> np.ndarray | None:
    """The material's texture (its file's, or the image its mesh's file embeds) as linear RGB
    (h, w, 3), or None (with a warning where it cannot be read)."""
    if material.texture is None and material.image is None:
        return None
    import contextlib

    from PIL import Image

    try:
        with Image.open(material.texture) if material.image is None else \
                contextlib.nullcontext(material.image) as image:      # not ours to close
            if image.width * image.height > MAX_TEXTURE_PIXELS:
                raise ValueError(f"{image.width}x{image.height} is over "
                                 f"{MAX_TEXTURE_PIXELS // 2 ** 20} megapixels")
            pixels = np.asarray(image.convert("RGB"), dtype=float) / 255.0
    except (OSError, ValueError) as exc:
        which = material.texture.name if material.image is None else "(embedded)"
        _warn(path, f"material {name}'s texture {which} cannot be read ({exc}); its base "
                    f"colour is used")
        return None
    return _linear(pixels)


def _sample(image: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Bilinear samples of ``image`` at texture coordinates ``uv`` (..., 2), wrapping (v up,
    as OBJ has it)."""
    from scipy.ndimage import map_coordinates

    height, width = image.shape[:2]
    flat = uv.reshape(-1, 2)
    rows = (1.0 - flat[:, 1]) * height - 0.5
    columns = flat[:, 0] * width - 0.5
    channels = [map_coordinates(image[..., c], [rows, columns], order=1, mode="grid-wrap")
                for c in range(3)]
    return np.stack(channels, axis=-1).reshape(uv.shape[:-1] + (3,))


def _per_vertex(count: int, triangles: np.ndarray, corner: np.ndarray) -> np.ndarray:
    """Each vertex's mean over its corners' colours (NaN corners left out; a vertex with none
    takes the skin's colour)."""
    from structface.geometry.head import SKIN

    known = ~np.isnan(corner).any(axis=-1)
    total = np.zeros((count, 3))
    hits = np.zeros(count)
    np.add.at(total, triangles[known], corner[known])
    np.add.at(hits, triangles[known], 1.0)
    out = np.tile(SKIN, (count, 1))
    seen = hits > 0
    out[seen] = total[seen] / hits[seen, None]
    return out


def _warn(path: Path, message: str) -> None:
    warnings.warn(StructfaceWarning(f"{path}: {message}"), stacklevel=3)
