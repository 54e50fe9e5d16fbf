"""Hypothesis strategies for FACS events on the built-in model."""

from hypothesis import strategies as st

from structface.model.load import load_model
from structface.model.facs import AUTerm

MODEL = load_model()
CODES = sorted(MODEL.aus.aus)


def sides_for(code: int) -> list:
    info = MODEL.aus.aus[code]
    sides = []
    if info.bilateral:
        sides.append(None)
    if info.unilateral:
        sides += ["L", "R", "U"]            # U: scored one-sided, side unspecified
    if info.lips:
        sides += ["T", "B"]
    return sides


@st.composite
def terms(draw, intensity=st.floats(0.0, 1.0, allow_nan=False)):
    code = draw(st.sampled_from(CODES))
    side = draw(st.sampled_from(sides_for(code)))
    return AUTerm(code, side, None, draw(intensity))


bilateral_codes = [c for c in CODES if None in sides_for(c)]


@st.composite
def events(draw, max_size=5):
    """Valid events: no repeated AU, no exclusive pair."""
    from structface.errors import StructfaceError
    from structface.model.facs import format_facs, parse_facs

    chosen = draw(st.lists(terms(), max_size=max_size, unique_by=lambda t: t.au))
    try:
        return parse_facs(format_facs(chosen, MODEL.aus, continuous=True), MODEL.aus)
    except StructfaceError:
        from hypothesis import assume
        assume(False)
