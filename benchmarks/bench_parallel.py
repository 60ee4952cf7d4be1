"""Benchmark: do both cores stay busy, and what do two MPI ranks buy?

1. The default config's rod sweep (its bed and every blade run, with their
   analyses) from scratch by `snakemake --cores 2`: wall time, the CPU time
   of every process it started (user + system, from getrusage), and their
   ratio, the mean number of cores in use (target above 1.8).
2. One blade run of that sweep on the same bed, alone on the machine, on one
   and on two MPI ranks (at `--velocity`, default 0.3 m/s, 3x the config's, to
   keep it short), each `--repeats` times (default 3: the wall time of one run
   varies by 15 % on a shared machine): the median wall times, the speed-up of
   the medians (target above 1.6) and its range over the repeats.
3. With `--scale K`, the same on a bed K times as wide and as long, poured here
   on two ranks (the paper's bed holds ~70 times the default's).

Usage: python benchmarks/bench_parallel.py [--workdir DIR] [--velocity V]
           [--repeats N] [--scale K] [--skip-sweep]
(--skip-sweep reuses the sweep's bed in an earlier run's --workdir.)
"""

import argparse
import json
import resource
import tempfile
import time
from pathlib import Path

import numpy as np
from workflow_run import run_workflow

from powderbed import catalogue
from powderbed.beds import pour_scene_bed
from powderbed.config import sweep_table
from powderbed.prepare import load_config
from powderbed.spreaders.blade import blade_run

ROOT = Path(__file__).resolve().parents[1]


def children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workdir", type=Path, default=None)
    parser.add_argument("--velocity", type=float, default=0.3)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--scale", type=float, default=0.0)
    parser.add_argument("--skip-sweep", action="store_true")
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="bench_parallel_"))
    config = load_config(ROOT / "config/config.yaml")
    seed = config["bed"]["seeds"][0]
    runs = [
        f"{catalogue.folder('spread_blade', mix='rods', seed=seed, **row)}/metrics.json"
        for row in sweep_table(config).to_dict("records")
    ]
    summary = {}
    if not args.skip_sweep:
        summary.update(sweep_cores(runs, workdir))
    bed = workdir / catalogue.folder("rainfall_bed", mix="rods", seed=seed)
    summary["speedup"] = speedup_on(
        bed, config, config["domain"], workdir / "speedup", args.velocity, args.repeats
    )
    if args.scale:
        summary[f"speedup_bed_x{args.scale:g}"] = speedup_on(
            pour_large_bed(config, workdir, args.scale),
            config,
            {k: v * args.scale for k, v in config["domain"].items()},
            workdir / "speedup_large",
            args.velocity,
            args.repeats,
        )
    print(json.dumps(summary))


def sweep_cores(runs: list[str], workdir: Path) -> dict:
    """Wall and CPU time of the sweep from scratch, and their ratio."""
    cpu0, wall0 = children_cpu(), time.perf_counter()
    run_workflow(workdir, *runs)
    wall, cpu = time.perf_counter() - wall0, children_cpu() - cpu0
    print(f"rod sweep ({len(runs)} blade runs and their bed), snakemake --cores 2:")
    print(f"  wall {wall:.0f} s, CPU {cpu:.0f} s, mean cores in use {cpu / wall:.2f}")
    return {"wall": wall, "cpu": cpu, "cores": cpu / wall}


def pour_large_bed(config: dict, workdir: Path, scale: float) -> Path:
    """The default rod bed `scale` times as wide and long, on 2 ranks."""
    domain = config["domain"]
    templates = [
        workdir / f"results/templates/rod_Ar{float(ar)}.mol"
        for ar in config["rods"]["aspect_ratios"]
    ]
    start = time.perf_counter()
    bed = pour_scene_bed(
        config,
        workdir / "large_bed",
        config["bed"]["seeds"][0],
        templates=templates,
        fractions=config["rods"]["fractions"],
        overrides={
            "domain.width": domain["width"] * scale,
            "domain.bed_length": domain["bed_length"] * scale,
        },
    )
    print(
        f"bed {scale:g} x as wide and long poured on 2 ranks in {time.perf_counter() - start:.0f} s"
    )
    return bed


def speedup_on(
    bed: Path, config: dict, domain: dict, out: Path, velocity: float, repeats: int
) -> float:
    """Median wall times of the sweep's last blade run on `bed`, on 1 and 2 ranks."""
    row_values = sweep_table(config).iloc[-1]
    walls = {1: [], 2: []}
    for repeat in range(repeats):
        for ranks in (1, 2):
            run_dir = out / f"ranks{ranks}_{repeat}"
            run_dir.mkdir(parents=True, exist_ok=True)
            start = time.perf_counter()
            sections = {
                **{k: config[k] for k in ("material", "contact", "spreading", "blade", "run")},
                "domain": domain,
            }
            row = {k: row_values[k] for k in ("n_s", "a_s", "b_s")}
            info = blade_run(sections, {**row, "velocity": velocity}, bed, run_dir, ranks=ranks)
            walls[ranks].append(time.perf_counter() - start)
            print(
                f"blade run n_s = {row_values['n_s']:g} at V = {velocity} m/s, bed {domain['width']:g} x "
                f"{domain['bed_length']:g} D, {ranks} rank(s): {walls[ranks][-1]:.1f} s wall, "
                f"{info.steps} steps, {info.atoms} atoms"
            )
    one, two = (float(np.median(walls[r])) for r in (1, 2))
    print(
        f"median wall 1 rank {one:.1f} s, 2 ranks {two:.1f} s: 2-rank speed-up {one / two:.2f} "
        f"(over the repeats {min(walls[1]) / max(walls[2]):.2f}-{max(walls[1]) / min(walls[2]):.2f})"
    )
    return one / two


if __name__ == "__main__":
    main()
