"""The viseme and behaviour tables (model.tables)."""

from __future__ import annotations

import pytest

from structface.cli import EXIT_INPUT, main
from structface.errors import StructfaceError


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_a_viseme_key_with_an_intensity_letter_is_refused(data_copy):
    """`28B` in a table reads as AU28 at intensity B (both lips); the lower lip is B28."""
    from structface.model.landmarks import default_path
    from structface.model.tables import load_tables

    path = data_copy / "visemes.yaml"
    path.write_text(default_path("visemes.yaml").read_text().replace("B28: 0.45", "28B: 0.45"))
    with pytest.raises(StructfaceError) as err:
        load_tables(visemes_path=path)
    assert "28B" in str(err.value) and err.value.line is not None
    assert load_tables().clusters["labiodental"].aus["B28"] == 0.45


@pytest.mark.parametrize("file,old,new,fragment", [
    ("visemes.yaml", "    vowel: true\n", "    vowel: maybe\n", "vowel is true or false"),
    ("visemes.yaml", "unknown: velar", "unknown: nasal", "must be one of the clusters"),
    ("visemes.yaml", "aus: {24: 0.45}", "aus: {24: 4.5}", "at most 1"),
    ("behaviour.yaml", "aus: {6: 0.45, 12: 0.6}", "aus: {6: 0.45, 99: 0.6}", "AU99"),
    ("behaviour.yaml", "voice: {pitch: 60,", "voice: {pitch: loud,", "must be a number"),
    ("behaviour.yaml", "posed: {6: 1.0, 12: 1.0,", "posed: {6: 1.0, 12: 1.5,", "at most 1"),
])
def test_a_bad_viseme_or_behaviour_table_names_its_line(tmp_path, capsys, file, old, new,
                                                        fragment):
    run(capsys, "export-data", str(tmp_path))
    path = tmp_path / file
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    flag = "--visemes" if file == "visemes.yaml" else "--behaviour"
    code, _, err = run(capsys, "say", "Hi.", "-o", str(tmp_path / "x.json"), flag, str(path))
    assert code == EXIT_INPUT and fragment in err and f"{file}, line " in err, err
    assert "Traceback" not in err and not (tmp_path / "x.json").exists()


def test_an_emotion_without_a_posed_prototype_poses_its_affect_display(data_copy):
    """`posed` is optional: a user's behaviour table from before it existed still loads, and a
    still of its emotion shows the display held under speech."""
    from structface.model.landmarks import default_path
    from structface.model.tables import load_tables, posed

    path = data_copy / "behaviour.yaml"
    text = default_path("behaviour.yaml").read_text()
    assert "    posed: {6: 1.0, 12: 1.0, 25: 0.5}\n" in text
    path.write_text(text.replace("    posed: {6: 1.0, 12: 1.0, 25: 0.5}\n", ""))
    as_read = lambda emotion: {str(au): value for au, value in posed(emotion).items()}
    assert as_read(load_tables(behaviour_path=path).emotion("happiness")) == {"6": 0.45,
                                                                              "12": 0.6}
    assert as_read(load_tables().emotion("happiness")) == {"6": 1.0, "12": 1.0, "25": 0.5}
