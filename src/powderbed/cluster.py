"""What a Slurm submission needs before its first job goes out
(workflow/profiles/slurm, checked by the Snakefile's `onstart`)."""

from collections.abc import Iterable, Mapping

# sbatch's -A and -p: left empty, snakemake-executor-plugin-slurm guesses an
# account from the user's past jobs and takes the default partition, which on
# a shared cluster bills the wrong grant or queues the DEM jobs where they fit
# no node; a missing one is refused instead
SLURM_KEYS = {
    "slurm_account": "your Slurm account (sacctmgr show assoc user=$USER lists yours)",
    "slurm_partition": "the partition the jobs run in (sinfo lists them)",
}
PROFILE = "workflow/profiles/slurm/config.yaml"


def missing_slurm_settings(jobs: Iterable[tuple[str, Mapping]]) -> list[str]:
    """One message per key of SLURM_KEYS that some job to run (rule name,
    resources) leaves unset or empty, naming the key, how many jobs and which
    rules lack it, and where to set it."""
    lacking: dict[str, list[str]] = {key: [] for key in SLURM_KEYS}
    for rule, resources in jobs:
        for key in SLURM_KEYS:
            if not str(resources.get(key) or "").strip():
                lacking[key].append(rule)
    return [
        f"resource {key} is not set for {_jobs(rules)}: give {SLURM_KEYS[key]} "
        f"in {PROFILE} (default-resources: {key}: NAME)"
        for key, rules in lacking.items()
        if rules
    ]


def _jobs(rules: list[str]) -> str:
    names = ", ".join(sorted(set(rules)))
    return f"{len(rules)} job{'s' if len(rules) > 1 else ''} (rules {names})"
