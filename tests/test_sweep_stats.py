"""The intervals every comparison of the rod sweep carries (powderbed.analysis.sweep),
on synthetic tables whose answer is known; and the straight edge in the sweep."""

import copy
import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from powderbed.analysis.sweep import (
    beds_needed,
    blade_summary,
    difference,
    distinguishable,
    holm,
    mean_interval,
    optimum,
    replicate_stats,
    upper_sd,
)
from powderbed.config import blade_runs
from powderbed.scene_study import (
    against_reference,
    against_velocity,
    bed_scene,
    grain_blades,
    on_same_pours,
    reference_scene,
    scene_study_table,
    study_blade_settings,
    study_blades,
    study_of,
    study_scene,
)
from tests.conftest import TEST_CONFIG


def test_mean_interval_is_students_t():
    m = mean_interval([0.50, 0.52, 0.54])
    assert m["mean"] == pytest.approx(0.52)
    assert m["se"] == pytest.approx(0.02 / math.sqrt(3))
    # t_{0.975, 2} = 4.303
    assert m["ci95"] == pytest.approx(4.3027 * 0.02 / math.sqrt(3), rel=1e-4)
    assert math.isnan(mean_interval([0.5])["ci95"]) and mean_interval([0.5])["n"] == 1


def test_the_interval_covers_the_true_mean_95_percent_of_the_time():
    rng = np.random.default_rng(0)
    covered = [
        abs(m["mean"] - 0.5) <= m["ci95"]
        for m in (mean_interval(0.5 + 0.02 * rng.standard_normal(3)) for _ in range(4000))
    ]
    # 4000 trials: the binomial standard error of 95 % is 0.35 %
    assert np.mean(covered) == pytest.approx(0.95, abs=0.012)


def _beds(values: dict) -> pd.Series:
    return pd.Series(values, dtype=float)


def test_pairing_by_bed_resolves_what_the_beds_hide():
    """Two blades on three beds that differ by 0.03 from bed to bed: blade a
    is 0.01 above b on every bed. Paired, the difference is resolved;
    unpaired, the beds' spread hides it."""
    b = _beds({1: 0.50, 2: 0.53, 3: 0.56})
    a = b + _beds({1: 0.011, 2: 0.009, 3: 0.010})
    paired = difference(a, b)
    assert paired["pairing"] == "paired by bed" and paired["difference"] == pytest.approx(0.01)
    assert distinguishable(paired)
    unpaired = difference(a, b, paired=False)
    assert unpaired["pairing"] == "unpaired (Welch)"
    assert unpaired["difference"] == pytest.approx(0.01) and not distinguishable(unpaired)


def test_one_bed_gives_no_interval_and_resolves_nothing():
    d = difference(_beds({1: 0.55}), _beds({1: 0.40}))
    assert math.isnan(d["lo"]) and not distinguishable(d)


def _run(seed: int, n_s: float, a_s: float, phi_s: float) -> dict:
    """One analysed rod run of a synthetic sweep (b_s = a_s, V = 0.1 m/s)."""
    return {
        "mix": "rods",
        "seed": seed,
        "n_s": n_s,
        "a_s": a_s,
        "b_s": a_s,
        "velocity": 0.1,
        "phi_s": phi_s,
        "epsilon": 0.7,
        "n_bodies": 50,
    }


def _sweep_table(best_margin: float, noise: float, seeds=(1, 2, 3)) -> pd.DataFrame:
    """Three blades and the straight edge on the same beds: n_s = 5 above
    n_s = 2 by `best_margin`, the straight edge 0.12 below; a bed effect of
    0.1 `noise` and run noise `noise`."""
    rng = np.random.default_rng(3)
    rows = []
    blades = {
        (0.5, 10.0): 0.50,
        (2.0, 10.0): 0.54,
        (5.0, 10.0): 0.54 + best_margin,
        (np.inf, 1.0): 0.42,
    }
    for seed in seeds:
        bed = 0.1 * noise * rng.standard_normal()
        for (n_s, a_s), phi in blades.items():
            rows.append(_run(seed, n_s, a_s, phi + bed + noise * rng.standard_normal()))
    return pd.DataFrame(rows)


def test_beds_needed_for_a_half_width_follow_students_t():
    # t(0.975, 5) / sqrt(6) = 1.050 > 1 >= t(0.975, 6) / sqrt(7) = 0.925
    assert beds_needed(0.01, 0.01) == 7
    # for many beds the normal limit, (1.96 sd / half-width)^2 = 61.5 here
    assert 61.5 < beds_needed(0.04, 0.01) < 1.1 * 61.5
    assert math.isnan(beds_needed(float("nan"))) and math.isnan(beds_needed(1.0, 0.01, most=50))


def _with_spread(mean: float, sd: float, n: int) -> np.ndarray:
    """n values of exactly this mean and sample standard deviation."""
    x = np.random.default_rng(n).standard_normal(n)
    return mean + sd * (x - x.mean()) / x.std(ddof=1)


def test_beds_to_bound_a_difference_are_where_welch_s_interval_first_fits():
    """Two scenes of spreads 0.012 and 0.006 whose means differ by 0.004:
    at the beds returned scipy's Welch interval of samples with exactly those
    spreads lies within +/- 0.01, with one bed fewer it does not."""
    from powderbed.analysis.sweep import beds_to_bound

    n = beds_to_bound(0.004, 0.012, 0.006, 0.01)
    assert n > 5

    def fits(beds):
        a, b = _with_spread(0.584, 0.012, int(beds)), _with_spread(0.58, 0.006, int(beds))
        ci = stats.ttest_ind(a, b, equal_var=False).confidence_interval(0.95)
        return -0.01 <= ci.low and ci.high <= 0.01

    assert fits(n) and not fits(n - 1)
    # many beds: the normal limit, 2 (1.96 sd / bound)^2 = 123 a side here
    assert 123 < beds_to_bound(0.0, 0.04, 0.04, 0.01) < 1.05 * 123
    # a difference as large as the bound, or an unknown spread, no beds show the same
    assert math.isnan(beds_to_bound(0.01, 0.001, 0.001, 0.01))
    assert math.isnan(beds_to_bound(0.0, float("nan"), 0.01, 0.01))


def test_summary_compares_each_blade_with_the_straight_edge_and_the_best():
    summary = blade_summary(_sweep_table(best_margin=0.02, noise=0.002), objective="phi_s")
    assert (
        summary["straight_edge"].sum() == 1
        and (summary["beds"] == 3).all()
        and (summary["runs"] == 3).all()
    )
    sweep = summary[~summary["straight_edge"]].set_index("n_s")
    assert sweep.loc[5.0, "vs_straight_edge"] == pytest.approx(0.14, abs=0.01)
    assert (sweep["vs_straight_edge_pairing"] == "paired by bed").all()
    assert math.isnan(sweep.loc[5.0, "vs_best"])  # the best itself
    assert sweep.loc[2.0, "vs_best"] == pytest.approx(-0.02, abs=0.01)
    assert sweep.loc[2.0, "vs_best_hi"] < 0
    # the same draws ten times as noisy: every blade needs more beds for 0.01
    noisy = blade_summary(_sweep_table(best_margin=0.02, noise=0.02), objective="phi_s")
    assert (noisy["objective_beds_needed"] > summary["objective_beds_needed"]).all()
    assert (summary["objective_beds_needed"] <= 5).all()


def test_optimum_says_whether_it_beats_the_runner_up():
    clear = optimum(_sweep_table(best_margin=0.02, noise=0.002), objective="phi_s")
    assert clear["n_s"] == 5.0 and clear["runner_up"]["n_s"] == 2.0
    assert clear["distinguishable_from_runner_up"]
    assert clear["straight_edge"]["distinguishable"] and clear["straight_edge"]["thickness"] == 2.0
    assert clear["paper_straight_edge_phi_s"] == 0.4
    # a margin well inside the run noise is not resolved
    tied = optimum(_sweep_table(best_margin=0.001, noise=0.02), objective="phi_s")
    assert not tied["distinguishable_from_runner_up"]
    one_bed = optimum(_sweep_table(best_margin=0.02, noise=0.002, seeds=(1,)), objective="phi_s")
    assert one_bed["phi_s_ci95"] is None and not one_bed["distinguishable_from_runner_up"]


def test_the_objective_decides_the_ranking_and_the_box_phi_s_stays_beside_it():
    """The box's phi_s ranks n_s = 5 first, the deposited packing n_s = 2
    (0.05 ahead, the straight edge 0.15 behind it): the summary's differences
    and the optimum follow the objective named, and the optimum reports the
    box's phi_s of the blade it chose."""
    table = _sweep_table(best_margin=0.02, noise=0.002)
    lead = table["n_s"].map({0.5: 0.0, 2.0: 0.05, 5.0: 0.0, np.inf: -0.10})
    table["phi_layer_gap"] = 0.40 + lead + 0.001 * table["seed"]
    by_box = optimum(table, objective="phi_s")
    by_gap = optimum(table, objective="phi_layer_gap")
    assert by_box["n_s"] == 5.0 and by_gap["n_s"] == 2.0
    assert by_gap["objective"] == "phi_layer_gap"
    assert by_gap["phi_layer_gap"] == pytest.approx(0.452)
    assert by_gap["phi_s"] == pytest.approx(0.54, abs=0.005)
    assert by_gap["straight_edge"]["difference"]["mean"] == pytest.approx(0.15)
    summary = blade_summary(table, objective="phi_layer_gap").set_index("n_s")
    assert (summary["objective"] == "phi_layer_gap").all()
    assert summary.loc[5.0, "vs_best"] == pytest.approx(-0.05)
    assert summary.loc[5.0, "phi_s_mean"] > summary.loc[2.0, "phi_s_mean"]


def test_an_objective_that_is_no_ranking_measure_or_not_recorded_is_refused():
    table = _sweep_table(best_margin=0.02, noise=0.002)
    with pytest.raises(ValueError, match="'epsilon' is not a measure spreaders are ranked by"):
        blade_summary(table, objective="epsilon")
    with pytest.raises(ValueError, match="the runs record no 'phi_s_gap'.*analyse them again"):
        optimum(table, objective="phi_s_gap")


def test_the_schema_offers_exactly_the_ranking_measures():
    import yaml

    from powderbed.analysis.sweep import OBJECTIVES
    from powderbed.fidelity import SCHEMA

    schema = yaml.safe_load(SCHEMA.read_text())
    enum = schema["properties"]["analysis"]["properties"]["objective"]["enum"]
    assert enum == list(OBJECTIVES)


NO_BODY = "no body lies wholly inside the box: z 0 to 2e-05 m, the mean surface at 8e-05 m"


def _one_bed_lost(table: pd.DataFrame, n_s: float, seed: int) -> pd.DataFrame:
    """`table` with the run of blade `n_s` on bed `seed` measuring no phi_s,
    its reason as analyse_bed records it."""
    lost = (table["n_s"] == n_s) & (table["seed"] == seed)
    return table.assign(phi_s=table["phi_s"].mask(lost), phi_s_missing=np.where(lost, NO_BODY, ""))


def test_a_bed_without_phi_s_is_counted_named_and_warned_of():
    """Blade n_s = 2 loses phi_s on bed 2 of three: its row says two beds of
    three, names the bed and why, and warns; its differences pair the two
    beds left; the other blades keep all three."""
    table = _one_bed_lost(_sweep_table(best_margin=0.02, noise=0.002), 2.0, 2)
    with pytest.warns(UserWarning, match=r"n_s = 2, .*phi_s measured on 2 of 3 beds") as said:
        summary = blade_summary(table, objective="phi_s")
    assert f"seed 2 ({NO_BODY})" in str(said[0].message)
    by_n = summary.set_index("n_s")
    assert by_n.loc[2.0, "runs"] == 3 and by_n.loc[2.0, "beds_phi_s"] == by_n.loc[2.0, "beds"] == 2
    assert by_n.loc[2.0, "missing_phi_s"] == f"seed 2 ({NO_BODY})"
    assert by_n.loc[2.0, "beds_epsilon"] == 3 and by_n.loc[2.0, "missing_epsilon"] == ""
    others = by_n.drop(index=2.0)
    assert (others["beds_phi_s"] == 3).all() and (others["missing_phi_s"] == "").all()
    assert by_n.loc[2.0, "vs_straight_edge_pairs"] == by_n.loc[2.0, "vs_best_pairs"] == 2
    assert by_n.loc[0.5, "vs_straight_edge_pairs"] == by_n.loc[0.5, "vs_best_pairs"] == 3
    # the straight edge losing a bed: every blade's difference to it pairs two
    edge_lost = _one_bed_lost(_sweep_table(best_margin=0.02, noise=0.002), np.inf, 3)
    with pytest.warns(UserWarning, match=r"the straight edge \(2 D thick\) at V = 0.1 m/s"):
        best = optimum(edge_lost, objective="phi_s")
    assert best["straight_edge"]["replicates"] == 2
    assert best["straight_edge"]["missing_phi_s"] == f"seed 3 ({NO_BODY})"
    assert best["straight_edge"]["difference"]["pairs"] == 2 and best["missing_phi_s"] == ""


def test_a_bed_missing_without_a_reason_is_named_all_the_same():
    """A table from runs that recorded no reason, and the grain study's and
    the finite-size study's tables, name the bed the same way."""
    table = _sweep_table(best_margin=0.02, noise=0.002)
    table.loc[(table["n_s"] == 5.0) & (table["seed"] == 1), "phi_s"] = np.nan
    with pytest.warns(UserWarning, match="study's 20 D bed in the rough scene, the blade n_s = 5"):
        sizes = scene_study_table(
            table.assign(bed_length=20.0, scene="rough", wall_seconds=1.0, ranks=1)
        )
    assert sizes.set_index("n_s").loc[5.0, "missing_phi_s"] == "seed 1 (no reason recorded)"
    grains = table[table["n_s"].isin([0.5, 5.0])].assign(mix="grains")
    grains["spreader"] = np.where(grains["n_s"] == 5.0, "blade", "roller")
    with pytest.warns(UserWarning, match="the grain study, the blade at V = 0.1 m/s"):
        stats = replicate_stats(grains)
    assert stats.loc[("blade", 0.1), ("phi_s", "count")] == 2
    assert stats.loc[("blade", 0.1), ("phi_s", "missing")] == "seed 1 (no reason recorded)"
    assert stats.loc[("roller", 0.1), ("phi_s", "missing")] == ""


def test_the_straight_edge_runs_at_every_sweep_velocity():
    config = {
        **TEST_CONFIG,
        "sweep": [*TEST_CONFIG["sweep"], {**TEST_CONFIG["sweep"][0], "velocity": 0.25}],
    }
    runs = blade_runs(config)
    edges = runs[np.isinf(runs["n_s"])]
    assert sorted(edges["velocity"]) == [0.25, 0.5]
    half = TEST_CONFIG["blade"]["straight_edge_thickness"] / 2
    assert (edges["a_s"] == half).all() and (edges["b_s"] == half).all()
    assert len(runs) == len(config["sweep"]) + 2


def test_a_scene_of_the_study_has_its_length_its_floor_and_the_box_scaled_with_it():
    scene = study_scene(TEST_CONFIG, 20.0, "rough", seed=7)
    scale = 20.0 / TEST_CONFIG["domain"]["bed_length"]
    assert scene["domain"]["bed_length"] == 20.0
    assert scene["domain"]["width"] == TEST_CONFIG["domain"]["width"]
    assert scene["domain"]["floor"] == "rough"
    assert study_scene(TEST_CONFIG, 20.0, "smooth")["domain"]["floor"] == "smooth"
    assert scene["analysis"]["box"]["y"] == [scale * y for y in TEST_CONFIG["analysis"]["box"]["y"]]
    assert scene["bed"]["thickness"] == TEST_CONFIG["bed"]["thickness"]
    assert scene["bed"]["seed"] == 7 and "seeds" not in scene["bed"]
    assert scene["spreading"]["gap"] == TEST_CONFIG["spreading"]["gap"]
    blades = study_blades(TEST_CONFIG)
    study = TEST_CONFIG["scene_study"]
    assert len(blades) == (len(study["blades"]) + 1) * len(study["velocities"])
    assert np.isinf(blades["n_s"]).sum() == len(study["velocities"])
    assert reference_scene(TEST_CONFIG) == (20.0, "smooth")


def test_a_grain_scene_is_the_grain_study_s_at_its_length_on_the_floor_it_names():
    """The grain study's width, bed thickness, gap and settle stay; its box
    scales with its own bed length (not the rods'); the floors are those the
    grains' section names; the blade is the grain study's, not scaled."""
    grains = TEST_CONFIG["grain_study"]
    scene = study_scene(TEST_CONFIG, 16.0, "rough", seed=3, mix="grains")
    scale = 16.0 / grains["domain"]["bed_length"]
    assert scene["domain"] == {**grains["domain"], "bed_length": 16.0, "floor": "rough"}
    assert scene["analysis"]["box"]["y"] == [scale * y for y in grains["analysis"]["box"]["y"]]
    assert scene["bed"]["thickness"] == grains["bed"]["thickness"] and scene["bed"]["seed"] == 3
    assert scene["spreading"]["gap"] == grains["spreading"]["gap"]
    assert scene["spreading"]["settle_time"] == grains["spreading"]["settle_time"]
    study = study_of(TEST_CONFIG, "grains")
    assert list(study["scenes"]) == TEST_CONFIG["scene_study"]["grains"]["scenes"]
    assert study["lengths"] == [8.0, 16.0] and "blades" not in study
    assert [bed_scene(TEST_CONFIG, 8.0, f, "grains") for f in study["scenes"]] == list(
        study["scenes"]
    )
    assert reference_scene(TEST_CONFIG, "grains") == (16.0, "smooth")
    blade = grain_blades(TEST_CONFIG)
    assert blade[["n_s", "a_s", "b_s"]].to_dict("records") == [
        {k: float(v) for k, v in grains["blade"].items()}
    ]
    assert study_blade_settings(TEST_CONFIG, "grains")["top"] == 61.0
    assert study_blade_settings(TEST_CONFIG)["top"] == TEST_CONFIG["blade"]["top"]


def test_a_scene_that_differs_only_in_its_spreading_spreads_another_scene_s_beds():
    """The dam (a wall in the spreading run only) spreads the smooth floor's
    pours; the rough base is a pour of its own; so does a dam on the rough
    base, and a floor written as the default's own (`{}` is `rough` there)."""
    config = copy.deepcopy(TEST_CONFIG)
    scenes = config["scene_study"]["scenes"]
    assert [bed_scene(config, 10.0, f) for f in scenes] == ["smooth", "rough", "smooth"]
    scenes["rough_dam"] = {"domain.floor": "rough", "spreading.dam_height": 1.0}
    scenes["thicker"] = {"bed.thickness": 12.0}
    assert bed_scene(config, 10.0, "rough_dam") == "rough"
    assert bed_scene(config, 10.0, "thicker") == "thicker"
    default = copy.deepcopy(config)
    default["domain"]["floor"] = "rough"
    default["scene_study"]["scenes"] = {"base": {}, "rough": {"domain.floor": "rough"}}
    assert bed_scene(default, 10.0, "rough") == "base"


def _pour_runs(scene: str, pours: str, shift: float, noise_seed: int) -> pd.DataFrame:
    """The straight edge on three pours of 24 D whose phi_s differ by 0.03
    from bed to bed, spread in `scene`: `shift` above the pours' own values,
    and a run noise of 0.001 drawn with `noise_seed`."""
    rng = np.random.default_rng(noise_seed)
    seeds = (1, 2, 3)
    pour = {seed: 0.55 + 0.03 * (seed - 2) for seed in seeds}
    rows = [
        _run(seed, np.inf, 1.0, pour[seed] + shift + 0.001 * rng.standard_normal())
        for seed in seeds
    ]
    runs = pd.DataFrame(rows).assign(bed_length=24.0, scene=scene, bed_scene=pours)
    runs["phi_s_lifted"] = runs["phi_s"]
    runs["layer_solid_height"] = 2e-4 * runs["phi_s"]
    return runs.assign(floor_slip=1e-5 * (1 + 100 * shift))


def test_a_scene_on_another_s_pours_is_compared_with_it_bed_by_bed():
    """The dam raises phi_s by 0.01 on each of the smooth floor's three pours,
    whose phi_s spread by 0.03 from bed to bed: paired by bed the 0.01 is
    resolved (Welch's interval over the same numbers is not); a dam that
    changes nothing is not resolved from 0; a floor with pours of its own (the
    rough base), and runs recorded before the dam (no `bed_scene`), are no rows."""
    smooth = _pour_runs("smooth", "smooth", 0.0, noise_seed=1)
    runs = pd.concat(
        [smooth, _pour_runs("dam", "smooth", 0.01, 2), _pour_runs("rough", "rough", 0.03, 3)]
    )
    (row,) = on_same_pours(runs).to_dict("records")
    assert (row["scene"], row["on_pours_of"], row["pairs"]) == ("dam", "smooth", 3)
    assert row["phi_s_vs_pours"] == pytest.approx(0.01, abs=0.002)
    assert 0.0 < row["phi_s_vs_pours_lo"] < 0.01 < row["phi_s_vs_pours_hi"] < 0.012
    assert row["layer_solid_height_vs_pours_lo"] > 0.0
    dam = runs[runs["scene"] == "dam"]
    welch = difference(
        dam.set_index("seed")["phi_s"], smooth.set_index("seed")["phi_s"], paired=False
    )
    assert welch["lo"] < 0.0 < welch["hi"]

    null = pd.concat([smooth, _pour_runs("dam", "smooth", 0.0, noise_seed=4)])
    (row,) = on_same_pours(null).to_dict("records")
    assert row["phi_s_vs_pours_lo"] < 0.0 < row["phi_s_vs_pours_hi"]
    assert on_same_pours(runs.drop(columns="bed_scene")).empty


def test_another_speed_on_the_same_beds_is_compared_with_it_bed_by_bed():
    """V = 0.03 m/s leaves 0.01 more phi_s than 0.1 on each of three pours
    spread 0.03 apart: paired by bed that is resolved; a study at one V has
    nothing to compare."""
    fast = _pour_runs("rough", "rough", 0.0, noise_seed=1)
    slow = _pour_runs("rough", "rough", 0.01, noise_seed=2).assign(velocity=0.03)
    (row,) = against_velocity(pd.concat([fast, slow]), 0.1).to_dict("records")
    assert (row["velocity"], row["against_velocity"], row["pairs"]) == (0.03, 0.1, 3)
    assert 0.0 < row["phi_s_vs_velocity_lo"] < 0.01 < row["phi_s_vs_velocity_hi"] < 0.015
    assert against_velocity(fast, 0.1).empty


def _scene_runs(margins: dict) -> pd.DataFrame:
    """Synthetic analysed runs of each (length, scene): the blade beats
    the straight edge by that scene's margin on every bed."""
    parts = []
    for (length, scene), margin in margins.items():
        runs = _sweep_table(best_margin=0.02, noise=0.002)
        edge = np.isinf(runs["n_s"])
        runs.loc[edge, "phi_s"] = runs.loc[runs["n_s"] == 5.0, "phi_s"].to_numpy() - margin
        runs["layer_solid_height"] = 2e-4 * runs["phi_s"]
        parts.append(runs.assign(bed_length=length, scene=scene, wall_seconds=length, ranks=2))
    return pd.concat(parts)


def test_the_scene_table_contrasts_each_scene_on_its_own_beds():
    """On the short bed the blade beats the straight edge by 0.14 on every
    bed, on the long one by 0.05: each scene's difference comes from its own runs."""
    table = scene_study_table(_scene_runs({(10.0, "smooth"): 0.14, (20.0, "smooth"): 0.05}))
    blade = table[table["n_s"] == 5.0].set_index("bed_length")
    assert blade.loc[10.0, "vs_straight_edge"] == pytest.approx(0.14)
    assert blade.loc[20.0, "vs_straight_edge"] == pytest.approx(0.05)
    assert list(table["scene"].unique()) == ["smooth"]
    assert (
        table.set_index("bed_length")["core_seconds_mean"] == 2 * table["bed_length"].to_numpy()
    ).all()


def test_a_scene_is_the_reference_s_only_when_its_interval_lies_within_0_01():
    """Three scenes against the 20 D smooth reference: the rough floor's
    runs repeat the reference's exactly (an interval of width 0: the same);
    the 10 D bed's straight edge is 0.09 looser than the reference's (not
    the same); a scene of noisy beds whose interval spans +/- 0.03 is not
    the same either, though its mean difference is 0 (it cannot be told)."""
    runs = _scene_runs({(20.0, "smooth"): 0.05, (20.0, "rough"): 0.05, (10.0, "smooth"): 0.14})
    noisy = runs[(runs["bed_length"] == 20.0) & (runs["scene"] == "smooth")].copy()
    rng = np.random.default_rng(3)
    noisy["phi_s"] += 0.02 * rng.standard_normal(len(noisy))
    runs = pd.concat([runs, noisy.assign(scene="noisy")])
    # the lifted box's phi_s is reported, and differs, but is not the rule
    runs["phi_s_lifted"] = runs["phi_s"] + np.where(runs["scene"] == "rough", 0.03, 0.0)
    compared = (
        against_reference(runs, (20.0, "smooth"))
        .set_index(["bed_length", "scene", "n_s"])
        .sort_index()
    )
    assert compared.loc[(20.0, "rough"), "same_as_reference"].all()
    assert compared.loc[(20.0, "rough", 5.0), "phi_s_vs_reference"] == pytest.approx(0.0)
    assert compared.loc[(20.0, "rough", 5.0), "phi_s_lifted_vs_reference"] == pytest.approx(0.03)
    short_edge = compared.loc[(10.0, "smooth", np.inf)]
    assert short_edge["phi_s_vs_reference"] == pytest.approx(-0.09)
    assert not short_edge["same_as_reference"]
    assert not compared.loc[(20.0, "noisy"), "same_as_reference"].any()
    assert (20.0, "smooth", 5.0) not in compared.index


def test_the_default_scene_is_the_cheapest_that_holds_its_layer_and_gives_its_own_longest_answer():
    """The smooth floor's 20 D bed gives its 40 D bed's answer at half the
    cost, but its layer slides 2 D; on the rough base (0.2 D) the 10 D
    blade's lead differs from the 40 D bed's, the 20 D bed's does not: the
    rough 20 D bed is chosen. A 30 D rough bed of noisy beds is neither the
    same nor shown to differ. A dam run on the 20 D bed alone holds, but has
    no longer bed of its own to show its answer: it does not qualify, however
    cheap. With every floor sliding, nothing is chosen."""
    from powderbed.scene_study import scene_decision

    scenes = {
        (20.0, "smooth"): 0.05,
        (40.0, "smooth"): 0.05,
        (10.0, "rough"): 0.14,
        (20.0, "rough"): 0.05,
        (40.0, "rough"): 0.05,
    }
    runs = _scene_runs(scenes).assign(**{"material.sphere_diameter": 1e-4})
    runs["floor_slip"] = np.where(runs["scene"] == "smooth", 2e-4, 2e-5)
    # a 30 D rough bed like the 40 D one but for beds of +/- 0.02: it can be told from neither
    noisy = runs[(runs["bed_length"] == 40.0) & (runs["scene"] == "rough")]
    noisy = noisy.assign(bed_length=30.0)
    noisy["phi_s"] += 0.02 * np.random.default_rng(3).standard_normal(len(noisy))
    # a dam measured at one length only, short of the study's longest, dearer
    dam = runs[(runs["bed_length"] == 20.0) & (runs["scene"] == "rough")]
    dam = dam.assign(scene="dam", wall_seconds=3 * dam["wall_seconds"])
    runs = pd.concat([runs, noisy, dam], ignore_index=True)
    decision = scene_decision(runs).set_index(["bed_length", "scene"])
    assert decision.loc[(20.0, "dam"), "holds"] and not decision.loc[(20.0, "dam"), "differs"]
    assert not decision.loc[(20.0, "dam"), "converged"]
    # and were it the cheapest scene of all
    on_dam = runs["scene"] == "dam"
    cheap_dam = runs.assign(wall_seconds=runs["wall_seconds"].where(~on_dam, 0.1))
    assert (
        scene_decision(cheap_dam).set_index(["bed_length", "scene"]).loc[(20.0, "rough"), "chosen"]
    )
    assert decision["chosen"].sum() == 1 and decision.loc[(20.0, "rough"), "chosen"]
    assert decision.loc[(20.0, "smooth"), "converged"]
    assert not decision.loc[(20.0, "smooth"), "holds"]
    assert decision.loc[(20.0, "smooth"), "floor_slip_max"] == pytest.approx(2.0)
    assert not decision.loc[(10.0, "rough"), "converged"]
    assert decision.loc[(10.0, "rough"), "differs"]
    assert not decision.loc[(20.0, "rough"), "differs"]
    assert not decision.loc[(30.0, "rough"), "converged"]
    assert not decision.loc[(30.0, "rough"), "differs"]
    assert decision.loc[(40.0, "rough"), "qualifies"]
    assert (decision["beds"] == 3).all()
    # one bed's runs of the two blades: 10 D x 2 ranks each
    assert decision.loc[(10.0, "rough"), "core_seconds"] == pytest.approx(
        2 * 10.0 * runs["n_s"].nunique()
    )
    unmeasured = runs.copy()
    unmeasured.loc[unmeasured.index[unmeasured["bed_length"] == 30.0][0], "floor_slip"] = np.nan
    assert (
        not scene_decision(unmeasured)
        .set_index(["bed_length", "scene"])
        .loc[(30.0, "rough"), "holds"]
    )
    sliding = scene_decision(runs.assign(floor_slip=2e-4))
    assert not sliding["qualifies"].any() and not sliding["chosen"].any()
    assert not sliding["provisional"].any()
    # the beds a side to show a scene converged: a few for the quiet 20 D bed
    # (more at the spreads' upper bounds); none for the noisy 30 D bed, one
    # of whose blades is 0.009 off (over 1000 beds), nor for the 10 D bed
    # whose lead is 0.09 off, nor for the longest bed
    beds = decision["beds_to_converge"]
    assert 2 <= beds[(20.0, "rough")] < decision.loc[(20.0, "rough"), "beds_to_converge_upper"]
    assert beds[[(10.0, "rough"), (30.0, "rough"), (40.0, "rough")]].isna().all()
    assert decision["provisional"].sum() == 1 and decision.loc[(20.0, "rough"), "provisional"]
    # a blade run on the 20 D rough beds alone (no 40 D answer to compare)
    # leaves the rule as it was: not in the beds, the cost or the comparisons
    wide = runs[(runs["bed_length"] == 20.0) & (runs["scene"] == "rough")]
    wide = wide[wide["n_s"] == 5.0].assign(a_s=100.0, wall_seconds=50.0, phi_s=0.3)
    with_wide = scene_decision(pd.concat([runs, wide], ignore_index=True))
    pd.testing.assert_frame_equal(with_wide, scene_decision(runs))
    # with one 40 D bed only the longest bed is known to give its own answer:
    # it is chosen; and one bed cannot show even the 10 D bed to differ, so
    # that cheapest bed is the provisional one, with no count of beds yet
    one_bed = runs[~((runs["bed_length"] == 40.0) & (runs["seed"] != runs["seed"].min()))]
    few = scene_decision(one_bed).set_index(["bed_length", "scene"])
    assert few.loc[(40.0, "rough"), "chosen"] and few.loc[(10.0, "rough"), "provisional"]
    assert few.xs("rough", level="scene")["beds_to_converge"].isna().all()


def test_the_scene_figure_draws_each_scene_s_slip_in_d_against_the_0_5_d_bound():
    """Runs in metres with D = 1e-4 m: the smooth floor's bottom layer slid
    3 D, the rough base's 0.2 D; the figure's slip row says so in D, beside
    the issue's bound."""
    from powderbed.analysis.bed import SLIP_BOUND
    from powderbed.figures.scene_study import scene_study_figure

    runs = _scene_runs({(20.0, "smooth"): 0.05, (20.0, "rough"): 0.05, (10.0, "rough"): 0.05})
    runs["floor_slip"] = np.where(runs["scene"] == "smooth", 3e-4, 2e-5)
    fig = scene_study_figure(scene_study_table(runs), diameter=1e-4)
    axes = np.array(fig.axes).reshape(4, 2)
    for column, slip in ((0, 3.0), (1, 0.2)):
        ax = axes[2][column]
        drawn = [line.get_ydata() for line in ax.get_lines() if len(line.get_xdata()) > 0]
        blades = [y for y in drawn if not np.allclose(y, SLIP_BOUND)]
        assert blades and all(np.allclose(y, slip) for y in blades)
        assert any(np.allclose(y, SLIP_BOUND) for y in drawn)
    assert [ax.get_title() for ax in axes[0]] == [
        "smooth, V = 0.1 m/s",
        "rough, V = 0.1 m/s",
    ]


def test_the_scene_figure_keeps_a_blade_s_colour_in_a_scene_that_ran_fewer_blades():
    """The smooth floor ran only the straight edge, the rough base three
    blades too: the straight edge's colour is the same in both columns, and
    the first column's legend names all four."""
    from matplotlib.colors import to_hex

    from powderbed.figures.scene_study import scene_study_figure

    runs = _scene_runs({(20.0, "smooth"): 0.05, (20.0, "rough"): 0.05, (10.0, "rough"): 0.05})
    runs = runs[(runs["scene"] == "rough") | np.isinf(runs["n_s"])].assign(floor_slip=2e-5)
    fig = scene_study_figure(scene_study_table(runs), diameter=1e-4)
    axes = np.array(fig.axes).reshape(4, 2)

    def colours(ax) -> dict:
        return {
            c.get_label(): to_hex(c.lines[0].get_color())
            for c in ax.containers
            if c.get_label().startswith(("straight", "$n_s$"))
        }

    smooth, rough = colours(axes[0][0]), colours(axes[0][1])
    assert set(smooth) == {"straight edge 2 D"} and len(rough) == 4
    assert smooth["straight edge 2 D"] == rough["straight edge 2 D"]
    # the legend, in the first column (the smooth floor's), names every blade in its colour
    legend = axes[0][0].get_legend()
    named = {
        t.get_text(): to_hex(h.get_color()) for t, h in zip(legend.texts, legend.legend_handles)
    }
    assert named == rough


def test_fig6_shows_one_panel_for_a_sweep_of_n_s_and_the_papers_panels_for_its_grid(tmp_path):
    from PIL import Image

    from powderbed.figures.blade_sweep import fig6_layout, plot_blade_sweep

    one_axis = _sweep_table(0.02, 0.01)
    grid = pd.concat(
        [one_axis, one_axis[one_axis["n_s"] == 2.0].assign(a_s=25.0, b_s=25.0)], ignore_index=True
    )
    assert fig6_layout(blade_summary(one_axis, objective="phi_s")) == "n_s"
    assert fig6_layout(blade_summary(grid, objective="phi_s")) == "paper"
    widths = {}
    for name, table in (("one", one_axis), ("grid", grid)):
        plot_blade_sweep(table, tmp_path / f"{name}.png", "phi_s")
        widths[name] = Image.open(tmp_path / f"{name}.png").size[0]
    # one panel; the grid's: a panel for its n_s of two blades, then phi_s against n_s
    assert widths["one"] == 750 and widths["grid"] == 780


def _hidden_sweep(lead: dict, beds: int, rng) -> pd.DataFrame:
    """Blades n_s = 1..k and the straight edge on the same `beds`: blade n_s
    lies `lead[n_s]` above the straight edge; a bed effect of 0.02 and run
    noise of 0.01."""
    rows = []
    for seed in range(1, beds + 1):
        bed = 0.02 * rng.standard_normal()
        for n_s, above in [*lead.items(), (np.inf, 0.0)]:
            a_s = 1.0 if np.isinf(n_s) else 10.0
            rows.append(_run(seed, n_s, a_s, 0.5 + above + bed + 0.01 * rng.standard_normal()))
    return pd.DataFrame(rows)


def test_a_hidden_difference_is_resolved_and_its_equal_neighbours_are_not():
    """Eight blades on five beds, one 0.05 above the straight edge, the rest
    level with it: after Holm only that one is resolved, and every joint
    interval holds its blade's true difference."""
    lead = {float(n): 0.0 for n in range(1, 9)} | {5.0: 0.05}
    summary = blade_summary(_hidden_sweep(lead, 5, np.random.default_rng(8)), objective="phi_s")
    sweep = summary[~summary["straight_edge"]].set_index("n_s")
    assert list(sweep.index[sweep["vs_straight_edge_resolved"]]) == [5.0]
    truth = pd.Series(lead)
    assert (sweep["vs_straight_edge_joint_lo"] <= truth).all()
    assert (sweep["vs_straight_edge_joint_hi"] >= truth).all()
    # the joint interval is wider than the single one
    single = sweep["vs_straight_edge_hi"] - sweep["vs_straight_edge_lo"]
    joint = sweep["vs_straight_edge_joint_hi"] - sweep["vs_straight_edge_joint_lo"]
    assert (joint > single).all()


def test_holm_keeps_a_null_sweep_s_false_alarms_to_five_percent():
    """2,000 sweeps of ten blades no different from the straight edge, on
    three beds each (paired t-tests): unadjusted, some blade beats the
    straight edge at 5 % in about 40 % of them; after Holm in at most 5 %."""
    rng = np.random.default_rng(11)
    sweeps, blades, beds = 2000, 10, 3
    d = rng.standard_normal((sweeps, blades, beds))
    t = d.mean(axis=2) / (d.std(axis=2, ddof=1) / np.sqrt(beds))
    p = 2 * stats.t.sf(np.abs(t), beds - 1)
    unadjusted = (p < 0.05).any(axis=1).mean()
    adjusted = np.mean([(holm(row) < 0.05).any() for row in p])
    assert unadjusted > 0.3
    assert adjusted <= 0.05 + 3 * np.sqrt(0.05 * 0.95 / sweeps)


def test_the_upper_bound_of_a_three_bed_spread_covers_the_true_spread_95_percent_of_the_time():
    rng = np.random.default_rng(12)
    samples = rng.standard_normal((20_000, 3))
    # the bound is the measured sd times a factor of n alone
    bounds = samples.std(axis=1, ddof=1) * upper_sd(1.0, 3)
    assert upper_sd(0.02, 3) == pytest.approx(0.02 * upper_sd(1.0, 3))
    assert np.mean(bounds >= 1.0) == pytest.approx(0.95, abs=0.01)
    # the beds a half-width of 0.01 needs at sd 0.02, and at its three-bed upper bound
    assert beds_needed(0.02) == 18.0
    assert beds_needed(upper_sd(0.02, 3)) > 4 * beds_needed(0.02)
