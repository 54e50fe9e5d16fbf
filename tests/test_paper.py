"""The paper's own texts and numbers (Platt et al. 1991, sections 5-7, Figures 7 and 9)."""

import numpy as np
import pytest

from conftest import FIXTURES
from structface import api
from structface.model.load import load_model
from structface.model.descriptions import check_au, parse_descriptions
from structface.solve.ual import Action, resolve

INCH = 25.4


@pytest.fixture(scope="module")
def paper_model():
    return load_model(actions=FIXTURES / "paper_figure9.macros")


def test_figure9_macros_load_unchanged(paper_model):
    macros = paper_model.macros.macros
    assert set(macros) == {"AU1R", "AU1L", "AU1"}
    first = macros["AU1R"].steps[0]
    assert (first.target, first.primitive, first.direction, first.amount) == \
        ("right-brow-central", "move", "up", 1.0)
    assert [s.amount for s in macros["AU1R"].steps] == [1.0, 0.75, 0.5, 1.0]


def test_au1r_raises_right_central_and_medial_brow_and_between_brow(paper_model):
    p = api.pose("R1E", model=paper_model)
    up = {name: p.displacement(name)[1] for name in paper_model.regions.names}
    regions = paper_model.regions.regions
    # the macro's amounts are fractions of each region's maximal upward motion (paper section 5)
    assert up["right-brow-central"] == pytest.approx(1.0 * regions["right-brow-central"].max_motion["up"])
    assert up["right-brow-medial"] == pytest.approx(0.75 * regions["right-brow-medial"].max_motion["up"])
    assert up["between-brow"] == pytest.approx(0.5 * regions["between-brow"].max_motion["up"])
    # the left side moves at most by what propagates through the midline (furrow strips are seams
    # that take the mean of their borders, so the glabellar furrow is left out here)
    left = [n for n in paper_model.regions.names if regions[n].side == 1 and not regions[n].is_furrow]
    largest_left = max(np.linalg.norm(p.displacement(n)) for n in left)
    assert largest_left < 0.1 * up["right-brow-central"]
    assert np.linalg.norm(p.displacement("left-brow-central")) < 0.05
    assert np.linalg.norm(p.displacement("left-brow-medial")) < 0.05


def test_bilateral_au1_is_au1l_with_au1r(paper_model):
    both = api.solve("1E", model=paper_model)[0]
    halves = api.solve("L1E+R1E", model=paper_model)[0]
    # the paper's AU1 omits nothing of AU1R+AU1L but also applies BETWEEN-BROW once only
    for name in ("left-brow-central", "right-brow-central", "left-brow-medial"):
        i = both.index(name)
        assert both.displacement[i] == pytest.approx(halves.displacement[i])


def test_brow_up_point_one_inch_moves_above_brow_up_point_zero_four(model):
    """"Moving the Brow UP 0.1 inches will also move the Above-Brow UP 0.04 inches" (section 5)."""
    [conn] = [c for c in model.regions.connections
              if (c.source, c.target) == ("right-brow-central", "right-above-brow-central")]
    homes, pivots = api.face_frame(model)
    action = Action("right-brow-central", "move", (0.0, 0.1 * INCH, 0.0), 0.0, None, "test")
    state = resolve([action], regions=model.regions, homes=homes, pivots=pivots)
    brow = state.displacement[state.index("right-brow-central")]
    above = state.displacement[state.index("right-above-brow-central")]
    assert brow[1] == pytest.approx(0.1 * INCH)
    assert above[1] / INCH == pytest.approx(0.1 * conn.factors["up"])
    assert above[1] / INCH == pytest.approx(0.04)


def test_actual_clipped_amount_is_what_propagates(model):
    homes, pivots = api.face_frame(model)
    limit = model.regions.regions["right-brow-central"].max_motion["up"]
    action = Action("right-brow-central", "move", (0.0, 3 * limit, 0.0), 0.0, None, "test")
    state = resolve([action], regions=model.regions, homes=homes, pivots=pivots)
    assert state.displacement[state.index("right-brow-central")][1] == pytest.approx(limit)
    above = state.displacement[state.index("right-above-brow-central")][1]
    assert above == pytest.approx(0.4 * limit)


def test_concurrent_moves_are_summed_then_clipped(model):
    homes, pivots = api.face_frame(model)
    limit = model.regions.regions["left-lip-corner"].max_motion["up"]
    moves = [Action("left-lip-corner", "move", (0.0, 0.6 * limit, 0.0), 0.0, None, src)
             for src in ("a", "b")]
    state = resolve(moves, regions=model.regions, homes=homes, pivots=pivots)
    assert state.displacement[state.index("left-lip-corner")][1] == pytest.approx(limit)
    state = resolve(moves[:1], regions=model.regions, homes=homes, pivots=pivots)
    assert state.displacement[state.index("left-lip-corner")][1] == pytest.approx(0.6 * limit)


def test_furrows_block_propagation_and_deepen(model):
    """AU10L: the left nasolabial furrow deepens (Figure 12a); cheek motion does not cross it."""
    p = api.pose("L10E", model=model)
    j = p.to_json()
    assert j["furrows"]["left-nasolabial-furrow-upper"] > 0.5
    assert j["furrows"]["right-nasolabial-furrow-upper"] < 0.2 * j["furrows"]["left-nasolabial-furrow-upper"]
    # cheek raise (AU6) deepens the furrow from the cheek side, and the lip does not follow it
    homes, pivots = api.face_frame(model)
    action = Action("left-infraorbital", "move", (0.0, 5.0, 0.0), 0.0, None, "test")
    state = resolve([action], regions=model.regions, homes=homes, pivots=pivots)
    assert state.furrow[state.index("left-nasolabial-furrow-upper")] > 1.0
    # the lip gets only what travels around the furrow's end, through the nose wing (two hops)
    assert np.linalg.norm(state.own[state.index("left-upper-lip-lateral")]) <= 0.1 * 5.0


def test_au4_furrows_between_the_brows(model):
    j = api.pose("4D", model=model).to_json()
    assert j["furrows"]["left-glabellar-furrow"] > 0.5
    assert j["wrinkles"]["between-brow"] > 0.1


def test_jaw_rotates_about_the_joint_and_the_lower_face_follows(model):
    p = api.pose("26E", model=model)
    j = p.to_json()
    assert j["rigid"]["jaw"]["rotation_deg"][0] == pytest.approx(0.5 * 27.0)
    chin = p.displacement("chin-boss")
    lip = p.displacement("lower-lip-red-central")
    corner = p.displacement("left-lip-corner")
    assert chin[1] < -10 and lip[1] < -10                # they ride down with the mandible
    assert corner[1] < 0 and abs(corner[1]) < abs(lip[1])  # the corner follows partly
    assert np.linalg.norm(p.displacement("upper-lip-red-central")) < 0.5
    # the cheeks follow as propagated moves, attenuated
    assert 0 < -p.displacement("left-buccal")[1] < -lip[1]


def test_eyes_rotate_and_the_upper_lid_follows(model):
    down = api.pose("64E", model=model)
    j = down.to_json()
    assert j["rigid"]["left-eyeball"]["rotation_deg"][0] == pytest.approx(28.0)
    assert down.displacement("left-upper-lid")[1] < -3.0
    up = api.pose("63E", model=model)
    assert 0 < up.displacement("left-upper-lid")[1] < -down.displacement("left-upper-lid")[1]
    left = api.pose("61E", model=model).to_json()["rigid"]
    assert left["left-eyeball"]["rotation_deg"][1] == pytest.approx(40.0)
    assert left["right-eyeball"]["rotation_deg"][1] == pytest.approx(40.0)
    cross = api.pose("66E", model=model).to_json()["rigid"]
    assert cross["left-eyeball"]["rotation_deg"][1] < 0 < cross["right-eyeball"]["rotation_deg"][1]


def test_head_positions_follow_the_degree_table(model):
    expected = {"A": 5, "B": 12, "C": 25, "D": 40, "E": 60}
    for letter, degrees in expected.items():
        j = api.pose(f"51{letter}", model=model).to_json()
        assert j["rigid"]["skull"]["rotation_deg"][1] == pytest.approx(degrees, abs=0.05)
    nose = api.pose("51E", model=model).landmarks["nose-tip"]
    assert nose[0] > 20                                 # turned toward the subject's left (+x)


def test_figure7_description_parses_and_checks(model):
    text = (FIXTURES / "paper_figure7.txt").read_text()
    described = parse_descriptions(text, source="figure7", regions=model.regions, catalog=model.aus)
    au1 = described.get(1)
    assert [c for c in au1.changes] == ["PC1", "PC2", "PC3", "SC4", "TC5", "TC6", "TC7"]
    assert au1.changes["TC7"].direction == "med"          # Move(dir=central)
    assert au1.changes["TC5"].targets == ("*-forehead-medial",)
    state = api.solve("R1E", model=model)[0]
    check = check_au(au1, "right", state, model.regions)
    assert {"PC1", "PC2", "SC4"} <= set(check.present)
    assert check.ok
    weak = check_au(au1, "right", api.solve("R1@0.01", model=model)[0], model.regions)
    assert not weak.mandatory_met                           # too weak to be seen
