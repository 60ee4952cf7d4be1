"""The cluster path on a real Slurm: `make test-cluster` starts a one-node
Slurm on this machine (tests/cluster/slurm.sh), runs the tests marked
`cluster` and stops it. The test config goes through the workflow's Slurm
profile to the end and gives a local run's tables; a job Slurm ends at its
walltime resumes from its checkpoint; a missing account or partition is
refused before anything is submitted."""

import re
import subprocess
from pathlib import Path

import pandas as pd
import pytest
import yaml

from powderbed.cluster import SLURM_KEYS, missing_slurm_settings
from powderbed.prepare import load_config
from tests.conftest import ROOT
from tests.workflow_run import SNAKEMAKE_COMMAND, job_counts, snakemake

# tests/cluster/slurm.sh's account and partition
ACCOUNT, PARTITION = "powderbed-test", "powderbed"
PROFILE = ROOT / "workflow/profiles/slurm/config.yaml"
DEM_RULES = ("rainfall_bed", "spread_blade", "spread_roller", "shear_flow")
# the test config with two ranks in every DEM job and a checkpoint every 20,000
# steps, as overlays: Snakemake does not pass --replace-workflow-config (the
# other workflow tests' whole configs) on to a cluster's jobs
OVERLAYS = [str(ROOT / ".test/config/config.yaml"), str(ROOT / ".test/config/cluster.yaml")]
# the spreading run the walltime test cuts short (its overlay slows it down)
WALLTIME_OVERLAY = str(ROOT / ".test/config/walltime.yaml")
KILLED_RUN = "results/spreading/grains/seed1/roller/velocity~0.05"
# a table's columns and a summary's keys that are the machine's timings, not results
TIMING = re.compile(r"second|hour|minute|throughput|wall|elapsed|resumed_from")


def workflow(workdir: Path, *args: str, overlays=()) -> subprocess.CompletedProcess:
    """Snakemake on the test config's overlays (and `overlays`), in `workdir`."""
    configs = [*OVERLAYS, *overlays]
    return subprocess.run(
        [*SNAKEMAKE_COMMAND, "--directory", str(workdir), "--configfile", *configs, *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )


def planned_jobs(workdir: Path) -> dict[str, int]:
    proc = workflow(workdir, "--dry-run", "--cores", "2")
    assert proc.returncode == 0, proc.stderr + proc.stdout
    return job_counts(proc.stdout + proc.stderr)


def cluster_profile(directory: Path, **set_resources: dict) -> Path:
    """The workflow's Slurm profile as a user fills it in for this one-node
    cluster: its account and partition, and each job's ranks and memory cut to
    what the node has (2 cores); `set_resources` adds rule resources.
    Status checks start after 1 s rather than 40 s: these jobs take seconds."""
    profile = yaml.safe_load(PROFILE.read_text())
    profile["default-resources"].update(slurm_account=ACCOUNT, slurm_partition=PARTITION)
    for resources in profile["set-resources"].values():
        if "tasks" in resources:
            resources["tasks"] = 2
        resources["mem_mb"] = min(resources["mem_mb"], 4000)
    for rule, resources in set_resources.items():
        profile["set-resources"].setdefault(rule, {}).update(resources)
    profile["set-threads"] = dict.fromkeys(profile["set-threads"], 2)
    profile["slurm-init-seconds-before-status-checks"] = 1
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "config.yaml").write_text(yaml.safe_dump(profile))
    return directory


def slurm_jobs(workdir: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Every Slurm job the run in `workdir` submitted, by the ids its
    Snakemake log names: id, rule (from the executor's comment), state and
    elapsed time (s);
    and the steps run in them: id, name, tasks, state and peak memory (MB)."""
    logs = sorted((workdir / ".snakemake/log").glob("*.snakemake.log"))
    ids = re.findall(r"submitted with SLURM jobid (\d+)", "".join(p.read_text() for p in logs))
    assert ids, "no job went through sbatch"
    out = subprocess.run(
        [
            *("sacct", "-n", "-P", "-j", ",".join(ids)),
            *("-o", "JobID,JobName,NTasks,State,MaxRSS,Comment%300,ElapsedRaw"),
        ],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    rows = [line.split("|") for line in out.splitlines() if line]
    jobs = pd.DataFrame(
        [
            {
                "id": r[0],
                "rule": re.match(r"rule_(\w+?)(_wildcards|$)", r[5])[1],
                "state": r[3],
                "elapsed": int(r[6]),
            }
            for r in rows
            if "." not in r[0]
        ]
    )
    steps = pd.DataFrame(
        [
            {
                "id": r[0].split(".")[0],
                "step": r[1],
                "tasks": int(r[2] or 0),
                "state": r[3],
                "max_rss_mb": _megabytes(r[4]),
            }
            for r in rows
            if "." in r[0]
        ]
    )
    return jobs, steps


def _megabytes(rss: str) -> float:
    """sacct's MaxRSS (e.g. 49668K, 1.2G) in MB."""
    if not rss:
        return float("nan")
    scale = {"K": 1e-3, "M": 1.0, "G": 1e3}.get(rss[-1], 1e-6)
    return float(rss.rstrip("KMG")) * scale


def without_timings(value):
    """A summary (dicts, lists, numbers) without the keys that are timings."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if not TIMING.search(k)}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def results_of(workdir: Path) -> dict[str, object]:
    """Every table and summary of a finished run, without its timings
    (throughputs.json is nothing but)."""
    tables = {}
    for path in sorted((workdir / "results/tables").iterdir()):
        if TIMING.search(path.name):
            continue
        if path.suffix == ".parquet":
            table = pd.read_parquet(path)
        elif path.suffix == ".csv":
            table = pd.read_csv(path)
        elif path.suffix == ".json":
            tables[path.name] = without_timings(yaml.safe_load(path.read_text()))
            continue
        else:
            continue
        tables[path.name] = table[[c for c in table.columns if not TIMING.search(c)]]
    return tables


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("local")
    proc = workflow(workdir, "--cores", "2")
    assert proc.returncode == 0, proc.stderr[-5000:]
    return workdir


@pytest.fixture(scope="module")
def cluster_run(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("cluster")
    planned = planned_jobs(workdir)
    profile = cluster_profile(workdir / "profile")
    proc = workflow(workdir, "--workflow-profile", str(profile))
    assert proc.returncode == 0, proc.stderr[-5000:]
    return workdir, planned


@pytest.mark.cluster
def test_the_test_config_goes_through_slurm_and_gives_the_local_tables(local_run, cluster_run):
    workdir, planned = cluster_run
    jobs, steps = slurm_jobs(workdir)
    print(jobs.groupby(["rule", "state"]).size().to_string())
    peaks = steps.merge(jobs[["id", "rule"]], on="id").groupby(["rule", "step"])["max_rss_mb"]
    print("peak memory (MB) per task, by rule and step:\n" + peaks.max().round().to_string())
    # every job but the target `all` went through sbatch, once, and completed
    assert (jobs["state"] == "COMPLETED").all()
    assert jobs["rule"].value_counts().to_dict() == {
        rule: n for rule, n in planned.items() if rule != "all"
    }
    # each DEM job ran LAMMPS as one step of its two ranks inside its allocation
    dem = jobs[jobs["rule"].isin(DEM_RULES)]
    lammps = steps[steps["step"] == "lmp"]
    assert set(lammps["id"]) == set(dem["id"])
    assert (lammps["tasks"] == 2).all() and (lammps["state"] == "COMPLETED").all()
    for log in (workdir / "results").rglob("log.lammps"):
        assert " on 2 procs for " in log.read_text(), log
    # the same tables, to the last digit but for the timings
    local, cluster = results_of(local_run), results_of(workdir)
    assert local.keys() == cluster.keys() and "spreading.parquet" in local
    for name, table in local.items():
        if isinstance(table, pd.DataFrame):
            pd.testing.assert_frame_equal(cluster[name], table, check_exact=True, obj=name)
        else:
            assert cluster[name] == table, name
    phi = local["spreading.parquet"]["phi_s"]
    assert phi.notna().any()


@pytest.mark.cluster
def test_a_job_slurm_ends_at_its_walltime_resumes_and_ends_as_an_unbroken_run(tmp_path):
    """A roller run of about 2 min gets a walltime of 1 min: Slurm ends it
    (TIMEOUT), the profile's retries resubmit it, and it resumes from its last
    checkpoint to the outputs of the same run made locally without a break.
    An attempt whose walltime runs out between two segments, before
    slurmctld's time-limit check (every 30 s) ends it, ends FAILED instead:
    its next segment's srun is refused ("Job/step already completing or
    completed"). Either way it ran to its limit, and resumes the same way."""
    target = f"{KILLED_RUN}/final.dump"
    unbroken = tmp_path / "local"
    proc = workflow(unbroken, "--cores", "2", target, overlays=[WALLTIME_OVERLAY])
    assert proc.returncode == 0, proc.stderr[-5000:]
    workdir = tmp_path / "cluster"
    profile = cluster_profile(workdir / "profile", spread_roller={"runtime": 1})
    args = ("--workflow-profile", str(profile), target)
    proc = workflow(workdir, *args, overlays=[WALLTIME_OVERLAY])
    assert proc.returncode == 0, proc.stderr[-5000:]
    jobs, _ = slurm_jobs(workdir)
    roller = jobs[jobs["rule"] == "spread_roller"]
    print(roller.to_string())
    *cut, last = roller.itertuples()
    assert cut and last.state == "COMPLETED"
    assert all(a.state in ("TIMEOUT", "FAILED") and a.elapsed >= 60 for a in cut)
    run, reference = workdir / KILLED_RUN, unbroken / KILLED_RUN
    assert (run / "final.dump").read_bytes() == (reference / "final.dump").read_bytes()
    resumed = yaml.safe_load((run / "run.json").read_text())
    assert resumed["resumed_from_step"] > 0
    assert without_timings(resumed) == without_timings(
        yaml.safe_load((reference / "run.json").read_text())
    )


@pytest.mark.cluster
@pytest.mark.parametrize("key", SLURM_KEYS)
def test_a_profile_without_an_account_or_partition_is_refused_before_any_submission(key, tmp_path):
    profile = cluster_profile(tmp_path / "profile")
    settings = yaml.safe_load((profile / "config.yaml").read_text())
    settings["default-resources"][key] = ""
    (profile / "config.yaml").write_text(yaml.safe_dump(settings))
    proc = workflow(tmp_path, "--workflow-profile", str(profile))
    assert proc.returncode != 0
    assert key in proc.stderr and "workflow/profiles/slurm/config.yaml" in proc.stderr
    assert "submitted with SLURM jobid" not in proc.stderr + proc.stdout


@pytest.mark.cluster
def test_a_whole_config_that_replaces_the_default_is_refused_before_any_submission(tmp_path):
    """As the other workflow tests run a whole config: valid, but its jobs
    on a cluster would not see it."""
    profile = cluster_profile(tmp_path / "profile")
    whole = load_config(ROOT / "config/config.yaml", *OVERLAYS)
    proc = snakemake(tmp_path, whole, "--workflow-profile", str(profile))
    assert proc.returncode != 0 and "--replace-workflow-config does not reach" in proc.stderr
    assert "submitted with SLURM jobid" not in proc.stderr + proc.stdout


def test_each_unset_slurm_key_is_named_with_where_to_set_it():
    jobs = [
        ("rainfall_bed", {"slurm_account": "grant1", "slurm_partition": ""}),
        ("spread_blade", {"slurm_account": "grant1"}),
    ]
    (message,) = missing_slurm_settings(jobs)
    assert "slurm_partition" in message and "2 jobs (rules rainfall_bed, spread_blade)" in message
    assert "workflow/profiles/slurm/config.yaml" in message
    assert missing_slurm_settings([("a", {"slurm_account": "x", "slurm_partition": "p"})]) == []
