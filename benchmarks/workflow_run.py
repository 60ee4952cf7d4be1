"""The default config's workflow, run from a benchmark in its own folder."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_workflow(workdir: Path, *targets: str, cores: int = 2) -> None:
    """`snakemake --cores N [targets]` on the default config, results in `workdir`."""
    subprocess.run(
        [sys.executable, "-m", "snakemake", *targets, "--cores", str(cores), "--quiet"]
        + ["--snakefile", str(ROOT / "Snakefile"), "--directory", str(workdir)]
        + ["--configfile", str(ROOT / "config/config.yaml")],
        check=True,
        cwd=ROOT,
    )
