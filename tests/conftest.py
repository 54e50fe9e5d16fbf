"""What the tests share: the model, paths, data-file copies, an imported scan, an AU script, a
quiet recording."""

import json
import wave
from pathlib import Path

import numpy as np
import pytest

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
    from structface.model.landmarks import default_path
    from structface.model.load import DATA_FILES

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


EXAMPLE = ROOT / "examples" / "smile-and-blink.json"
MFA = FIXTURES / "mfa"

# an AU script of five events (a smile, a cheek raise, one brow's keyframes, a blink, a jaw
# drop): the animation, script and command tests share it
SCRIPT = {
    "format": "structface-script/1", "duration": 3.0, "seed": 7,
    "events": [
        {"au": 12, "side": None, "intensity": 0.8, "start": 0.3, "apex": 0.8, "release": 2.0,
         "end": 2.6, "source": "user"},
        {"au": 6, "side": None, "intensity": 0.5, "start": 0.4, "apex": 0.9, "release": 1.9,
         "end": 2.5, "source": "user"},
        {"au": 1, "side": "L", "keyframes": [[0.0, 0.0], [1.2, 0.6], [1.6, 0.0]], "source": "rule"},
        {"au": 45, "side": None, "intensity": 1.0, "start": 1.0, "apex": 1.08, "release": 1.12,
         "end": 1.3, "source": "user"},
        {"au": 26, "side": None, "intensity": 0.6, "start": 2.0, "apex": 2.3, "release": 2.6,
         "end": 2.9, "source": "user"},
    ],
}


@pytest.fixture
def script_file(tmp_path):
    path = tmp_path / "script.json"
    path.write_text(json.dumps(SCRIPT, indent=1))
    return path


def quiet_wav(path, seconds, rate=16000):
    """A quiet 16-bit recording of the TextGrid's length (the speech's sound does not shape
    the lips; its phones do)."""
    rng = np.random.default_rng(0)
    samples = (rng.normal(scale=300, size=int(seconds * rate))).astype("<i2")
    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(rate)
        out.writeframes(samples.tobytes())
    return path


def said_from_textgrid(tmp_path, capsys, grid, seconds, *extra):
    """The script ``say`` makes of a TextGrid (with a quiet recording of ``seconds``), and
    what it printed on stderr."""
    from structface import exchange
    from structface.cli import main
    wav = quiet_wav(tmp_path / f"{grid.stem}.wav", seconds)
    out = tmp_path / f"{grid.stem}.json"
    code = main(["say", "--audio", str(wav), "--textgrid", str(grid), "-o", str(out), *extra])
    err = capsys.readouterr().err
    assert code == 0, err
    return exchange.read(out, "script", catalog=load_model().aus), err


def box_of(points):
    """The lowest and highest corners of the points' box."""
    points = np.asarray(points).reshape(-1, 3)
    return points.min(axis=0), points.max(axis=0)


def assert_same_box(points, scan_points, tolerance):
    low, high = box_of(points)
    scan_low, scan_high = box_of(scan_points)
    assert np.allclose(low, scan_low, atol=tolerance), (low, scan_low)
    assert np.allclose(high, scan_high, atol=tolerance), (high, scan_high)


@pytest.fixture(scope="session")
def scan(imported):
    """The imported scan's path and its vertices as its file has them."""
    from structface.exchange.meshes import read_mesh
    path, _ = imported
    vertices, _ = read_mesh(path)
    return path, vertices


def textgrid_of(tmp_path, utterance, end=None):
    """A TextGrid of an utterance's words and its phones in ARPAbet (as an aligner writes
    them), ``end`` seconds long (the utterance's length by default)."""
    from praatio import textgrid
    grid = textgrid.Textgrid()
    duration = end or utterance.duration
    words = [(w.start, w.end, w.text) for w in utterance.words]
    arpabet = {"dZ": "JH", "u:": "UW1", "l": "L", "i": "IY0", "@": "AH0", "p": "P", "r": "R",
               "I": "IH0", "f": "F", "3:": "ER1", "z": "Z", "0": "AA1", "k": "K", "O@": "AO0",
               "n": "N"}
    phones = [(p.start, p.end, arpabet.get(p.symbol, "AH0")) for p in utterance.phones
              if p.word >= 0]
    grid.addTier(textgrid.IntervalTier("words", words, 0, duration))
    grid.addTier(textgrid.IntervalTier("phones", phones, 0, duration))
    path = tmp_path / "x.TextGrid"
    grid.save(str(path), format="long_textgrid", includeBlankSpaces=True)
    return path


def growth(read, make, n: int, runs: int = 5) -> float:
    """How many times longer ``read(make(4 * n))`` takes than ``read(make(n))``, each the best
    of ``runs`` runs taken by turns (a slow spell of the machine then slows both sizes, not
    one: best of three, each size's in a row, once read 8.03 for linear work on a clean CI
    run): about 4 for linear work, 16 for quadratic."""
    import time

    inputs = (make(n), make(4 * n))
    best = [float("inf"), float("inf")]
    for _ in range(runs):
        for k, made in enumerate(inputs):
            start = time.perf_counter()
            read(made)
            best[k] = min(best[k], time.perf_counter() - start)
    return best[1] / best[0]


def write_obj(path, vertices, triangles, *, header="", uv=None, material_of=None):
    """An OBJ with a texture coordinate per vertex (``uv``) and faces grouped by
    ``material_of`` (a name per triangle)."""
    lines = [header] if header else []
    lines += [f"v {x:.5f} {y:.5f} {z:.5f}" for x, y, z in vertices]
    if uv is not None:
        lines += [f"vt {u:.5f} {v:.5f}" for u, v in uv]
    current = None
    for t, tri in enumerate(triangles):
        if material_of is not None and material_of[t] != current:
            current = material_of[t]
            lines.append(f"usemtl {current}")
        corner = "{0}/{0}" if uv is not None else "{0}"
        lines.append("f " + " ".join(corner.format(i + 1) for i in tri))
    path.write_text("\n".join(lines) + "\n")


ICT_MATERIALS = ("M_Face", "M_ScleraLeft", "M_Teeth", "M_GumsTongue")


def ict_materials():
    """ICT-FaceKit's head (as vendored: its vertices in mm, its triangles) and each triangle's
    material, named as ICT names them (ICT_MATERIALS)."""
    from structface.geometry.scanhead import _arrays, _scan
    arrays = _arrays()
    vertices, triangles = _scan()
    names = [str(p) for p in arrays["parts"]]
    kind = np.array(names)[arrays["part"]][triangles[:, 0]]
    material = np.select([kind == "eyeball", kind == "upper-teeth", kind == "lower-teeth",
                          kind == "gums-and-tongue"],
                         ["M_ScleraLeft", "M_Teeth", "M_Teeth", "M_GumsTongue"], "M_Face")
    return vertices, triangles, material


def ict_with_materials(path):
    """ICT-FaceKit's head (as vendored) written as an OBJ at ``path`` in its own units (cm),
    its faces under materials named as ICT names them, with a lash card (two triangles under
    M_EyeLashes) and their MTL beside it; its triangles without the card."""
    from structface.geometry.scanhead import _arrays
    arrays = _arrays()
    vertices, triangles, material = ict_materials()
    lash = np.array([[0, 1, 2], [1, 2, 3]]) + len(vertices)
    card = vertices[arrays["ibug68"][[37, 38, 43, 44]]] + [0.0, 1.0, 2.0]
    path.with_suffix(".mtl").write_text("".join(f"newmtl {m}\nKd 0.6 0.6 0.6\n" for m in
                                                ICT_MATERIALS + ("M_EyeLashes",)))
    write_obj(path, np.vstack([vertices, card]) / 10.0, np.vstack([triangles, lash]),
              header=f"mtllib {path.with_suffix('.mtl').name}",
              material_of=list(material) + ["M_EyeLashes"] * 2)
    return triangles
