"""AU descriptions and their predicates (model.descriptions)."""

import pytest

from structface import api
from structface.errors import StructfaceError
from structface.model.descriptions import evaluate, parse_descriptions
from structface.model.facs import AUTerm

from strategies import sides_for


def parse(text, model):
    return parse_descriptions(text, source="d.txt", regions=model.regions, catalog=model.aus)


def test_predicate_grammar(model):
    text = ("AU 12 -- Lip\nPrimary Changes:\n  PC1: Move(dir=up): (* lip corner)\n"
            "  PC2: Move(dir=lat): (* lip corner)\nPredicates:\n  P1: not (PC1 and PC2) -> PC1 or PC2\n"
            "Mandatory:\n  PC1\n")
    [p1] = parse(text, model).get(12).predicates
    assert p1.tree[0] == "->"
    assert evaluate(p1.tree, set()) is False          # true -> false
    assert evaluate(p1.tree, {"PC1"}) is True
    assert evaluate(p1.tree, {"PC1", "PC2"}) is True  # false -> anything


@pytest.mark.parametrize("text,fragment", [
    ("AU 1 -- X\nPrimary Changes:\n  PC1: Move(dir=sideways): (* brow central)\n", "unknown direction"),
    ("AU 1 -- X\nPrimary Changes:\n  PC1: Move(dir=up): (* brow centre)\n", "unknown region"),
    ("AU 1 -- X\nPrimary Changes:\n  PC1: Twist: (* brow central)\n", "unknown change kind"),
    ("AU 1 -- X\nPrimary Changes:\n  PC1: Move(dir=up): (* brow central)\nPredicates:\n  P1: PC1 and\n",
     "malformed predicate"),
    ("AU 1 -- X\nPrimary Changes:\n  PC1: Move(dir=up): (* brow central)\nMandatory:\n  PC2\n",
     "undefined change"),
    ("AU 98 -- X\n", "not in the catalogue"),
    # RecursionError once, past some hundreds of levels
    ("AU 1 -- X\nPrimary Changes:\n  PC1: Move(dir=up): (* brow central)\nPredicates:\n  P1: "
     + "(" * 100 + "PC1" + ")" * 100 + "\n", "nested over 32 deep"),
    ("AU 1 -- X\nPrimary Changes:\n  PC1: Move(dir=up): (* brow central)\nPredicates:\n  P1: "
     + "not " * 3000 + "PC1\n", "over 256 words"),
    ("Primary Changes:\n", "expected `AU n -- Name`"),
])
def test_bad_descriptions_are_refused(model, text, fragment):
    with pytest.raises(StructfaceError) as info:
        parse(text, model)
    assert fragment in str(info.value)
    assert info.value.line is not None


def test_every_au_at_c_and_e_meets_its_description(model):
    for code in sorted(model.aus.aus):
        for letter in "CE":
            p = api.pose([AUTerm(code, sides_for(code)[0], letter)], model=model)
            for check in p.checks:
                assert check.ok, (code, letter, check)


def test_strict_mode_fails_an_invisible_au(model):
    with pytest.raises(StructfaceError, match="mandatory"):
        api.pose("12@0.001", model=model, strict=True)
    assert api.pose("12@0.001", model=model).checks[0].mandatory_met is False
