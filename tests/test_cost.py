"""The cost model (powderbed.cost): the scene studies' runs, and the bound on
what the active window saves."""

import copy
from pathlib import Path

import pandas as pd
import pytest
from conftest import TEST_CONFIG

from powderbed.config import scene
from powderbed.cost import (
    layer_shares,
    predicted_core_minutes,
    predicted_study_runs,
    window_bound,
)

# a measured rod bed and throughputs: any positive values
BED = {
    "mean_body_volume": 1.1e-12,
    "atoms": 1800,
    "n_bodies": 635,
    "steps": 1.5e5,
    "timestep": 1e-7,
}
RATES = {
    "bed_rods": 2e6,
    "spread_rods_blade": 4e6,
    "bed_grains": 2e6,
    "spread_grains_blade": 4e6,
    "spread_grains_roller": 2e6,
}


def study_runs(config: dict, mix: str = "rods") -> pd.DataFrame:
    """The predicted runs of `mix`'s study, with the parts of their names."""
    runs = predicted_study_runs(config, {"rods": [BED], "grains": [BED]}, RATES)
    parts = runs["run"].str.split("/")
    runs = runs.assign(length=parts.str[1], scene=parts.str[2], seed=parts.str[3])
    assert (parts.str[0] == runs["mix"]).all()
    return runs[runs["mix"] == mix]


def test_the_scene_study_pours_a_bed_for_each_scene_but_the_one_sharing_another_s_pours():
    study = TEST_CONFIG["scene_study"]
    runs = study_runs(TEST_CONFIG)
    beds = runs[runs["kind"] == "bed"]
    # the dam spreads the smooth floor's pours (powderbed.scene_study.bed_scene)
    assert sorted(beds["scene"].unique()) == ["rough", "smooth"]
    assert len(beds) == len(study["lengths"]) * 2 * len(study["seeds"])
    blades = runs[runs["kind"] == "spread_blade"]
    per_bed = (len(study["blades"]) + 1) * len(study["velocities"])  # and the straight edge
    assert (
        len(blades) == len(study["lengths"]) * len(study["scenes"]) * len(study["seeds"]) * per_bed
    )
    assert blades["run"].str.contains("/blade/n_s~inf/").sum() == len(blades) // per_bed


def test_the_walltimes_cover_the_scene_study_only_where_the_config_has_one():
    measured = {
        "beds": {"rods": [BED], "grains": [BED]},
        "rates": {
            **RATES,
            "bed_grains": 2e6,
            "spread_grains_blade": 4e6,
            "spread_grains_roller": 2e6,
            "shear": 1e6,
        },
    }
    with_study = predicted_core_minutes(TEST_CONFIG, measured)
    config = copy.deepcopy(TEST_CONFIG)
    del config["scene_study"]  # an optional section
    without = predicted_core_minutes(config, measured)
    study = {k for k in with_study if k.startswith("scene_study/")}
    assert len(study) == len(study_runs(TEST_CONFIG)) + len(study_runs(TEST_CONFIG, "grains"))
    assert set(with_study) - study == set(without)
    # without the grains' part, only the rods' study
    config = copy.deepcopy(TEST_CONFIG)
    del config["scene_study"]["grains"]
    rods_only = predicted_core_minutes(config, measured)
    assert {k for k in rods_only if k.startswith("scene_study/")} == {
        k for k in study if k.startswith("scene_study/rods/")
    }


def test_a_study_bed_twice_as_long_costs_twice_its_pour_and_more_than_twice_each_pass():
    config = copy.deepcopy(TEST_CONFIG)
    short, long_ = config["scene_study"]["lengths"] = [10.0, 20.0]
    runs = study_runs(config).query("scene == 'rough' and seed == 'seed1'")
    cost = {(r.length, r.kind, r.run.split("/blade/")[-1]): r for r in runs.itertuples()}
    short_bed = cost[(f"L{short}", "bed", f"rods/L{short}/rough/seed1")]
    long_bed = cost[(f"L{long_}", "bed", f"rods/L{long_}/rough/seed1")]
    # the same drop height: the same settling steps, twice the bodies
    assert long_bed.steps == short_bed.steps
    assert long_bed.atoms == pytest.approx(2 * short_bed.atoms, rel=0.01)
    assert long_bed.core_hours == pytest.approx(2 * short_bed.core_hours, rel=0.01)
    blades = runs[runs["kind"] == "spread_blade"]
    for name, pair in blades.groupby(blades["run"].str.split("/blade/").str[-1]):
        by_length = pair.set_index("length")
        # the blade travels the bed and its own thickness: more than half the
        # long bed's steps, fewer than all of them, over twice the bodies
        shorter, longer = by_length.loc[f"L{short}"], by_length.loc[f"L{long_}"]
        assert 0.5 * longer["steps"] < shorter["steps"] < longer["steps"], name
        assert longer["core_hours"] > 2 * shorter["core_hours"], name


def test_the_grain_scene_study_runs_the_paper_s_blade_and_the_roller_on_each_grain_bed():
    study = TEST_CONFIG["scene_study"]["grains"]
    runs = study_runs(TEST_CONFIG, "grains")
    scenes = len(study["lengths"]) * len(study["scenes"]) * len(study["seeds"])
    velocities = len(TEST_CONFIG["scene_study"]["velocities"])
    kinds = runs["kind"].value_counts()
    assert kinds["bed"] == scenes
    assert kinds["spread_blade"] == kinds["spread_roller"] == scenes * velocities
    blade = TEST_CONFIG["grain_study"]["blade"]
    name = f"/blade/n_s~{float(blade['n_s'])}/a_s~{float(blade['a_s'])}/b_s~{float(blade['b_s'])}/"
    # not scaled with the bed: the same blade on every length
    assert runs.loc[runs["kind"] == "spread_blade", "run"].str.contains(name).all()
    # the 200 D blade travels far past a short bed: its pass dwarfs the roller's
    one = runs[(runs["length"] == f"L{min(study['lengths'])}") & (runs["seed"] == "seed1")]
    steps = one.groupby("kind")["steps"].max()
    assert steps["spread_blade"] > 5 * steps["spread_roller"]


def test_a_layer_as_thick_as_the_poured_bed_holds_all_of_its_spheres():
    d = TEST_CONFIG["material"]["sphere_diameter"]
    domain = scene(TEST_CONFIG, "rods")["domain"]
    area = domain["width"] * domain["bed_length"] * d**2
    bed = {"n_bodies": 200, "mean_body_volume": 2.0 * d**3}
    solid_height = bed["n_bodies"] * bed["mean_body_volume"] / area
    spreading = pd.DataFrame(
        {"mix": ["rods", "rods"], "layer_solid_height": [solid_height, 0.5 * solid_height]}
    )
    assert layer_shares(spreading, {"rods": [bed]}, TEST_CONFIG) == {"rods": pytest.approx(0.75)}


def test_the_bound_freezes_half_the_layer_over_the_pass_and_all_of_it_in_the_settle():
    runs = pd.DataFrame(
        {
            "kind": ["bed", "spread_blade", "spread_blade", "spread_roller"],
            "mix": ["rods", "rods", "grains", "grains"],
            "run": ["rods/seed1", "rods/seed1/blade", "grains/seed1/blade", "grains/seed1/roller"],
            "steps": [500, 1000, 1000, 1000],
            "settle_steps": [0, 200, 0, 1000],
            "core_hours": [1.0, 10.0, 10.0, 10.0],
        }
    )
    bound = window_bound(runs, {"rods": 0.3, "grains": 0.2})
    # the bed as it is; 0.3 x (800 / 2 + 200) / 1000; 0.2 / 2 over a pass; 0.2 held
    assert bound.tolist() == pytest.approx([1.0, 10.0 * (1 - 0.18), 9.0, 8.0])


def test_the_paper_claims_runs_are_priced_under_the_scene_study_s_folders():
    """The default's claims: a bed of each seed and the ten spreaders on each
    (claims 1-3's nine on their further seeds),
    named as the scene study's folders (their walltimes found by the same
    key); the 200 D optimum travels the bed plus its thickness, so many
    times the straight edge's steps."""
    from powderbed.claims import claim_seeds
    from powderbed.cost import predicted_claim_runs
    from powderbed.prepare import load_config

    root = Path(__file__).resolve().parents[1]
    config = load_config(root / "config/config.yaml")
    runs = predicted_claim_runs(config, {"rods": [BED]}, RATES)
    claims = config["paper_claims"]
    assert (runs["kind"] == "bed").sum() == len(claim_seeds(claims))
    spreads = runs[runs["kind"] == "spread_blade"].set_index("run")
    # claims 1-3's nine blades on their two further seeds
    assert len(spreads) == 10 * len(claims["seeds"]) + 9 * 2
    edge = spreads.loc["rods/L24.0/rough/seed101/blade/n_s~inf/a_s~1.0/b_s~1.0/velocity~0.1"]
    optimum = spreads.loc["rods/L24.0/rough/seed101/blade/n_s~5.0/a_s~100.0/b_s~10.0/velocity~0.1"]
    assert optimum["steps"] > 4 * edge["steps"]
    measured = {"beds": {"rods": [BED], "grains": [BED]}, "rates": {**RATES, "shear": 1e6}}
    minutes = predicted_core_minutes(config, measured)
    assert all(f"scene_study/{run}" in minutes for run in runs["run"])


def test_every_predicted_run_is_named_by_the_catalogue_folder_of_its_rule():
    """The cost model's folders are those the rules write (a walltime is
    looked up by them): each is its rule's catalogue pattern filled in, the
    spreader's part of it (its `run_name()`) included."""
    import re

    from powderbed import catalogue
    from powderbed.cost import predicted_runs

    measured = {"rods": [BED], "grains": [BED]}
    rates = {**RATES, "shear": 1e6}
    runs = pd.concat(
        [
            predicted_runs(TEST_CONFIG, measured, rates),
            predicted_study_runs(TEST_CONFIG, measured, rates),
        ]
    )
    assert set(runs["rule"]) == set(catalogue.FOLDERS) - {"tradeoff_bed", "tradeoff_spread"}
    for row in runs.itertuples():
        pattern = re.sub(r"\{(\w+)\}", r"(?P<\1>[^/]+)", catalogue.FOLDERS[row.rule])
        wildcards = re.fullmatch(pattern, row.folder)
        assert wildcards is not None, (row.rule, row.folder)
        assert catalogue.relative(row.rule, row.folder) == row.run
