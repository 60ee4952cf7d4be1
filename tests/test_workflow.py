"""The Snakemake workflow: config checks, a tiny end-to-end run on LAMMPS, and
that editing the config re-runs only what depends on the edit."""

import copy
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from tests.conftest import ROOT

SNAKEMAKE = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile")]
TEST_CONFIG = yaml.safe_load((ROOT / ".test/config/config.yaml").read_text())


def snakemake(workdir: Path, config: dict, *args: str) -> subprocess.CompletedProcess:
    path = workdir / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    return subprocess.run(
        [*SNAKEMAKE, "--directory", str(workdir), "--configfile", str(path), *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )


def planned_jobs(workdir: Path, config: dict) -> dict[str, int]:
    """Job counts by rule of a dry run."""
    proc = snakemake(workdir, config, "--dry-run", "--cores", "2")
    assert proc.returncode == 0, proc.stderr + proc.stdout
    text = proc.stdout + proc.stderr
    if "Nothing to be done" in text:
        return {}
    table = text.split("Job stats:")[1]
    return {m[0]: int(m[1]) for m in re.findall(r"^(\w+)\s+(\d+)$", table, re.M) if m[0] != "total"}


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """The tiny test config run to completion, once for the module."""
    workdir = tmp_path_factory.mktemp("e2e")
    proc = snakemake(workdir, TEST_CONFIG, "--cores", "2")
    assert proc.returncode == 0, proc.stderr[-5000:]
    return workdir


def test_tiny_pipeline_runs_end_to_end(finished):
    table = pd.read_parquet(finished / "results/tables/spreading.parquet")
    assert sorted(table["n_s"]) == sorted(TEST_CONFIG["sweep"]["n_s"])
    assert table["phi_s"].between(0.05, 0.74).all()
    assert (table["roughness"] > 0).all()
    assert (finished / "results/tables/spreading.csv").exists()
    assert (finished / "results/figures/fig06_blade_sweep.png").stat().st_size > 10_000
    for run_dir in table["run_dir"]:
        assert (finished / run_dir / "final.dump").exists()
        assert "Loop time" in (finished / run_dir / "log.lammps").read_text()


def test_nothing_to_do_after_a_finished_run(finished):
    assert planned_jobs(finished, TEST_CONFIG) == {}


def test_new_n_s_adds_one_run_and_keeps_the_bed(finished):
    config = copy.deepcopy(TEST_CONFIG)
    config["sweep"]["n_s"].append(3.0)
    assert planned_jobs(finished, config) == {
        "all": 1,
        "spread_blade": 1,
        "analyse_run": 1,
        "spreading_table": 1,
        "fig06_blade_sweep": 1,
    }


def test_new_measurement_box_reanalyses_without_rerunning_lammps(finished):
    config = copy.deepcopy(TEST_CONFIG)
    config["analysis"]["box"]["y"] = [3.0, 7.0]
    jobs = planned_jobs(finished, config)
    assert jobs.get("analyse_run") == len(TEST_CONFIG["sweep"]["n_s"])
    assert "spread_blade" not in jobs and "rainfall_bed" not in jobs


def test_new_contact_stiffness_rebuilds_the_bed(finished):
    config = copy.deepcopy(TEST_CONFIG)
    config["contact"]["k_n"] = 1600.0
    jobs = planned_jobs(finished, config)
    assert jobs.get("rainfall_bed") == 1
    assert jobs.get("spread_blade") == len(TEST_CONFIG["sweep"]["n_s"])


def _edit(config, dotted, value):
    config = copy.deepcopy(config)
    *path, key = dotted.split(".")
    node = config
    for p in path:
        node = node[p]
    if value is None:
        del node[key]
    else:
        node[key] = value
    return config


@pytest.mark.parametrize(
    "dotted, value, named",
    [
        ("contact.k_nn", 1500.0, "k_nn"),  # misspelt key
        ("contact.timestep_fraction", 0.5, "timestep_fraction"),
        ("blade.gap", 0.5, "gap"),
        ("sweep.n_s", [0.0, 2.0], "n_s"),
        ("rods.fractions", [0.0, 0.0, 0.0], "empty"),
        ("rods.aspect_ratios", [], "aspect_ratios"),
        ("rods.aspect_ratios", [1.5, 1.7, 2.5], "1.7"),
        ("blade.sphere_spacing", 1.5, "sphere_spacing"),
    ],
)
def test_bad_config_fails_before_any_job_naming_the_key(tmp_path, dotted, value, named):
    proc = snakemake(tmp_path, _edit(TEST_CONFIG, dotted, value), "--dry-run", "--cores", "1")
    assert proc.returncode != 0
    assert named in proc.stderr + proc.stdout
    assert not (tmp_path / "results").exists()


def test_paper_config_validates_and_plans_the_fig6_sweep(tmp_path):
    config = yaml.safe_load((ROOT / "config/paper.yaml").read_text())
    jobs = planned_jobs(tmp_path, config)
    assert jobs["rainfall_bed"] == 1
    assert jobs["spread_blade"] == 8 * 3 * 3
