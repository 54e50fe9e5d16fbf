from pathlib import Path

import numpy as np
import pytest

from structface.model.bundle import load_model

FIXTURES = Path(__file__).parent / "fixtures"


@pytest.fixture(scope="session")
def model():
    return load_model()


@pytest.fixture
def data_copy(tmp_path):
    """A writable copy of the built-in data files, to break on purpose."""
    from structface.model.bundle import DATA_FILES
    from structface.model.landmarks import default_path

    for name in DATA_FILES:
        (tmp_path / name).write_text(default_path(name).read_text(encoding="utf-8"),
                                     encoding="utf-8")
    return tmp_path


def mirrored(vector):
    out = np.array(vector, dtype=float)
    out[..., 0] *= -1
    return out
