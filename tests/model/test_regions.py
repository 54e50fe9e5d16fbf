"""The region database (model.regions)."""

import pytest

from structface.errors import StructfaceError
from structface.model.directions import unit
from structface.model.landmarks import load_landmarks
from structface.model.load import load_model
from structface.model.regions import load_regions

PAPER_NAMES = ["right-brow-central", "right-brow-medial", "between-brow",
               "right-above-brow-central", "left-brow-central", "left-above-brow-central",
               "left-brow-medial"]


def load_yaml_types():
    from structface.model.landmarks import default_path
    from structface.yamlio import load_yaml
    path = default_path("regions.yaml")
    return load_yaml(path.read_text(), source=str(path))["types"]


def _broken(data_copy, old, new):
    path = data_copy / "regions.yaml"
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    return path


def _line_of(path, snippet):
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        if snippet in line:
            return number
    raise AssertionError(snippet)


def test_covers_the_whole_face(model):
    groups = model.regions.groups
    for group in ("forehead", "brow", "eye-cover-fold", "cheek", "nose", "nasolabial-furrow",
                  "upper-lip", "lower-lip", "lip-corner", "chin", "neck"):
        assert group in groups, group
    for region in ("skull", "jaw", "left-eyeball", "right-eyeball", "left-upper-lid",
                   "right-lower-lid", "between-brow", "tongue", "left-neck-side"):
        assert region in model.regions.regions, region
    assert len(model.regions.regions) > 80


def test_paper_region_names_exist(model):
    for name in PAPER_NAMES:
        assert name in model.regions.regions


def test_furrowing_properties_are_inherited_from_the_parent_type(model):
    parts = [model.regions.regions[f"left-nasolabial-furrow-{p}"] for p in ("upper", "lower")]
    parent = model.regions.types["nasolabial-furrow"]
    for part in parts:
        assert part.is_furrow
        assert part.furrow.max_depth == parent["furrow"]["max_depth"]
    # the child types set nothing of their own
    assert "furrow" not in load_yaml_types()["nasolabial-furrow-upper"]


def test_bilateral_instances_fix_which_way_is_out(model):
    left = model.regions.regions["left-brow-lateral"]
    right = model.regions.regions["right-brow-lateral"]
    assert (left.side, right.side) == (1, -1)
    assert unit("lat", left.side)[0] == 1.0 and unit("lat", right.side)[0] == -1.0
    assert left.type == right.type == "brow-lateral"
    assert model.regions.groups["left-brow"] == ("left-brow-medial", "left-brow-central",
                                                "left-brow-lateral")


def test_every_minimal_region_has_three_kinds_of_state(model):
    homes = model.regions.homes({n: lm.position for n, lm in model.landmarks.landmarks.items()})
    for name, region in model.regions.regions.items():
        assert len(homes[name]) == 3                       # physical: where its centroid sits
        assert region.max_motion and region.relax_ms > 0   # functional
        assert region.movement_class in ("high", "regular", "low")
    connected = {c.source for c in model.regions.connections} | \
        {c.target for c in model.regions.connections}
    unconnected = set(model.regions.regions) - connected
    assert unconnected <= {"skull"}                          # connective (the skull carries the head)


def test_furrows_pass_nothing_on(model):
    for conn in model.regions.connections:
        assert not model.regions.regions[conn.source].is_furrow
        if model.regions.regions[conn.target].is_furrow:
            assert conn.kind == "furrow"


def test_paper_attenuation_is_stated_in_the_database(model):
    [conn] = [c for c in model.regions.connections
              if (c.source, c.target) == ("left-brow-central", "left-above-brow-central")]
    assert conn.factors["up"] == pytest.approx(0.4)       # 0.1 in -> 0.04 in (paper section 5)


@pytest.mark.parametrize("old,new,message,value", [
    ("  brow-medial: {parent: brow,", "  brow-medial: {parent: browz,", "unknown parent", "browz"),
    ("  forehead-central: {parent: forehead,", "  forehead-central: {parent: forehead, colour: red,",
     "unknown key", "colour"),
    ("  forehead-central: {parent: forehead, max_motion: {lat: 1}}",
     "  forehead-central: {parent: forehead, max_motion: {lat: .nan}}", "finite", float("nan")),
    ("  brow-central       -- brow-lateral          0.5", "  brow-central       -- brow-lateral          lots",
     "expected a number", "lots"),
    ("  brow-central       -- brow-lateral          0.5", "  brow-central       -- brow-latteral          0.5",
     "unknown region", "brow-latteral"),
    ("brow-central: {site: brow-peak}", "brow-central: {site: brow-peek}", "unknown landmark",
     "brow-peek"),
])
def test_bad_region_files_name_file_line_and_value(data_copy, old, new, message, value):
    path = _broken(data_copy, old, new)
    with pytest.raises(StructfaceError) as info:
        load_model(regions=path)
    err = info.value
    assert message in str(err)
    assert err.source == str(path)
    assert err.value == value or (value != value and err.value != err.value)
    assert err.line == _line_of(path, new.strip()[:40])


def test_inheritance_cycle_is_refused(data_copy):
    path = _broken(data_copy, "  region:\n", "  region:\n    parent: brow\n")
    with pytest.raises(StructfaceError, match="cycle"):
        load_model(regions=path)


def test_duplicate_key_is_refused_with_its_line(data_copy):
    path = _broken(data_copy, "  brow-central: {parent: brow}",
                   "  brow-central: {parent: brow}\n  brow-central: {parent: brow}")
    with pytest.raises(StructfaceError, match="duplicate key") as info:
        load_model(regions=path)
    assert info.value.line == _line_of(path, "brow-central: {parent: brow}") + 1


def test_malformed_yaml_names_its_line(data_copy):
    path = _broken(data_copy, "  brow-central: {parent: brow}", "  brow-central: {parent: [brow}")
    with pytest.raises(StructfaceError, match="malformed YAML") as info:
        load_model(regions=path)
    assert abs(info.value.line - _line_of(path, "brow-central: {parent: [brow}")) <= 1


def test_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises(StructfaceError, match="file not found"):
        load_regions(tmp_path / "nope.yaml", landmarks=load_landmarks())


def test_not_utf8_is_a_clear_error(tmp_path):
    path = tmp_path / "regions.yaml"
    path.write_bytes(b"format: \xff\xfe\n")
    with pytest.raises(StructfaceError, match="UTF-8"):
        load_regions(path, landmarks=load_landmarks())


def test_negative_maximal_motion_is_refused(data_copy):
    path = _broken(data_copy, "max_motion: {up: 11, down: 9, med: 5}", "max_motion: {up: -9}")
    with pytest.raises(StructfaceError, match="at least 0"):
        load_model(regions=path)


def test_a_parting_passes_no_motion_and_takes_no_factor(model, data_copy):
    """`A // B`: the lids part; no motion passes between them, either way, and the solver and
    the region graph's neighbours ignore it."""
    from structface.geometry.skin import skin_neighbours
    parted = {(c.source, c.target) for c in model.regions.connections if c.kind == "part"}
    assert ("left-upper-lid", "left-lower-lid") in parted
    assert ("right-upper-lid", "right-lower-lid") in parted
    assert "left-lower-lid" not in skin_neighbours(model.regions)["left-upper-lid"]
    path = _broken(data_copy, "upper-lid          // lower-lid", "upper-lid // lower-lid 0.5")
    with pytest.raises(StructfaceError, match="parting") as info:
        load_model(regions=path)
    assert info.value.line == _line_of(path, "upper-lid // lower-lid 0.5")


def test_a_group_named_in_a_connection_connects_each_of_its_regions(model):
    """`upper-lip-central -- upper-lip-red-central 0.5` reaches both bands of the lip's red,
    and a sided group (`upper-lip-red-lateral -- lip-corner`) connects each side's bands to
    that side's corner only."""
    pairs = {(c.source, c.target): c for c in model.regions.connections}
    for band in model.regions.members("upper-lip-red-central"):
        assert pairs[("upper-lip-central", band)].factors
    for side in ("left", "right"):
        for band in model.regions.members(f"{side}-upper-lip-red-lateral"):
            assert (band, f"{side}-lip-corner") in pairs
            other = "right" if side == "left" else "left"
            assert (band, f"{other}-lip-corner") not in pairs
    parted = {k for k, c in pairs.items() if c.kind == "part"}
    assert ("upper-lip-red-central-inner", "lower-lip-red-central-inner") in parted


def test_a_type_chain_too_deep_is_refused_naming_it(data_copy):
    """3,000 types each inheriting from the next overflowed the stack (RecursionError)."""
    path = data_copy / "regions.yaml"
    chain = "".join(f"  deep{i}: {{parent: deep{i + 1}}}\n" for i in range(2999))
    text = path.read_text().replace("\ntypes:\n", "\ntypes:\n" + chain +
                                    "  deep2999: {parent: region}\n", 1)
    path.write_text(text)
    with pytest.raises(StructfaceError, match="types inherit over 32 deep: deep0 -> deep1"):
        load_model(regions=path)


def test_a_landmark_faces_up_or_down_and_a_mistake_names_its_line(data_copy):
    """The closed lips' landmarks say which way their lip's surface faces; anything else is
    refused at its line."""
    landmarks = load_landmarks()
    assert landmarks.landmarks["left-inner-upper-lip-lateral"].faces == "down"
    assert landmarks.landmarks["right-inner-lower-lip-lateral"].faces == "up"
    assert landmarks.landmarks["left-mouth-corner"].faces is None
    path = data_copy / "landmarks.yaml"
    text = path.read_text()
    path.write_text(text.replace("region: upper-lip-red-medial-inner, faces: down",
                                 "region: upper-lip-red-medial-inner, faces: inward"))
    with pytest.raises(StructfaceError) as err:
        load_landmarks(path)
    assert "faces is up or down" in str(err.value) and err.value.value == "inward"
    assert err.value.line == next(i for i, line in enumerate(text.splitlines(), 1)
                                  if "inner-upper-lip:" in line)
