"""Benchmark: do both cores stay busy, and what do two MPI ranks buy?

1. The default config's rod sweep (its bed and every blade run, with their
   analyses) from scratch by `snakemake --cores 2`: wall time, the CPU time
   of every process it started (user + system, from getrusage), and their
   ratio, the mean number of cores in use (target above 1.8).
2. One blade run of that sweep on the same bed, alone on the machine, on one
   and on two MPI ranks (at `--velocity`, default 0.3 m/s, 3x the config's, to
   keep it short): wall times and the speed-up (target above 1.6).

Usage: python benchmarks/bench_parallel.py [--workdir DIR] [--velocity V]
"""

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from powderbed.config import sweep_table
from powderbed.dem.runs import spread_with_blade

ROOT = Path(__file__).resolve().parents[1]


def children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workdir", type=Path, default=None)
    parser.add_argument("--velocity", type=float, default=0.3)
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="bench_parallel_"))
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    seed = config["bed"]["seed"]
    runs = [
        f"results/spreading/rods/seed{seed}/blade/n_s~{r.n_s}/a_s~{r.a_s}/b_s~{r.b_s}/"
        f"velocity~{r.velocity}/metrics.json"
        for r in sweep_table(config).itertuples(index=False)
    ]
    cpu0, wall0 = children_cpu(), time.perf_counter()
    subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            *runs,
            "--cores",
            "2",
            "--quiet",
            "--snakefile",
            str(ROOT / "Snakefile"),
            "--directory",
            str(workdir),
            "--configfile",
            str(ROOT / "config/config.yaml"),
        ],
        check=True,
        cwd=ROOT,
    )
    wall, cpu = time.perf_counter() - wall0, children_cpu() - cpu0
    print(f"rod sweep ({len(runs)} blade runs and their bed), snakemake --cores 2:")
    print(f"  wall {wall:.0f} s, CPU {cpu:.0f} s, mean cores in use {cpu / wall:.2f}")

    bed = workdir / f"results/beds/rods/seed{seed}"
    row = sweep_table(config).iloc[-1]
    walls = {}
    for ranks in (1, 2):
        out = workdir / f"speedup/ranks{ranks}"
        out.mkdir(parents=True, exist_ok=True)
        start = time.perf_counter()
        info = spread_with_blade(
            bed / "bed.restart",
            bed / "bed.dump",
            bed / "bed.json",
            config["material"],
            config["contact"],
            config["domain"],
            config["spreading"],
            config["blade"],
            {**config["run"], "ranks_spreading": ranks},
            row["n_s"],
            row["a_s"],
            row["b_s"],
            args.velocity,
            out / "final.dump",
            out / "log.lammps",
            out / "run.json",
        )
        walls[ranks] = time.perf_counter() - start
        print(
            f"blade run n_s = {row['n_s']:g} at V = {args.velocity} m/s on {ranks} rank(s): "
            f"{walls[ranks]:.1f} s wall, {info['steps']} steps, {info['atoms']} atoms"
        )
    print(f"2-rank speed-up: {walls[1] / walls[2]:.2f}")
    print(
        json.dumps({"wall": wall, "cpu": cpu, "cores": cpu / wall, "speedup": walls[1] / walls[2]})
    )


if __name__ == "__main__":
    main()
