"""The Snakemake workflow without a finished run: config checks end to end,
the paper config's plan, the tables and figures drawn from synthetic runs, a
user's own grains, and what each job asks of a scheduler. (Every bad-config
case is checked in-process in tests/test_config_checks.py.)"""

import copy
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from powderbed.analysis.sweep import MEASURES, replicate_stats
from powderbed.claims import claim_runs, claim_seeds
from powderbed.config import straight_edge
from powderbed.prepare import load_config
from powderbed.scene_study import bed_scene
from tests.conftest import ROOT, TEST_CONFIG, committed_checkpoint
from tests.test_config_checks import edit
from tests.workflow_run import (
    GRID_CONFIG,
    PAPER_CONFIG,
    ROD_RUNS,
    SCENE_STUDY_CONFIG,
    SNAKEMAKE,
    forked,
    job_counts,
    plan,
    planned_jobs,
    snakemake,
)

pytestmark = pytest.mark.slow  # every test runs Snakemake

# the measure the workflow's summaries rank by
OBJECTIVE = TEST_CONFIG["analysis"]["objective"]


@pytest.fixture(scope="module")
def test_config_jobs(tmp_path_factory) -> dict[str, int]:
    """The job counts of the test config's plan of `all`, shared by the tests
    that read it (a dry run is a Snakemake start of seconds)."""
    return planned_jobs(tmp_path_factory.mktemp("plan"), TEST_CONFIG)


@pytest.mark.parametrize(
    "dotted, value, named",
    [
        ("contact.k_nn", 1500.0, "k_nn"),  # misspelt key: the schema
        ("roller.radius", 1.0, "roller.radius"),  # a check across keys: check_config
    ],
)
def test_bad_config_fails_before_any_job_naming_the_key(tmp_path, dotted, value, named):
    """Two of the bad configs of tests/test_config_checks.py end to end: the
    Snakefile prepares its config with that same function."""
    proc = snakemake(tmp_path, edit(TEST_CONFIG, dotted, value), "--dry-run", "--cores", "1")
    assert proc.returncode != 0
    assert named in proc.stderr + proc.stdout
    assert not (tmp_path / "results").exists()


def test_paper_config_validates_and_plans_the_fig6_sweep(tmp_path):
    jobs, outputs = plan(tmp_path, PAPER_CONFIG)
    # its own results root: the default's beds (seed 4242 too) and runs are
    # never its, so neither config resumes or discards the other's checkpoints
    assert PAPER_CONFIG["results"] == "results/paper"
    assert outputs and all(o.startswith("results/paper/") for o in outputs)
    seeds, speeds = 3, 3
    assert jobs["rainfall_bed"] == 1 + seeds
    # the 48 of Fig. 6 and the straight edge at their one V, on one rod bed
    assert jobs["spread_blade"] == 48 + 1 + seeds * speeds
    assert jobs["spread_roller"] == seeds * speeds
    assert jobs["shear_flow"] == 60


def test_grid_config_plans_the_fig6_grid_in_a_results_root_of_its_own(tmp_path):
    jobs, outputs = plan(tmp_path, GRID_CONFIG)
    # the default's rows run at its blade top: its own root, not the default's folders
    assert outputs and all(o.startswith("results/grid/") for o in outputs)
    rod_seeds, grain_seeds, speeds = 3, 3, 3
    assert jobs["rainfall_bed"] == rod_seeds + grain_seeds
    # the 48 of Fig. 6 and the straight edge on each of the default's rod beds
    assert jobs["spread_blade"] == (48 + 1) * rod_seeds + grain_seeds * speeds
    assert jobs["spread_roller"] == grain_seeds * speeds


def test_paper_config_plans_under_the_slurm_profile_with_mpi_ranks(tmp_path):
    """On a machine without SLURM the profile still plans; every DEM job asks
    for its MPI ranks and srun."""
    proc = snakemake(
        tmp_path,
        PAPER_CONFIG,
        "--dry-run",
        "--workflow-profile",
        str(ROOT / "workflow/profiles/slurm"),
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    jobs = proc.stdout.split("\nrule ")[1:]
    dem = [j for j in jobs if j.split(":")[0] in ("rainfall_bed", "spread_blade", "shear_flow")]
    assert len(dem) == 4 + 58 + 60
    assert all("mpi=srun" in j and "tasks=" in j and "runtime=" in j for j in dem)


def test_the_paper_claims_plan_their_ten_spreaders_on_the_study_s_beds_on_slurm_too(tmp_path):
    """The default's `paper_claims`: the scene study's three 24 D rough beds,
    the claims' ten spreaders on each (the scene study's two among them, the
    same folders), claims 1-3's nine on their two further beds, their analyses and
    the claims' table; under the Slurm profile every DEM job on srun with its
    ranks."""
    default = load_config(ROOT / "config/config.yaml")
    claims = default["paper_claims"]
    assert claims["claims"] == ["1", "2", "3", "5a", "5b", "5c"]
    proc = snakemake(
        tmp_path,
        default,
        "--dry-run",
        "--workflow-profile",
        str(ROOT / "workflow/profiles/slurm"),
        "paper_claims",
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    jobs = job_counts(proc.stdout + proc.stderr)
    # claims 1-3's nine blades on their two further beds
    runs = 10 * len(claims["seeds"]) + 9 * 2
    assert len(claim_runs(claims, straight_edge(default))) == runs
    assert jobs["scene_study_bed"] == len(claim_seeds(claims))
    assert jobs["scene_study_spread"] == jobs["scene_study_analyse"] == runs
    assert jobs["paper_claims_table"] == 1
    assert not {"rainfall_bed", "spread_blade", "shear_flow"} & set(jobs)
    assert "paper_claims" not in planned_jobs(tmp_path, default)
    spreads = [j for j in proc.stdout.split("\nrule ")[1:] if j.startswith("scene_study_spread:")]
    assert len(spreads) == runs
    assert all("L24.0/rough/seed10" in j and "mpi=srun" in j and "tasks=" in j for j in spreads)


def test_the_scene_study_config_plans_under_the_slurm_profile_with_mpi_ranks(tmp_path):
    """config/scene_study.yaml's `scene_study`: for the rods a bed for each
    length, seed and floor but the dam (it spreads the smooth floor's
    pours), three blades on each length, floor and seed; for the grains a
    bed, the paper's blade and the roller on each of their lengths, floors
    and seeds; every DEM job on srun with its ranks."""
    proc = snakemake(
        tmp_path,
        SCENE_STUDY_CONFIG,
        "--dry-run",
        "--workflow-profile",
        str(ROOT / "workflow/profiles/slurm"),
        "scene_study",
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    jobs = proc.stdout.split("\nrule ")[1:]
    study = SCENE_STUDY_CONFIG["scene_study"]
    assert 192.0 in study["lengths"] and 96.0 in study["grains"]["lengths"]
    rods = len(study["lengths"]) * len(study["seeds"])
    grains = len(study["grains"]["lengths"]) * len(study["grains"]["seeds"]) * 2

    def of(rule: str, mix: str) -> list[str]:
        return [j for j in jobs if j.startswith(f"{rule}:") and f"mix={mix}," in j]

    assert len(of("scene_study_bed", "rods")) == rods * 2
    assert len(of("scene_study_spread", "rods")) == rods * 3 * 3
    assert len(of("scene_study_bed", "grains")) == grains
    assert len(of("scene_study_spread", "grains")) == grains
    assert len(of("scene_study_roll", "grains")) == grains
    # the paper's blade at every length, not scaled with the bed
    assert all("a_s=100.0, b_s=50.0" in j for j in of("scene_study_spread", "grains"))
    dem = [j for j in jobs if j.split(":")[0] in DEM_RULES]
    assert len(dem) == rods * (2 + 9) + grains * 3
    assert all("mpi=srun" in j and "tasks=4" in j and "runtime=" in j for j in dem)


def test_fig11_is_drawn_from_the_table_alone(tmp_path):
    rng = np.random.default_rng(1)
    rows = [
        {
            "mix": "grains",
            "spreader": s,
            "velocity": v,
            "seed": seed,
            "phi_s": p,
            "epsilon": e,
            OBJECTIVE: p - 0.1,
        }
        for s in ("blade", "roller")
        for v in (0.03, 0.06, 0.09)
        for seed in (1, 2)
        for p, e in [(0.55 + 0.01 * rng.standard_normal(), 0.5 + 0.05 * rng.random())]
    ]
    rows.append({"mix": "rods", "spreader": "blade", "velocity": 0.1, "seed": 1, "phi_s": 0.5})
    table = tmp_path / "results/tables/spreading.parquet"
    table.parent.mkdir(parents=True)
    pd.DataFrame(rows).to_parquet(table)
    figure = "results/figures/fig11_roller_vs_blade.png"
    proc = snakemake(
        tmp_path, TEST_CONFIG, "--cores", "1", figure, "--allowed-rules", "fig11_roller_vs_blade"
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (tmp_path / figure).stat().st_size > 10_000
    assert sorted(p.name for p in (tmp_path / "results").iterdir()) == ["figures", "logs", "tables"]
    stats = replicate_stats(pd.read_parquet(table))
    assert len(stats) == 6 and (stats[("phi_s", "count")] == 2).all()


def test_fig06_and_the_optimum_come_from_the_table_alone(tmp_path):
    """A paper-like sweep (3 x 3 x 5 grid and 3 extra n_s at one blade, two
    seeds) where phi_s peaks at n_s = 5, a_s = 100, b_s = 50."""
    rng = np.random.default_rng(2)
    rows = []
    grid = [
        (n, a, b)
        for a in (10.0, 25.0, 100.0)
        for b in (10.0, 20.0, 50.0)
        for n in (0.5, 1.0, 1.5, 2.0, 5.0)
    ]
    straight_edge = (np.inf, 1.0, 1.0)
    for n, a, b in grid + [(n, 100.0, 50.0) for n in (7.5, 10.0, 15.0)] + [straight_edge]:
        peak = 0.58 - 0.02 * abs(np.log(n / 5.0)) - 0.0005 * (100 - a) - 0.001 * (50 - b)
        if np.isinf(n):
            peak = 0.41
        for seed in (1, 2):
            rows.append(
                {
                    "mix": "rods",
                    "spreader": "blade",
                    "seed": seed,
                    "n_s": n,
                    "a_s": a,
                    "b_s": b,
                    "velocity": 0.03,
                    "epsilon": 0.5,
                    "phi_s": peak + 0.002 * rng.standard_normal(),
                    # the objective ranks; here it peaks where phi_s does
                    OBJECTIVE: peak - 0.05 + 0.002 * rng.standard_normal(),
                }
            )
    table = tmp_path / "results/tables/spreading.parquet"
    table.parent.mkdir(parents=True)
    pd.DataFrame(rows).to_parquet(table)
    targets = ["results/figures/fig06_blade_sweep.png", "results/tables/optimum.json"]
    proc = snakemake(
        tmp_path,
        TEST_CONFIG,
        "--cores",
        "1",
        *targets,
        "--allowed-rules",
        "fig06_blade_sweep",
        "optimum",
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    best = json.loads((tmp_path / targets[1]).read_text())
    assert (best["n_s"], best["a_s"], best["b_s"]) == (5.0, 100.0, 50.0)
    assert best["replicates"] == 2 and best["blades_compared"] == 48
    assert best["straight_edge"]["phi_s"] == pytest.approx(0.41, abs=0.01)
    assert best["straight_edge"]["difference"]["pairing"] == "paired by bed"
    # adjusted for the 48 blades compared: wider than the single interval
    single, joint = (
        best["straight_edge"]["difference"]["ci95"],
        best["straight_edge"]["difference_joint_ci95"],
    )
    assert joint[0] < single[0] and joint[1] > single[1]
    assert best["straight_edge"]["holm_p"] is not None
    assert (tmp_path / targets[0]).stat().st_size > 20_000


def test_the_scene_study_plans_every_blade_on_every_length_and_scene(tmp_path, test_config_jobs):
    study = TEST_CONFIG["scene_study"]
    # the dam spreads the smooth floor's beds: two pours a length and seed
    assert list(study["scenes"]) == ["smooth", "rough", "dam"]
    beds = len(study["lengths"]) * 2 * len(study["seeds"])
    runs = len(study["lengths"]) * 3 * len(study["seeds"])
    runs *= (len(study["blades"]) + 1) * len(study["velocities"])
    jobs = planned_jobs(tmp_path, TEST_CONFIG, targets=("scene_study_rods",))
    assert jobs["scene_study_bed"] == beds and jobs["scene_study_spread"] == runs
    assert jobs["scene_study_analyse"] == runs and jobs["scene_study_table"] == 1
    assert not {"rainfall_bed", "spread_blade", "shear_flow"} & set(jobs)
    assert not any(rule.startswith("scene_study") for rule in test_config_jobs)


def test_the_grain_scene_study_plans_the_paper_s_blade_and_the_roller_on_every_grain_bed(tmp_path):
    study = TEST_CONFIG["scene_study"]["grains"]
    scenes = len(study["lengths"]) * len(study["scenes"]) * len(study["seeds"])
    jobs = planned_jobs(tmp_path, TEST_CONFIG, targets=("scene_study_grains",))
    assert jobs["scene_study_bed"] == scenes
    assert jobs["scene_study_spread"] == jobs["scene_study_roll"] == scenes
    assert jobs["scene_study_analyse"] == 2 * scenes and jobs["scene_study_table"] == 1
    # grain beds: the grains' templates are made first, the rods' not
    assert jobs["grain_msa"] == len(TEST_CONFIG["grains"]["sizes"])
    assert "rod_template" not in jobs and "rainfall_bed" not in jobs
    both = planned_jobs(tmp_path, TEST_CONFIG, targets=("scene_study",))
    assert both["scene_study_table"] == 2


# what scene_study_table reads of an analysed run besides its measures
RUN_TABLE_FIELDS = {"ranks": 1, "box": [], "type_volumes": {}, "type_union_volumes": {}}


def grain_study_runs(root: Path, config: dict, lead: dict, slip: dict) -> None:
    """Synthetic analysed runs in every folder the grain scene study plans:
    the blade's phi_s over the roller's by `lead[length]`, a bed's spread of
    0.02 shared by its two runs, the bottom layer slid `slip[scene]` m."""
    study = config["scene_study"]["grains"]
    rng = np.random.default_rng(11)
    v = float(config["scene_study"]["velocities"][0])
    blade = {k: float(x) for k, x in config["grain_study"]["blade"].items()}
    blade_run = "blade/n_s~{n_s}/a_s~{a_s}/b_s~{b_s}".format(**blade)
    for length in study["lengths"]:
        for scene in study["scenes"]:
            for seed in study["seeds"]:
                bed = 0.02 * rng.standard_normal()
                for run, spreader, gain in (
                    (blade_run, "blade", lead[length]),
                    ("roller", "roller", 0.0),
                ):
                    folder = (
                        root / f"results/scene_study/grains/L{float(length)}/{scene}/seed{seed}"
                    )
                    folder = folder / run / f"velocity~{v}"
                    folder.mkdir(parents=True)
                    phi = 0.40 + bed + gain + 0.001 * rng.standard_normal()
                    shape = blade if spreader == "blade" else {}
                    metrics = {
                        "mix": "grains",
                        "spreader": spreader,
                        "bed_length": float(length),
                        "scene": scene,
                        "bed_scene": scene,
                        "seed": seed,
                        **shape,
                        "velocity": v,
                        "phi_s": phi,
                        "epsilon": 0.5,
                        "layer_solid_height": 2e-4,
                        "floor_slip": slip[scene],
                        "material.sphere_diameter": config["material"]["sphere_diameter"],
                        "n_bodies": 20,
                        "wall_seconds": 10.0 * length,
                        **RUN_TABLE_FIELDS,
                    }
                    (folder / "metrics.json").write_text(json.dumps(metrics))


def test_the_grain_scene_tables_compare_blade_with_roller_and_choose_a_scene(tmp_path):
    """The blade's lead over the roller is 0.05 on the short grain beds and
    0 on the long ones, on both floors; the smooth floor slides its layer
    1 D, the rough base 0.1 D: the long rough bed is chosen, and the tables
    say the short beds' lead, the long beds' null, by bed."""
    study = TEST_CONFIG["scene_study"]["grains"]
    short, long_ = study["lengths"]
    d = TEST_CONFIG["material"]["sphere_diameter"]
    grain_study_runs(
        tmp_path, TEST_CONFIG, {short: 0.05, long_: 0.0}, {"smooth": 1.0 * d, "rough": 0.1 * d}
    )
    rules = ("scene_study_table", "scene_study_figure", "scene_study_grains")
    proc = snakemake(
        tmp_path, TEST_CONFIG, "--cores", "1", "scene_study_grains", "--allowed-rules", *rules
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    table = pd.read_csv(tmp_path / "results/tables/scene_study_grains.csv")
    assert set(table["spreader"]) == {"blade", "roller"}
    blade = table[table["spreader"] == "blade"].set_index(["scene", "bed_length"])
    for scene in study["scenes"]:
        assert blade.loc[(scene, short), "phi_s_vs_roller"] == pytest.approx(0.05, abs=0.005)
        assert blade.loc[(scene, short), "phi_s_vs_roller_lo"] > 0  # resolved, paired by bed
        lo, hi = blade.loc[(scene, long_), ["phi_s_vs_roller_lo", "phi_s_vs_roller_hi"]]
        assert lo < 0 < hi  # the null is not
    compared = pd.read_csv(tmp_path / "results/tables/scene_study_grains_vs_reference.csv")
    assert set(zip(compared["scene"], compared["bed_length"], compared["spreader"])) == {
        (f, x, s)
        for f, x in [("smooth", short), ("rough", short), ("rough", long_)]
        for s in ("blade", "roller")
    }
    decision = pd.read_csv(tmp_path / "results/tables/scene_study_grains_decision.csv")
    chosen = decision[decision["chosen"]]
    assert list(zip(chosen["bed_length"], chosen["scene"])) == [(long_, "rough")]
    assert (tmp_path / "results/figures/scene_study_grains.png").stat().st_size > 10_000


def test_the_scene_tables_and_figure_come_from_the_runs_alone(tmp_path):
    """Synthetic analysed runs in every folder the study plans: the blade's
    lead over the straight edge shrinks from 0.1 on the short beds to 0.04
    on the long ones, on every floor; the long rough beds repeat the long
    smooth ones (the reference) but for their noise."""
    study = TEST_CONFIG["scene_study"]
    rng = np.random.default_rng(5)
    blades = [*study["blades"], {"n_s": "inf", "a_s": 0.5, "b_s": 0.5}]
    for length, lead in zip(study["lengths"], (0.1, 0.04)):
        for scene in study["scenes"]:
            for seed in study["seeds"]:
                bed = 0.02 * rng.standard_normal()
                for blade in blades:
                    for v in study["velocities"]:
                        edge = blade["n_s"] == "inf"
                        shape = {k: float(blade[k]) for k in ("n_s", "a_s", "b_s")}
                        folder = tmp_path / (
                            f"results/scene_study/rods/L{float(length)}/{scene}/seed{seed}/blade/"
                            f"n_s~{shape['n_s']}/a_s~{shape['a_s']}/b_s~{shape['b_s']}"
                            f"/velocity~{float(v)}"
                        )
                        folder.mkdir(parents=True)
                        phi = 0.45 + bed + (0.0 if edge else lead) + 0.001 * rng.standard_normal()
                        metrics = {
                            "mix": "rods",
                            "bed_length": float(length),
                            "scene": scene,
                            "bed_scene": bed_scene(TEST_CONFIG, float(length), scene),
                            "seed": seed,
                            **shape,
                            "velocity": float(v),
                            "phi_s": phi,
                            "epsilon": 0.7,
                            "phi_layer_gap": 0.8 * phi,
                            "phi_layer_surface": phi,
                            "layer_solid_height": 2e-4 * phi,
                            "floor_slip": 0.0 if scene == "rough" else 1e-4,
                            "material.sphere_diameter": TEST_CONFIG["material"]["sphere_diameter"],
                            "n_bodies": 40,
                            "n_bodies_layer": 120,
                            "wall_seconds": 10.0 * length,
                            **RUN_TABLE_FIELDS,
                        }
                        (folder / "metrics.json").write_text(json.dumps(metrics))
    rules = ("scene_study_table", "scene_study_figure", "scene_study_rods")
    proc = snakemake(
        tmp_path, TEST_CONFIG, "--cores", "1", "scene_study_rods", "--allowed-rules", *rules
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    table = pd.read_csv(tmp_path / "results/tables/scene_study_rods.csv")
    blade = table[table["n_s"] == study["blades"][0]["n_s"]].set_index(["scene", "bed_length"])
    for scene in study["scenes"]:
        lead = blade.loc[scene, "vs_straight_edge"].to_numpy()
        assert lead == pytest.approx([0.1, 0.04], abs=0.005)
    assert (blade["vs_straight_edge_pairing"] == "paired by bed").all()
    assert blade.loc[("smooth", 10.0), "floor_slip_mean"] == pytest.approx(1e-4)
    assert blade.loc[("rough", 20.0), "core_seconds_mean"] == pytest.approx(200.0)
    compared = pd.read_csv(tmp_path / "results/tables/scene_study_rods_vs_reference.csv")
    scenes = set(zip(compared["bed_length"], compared["scene"]))
    assert scenes == {
        (10.0, "smooth"),
        (20.0, "dam"),
        (10.0, "dam"),
        (10.0, "rough"),
        (20.0, "rough"),
    }
    long_rough = compared[(compared["bed_length"] == 20.0) & (compared["scene"] == "rough")]
    # different pours of the same scene: the interval holds 0 and spans the beds' spread
    assert (long_rough["phi_s_vs_reference_lo"] < 0).all()
    assert (long_rough["phi_s_vs_reference_hi"] > 0).all()
    assert (tmp_path / "results/figures/scene_study_rods.png").stat().st_size > 10_000
    # the smooth floor slides its layer 1e-4 m, and the dam on it here; on the rough base the short
    # bed's lead (0.1) is not the long bed's (0.04): the long rough bed is chosen
    decision = pd.read_csv(tmp_path / "results/tables/scene_study_rods_decision.csv")
    chosen = decision[decision["chosen"]]
    assert list(zip(chosen["bed_length"], chosen["scene"])) == [(20.0, "rough")]
    # the dam spreads the smooth floor's pours: its runs pair with theirs bed by bed
    same_pours = pd.read_csv(tmp_path / "results/tables/scene_study_rods_same_pours.csv")
    assert set(zip(same_pours["bed_length"], same_pours["scene"], same_pours["on_pours_of"])) == {
        (10.0, "dam", "smooth"),
        (20.0, "dam", "smooth"),
    }
    assert (same_pours["pairs"] == len(study["seeds"])).all()
    # one V in the study: the speed table is its header alone
    speed = pd.read_csv(tmp_path / "results/tables/scene_study_rods_speed.csv")
    assert speed.empty and "against_velocity" in speed.columns


def test_sweep_paths_are_stable_for_float_values(tmp_path):
    """1 and 1.0 name the same run; 0.5 and 7.5 keep their digits."""
    config = copy.deepcopy(TEST_CONFIG)
    config["sweep"] = [{"n_s": n, "a_s": 4, "b_s": 4.0, "velocity": 0.25} for n in (0.5, 1, 7.5)]
    proc = snakemake(tmp_path, config, "--dry-run", "--cores", "1")
    assert proc.returncode == 0, proc.stderr[-3000:]
    for n_s in ("0.5", "1.0", "7.5"):
        assert f"blade/n_s~{n_s}/a_s~4.0/b_s~4.0/velocity~0.25/final.dump" in proc.stdout


def _scratch_workflow(tmp_path: Path) -> Path:
    """A copy of the workflow, so a test can put a user's inputs in its resources/."""
    copy_root = tmp_path / "workflow_copy"
    copy_root.mkdir()
    for part in ("Snakefile", "workflow", "config", "resources"):
        source = ROOT / part
        if source.is_dir():
            shutil.copytree(source, copy_root / part)
        else:
            shutil.copy(source, copy_root / part)
    return copy_root


def test_a_users_stl_and_height_map_go_through_the_grain_chain(tmp_path):
    import trimesh

    root = _scratch_workflow(tmp_path)
    capsule = trimesh.creation.capsule(height=1.0, radius=0.5, count=[32, 32])
    capsule.apply_scale(1e-4)
    (root / "resources/stl").mkdir(exist_ok=True)
    capsule.export(root / "resources/stl/mine.stl")
    # a hemisphere of radius 50 um on the substrate, pixels 1 um apart
    y, x = np.mgrid[0:121, 0:121] - 60.0
    (root / "resources/depth").mkdir()
    np.save(root / "resources/depth/dome.npy", np.sqrt(np.clip(2500.0 - x**2 - y**2, 0.0, None)))
    config = copy.deepcopy(TEST_CONFIG)
    config["grains"]["sizes"] = {"mine": 2e-4, "dome": 1e-4}
    work = tmp_path / "run"
    work.mkdir()
    targets = ["results/templates/grain_mine.mol", "results/templates/grain_dome.mol"]
    snakefile = ["--snakefile", str(root / "Snakefile")]

    def run(*args):
        path = work / "config.yaml"
        path.write_text(yaml.safe_dump(config))
        return forked(
            [*SNAKEMAKE, *snakefile, "--directory", str(work), "--configfile", str(path), *args],
            cwd=root,
        )

    # the height map's scale is missing: refused before any job, naming the key
    refused = run("--cores", "1", *targets)
    assert refused.returncode != 0 and "grains.depth_maps.dome" in refused.stdout + refused.stderr
    assert not (work / "results/grains").exists()
    config["grains"]["depth_maps"] = {"dome": {"pixel_size": 1e-6, "height_scale": 1e-6}}
    done = run("--cores", "1", *targets)
    assert done.returncode == 0, done.stderr[-3000:]
    msa = {
        name: next(
            s
            for s in json.loads((work / f"results/grains/{name}/msa.json").read_text())
            if s["smoothing"] == config["grains"]["smoothing"]
        )
        for name in ("mine", "dome")
    }
    # each template has its input's volume to the discretisation error (20 cells a side)
    assert msa["mine"]["volume"] == pytest.approx(capsule.volume, rel=0.05)
    assert msa["dome"]["volume"] == pytest.approx(2 / 3 * np.pi * (50e-6) ** 3, rel=0.05)
    # the user's STL entered the chain as it is: no reconstruction of it
    assert not (work / "results/grains/mine/grain.stl").exists()
    assert (work / "results/grains/dome/grain.stl").exists()


def test_another_config_s_checkpoint_survives_a_run_and_goes_only_when_asked(tmp_path):
    """A run this config does not make (a blade it does not sweep: another
    config's, killed) keeps its checkpoint through a workflow run of this
    config; `powderbed checkpoints` lists it and removes it only when named."""
    other = tmp_path / "results/spreading/rods/seed4242/blade/n_s~9.0/a_s~4.0/b_s~4.0/velocity~0.25"
    committed_checkpoint(other / "checkpoint", 100, "k", size=2_000_000)
    done = snakemake(tmp_path, TEST_CONFIG, "--cores", "1", "results/figures/fig03_profiles.png")
    assert done.returncode == 0, done.stderr[-3000:]
    assert (other / "checkpoint/step100.restart").exists()
    assert "kept 1 checkpoint folders of runs this config does not make (2.0 MB)" in (
        done.stdout + done.stderr
    )

    def checkpoints(*args):
        proc = subprocess.run(
            [sys.executable, "-m", "powderbed", "checkpoints", *args],
            cwd=tmp_path,
            capture_output=True,
            text=True,
        )
        assert proc.returncode == 0, proc.stderr
        return proc.stdout

    folder = other.relative_to(tmp_path) / "checkpoint"
    assert f"{folder}  2.0 MB  resumes from step 100" in checkpoints()
    assert f"kept {folder} (2.0 MB): its run resumes from step 100" in checkpoints("--remove")
    assert (other / "checkpoint").exists()
    assert f"removed {folder} (2.0 MB)" in checkpoints("--remove", str(other.relative_to(tmp_path)))
    assert not (other / "checkpoint").exists()


def test_each_dem_job_requests_the_walltime_the_cost_model_predicts_for_it(tmp_path):
    """With a finished run's throughputs (synthetic here) every bed, spreading
    and shear job, the main job's and the scene study's, asks for twice its
    predicted core-hours over its ranks; without, the fixed fallback."""
    from powderbed.cost import predicted_core_minutes, walltime_minutes

    bed = {
        "mean_body_volume": 8e-13,
        "atoms": 2000,
        "n_bodies": 800,
        "steps": 4e5,
        "timestep": 1e-7,
    }
    kinds = ["bed_rods", "bed_grains", "spread_rods_blade", "spread_grains_blade"]
    rates = {k: 1e5 for k in [*kinds, "spread_grains_roller", "shear"]}
    measured = {"rates": rates, "beds": {"rods": [bed], "grains": [bed]}}
    (tmp_path / "throughputs.json").write_text(json.dumps(measured))
    config = copy.deepcopy(TEST_CONFIG)
    config["run"]["throughputs"] = str(tmp_path / "throughputs.json")
    # as the workflow reads it: the config file's keys are sorted, and the
    # first of the study's floors that share a bed pours it
    config = yaml.safe_load(yaml.safe_dump(config))
    expected = predicted_core_minutes(config, measured)

    def runtimes(config: dict) -> dict[str, tuple[str, int]]:
        plan = snakemake(tmp_path, config, "--dry-run", "--cores", "2", "all", "scene_study")
        assert plan.returncode == 0, plan.stderr[-3000:]
        found = {}
        for job in plan.stdout.split("\nrule ")[1:]:
            rule = job.split(":")[0]
            output = re.search(r"output: (\S+?)(,|\n)", job)
            runtime = re.search(r"runtime=(\d+)", job)
            if output and runtime and rule in DEM_RULES:
                # the cost model names a run below the config's results root
                run = Path(output.group(1)).parent.relative_to(config["results"])
                found[str(run)] = (rule, int(runtime.group(1)))
        return found

    predicted = runtimes(config)
    assert len(predicted) == len(expected)  # every bed, spreading and shear run
    assert any(folder.startswith("scene_study/rods/") for folder in predicted)
    assert any(folder.startswith("scene_study/grains/") for folder in predicted)
    ranks = {
        "rainfall_bed": "ranks_bed",
        "scene_study_bed": "ranks_bed",
        "shear_flow": "ranks_shear",
    }
    for folder, (rule, minutes) in predicted.items():
        threads = config["run"][ranks.get(rule, "ranks_spreading")]
        assert minutes == walltime_minutes(expected[folder], threads), folder
    config["run"]["throughputs"] = None
    assert {minutes for _, minutes in runtimes(config).values()} == {720, 2880, 4320}


DEM_RULES = (
    "rainfall_bed",
    "spread_blade",
    "spread_roller",
    "shear_flow",
    "scene_study_bed",
    "scene_study_spread",
    "scene_study_roll",
)


def test_frames_are_asked_for_by_the_config_and_off_by_default(tmp_path, test_config_jobs):
    """`run.snapshots` > 0 adds a strip per spreading run of the sweep and the
    grain study; 0 (the default) plans none, so the main job does not change."""
    runs = ROD_RUNS + 2 * len(TEST_CONFIG["grain_study"]["seeds"]) * len(
        TEST_CONFIG["grain_study"]["velocities"]
    )
    assert "heap_strip" not in test_config_jobs
    assert planned_jobs(tmp_path, edit(TEST_CONFIG, "run.snapshots", 3))["heap_strip"] == runs


def test_a_one_blade_sweep_still_gives_every_table_and_figure(tmp_path):
    """The default's sweep is one row (n_s = 5) and the straight edge, its
    grain study one V: the comparisons that remain are the blade against the
    straight edge, and the roller against the blade."""
    rng = np.random.default_rng(3)
    rods = [
        {"mix": "rods", "spreader": "blade", "n_s": n, "a_s": a, "b_s": b, "phi_s": p}
        for n, a, b, p in [(5.0, 10.0, 10.0, 0.57), (np.inf, 1.0, 1.0, 0.55)]
    ]
    grains = [
        {"mix": "grains", "spreader": s, "n_s": n, "a_s": 2.0, "b_s": 1.0, "phi_s": p}
        for s, n, p in [("blade", 5.0, 0.47), ("roller", np.nan, 0.45)]
    ]
    rows = [
        {
            **{m: 1.0 for m in MEASURES},
            **run,
            "seed": seed,
            "velocity": 0.1,
            "phi_s": run["phi_s"] + 0.003 * rng.standard_normal(),
            OBJECTIVE: run["phi_s"] - 0.1 + 0.001 * rng.standard_normal(),
        }
        for run in rods + grains
        for seed in (1, 2, 3)
    ]
    table = tmp_path / "results/tables/spreading.parquet"
    table.parent.mkdir(parents=True)
    pd.DataFrame(rows).to_parquet(table)
    targets = [
        "results/figures/fig06_blade_sweep.png",
        "results/figures/fig11_roller_vs_blade.png",
        "results/tables/optimum.json",
        "results/tables/readme_tables.md",
    ]
    rules = ["fig06_blade_sweep", "fig11_roller_vs_blade", "optimum", "blade_summary"]
    proc = snakemake(
        tmp_path, TEST_CONFIG, "--cores", "1", *targets, "--allowed-rules", *rules, "readme_tables"
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    best = json.loads((tmp_path / targets[2]).read_text())
    assert best["n_s"] == 5.0 and best["blades_compared"] == 1
    assert best["straight_edge"]["difference"]["ci95"][0] > 0
    tables = (tmp_path / targets[3]).read_text()
    assert "roller" in tables and "inf" not in tables.split("roller")[-1]


def test_the_paper_claims_table_comes_from_the_runs_alone(tmp_path):
    """Synthetic analysed runs in every folder the default's claims plan:
    each wider blade 0.03 above the narrower on every bed (the beds' own
    spread 0.02), so claim 1 is supported; the rest as the paper has it but
    claim 2, whose narrow blade lies 0.03 below the wide one: contradicted.
    The rule writes both tables, its verdicts paired by pour."""
    default = load_config(ROOT / "config/config.yaml")
    claims = default["paper_claims"]
    rng = np.random.default_rng(9)
    objective = default["analysis"]["objective"]

    def value(n_s: float, a_s: float) -> float:
        if np.isinf(n_s):
            return 0.40
        return (
            0.40 + 0.02 * {0.5: 0, 1.0: 1, 2.0: 2, 5.0: 3}[n_s] + 0.03 * np.log(a_s / 5) / np.log(5)
        )

    runs = claim_runs(claims, straight_edge(default))
    for seed, blades in runs.groupby("seed"):
        bed = 0.02 * rng.standard_normal()
        for b in blades.itertuples():
            folder = tmp_path / (
                f"results/scene_study/rods/L24.0/{claims['scene']}/seed{seed}/blade/"
                f"n_s~{b.n_s}/a_s~{b.a_s}/b_s~{b.b_s}/velocity~{b.velocity}"
            )
            folder.mkdir(parents=True)
            phi = value(b.n_s, b.a_s) + bed + 0.001 * rng.standard_normal()
            metrics = {
                "seed": seed,
                "bed_digest": f"pour{seed}",
                "n_s": b.n_s,
                "a_s": b.a_s,
                "b_s": b.b_s,
                "velocity": b.velocity,
                objective: phi,
                "phi_s": 0.58 + 0.002 * rng.standard_normal(),
            }
            (folder / "metrics.json").write_text(json.dumps(metrics))
    out = ["results/tables/paper_claims.csv", "results/tables/paper_claims_contrasts.csv"]
    proc = snakemake(
        tmp_path, default, "--cores", "1", *out, "--allowed-rules", "paper_claims_table"
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    table = pd.read_csv(tmp_path / out[0]).set_index("claim")
    assert table.loc["1", "verdict"] == "supported"
    assert table.loc["2", "verdict"] == "contradicted"
    assert table.loc["3", "verdict"] == "supported"
    assert table.loc["5a", "verdict"] == "supported"
    contrasts = pd.read_csv(tmp_path / out[1])
    assert len(contrasts) == 4 + 1 + 3 + 1 + 2
    # claims 1-3 on their five beds, the others on the three
    paired = contrasts[contrasts["pairs"] > 0]
    beds = np.where(paired["claim"].astype(str).isin(["1", "2", "3"]), 5, 3)
    assert (paired["pairs"] == beds).all()


def test_the_tradeoff_pours_a_bed_only_for_the_settings_that_change_it(tmp_path):
    """The default's `tradeoff`: a bed for the reference and each bed knob's
    setting; a blade knob's run spreads the reference's bed, and its
    analysis measures the floor slip against that bed, not a pour of its own;
    a box knob re-analyses the reference's run."""
    from powderbed.tradeoff import BED_KNOBS, BLADE_KNOBS, settings

    default = load_config(ROOT / "config/config.yaml")
    tradeoff = default["tradeoff"]
    chosen = settings(tradeoff)
    seeds = len(tradeoff["seeds"])
    jobs = planned_jobs(tmp_path, default, targets=("tradeoff",))
    assert jobs["tradeoff_bed"] == seeds * (1 + sum(s.knob in BED_KNOBS for s in chosen[1:]))
    assert jobs["tradeoff_spread"] == seeds * (
        1 + sum(s.knob in BED_KNOBS + BLADE_KNOBS for s in chosen[1:])
    )
    assert jobs["tradeoff_analyse"] == seeds * len(chosen)
