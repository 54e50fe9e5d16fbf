"""FACS strings (model.facs)."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from structface.errors import StructfaceError
from structface.model.facs import AUTerm, format_facs, parse_facs

from strategies import MODEL, sides_for

CAT = MODEL.aus


@st.composite
def lettered_terms(draw):
    codes = draw(st.lists(st.sampled_from(sorted(CAT.aus)), min_size=1, max_size=6, unique=True))
    return [AUTerm(c, draw(st.sampled_from(sides_for(c))), draw(st.sampled_from([None, *"ABCDE"])))
            for c in codes]


@pytest.mark.parametrize("text,expected", [
    ("1+2+5B+26", [(1, None, None), (2, None, None), (5, None, "B"), (26, None, None)]),
    ("R12A+L14", [(12, "R", "A"), (14, "L", None)]),
    ("6+12+25", [(6, None, None), (12, None, None), (25, None, None)]),
    ("1+4+15B+54+64", [(1, None, None), (4, None, None), (15, None, "B"), (54, None, None),
                       (64, None, None)]),
    (" l12a + r12c ", [(12, "L", "A"), (12, "R", "C")]),
    ("B28", [(28, "B", None)]),
    # as papers and datasets write them: AU prefixes, spaces, CK+'s 27, lower-case letters
    ("AU6+AU12", [(6, None, None), (12, None, None)]),
    ("AU 1+4+15", [(1, None, None), (4, None, None), (15, None, None)]),
    ("1+2+5+27", [(1, None, None), (2, None, None), (5, None, None), (27, None, None)]),
    ("12c", [(12, None, "C")]),
    ("au6b+AU12E", [(6, None, "B"), (12, None, "E")]),
    # DISFA's, BP4D's and OpenFace's 0-5: a whole number is its letter
    ("6:2+12:4", [(6, None, "B"), (12, None, "D")]),
    ("AU 12 : 5+R14:1", [(12, None, "E"), (14, "R", "A")]),
])
def test_coder_strings_parse(text, expected):
    terms = parse_facs(text, CAT)
    assert [(t.au, t.side, t.letter) for t in terms] == expected


def test_neutral_is_zero_both_ways():
    assert parse_facs("0", CAT) == ()
    assert format_facs((), CAT) == "0"
    for spelling in ("neutral", "Neutral", " NEUTRAL ", "AU0", "au 0"):
        assert parse_facs(spelling, CAT) == ()


def test_letters_map_to_documented_numbers():
    assert [CAT.letters[l] for l in "ABCDE"] == [0.10, 0.25, 0.50, 0.75, 1.00]
    [term] = parse_facs("12", CAT)
    assert term.intensity(CAT) == CAT.unscored
    [closed] = parse_facs("43", CAT)
    assert closed.intensity(CAT) == 1.0           # "eyes closed" unscored means closed


def test_continuous_intensity_prints_as_its_band_or_its_value():
    terms = parse_facs("12@0.3+6@0.9", CAT)
    assert format_facs(terms, CAT) == "12B+6E"
    assert format_facs(terms, CAT, continuous=True) == "12@0.3+6@0.9"


@pytest.mark.parametrize("text,fragment", [
    ("26+27", "mutually exclusive"),
    ("51+52", "mutually exclusive"),
    ("63+64", "mutually exclusive"),
    ("5+7E", "mutually exclusive"),
    ("16+B28", "mutually exclusive"),
    ("1+1", "appears twice"),
    ("L12+12", "appears twice"),
    ("99", "not in the AU catalogue"),
    ("3", "not in the AU catalogue"),
    ("R26", "no one-sided form"),
    ("46", "is one-sided"),
    ("T12", "no top/bottom-lip form"),
    ("12F", "letters run A (trace) to E"),
    ("12@1.2", "from 0 to 1"),
    ("12@nan", "from 0 to 1"),
    ("12@-0.1", "from 0 to 1"),
    ("12:6", "a number from 0 to 5"),
    ("12:-1", "a number from 0 to 5"),
    ("12:nan", "a number from 0 to 5"),
    ("", "empty"),
    ("1++2", "term 2"),
    ("\u0661\u0662", "is not [side]AU[intensity]"),     # Arabic-Indic 12 once posed AU12
])
def test_impossible_strings_are_refused_clearly(text, fragment):
    with pytest.raises(StructfaceError) as info:
        parse_facs(text, CAT)
    assert fragment in str(info.value)
    assert info.value.source == "FACS string"


def test_one_sided_exclusive_pairs_only_collide_on_the_same_side():
    assert len(parse_facs("L5+R43", CAT)) == 2
    with pytest.raises(StructfaceError):
        parse_facs("L5+L43", CAT)


@settings(max_examples=200, deadline=None)
@given(lettered_terms())
def test_print_then_parse_is_the_identity(terms):
    try:
        parsed = parse_facs(format_facs(terms, CAT), CAT)
    except StructfaceError as exc:
        assert "exclusive" in str(exc)
        return
    assert list(parsed) == terms


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet="0123456789+LRTBUASCDE@.-x ", max_size=16))
def test_any_string_parses_or_raises_our_error(text):
    try:
        parse_facs(text, CAT)
    except StructfaceError:
        pass


def test_a_string_of_a_million_characters_is_refused_at_once():
    """Each term's message was made with the whole string in it: 40,000 terms took 12 s and a
    megabyte about half an hour, to end in a repeat error. One event's string is short."""
    import time
    start = time.perf_counter()
    with pytest.raises(StructfaceError, match="characters; one event is at most 4,000") as info:
        parse_facs("+".join(["12C", "6B", "L1A", "25"] * 62500), CAT)
    assert time.perf_counter() - start < 1.0          # not a timing target: it hung before
    assert len(str(info.value)) < 300                 # the message quotes its start and end


@pytest.mark.parametrize("text,kept,named", [
    ("1+2+50", [1, 2], "50 (speech)"),
    ("AU12+AU80+AU85", [12], "80 (swallow), 85 (head nod up and down)"),
    ("50", [], "50 (speech)"),
])
def test_a_dataset_s_supplementary_codes_are_left_out_with_one_warning(text, kept, named):
    """FACS's codes for speech, visibility and gross behaviour are not face movements: a
    dataset's string that holds them is shown without them, and says so once."""
    import warnings

    from structface.errors import StructfaceWarning
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        terms = parse_facs(text, CAT)
    assert [t.au for t in terms] == kept
    (warning,) = [w for w in caught if issubclass(w.category, StructfaceWarning)]
    assert named in str(warning.message) and "left out" in str(warning.message)


def test_a_fractional_0_5_intensity_runs_between_its_neighbours_letters(capsys):
    """OpenFace's 2.5 lies halfway between B and C; 0 is none; the CLI prints the canonical
    form back."""
    from structface.cli import main
    (term,) = parse_facs("12:2.5", CAT)
    assert term.value == pytest.approx((CAT.letters["B"] + CAT.letters["C"]) / 2)
    assert parse_facs("12:0", CAT)[0].value == 0.0
    assert main(["pose", "AU6:2+AU12:4", "--json"]) == 0
    assert '"expression": "6B+12D"' in capsys.readouterr().out

