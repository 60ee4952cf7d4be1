"""The speed-accuracy table: settings, costs as ratios to the reference,
changes flagged against the replicate noise; the MSA knob's union errors."""

import numpy as np
import pytest
import trimesh

from powderbed.fidelity import FidelityError
from powderbed.grains.grain import sphere_union_vs_stl
from powderbed.grains.molecule import MassProperties, Template
from powderbed.prepare import load_config
from powderbed.tradeoff import (
    REFERENCE,
    bed_of,
    check_tradeoff,
    run_of,
    setting_config,
    settings,
    tradeoff_table,
)
from tests.conftest import ROOT

TRADEOFF = {
    "seeds": [1, 2, 3],
    "case": {"n_s": 2.0, "a_s": 10.0, "b_s": 10.0, "velocity": 0.25},
    "reference": {"contact.timestep_fraction": 0.025, "analysis.box.y": [3.0, 11.0]},
    "cheaper": {"contact.timestep_fraction": [0.05, 0.1], "analysis.box.y": [[4.0, 10.0]]},
    "smoothing": [1.0, 5.0],
}


def test_settings_are_the_reference_then_each_knob_alone():
    names = [s.name for s in settings(TRADEOFF)]
    assert names == [
        REFERENCE,
        "contact.timestep_fraction~0.05",
        "contact.timestep_fraction~0.1",
        "analysis.box.y~4_10",
    ]
    config = load_config(ROOT / "config/config.yaml")
    config["tradeoff"] = TRADEOFF
    one = setting_config(config, "contact.timestep_fraction~0.1")
    assert one["contact"]["timestep_fraction"] == 0.1
    assert one["analysis"]["box"]["y"] == [3.0, 11.0]  # every other knob at the reference
    # a timestep pours its own bed; a measurement box re-analyses the reference run
    assert bed_of(TRADEOFF, "contact.timestep_fraction~0.1") == "contact.timestep_fraction~0.1"
    assert bed_of(TRADEOFF, "analysis.box.y~4_10") == REFERENCE
    assert run_of(TRADEOFF, "analysis.box.y~4_10") == REFERENCE


@pytest.mark.parametrize(
    "section, knob, value, named",
    [
        ("cheaper", "shear.lattice", [3], "not a knob the tradeoff target runs"),
        ("cheaper", "contact.timestep_fraction", [0.2], "outside the range"),
        ("reference", "domain.width", 2.0, "tradeoff.reference.domain.width = 2.0 is outside"),
    ],
)
def test_bad_tradeoff_settings_are_refused_naming_the_key(section, knob, value, named):
    config = {"tradeoff": {**TRADEOFF, section: {**TRADEOFF[section], knob: value}}}
    with pytest.raises(FidelityError, match=named):
        check_tradeoff(config)


def _summary(setting, seed, wall, phi, eps, atoms=1000):
    return {
        "setting": setting,
        "seed": seed,
        "wall_seconds": wall,
        "ranks": 1,
        "atoms": atoms,
        "steps": 100,
        "phi_s": phi,
        "epsilon": eps,
    }


def test_table_gives_cost_ratios_and_flags_changes_beyond_the_noise():
    rng = np.random.default_rng(0)
    metrics, beds = [], {}
    for seed in TRADEOFF["seeds"]:
        noise = rng.normal(0, 0.005)
        metrics += [
            _summary(REFERENCE, seed, 40.0, 0.50 + noise, 0.10),
            # half the cost, phi_s off by 0.1: far beyond a 0.005 noise
            _summary("contact.timestep_fraction~0.05", seed, 20.0, 0.40 + noise, 0.10),
            _summary("contact.timestep_fraction~0.1", seed, 10.0, 0.50 - noise, 0.10 + noise),
            _summary("analysis.box.y~4_10", seed, 0.0, 0.50 + noise, 0.10),
        ]
        for bed_setting, wall in (
            (REFERENCE, 10.0),
            ("contact.timestep_fraction~0.05", 5.0),
            ("contact.timestep_fraction~0.1", 2.5),
        ):
            beds[(bed_setting, seed)] = {
                "wall_seconds": wall,
                "ranks": 1,
                "atoms": 500,
                "steps": 10,
            }
    table = tradeoff_table(metrics, beds, TRADEOFF).set_index("setting")
    assert table.loc[REFERENCE, "core_seconds_ratio"] == pytest.approx(1.0)
    assert table.loc["contact.timestep_fraction~0.05", "core_seconds_ratio"] == pytest.approx(0.5)
    assert table.loc["contact.timestep_fraction~0.1", "core_seconds_ratio"] == pytest.approx(0.25)
    # re-analysing the reference run costs the reference run and its bed
    assert table.loc["analysis.box.y~4_10", "core_seconds_ratio"] == pytest.approx(1.0)
    assert table.loc["contact.timestep_fraction~0.05", "phi_s_change"] == pytest.approx(-0.1)
    assert table.loc["contact.timestep_fraction~0.05", "phi_s_beyond_noise"]
    assert not table.loc["contact.timestep_fraction~0.1", "phi_s_beyond_noise"]
    assert not table.loc[REFERENCE, "phi_s_beyond_noise"]


def test_a_setting_that_lost_a_bed_says_so_and_still_compares():
    """The cheaper timestep measures no phi_s on seed 2: its change is over
    the two beds left, which it counts and names with why, with a warning."""
    cheaper, no_body = "contact.timestep_fraction~0.05", "no body lies wholly inside the box"
    metrics, beds = [], {}
    for seed, phi in zip(TRADEOFF["seeds"], (0.50, 0.51, 0.52)):
        lost = seed == 2
        metrics += [
            _summary(REFERENCE, seed, 10.0, phi, 0.1) | {"phi_s_missing": ""},
            _summary(cheaper, seed, 10.0, np.nan if lost else phi - 0.1, 0.1)
            | {"phi_s_missing": no_body if lost else ""},
        ]
        for setting in (REFERENCE, cheaper):
            beds[(setting, seed)] = {"wall_seconds": 1.0, "ranks": 1, "atoms": 500, "steps": 10}
    tradeoff = {**TRADEOFF, "cheaper": {"contact.timestep_fraction": [0.05]}}
    with pytest.warns(UserWarning, match=f"{cheaper}: phi_s measured on 2 of 3 beds"):
        table = tradeoff_table(metrics, beds, tradeoff).set_index("setting")
    row = table.loc[cheaper]
    assert row["phi_s_change"] == pytest.approx(-0.1) and row["beds_phi_s"] == 2
    assert row["missing_phi_s"] == f"seed 2 ({no_body})"
    assert row["beds_epsilon"] == 3 and row["missing_epsilon"] == ""
    assert table.loc[REFERENCE, "beds_phi_s"] == 3 and table.loc[REFERENCE, "missing_phi_s"] == ""


def test_the_union_of_one_sphere_is_the_sphere():
    """A template of one sphere against an icosphere of the same radius: the
    grid-counted union agrees within the mesh's and the grid's resolution."""
    radius = 1e-4
    sphere = trimesh.creation.icosphere(subdivisions=5, radius=radius)
    template = Template(
        name="ball",
        centres=np.zeros((1, 3)),
        diameters=np.array([2 * radius]),
        props=MassProperties(mass=1.0, volume=sphere.volume, com=np.zeros(3), inertia=np.eye(3)),
    )
    errors = sphere_union_vs_stl(template, sphere, n=96)
    assert errors["volume_error"] < 5e-3 and errors["inertia_error"] < 1e-2
    half = sphere_union_vs_stl(
        Template("small", np.zeros((1, 3)), np.array([radius]), template.props), sphere, n=96
    )
    assert half["volume_error"] == pytest.approx(7 / 8, rel=1e-2)
