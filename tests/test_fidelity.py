"""One key switches every knob that costs run time; a knob set by hand wins;
unknown levels and knobs outside the covered range are refused by name."""

import copy

import pytest
import yaml

from powderbed.config import check_config
from powderbed.dem.contact import MAX_TIMESTEP_FRACTION
from powderbed.fidelity import (
    KNOB_RANGES,
    FidelityError,
    check_knob_ranges,
    fidelity_levels,
    resolve_fidelity,
)
from powderbed.prepare import load_config
from tests.conftest import ROOT

DEFAULT = ROOT / "config/config.yaml"
LEVELS_FILE = ROOT / "config/fidelity.yaml"


def _knob(config, dotted):
    for part in dotted.split("."):
        config = config[part]
    return config


@pytest.mark.parametrize("level", ["quick", "standard", "paper"])
def test_the_fidelity_key_sets_every_knob_of_its_level(level, tmp_path):
    levels = fidelity_levels(LEVELS_FILE)
    assert set(levels[level]) == set(KNOB_RANGES), "every level sets every knob"
    picked = tmp_path / "level.yaml"
    picked.write_text(yaml.safe_dump({"fidelity": level}))
    config = load_config(DEFAULT, picked)
    for knob, value in levels[level].items():
        assert _knob(config, knob) == value, knob
    check_config(config)  # every level is a config the pipeline runs


def test_a_knob_set_in_its_section_wins_over_the_level(tmp_path):
    override = tmp_path / "mine.yaml"
    override.write_text(
        yaml.safe_dump({"fidelity": "quick", "contact": {"timestep_fraction": 0.02}})
    )
    config = load_config(DEFAULT, override)
    assert config["contact"]["timestep_fraction"] == 0.02
    assert config["domain"]["width"] == fidelity_levels(LEVELS_FILE)["quick"]["domain.width"]


def test_the_levels_file_is_the_one_beside_the_first_config_unless_given(tmp_path):
    levels = yaml.safe_load(LEVELS_FILE.read_text())
    levels["quick"]["contact.timestep_fraction"] = 0.07
    mine = tmp_path / "levels.yaml"
    mine.write_text(yaml.safe_dump(levels))
    picked = tmp_path / "quick.yaml"
    picked.write_text(yaml.safe_dump({"fidelity": "quick"}))
    assert load_config(DEFAULT, picked)["contact"]["timestep_fraction"] == 0.1
    config = load_config(DEFAULT, picked, levels=mine)
    assert config["contact"]["timestep_fraction"] == 0.07


def test_an_overlay_removes_a_key_of_the_default_with_null(tmp_path):
    overlay = tmp_path / "overlay.yaml"
    overlay.write_text(
        "grains: {sizes: {grain2: null}}\nsweep: [{n_s: 1.0, a_s: 2.0, b_s: 3.0, velocity: 0.1}]\n"
    )
    config = load_config(DEFAULT, overlay)
    default = load_config(DEFAULT)
    assert set(config["grains"]["sizes"]) == set(default["grains"]["sizes"]) - {"grain2"}
    assert config["sweep"] == [
        {"n_s": 1.0, "a_s": 2.0, "b_s": 3.0, "velocity": 0.1}
    ]  # lists replace
    assert config["grains"]["cells"] == default["grains"]["cells"]  # dicts merge key by key


def test_the_timestep_knob_ends_where_the_contact_model_refuses():
    assert KNOB_RANGES["contact.timestep_fraction"][1] == MAX_TIMESTEP_FRACTION


def test_an_unknown_level_is_refused_naming_the_levels():
    with pytest.raises(FidelityError, match=r"fidelity = 'fastest' is not a level .*quick"):
        resolve_fidelity({"fidelity": "fastest"}, LEVELS_FILE)


def test_a_level_naming_a_key_that_is_no_knob_is_refused(tmp_path):
    levels = yaml.safe_load(LEVELS_FILE.read_text())
    levels["quick"]["bed.seed"] = 1
    path = tmp_path / "fidelity.yaml"
    path.write_text(yaml.safe_dump(levels))
    with pytest.raises(FidelityError, match=r"level quick sets \['bed.seed'\]"):
        fidelity_levels(path)


@pytest.mark.parametrize("knob", sorted(KNOB_RANGES))
def test_each_knob_is_refused_just_outside_its_covered_range(knob):
    lo, hi = KNOB_RANGES[knob]
    config = load_config(DEFAULT)
    check_knob_ranges(config)
    beyond = copy.deepcopy(config)
    node = beyond
    *parents, last = knob.split(".")
    for part in parents:
        node = node[part]
    node[last] = [lo, hi * 1.01] if isinstance(node[last], list) else hi * 1.01
    with pytest.raises(FidelityError, match=rf"{knob} = .* is outside .*\[{lo:g}, {hi:g}\]"):
        check_knob_ranges(beyond)
