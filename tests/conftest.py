from pathlib import Path

import numpy as np
import pytest

import json

from structface.model.load import load_model

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = Path(__file__).parent / "fixtures"
GOLDEN = Path(__file__).parent / "golden"


@pytest.fixture(scope="session")
def model():
    return load_model()


@pytest.fixture
def data_copy(tmp_path):
    """A writable copy of the built-in data files, to break on purpose."""
    from structface.model.load import DATA_FILES
    from structface.model.landmarks import default_path

    for name in DATA_FILES:
        (tmp_path / name).write_text(default_path(name).read_text(encoding="utf-8"),
                                     encoding="utf-8")
    return tmp_path


def mirrored(vector):
    out = np.array(vector, dtype=float)
    out[..., 0] *= -1
    return out


def _icosphere_head(subdivisions=4):
    """A head of another topology: an icosphere shrink-wrapped onto the skin."""
    import trimesh
    from structface.geometry import headshape
    sphere = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    directions = np.asarray(sphere.vertices)
    hits = headshape.CENTRE + headshape.raycast(directions)[:, None] * directions
    return hits, np.asarray(sphere.faces)


@pytest.fixture(scope="session")
def imported(tmp_path_factory, model):
    folder = tmp_path_factory.mktemp("scan")
    vertices, faces = _icosphere_head()
    # in metres, turned and moved: a scanner's frame
    angle = np.radians(20)
    rotation = np.array([[np.cos(angle), 0, np.sin(angle)], [0, 1, 0],
                         [-np.sin(angle), 0, np.cos(angle)]])
    to_scan = lambda p: (np.asarray(p) @ rotation.T) / 1000.0 + np.array([0.1, 1.6, -0.2])
    from structface.exchange.meshes import write_mesh
    write_mesh(folder / "scan.ply", to_scan(vertices), faces)
    ibug = [to_scan(model.landmarks.landmarks[n].position).tolist() for n in model.landmarks.ibug68]
    (folder / "scan.landmarks.json").write_text(json.dumps({"ibug68": ibug}))
    return folder / "scan.ply", to_scan
