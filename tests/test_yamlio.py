"""Reading the YAML data files (yamlio): what a hostile file cannot make the loader do."""

import pytest

from structface.cli import EXIT_INPUT, main
from structface.yamlio import MAX_DATA_BYTES


def _posed_with(tmp_path, capsys, name, text):
    path = tmp_path / name
    path.write_text(text)
    option = {"regions.yaml": "--regions", "aus.yaml": "--aus",
              "landmarks.yaml": "--landmarks"}[name]
    code = main(["pose", "12", option, str(path), "-q"])
    return code, capsys.readouterr().err


def _laughs(levels: int = 9) -> str:
    """Each alias list holds ten of the one before: 10^9 strings once expanded."""
    text = 'a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]\n'
    for i in range(1, levels):
        text += f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]\n"
    return text


@pytest.mark.parametrize("name", ["regions.yaml", "aus.yaml", "landmarks.yaml"])
def test_aliases_are_refused_before_they_expand(tmp_path, capsys, data_copy, name):
    """A 28 KB regions.yaml of aliases (a "billion laughs") ended in a MemoryError after 40 s
    under a 4 GB cap: values were expanded to be named in messages."""
    text = (data_copy / name).read_text()
    head, tail = text.split("\nformat:", 1)
    code, err = _posed_with(tmp_path, capsys, name, head + "\n" + _laughs() + "format:" + tail)
    assert code == EXIT_INPUT
    assert f"{name}, line " in err and "anchors and aliases" in err and "'&a0'" in err


def test_deep_nesting_is_refused_naming_its_line(tmp_path, capsys, data_copy):
    """300 nested brackets overflowed the YAML parser's stack (RecursionError)."""
    text = (data_copy / "regions.yaml").read_text()
    lines = text.count("\n")
    code, err = _posed_with(tmp_path, capsys, "regions.yaml",
                            text + "x: " + "[" * 300 + "]" * 300 + "\n")
    assert code == EXIT_INPUT
    assert f"regions.yaml, line {lines + 1}: lists and mappings nested over 64 deep" in err


def test_a_data_file_too_large_is_refused_before_it_is_read(tmp_path, capsys, data_copy):
    text = (data_copy / "regions.yaml").read_text()
    padding = "#" * (MAX_DATA_BYTES + 1) + "\n"
    code, err = _posed_with(tmp_path, capsys, "regions.yaml", text + padding)
    assert code == EXIT_INPUT
    assert "regions.yaml: the file is" in err and "a data file may have at most" in err
