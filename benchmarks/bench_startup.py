"""Snakemake's start-up with the fingerprint cache warm against cold.

    python benchmarks/bench_startup.py [REPEATS]

A dry run of the default config's `all` (Snakefile read, config checked,
every rule's code fingerprinted, the plan made), REPEATS times each way,
interleaved: cold with an empty cache folder (every module parsed, as the
first start after an edit of the package), warm with the cache the cold run
before it left (as every later start). Prints each run's seconds and the
ratio of the medians, warm over cold; docs/benchmarks/startup.txt holds a
run's output.
"""

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from workflow_run import ROOT


def dry_run_seconds(workdir: Path, cache: Path) -> float:
    """Wall seconds of one dry run of `all`, the fingerprint cache in `cache`."""
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "snakemake", "--dry-run", "--cores", "2", "--quiet", "rules"]
        + ["--snakefile", str(ROOT / "Snakefile"), "--directory", str(workdir)]
        + ["--configfile", str(ROOT / "config/config.yaml")],
        check=True,
        cwd=ROOT,
        env={**os.environ, "XDG_CACHE_HOME": str(cache)},
        stdout=subprocess.DEVNULL,
    )
    return time.perf_counter() - start


def main(repeats: int) -> None:
    with tempfile.TemporaryDirectory() as scratch:
        workdir = Path(scratch) / "work"
        workdir.mkdir()
        times = {"cold": [], "warm": []}
        for i in range(repeats):
            cache = Path(scratch) / f"cache{i}"
            times["cold"].append(dry_run_seconds(workdir, cache))
            times["warm"].append(dry_run_seconds(workdir, cache))
    for kind, seconds in times.items():
        print(f"{kind}: " + ", ".join(f"{s:.2f} s" for s in seconds))
    cold, warm = (statistics.median(times[k]) for k in ("cold", "warm"))
    print(f"median: cold {cold:.2f} s, warm {warm:.2f} s; warm / cold {warm / cold:.2f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
