"""Snakemake as the workflow tests run it: a whole config in a work
directory, by subprocess, and the job counts of a dry run."""

import re
import subprocess
import sys
from pathlib import Path

import yaml

from powderbed.config import blade_runs
from powderbed.prepare import load_config
from tests.conftest import ROOT, TEST_CONFIG

SNAKEMAKE_COMMAND = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile")]
# the tests pass whole configs (TEST_CONFIG, or one merged from the overlays):
# each replaces the default the Snakefile would merge it over
SNAKEMAKE = [*SNAKEMAKE_COMMAND, "--replace-workflow-config"]
# the paper's scale as Snakemake builds it: its overlay over the default
PAPER_CONFIG = load_config(ROOT / "config/config.yaml", ROOT / "config/paper.yaml")
# the paper's Fig. 6 grid on the default scene: its overlay over the default
GRID_CONFIG = load_config(ROOT / "config/config.yaml", ROOT / "config/grid.yaml")
# the scene study at its full extent (192 D): its overlay over the default
SCENE_STUDY_CONFIG = load_config(ROOT / "config/config.yaml", ROOT / "config/scene_study.yaml")
# the rod sweep's runs: every blade (the sweep's rows, the straight edge at
# each V) on every rod bed
ROD_SEEDS = TEST_CONFIG["bed"]["seeds"]
ROD_RUNS = len(blade_runs(TEST_CONFIG)) * len(ROD_SEEDS)


def snakemake(
    workdir: Path, config: dict, *args: str, env: dict | None = None
) -> subprocess.CompletedProcess:
    path = workdir / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    return subprocess.run(
        [*SNAKEMAKE, "--directory", str(workdir), "--configfile", str(path), *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
    )


def plan(
    workdir: Path, config: dict, env: dict | None = None, targets: tuple[str, ...] = ()
) -> tuple[dict[str, int], list[str]]:
    """Job counts by rule, and every output, of a dry run (`env`: of another
    environment) of `targets` (all)."""
    proc = snakemake(workdir, config, "--dry-run", "--cores", "2", *targets, env=env)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    outputs = re.findall(r"^\s+output: (.*)$", proc.stdout, re.M)
    return job_counts(proc.stdout + proc.stderr), [o for line in outputs for o in line.split(", ")]


def planned_jobs(
    workdir: Path, config: dict, env: dict | None = None, targets: tuple[str, ...] = ()
) -> dict[str, int]:
    """Job counts by rule of a dry run (`env`: of another environment) of `targets` (all)."""
    return plan(workdir, config, env, targets)[0]


def job_counts(dry_run: str) -> dict[str, int]:
    """Job counts by rule from a dry run's output ("Job stats")."""
    if "Nothing to be done" in dry_run:
        return {}
    table = dry_run.split("Job stats:")[1]
    return {m[0]: int(m[1]) for m in re.findall(r"^(\w+)\s+(\d+)$", table, re.M) if m[0] != "total"}
