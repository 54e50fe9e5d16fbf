"""Action macros (model.macros)."""

import pytest

from structface.errors import StructfaceError
from structface.model.load import load_model
from structface.model.macros import expand, parse_macros


def parse(text, model):
    return parse_macros(text, source="test.macros", regions=model.regions)


def test_templates_make_both_sides(model):
    macros = parse("MACRO AUX*\n*-BROW-MEDIAL UP 1.0\nBETWEEN-BROW UP 0.5\n", model)
    assert set(macros.macros) == {"AUXL", "AUXR"}
    assert macros.macros["AUXL"].steps[0].target == "left-brow-medial"
    assert macros.macros["AUXR"].steps[0].target == "right-brow-medial"


def test_calls_and_groups_expand_to_minimal_regions(model):
    macros = parse("MACRO A\nLEFT-BROW UP 0.5\nMACRO B\nA 0.5\nFOREHEAD-CENTRAL WRINKLE 1.0 "
                   "angle=0\n", model)
    prims = expand(macros, "B", model.regions)
    assert [p.region for p in prims] == ["left-brow-medial", "left-brow-central",
                                         "left-brow-lateral", "forehead-central"]
    assert prims[0].amount == pytest.approx(0.25)
    assert prims[-1].primitive == "wrinkle" and prims[-1].angle == 0


def test_every_built_in_au_has_a_macro(model):
    from structface.model.facs import AUTerm
    from structface.solve.ual import macro_names
    for code, info in model.aus.aus.items():
        sides = ([None] if info.bilateral else []) + (["L", "R"] if info.unilateral else []) + \
                (["T", "B"] if info.lips else [])
        for side in sides:
            assert macro_names(AUTerm(code, side), model.macros)


@pytest.mark.parametrize("text,line,fragment,value", [
    ("MACRO A\nLEFT-BROW-MEDIAL UPP 1.0\n", 2, "expected a direction", "UPP"),
    ("MACRO A\nLEFT-BROWW UP 1.0\n", 2, "unknown region", "LEFT-BROWW"),
    ("MACRO A\nLEFT-BROW-MEDIAL UP 3\n", 2, "at most 2", "3"),
    ("MACRO A\nLEFT-BROW-MEDIAL UP nan\n", 2, "above 0", "nan"),
    ("MACRO A\nLEFT-BROW-MEDIAL UP x\n", 2, "expected an amount", "x"),
    ("MACRO A\nLEFT-BROW-MEDIAL ROTATE DOWN 1.0\n", 2, "not a rigid figure", "ROTATE DOWN"),
    ("MACRO A\nFOREHEAD-CENTRAL LAT 1.0\n", 2, "midline", "MOVE LAT"),
    ("MACRO A\nLEFT-BROW-MEDIAL WRINKLE 1.0\n", 2, "no wrinkle capacity", "WRINKLE"),
    ("MACRO A\n*-BROW-MEDIAL UP 1.0\n", 2, "only inside a template", "*-BROW-MEDIAL"),
    ("MACRO A\nB 1.0\n", 2, "unknown macro", "B"),
    ("LEFT-BROW-MEDIAL UP 1.0\n", 1, "before the first MACRO", "LEFT-BROW-MEDIAL UP 1.0"),
    ("MACRO A\nLEFT-BROW-MEDIAL UP 1.0 sometimes=1\n", 2, "unknown option", "sometimes=1"),
    ("MACRO A\nLEFT-BROW-MEDIAL UP 1.0\nMACRO A\nLEFT-BROW-MEDIAL UP 1.0\n", 3, "defined twice", "A"),
])
def test_bad_macro_lines_name_the_line_and_value(model, text, line, fragment, value):
    with pytest.raises(StructfaceError) as info:
        parse(text, model)
    assert fragment in str(info.value)
    assert (info.value.source, info.value.line, info.value.value) == ("test.macros", line, value)


def test_macro_call_cycles_are_refused(model):
    with pytest.raises(StructfaceError, match="cycle"):
        parse("MACRO A\nB 1.0\nMACRO B\nA 1.0\n", model)


def test_a_macro_that_doubles_at_every_call_is_refused_at_once(model):
    """40 macros each calling the next twice flatten to 2^40 actions: checking every path took
    27 s at 2^24 and weeks at 2^40. Each macro is now sized once, and one that flattens to too
    many actions is refused naming itself and the call."""
    import time
    text = "MACRO M40\nLEFT-BROW-MEDIAL UP 0.1\n" + "".join(
        f"MACRO M{i}\nM{i + 1} 1.0\nM{i + 1} 1.0\n" for i in range(39, -1, -1))
    start = time.perf_counter()
    with pytest.raises(StructfaceError, match="expands to over 20,000 actions") as info:
        parse(text, model)
    assert time.perf_counter() - start < 5.0          # not a timing target: it hung before
    assert "M" in info.value.value and info.value.line is not None


@pytest.mark.parametrize("top_down", [False, True])
def test_macros_called_too_deep_are_refused_naming_the_chain(model, top_down):
    """Each macro calling the next, 5,000 deep, whichever way round the file lists them."""
    macros = [f"MACRO M{i}\nM{i + 1} 1.0\n" for i in range(5000)]
    macros.append("MACRO M5000\nLEFT-BROW-MEDIAL UP 0.1\n")
    text = "".join(macros if top_down else macros[::-1])
    with pytest.raises(StructfaceError, match="over 32 deep: M") as info:
        parse(text, model)
    assert "->" in str(info.value)


def test_group_actions_reject_only_the_regions_that_cannot_take_them(model):
    # the eye group holds lids that cannot ROTATE and eyeballs that can
    macros = parse("MACRO LOOK\nLEFT-EYE ROTATE DOWN 1.0\n", model)
    import dataclasses

    from structface.model.facs import AUTerm
    from structface.solve.ual import initialise
    macro_set = dataclasses.replace(macros, macros={"AU64": macros.macros["LOOK"]})
    actions, rejected = initialise([AUTerm(64, None, "E")], regions=model.regions,
                                   macros=macro_set, catalog=model.aus)
    assert [a.region for a in actions] == ["left-eyeball"]
    assert rejected and all("cannot ROTATE" in r.reason for r in rejected)


def test_a_bad_action_file_keeps_nothing(data_copy):
    path = data_copy / "actions.macros"
    path.write_text(path.read_text() + "\nMACRO AU99\nNOSE-TIP ROTATE DOWN 1.0\n")
    with pytest.raises(StructfaceError) as info:
        load_model(actions=path)
    assert info.value.line == len(path.read_text().splitlines())
