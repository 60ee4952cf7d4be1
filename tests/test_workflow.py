"""The Snakemake workflow end to end: a tiny run on LAMMPS, its tables and
report, and that editing the config re-runs only what depends on the edit.
(What needs no finished run is in tests/test_workflow_plans.py.)"""

import copy
import json
import os
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from powderbed.config import blade_runs
from powderbed.cost import predicted_runs, throughputs
from tests.conftest import ROOT, TEST_CONFIG
from tests.workflow_run import ROD_RUNS, ROD_SEEDS, planned_jobs, snakemake

pytestmark = pytest.mark.slow  # every test runs Snakemake, most of them LAMMPS


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """The tiny test config run to completion, once for the module."""
    workdir = tmp_path_factory.mktemp("e2e")
    proc = snakemake(workdir, TEST_CONFIG, "--cores", "2")
    assert proc.returncode == 0, proc.stderr[-5000:]
    return workdir


def test_tiny_pipeline_runs_end_to_end(finished):
    table = pd.read_parquet(finished / "results/tables/spreading.parquet")
    rods = table[table["mix"] == "rods"]
    assert sorted(rods["n_s"]) == sorted(list(blade_runs(TEST_CONFIG)["n_s"]) * len(ROD_SEEDS))
    # every blade, the straight edge too, on every bed
    beds = rods.groupby(["n_s", "a_s", "b_s", "velocity"])["seed"].apply(sorted)
    assert all(seeds == sorted(ROD_SEEDS) for seeds in beds)
    assert np.isinf(rods["n_s"]).sum() == len(ROD_SEEDS)
    summary = pd.read_csv(finished / "results/tables/blade_summary.csv")
    assert (
        len(summary) == len(blade_runs(TEST_CONFIG)) and (summary["runs"] == len(ROD_SEEDS)).all()
    )
    best = json.loads((finished / "results/tables/optimum.json").read_text())
    # every bed ran the best blade (by the objective); a bed whose layer did
    # not hold the objective is not a replicate of it, and is named with why
    objective = TEST_CONFIG["analysis"]["objective"]
    assert best["objective"] == objective and objective in best and "phi_s" in best
    assert best["runs"] == len(ROD_SEEDS) and "distinguishable_from_runner_up" in best
    named = [part for part in best[f"missing_{objective}"].split("; ") if part]
    assert best["replicates"] >= 1 and best["replicates"] + len(named) == len(ROD_SEEDS)
    assert best["straight_edge"]["thickness"] == TEST_CONFIG["blade"]["straight_edge_thickness"]
    # a physical solid fraction (the tiny layers are thin, so low); a layer
    # too thin to hold a whole body below its surface has none (NaN): the
    # tiny scene's 3 D gap measures 0-4 rods a run
    assert rods["phi_s"].notna().any()
    phi = table["phi_s"].dropna()
    assert ((phi > 0) & (phi < 0.74)).all()
    # every poured body is in the final dump, resting or in flight
    assert (table["n_bodies"] <= table["n_bodies_total"]).all()
    assert (table["n_bodies_total"] + table["n_airborne"] == table["bed_bodies_poured"]).all()
    assert (table["epsilon"] > 0).all()
    assert (finished / "results/tables/spreading.csv").exists()
    tables = (finished / "results/tables/readme_tables.md").read_text()
    assert "## Rod sweep" in tables and "## Roller against the optimised blade" in tables
    assert (finished / "results/figures/fig06_blade_sweep.png").stat().st_size > 10_000
    for run_dir in table["run_dir"]:
        assert (finished / run_dir / "final.dump").exists()
        assert "Loop time" in (finished / run_dir / "log.lammps").read_text()


def test_every_run_and_bed_has_a_picture_that_shows_something(finished):
    from PIL import Image

    table = pd.read_parquet(finished / "results/tables/spreading.parquet")
    beds = {str(Path(*Path(d).parts[:4])) for d in table["run_dir"]}  # results/spreading/mix/seedN
    pictures = [Path(d) / "snapshot.png" for d in table["run_dir"]]
    pictures += [Path(b.replace("spreading", "beds")) / "bed.png" for b in beds]
    assert len(pictures) == len(table) + len(ROD_SEEDS) + len(TEST_CONFIG["grain_study"]["seeds"])
    for picture in pictures:
        image = np.asarray(Image.open(finished / picture).convert("L"), dtype=float)
        # 6 inches at 110 dpi, as wide as the bed needs
        assert image.shape[0] == 660 and 400 <= image.shape[1] <= 1760, picture
        # spheres, the box and the surface: far from a blank page
        assert (image < 200).mean() > 0.05 and image.std() > 20, picture
    # the sweep's blades, a row each
    gallery = Image.open(finished / "results/figures/sweep_gallery.png")
    assert gallery.size[1] > len(blade_runs(TEST_CONFIG)) * 100


def test_grain_study_keeps_every_replicate_of_both_spreaders(finished):
    table = pd.read_parquet(finished / "results/tables/spreading.parquet")
    grains = table[table["mix"] == "grains"]
    study = TEST_CONFIG["grain_study"]
    points = grains.groupby(["spreader", "velocity"])["seed"].apply(sorted)
    assert len(points) == 2 * len(study["velocities"])
    assert all(seeds == sorted(study["seeds"]) for seeds in points)
    assert (finished / "results/figures/fig11_roller_vs_blade.png").stat().st_size > 10_000
    # the optimised blade, scaled to the short bed
    blade = grains[grains["spreader"] == "blade"]
    scale = study["domain"]["bed_length"] / 400.0
    assert blade["a_s"].eq(study["blade"]["a_s"] * scale).all()
    # LAMMPS moved each spreader by V t over its pass, then held it still
    # through the settle that the run's steps include
    settle = study["spreading"]["settle_time"]
    assert settle > 0
    assert (
        grains["steps"] * grains["timestep"] - grains["duration"] - settle
    ).abs().max() < 2 * grains["timestep"].max()
    expected = grains["velocity"] * grains["duration"]
    assert (grains["spreader_travel"] / expected).between(0.999, 1.001).all()
    # and LAMMPS saw it stand still: the blade's atoms, and the roller's
    # contacts where anything touched it during the hold
    d = TEST_CONFIG["material"]["sphere_diameter"]
    assert (blade["spreader_hold_drift"] == 0.0).all()
    roller = grains[grains["spreader"] == "roller"].dropna(subset=["spreader_held_y"])
    assert (roller["spreader_hold_drift"] < 1e-6 * d).all()
    held = roller["spreader_start_y"] + roller["spreader_travel"]
    assert ((roller["spreader_held_y"] - held).abs() < 1e-6 * d).all()


def test_jamming_study_tabulates_every_run_and_brackets_phi_c(finished):
    curves = pd.read_parquet(finished / "results/tables/flow_curves.parquet")
    shear = TEST_CONFIG["shear"]
    assert len(curves) == len(shear["volume_fractions"]) * len(shear["shear_rates"])
    assert sorted(curves["phi"].unique()) == sorted(shear["volume_fractions"])
    assert (curves["pressure_star"] > 0).all() and (curves["pressure_star_error"] >= 0).all()
    # the averaging window lies within the shear run and holds samples
    assert (curves["steady_from_strain"] >= 0).all()
    assert (curves["steady_to_strain"] <= shear["strain"] + 1e-9).all()
    assert (curves["n_samples"] >= 0.5 * shear["strain"] / shear["sample_strain"]).all()
    phi_c = json.loads((finished / "results/tables/phi_c.json").read_text())
    assert {"criterion", "bracket", "slopes", "phi_c"} <= set(phi_c)
    assert (finished / "results/tables/flow_curves.csv").exists()
    assert (finished / "results/figures/fig05_flow_curves.png").stat().st_size > 10_000


def test_new_shear_rate_runs_only_the_new_shear_flows(finished):
    config = copy.deepcopy(TEST_CONFIG)
    config["shear"]["shear_rates"].append(4000.0)
    n_phi = len(TEST_CONFIG["shear"]["volume_fractions"])
    assert planned_jobs(finished, config) == {
        "all": 1,
        "shear_flow": n_phi,
        "shear_stress": n_phi,
        "flow_curves": 1,
        "phi_c": 1,
        "fig05_flow_curves": 1,
        "cost_model": 1,
    }


def test_report_holds_every_figure_with_captions_from_the_config(finished):
    proc = snakemake(finished, TEST_CONFIG, "--report", str(finished / "report.html"))
    assert proc.returncode == 0, proc.stderr[-3000:]
    html = (finished / "report.html").read_text()
    for figure in (
        "fig03_profiles",
        "fig05_flow_curves",
        "fig06_blade_sweep",
        "sweep_gallery",
        "fig08_discretisation",
        "fig09_smoothing",
        "fig10_grains",
        "fig11_roller_vs_blade",
    ):
        assert f"{figure}.png" in html, figure
    # a picture of every run and bed
    assert "snapshot.png" in html and "bed.png" in html
    for table in (
        "spreading.csv",
        "flow_curves.csv",
        "phi_c.json",
        "optimum.json",
        "blade_summary.csv",
        "table2_discretisation.csv",
    ):
        assert table in html, table
    # captions say what was run: counts from this config
    assert f"{TEST_CONFIG['shear']['lattice'] ** 3} rods per run" in html
    assert f"({len(TEST_CONFIG['sweep'])} runs in the config" in html


def test_cost_model_predicts_the_paper_and_grid_configs_and_its_own_run(finished):
    table = pd.read_csv(finished / "results/tables/cost_model.csv")
    assert sorted(table["config"].unique()) == ["grid", "paper", "scene_study"]
    counts = table.groupby("config")["kind"].value_counts()
    # the scene studies at their full extent: the rods' 4 lengths x 3 seeds,
    # a bed for each floor but the dam (it spreads the smooth floor's), and 3
    # blades on each length, floor and seed; the grains' 4 lengths x 2 floors
    # x 3 seeds, a bed, the paper's blade and the roller on each
    study = counts["scene_study"]
    grains = 4 * 2 * 3
    assert study["bed"] == 4 * 3 * 2 + grains
    assert study["spread_blade"] == 4 * 3 * 3 * 3 + grains
    assert study["spread_roller"] == grains
    # the paper config: one rod bed; 48 sweep blades and the straight edge at
    # its one V, and 9 grain-study blade runs
    paper = counts["paper"]
    assert paper["bed"] == 4 and paper["spread_blade"] == 58 and paper["spread_roller"] == 9
    assert paper["shear_flow"] == 60 and paper["total"] == 1
    # the grid: the same 49 blades on each of the default's three rod beds
    grid = table[table["config"] == "grid"]
    assert grid["run"].str.startswith("rods/").sum() == 49 * 3 + 3  # the runs and the beds
    for _, cost in table.groupby("config"):
        runs = cost[cost["kind"] != "total"]
        assert (runs["core_hours"] > 0).all()
        for column in ("core_hours", "core_hours_window_bound"):
            total = cost.loc[cost["kind"] == "total", column].item()
            assert total == pytest.approx(runs[column].sum())
        # the window saves at most on the spreading runs, and something on each
        spread = runs["kind"].str.startswith("spread_")
        saved = runs["core_hours"] - runs["core_hours_window_bound"]
        assert (saved[spread] > 0).all() and (saved[~spread] == 0).all()
    # the model predicts the test config's own runs from their own throughput:
    # each kind's total within 10 % of what they cost
    spreading = pd.read_parquet(finished / "results/tables/spreading.parquet")
    curves = pd.read_parquet(finished / "results/tables/flow_curves.parquet")
    beds = {
        "rods": [
            json.loads((finished / f"results/beds/rods/seed{s}/bed.json").read_text())
            for s in ROD_SEEDS
        ],
        "grains": [
            json.loads((finished / f"results/beds/grains/seed{s}/bed.json").read_text())
            for s in TEST_CONFIG["grain_study"]["seeds"]
        ],
    }
    own = predicted_runs(TEST_CONFIG, beds, throughputs(spreading, curves, beds))
    measured = {
        "spread_blade": spreading.query("spreader == 'blade'"),
        "spread_roller": spreading.query("spreader == 'roller'"),
    }
    for kind, rows in measured.items():
        cost_s = (rows["wall_seconds"] * rows["ranks"]).sum()
        predicted = own.loc[own["kind"] == kind, "core_hours"].sum() * 3600
        assert predicted == pytest.approx(cost_s, rel=0.1), kind
    shear_s = (curves["wall_seconds"] * curves["ranks"]).sum()
    predicted = own.loc[own["kind"] == "shear_flow", "core_hours"].sum() * 3600
    assert predicted == pytest.approx(shear_s, rel=0.1)


def test_nothing_to_do_after_a_finished_run(finished):
    assert planned_jobs(finished, TEST_CONFIG) == {}


def test_new_n_s_adds_one_run_and_keeps_the_bed(finished):
    config = copy.deepcopy(TEST_CONFIG)
    config["sweep"].append({**config["sweep"][-1], "n_s": 3.0})
    assert planned_jobs(finished, config) == {
        "all": 1,
        "spread_blade": len(ROD_SEEDS),
        "analyse_run": len(ROD_SEEDS),
        "snapshot": len(ROD_SEEDS),
        "sweep_gallery": 1,
        "spreading_table": 1,
        "fig03_profiles": 1,
        "blade_summary": 1,
        "readme_tables": 1,
        "optimum": 1,
        "fig06_blade_sweep": 1,
        "fig11_roller_vs_blade": 1,
        "cost_model": 1,
    }


def test_new_measurement_box_reanalyses_without_rerunning_lammps(finished):
    config = copy.deepcopy(TEST_CONFIG)
    config["analysis"]["box"]["y"] = [3.0, 7.0]
    jobs = planned_jobs(finished, config)
    assert jobs.get("analyse_run") == ROD_RUNS
    assert "spread_blade" not in jobs and "rainfall_bed" not in jobs


def test_new_contact_stiffness_rebuilds_the_bed(finished):
    config = copy.deepcopy(TEST_CONFIG)
    config["contact"]["k_n"] = 1600.0
    jobs = planned_jobs(finished, config)
    study = TEST_CONFIG["grain_study"]
    replicates = len(study["seeds"]) * len(study["velocities"])
    assert jobs.get("rainfall_bed") == len(ROD_SEEDS) + len(study["seeds"])
    assert jobs.get("spread_blade") == ROD_RUNS + replicates
    assert jobs.get("spread_roller") == replicates


def test_more_shear_ranks_plan_no_spreading_job(finished):
    """A rule receives the values it uses, not whole sections: the shear
    ranks are no spreading run's input (nor, being resources, the shear's)."""
    config = copy.deepcopy(TEST_CONFIG)
    config["run"]["ranks_shear"] = 2
    assert planned_jobs(finished, config) == {}


def _edited_package(tmp_path: Path, module: str, line: str) -> dict:
    """A copy of the package with `line` (code, not a comment) added to
    `module`, and the environment that imports it instead of the installed one."""
    src = tmp_path / "src"
    shutil.copytree(ROOT / "src/powderbed", src / "powderbed")
    path = src / "powderbed" / module
    path.write_text(path.read_text() + f"\n{line}\n")
    return {**os.environ, "PYTHONPATH": str(src)}


def test_a_comment_in_the_package_re_runs_nothing(finished, tmp_path):
    env = _edited_package(tmp_path, "dem/contact.py", "# a comment only")
    assert planned_jobs(finished, TEST_CONFIG, env) == {}


def test_an_edit_of_the_roughness_re_runs_the_analyses_and_no_dem_run(finished, tmp_path):
    env = _edited_package(tmp_path, "analysis/roughness.py", "EDITED = True")
    jobs = planned_jobs(finished, TEST_CONFIG, env)
    runs = ROD_RUNS + 2 * len(TEST_CONFIG["grain_study"]["seeds"]) * len(
        TEST_CONFIG["grain_study"]["velocities"]
    )
    assert jobs["analyse_run"] == runs
    assert {"spreading_table", "fig06_blade_sweep", "fig11_roller_vs_blade"} <= set(jobs)
    assert not {"rainfall_bed", "spread_blade", "spread_roller", "shear_flow"} & set(jobs)


def test_an_edit_of_the_blade_re_runs_the_blade_runs_and_no_bed(finished, tmp_path):
    env = _edited_package(tmp_path, "spreaders/blade.py", "EDITED = True")
    jobs = planned_jobs(finished, TEST_CONFIG, env)
    study = TEST_CONFIG["grain_study"]
    runs = ROD_RUNS + len(study["seeds"]) * len(study["velocities"])
    assert jobs["spread_blade"] == runs
    assert jobs["analyse_run"] == runs
    assert not {"rainfall_bed", "spread_roller", "shear_flow", "rod_template"} & set(jobs)


def test_tradeoff_target_tabulates_every_setting_against_the_reference(finished):
    """`snakemake tradeoff` on the tiny scene: a row per setting and S_F, the
    reference's costs the unit, twice the timestep half the atom-steps."""
    proc = snakemake(finished, TEST_CONFIG, "--cores", "2", "tradeoff")
    assert proc.returncode == 0, proc.stderr[-4000:]
    table = pd.read_parquet(finished / "results/tables/tradeoff.parquet").set_index("setting")
    tradeoff = TEST_CONFIG["tradeoff"]
    n_settings = 1 + sum(len(v) for v in tradeoff["cheaper"].values())
    assert len(table) == n_settings + len(tradeoff["smoothing"])
    dem = table[table["knob"] != "grains.smoothing"]
    assert dem.loc["reference", "core_seconds_ratio"] == pytest.approx(1.0)
    assert (dem["n_seeds"] == len(tradeoff["seeds"])).all()
    assert dem.loc["contact.timestep_fraction~0.1", "atom_steps_ratio"] < 0.8
    # the measurement box re-analyses the reference run: the same cost
    assert dem.loc["analysis.box.y~3_7", "atom_steps_ratio"] == pytest.approx(1.0)
    # the tiny scene's blade leaves under half a diameter of layer: no rod lies
    # wholly in its measurement box, so its phi_s is NaN (the statistics are
    # tested on a synthetic table in test_tradeoff.py); epsilon is measured
    assert {"phi_s_change", "phi_s_noise", "phi_s_beyond_noise"} <= set(dem.columns)
    assert dem[["epsilon_change", "epsilon_noise"]].notna().all().all()
    msa = table[table["knob"] == "grains.smoothing"].sort_values("value")
    assert (msa["n_spheres"].diff().dropna() < 0).all()
    assert (msa["volume_error"] > 0).all()
    assert (finished / "results/figures/tradeoff.png").stat().st_size > 10_000
