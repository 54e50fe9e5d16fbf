"""Which faces there are, and getting a built-in one by name."""

from __future__ import annotations

from pathlib import Path

from structface.errors import StructfaceError
from structface.geometry.head import RESOLUTIONS, build_head

# the face a command takes when none is named: the scan-derived head (geometry/scanhead.py),
# which reads as a person where the generated heads read as a model of one; those stay for
# their resolutions and the paper's 400 -> 1,200 point swap
DEFAULT_FACE = "person"

# The paper's point sets for the 400 -> 1,200 swap: bound and solved like any face (the API,
# the tests and the benchmarks use them), but too coarse to be looked at as faces (their eyes
# and mouth are a few triangles cut from the grid), so not offered as faces
POINT_SETS = ("head-400", "head-1200")


def face_names() -> tuple[str, ...]:
    from structface.geometry.scanhead import NAME
    return tuple(RESOLUTIONS) + (NAME,)


def stored_faces() -> dict:
    """data/faces.yaml: each built-in head's counts as tools/count_faces.py made them."""
    from structface.model.landmarks import default_path
    from structface.yamlio import load_data_file

    _, data = load_data_file(None, default_path("faces.yaml"), format_tag="structface-faces/1",
                             keys={"default", "faces"}, what="the face counts")
    return data["faces"]


def describe_faces(*, point_sets: bool = False) -> list[dict]:
    """Each built-in face (and with ``point_sets`` the coarse POINT_SETS): name, points,
    triangles, whether it is the default and whether it is a point set; from the stored counts
    where the generator has not changed since (building head-100000 to count it took most of
    a minute), else from the head itself."""
    from structface.geometry.meshcache import source_key

    stored = stored_faces()
    out = []
    for name in RESOLUTIONS:
        if name in POINT_SETS and not point_sets:
            continue
        row = stored.get(name)
        if row is not None and row.get("source_key") == source_key(name):
            points, triangles = int(row["points"]), int(row["triangles"])
        else:
            mesh = build_head(name)
            points, triangles = mesh.points, int(len(mesh.triangles))
        out.append({"name": name, "points": points, "triangles": triangles,
                    "default": name == DEFAULT_FACE, "point_set": name in POINT_SETS})
    from structface.geometry.scanhead import NAME, counts
    points, triangles = counts()
    out.append({"name": NAME, "points": points, "triangles": triangles,
                "default": NAME == DEFAULT_FACE, "point_set": False})
    return out


def is_builtin(name: str) -> bool:
    """Whether ``name`` is a built-in face's; a malformed person spec is refused here, before
    anything is prepared."""
    from structface.geometry import person
    from structface.geometry.fitted import is_fitted
    if person.is_person(name):
        person.parse(name)
        return True
    return name in face_names() or is_fitted(name)


def unknown_face(name: str) -> StructfaceError:
    return StructfaceError(f"unknown face; built-in faces are {', '.join(face_names())}, "
                           f"person:SEED (structface faces), or a mesh file (.obj, .ply, .glb)",
                           value=name)


def get_face(name: str | None, model, landmarks: Path | None = None):
    """A built-in head by name (default DEFAULT_FACE, ``person``: the scan-derived head;
    ``person:SEED...``: a person drawn from it, geometry/person.py), bound to the model's
    regions (``api.face`` also loads a user's mesh file)."""
    from structface.geometry import person

    name = name or DEFAULT_FACE
    if not is_builtin(name):
        raise unknown_face(name)
    if landmarks is not None:
        raise StructfaceError("face landmarks are for a mesh file, not a built-in face",
                              value=name)
    if name in RESOLUTIONS:
        from structface.geometry.face import default_face
        return default_face(name, model)
    from structface.geometry.fitted import is_fitted
    from structface.geometry.scanhead import scan_face
    who = person.fitted(name) if is_fitted(name) else person.parse(name)
    key = (who, id(model))
    if key not in _SCANS:
        while len(_SCANS) >= KEEP_SCANS:
            _SCANS.pop(next(iter(_SCANS)))
        _SCANS[key] = scan_face(model, who)
    return _SCANS[key]


KEEP_SCANS = 4
_SCANS: dict = {}          # the scan heads bound last (people), oldest first
