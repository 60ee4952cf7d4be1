"""Validation of the active window (config `active_window`, docs/performance.md):
the same beds with it on and off, and what it saves.

On replicate rod beds of each length (6 D wide, the default scene otherwise,
poured on two ranks as in bench_throughput.py), the straight edge and the
n_s = 5, a_s = b_s = 10 D blade at V = 0.1 m/s, each run twice: with the
window off and on (the config's settings, `enabled: true`). The measurement
box is the default's [5, 20] D scaled by length / 24 D. Runs go two at a time
(one core each) in the order off, on of each bed and blade, so both sides of
a pair share the machine's conditions; a run that finished is reused.

It prints, per length and blade:
- each measure's on - off difference, paired by bed, with its 95 % interval
  (`powderbed.analysis.sweep.difference`), and the off runs' replicate spread;
- core-seconds (wall time of the whole run, LAMMPS processes and regroups)
  of each arm, and their ratio to off's. A resumed run's wall time misses
  what ran before the kill: where a run of the pair resumed, the ratio is of
  kept seconds (LAMMPS's loop time of the kept segments plus the regroups),
  and the report says so;
- frozen_hits and frozen_fraction of the on runs, and the frozen share
  over the run (every tenth segment);
- what an early end would have saved in each on run: the share of its
  steps after the first regroup from which the box's bodies stayed frozen
  with the spreader past it (every window run is given the box).

Usage: python benchmarks/bench_active_window.py [--workdir DIR] [--lengths 48 96]
       [--beds 3] [--floor smooth|rough] [--jobs N] [--blades "straight edge" n_s=5]
       [--ahead D] [--early-end]

With `--floor rough` the beds lie on the rough base (`domain.floor`); a
workdir holds one floor's runs (the runs' folders do not name it).
"""

import argparse
import json
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
from bench_throughput import ROOT, SEEDS, TODAY, with_values

from powderbed.analysis.bed import measure_spread
from powderbed.analysis.sweep import difference
from powderbed.beds import pour_scene_bed
from powderbed.config import scene, straight_edge
from powderbed.dem.spreading import WINDOW_SUMMARY
from powderbed.prepare import load_config
from powderbed.spreaders.blade import blade_run

N_S5 = {"n_s": 5.0, "a_s": 10.0, "b_s": 10.0}
VELOCITY = 0.1
MEASURES = ["phi_s", "epsilon", "phi_layer_gap", "layer_solid_height", "n_overflow", "floor_slip"]
DEFAULT_LENGTH = 24.0
CHECKPOINT_STEPS = 100_000  # since the 96 D runs; the 48 D runs had the config's 1,000,000


def config_of(length: float, floor: str) -> dict:
    config = load_config(ROOT / "config/config.yaml")
    scale = length / DEFAULT_LENGTH
    config["domain"]["bed_length"] = length
    config["domain"]["floor"] = floor
    config["analysis"]["box"]["y"] = [y * scale for y in config["analysis"]["box"]["y"]]
    return config


def one_run(job: dict) -> dict:
    """One run (skipped when its folder holds it): its measures and cost."""
    out = Path(job["out"])
    result = out / "bench.json"
    if result.exists():
        return json.loads(result.read_text())
    config = config_of(job["length"], job["floor"])
    sections = {k: config[k] for k in ("material", "contact", "blade", "run")}
    # a killed benchmark resumes its off runs from at most this far back too
    sections["run"] = {**config["run"], "checkpoint_steps": CHECKPOINT_STEPS}
    sections.update({k: scene(config, "rods")[k] for k in ("domain", "spreading")})
    sections["active_window"] = {
        **config["active_window"],
        "enabled": job["arm"] != "off",
        "early_end": job["arm"] == "early",
        "box_y": config["analysis"]["box"]["y"],
    }
    if job.get("ahead") is not None:
        sections["active_window"]["ahead"] = job["ahead"]
    start = time.perf_counter()
    run = blade_run(with_values(sections, TODAY), job["row"], job["bed"], out, ranks=1).to_dict()
    seconds = time.perf_counter() - start
    metrics = measure_spread(
        out,
        scene(config, "rods")["analysis"],
        config["material"]["sphere_diameter"],
        Path(job["bed"]) / "bed.dump",
    )
    window = _window(out)
    values = {
        **{k: job[k] for k in ("length", "floor", "seed", "blade", "arm")},
        **{m: metrics[m] for m in MEASURES},
        "core_seconds": seconds,
        "lammps_seconds": run["wall_seconds"],
        "frozen_hits": run["frozen_hits"],
        "frozen_fraction": run["frozen_fraction"],
        "frozen_shares": window.get("shares", []),
        "resumed_from_step": run["resumed_from_step"],
        "early_end_saving": _early_end_saving(window),
        "kept_seconds": run["wall_seconds"] + window.get("regroup_seconds", 0.0),
        "steps": run["steps"],
    }
    result.write_text(json.dumps(values))
    return values


def _early_end_saving(window: dict) -> float | None:
    """The share of the run's steps an early end would have saved, from the
    first regroup after which it could have ended at every later one (the
    box's bodies frozen from there on, so its bed is the run's); None if
    never."""
    if not window.get("early_end_steps"):
        return None
    first = window["shares"][0][0]
    regroups = [start for start, _ in window["shares"][1:]] + [window["step"]]
    could = set(window["early_end_steps"])
    k = len(regroups)
    while k > 0 and regroups[k - 1] in could:
        k -= 1
    if k == len(regroups):
        return None
    return (window["step"] - regroups[k]) / (window["step"] - first)


def _window(out: Path) -> dict:
    """The run's window summary (window.json), empty without the window."""
    path = out / WINDOW_SUMMARY
    return json.loads(path.read_text()) if path.exists() else {}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workdir", type=Path, default=None, help="reuses the runs it holds")
    parser.add_argument("--lengths", type=float, nargs="+", default=[48.0, 96.0])
    parser.add_argument("--beds", type=int, default=len(SEEDS))
    parser.add_argument(
        "--floor", default="smooth", choices=["smooth", "rough"], help="domain.floor"
    )
    parser.add_argument("--jobs", type=int, default=None, help="default: one per arm")
    parser.add_argument(
        "--early-end", action="store_true", help="a third arm: the window with early_end"
    )
    parser.add_argument(
        "--ahead", type=float, default=None, help="active_window.ahead (D); the config's"
    )
    parser.add_argument(
        "--blades",
        nargs="+",
        default=["straight edge", "n_s=5"],
        choices=["straight edge", "n_s=5"],
    )
    args = parser.parse_args()
    arms = ["off", "on", "early"] if args.early_end else ["off", "on"]
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="powderbed-window-"))
    print(f"beds and runs in {workdir}")
    jobs = []
    for length in args.lengths:
        config = config_of(length, args.floor)
        for seed in SEEDS[: args.beds]:
            beds = workdir / f"L{length:g}" / "beds"
            bed = pour_scene_bed(config, beds / f"bed{seed}", seed, overrides=TODAY)
            blades = {"straight edge": straight_edge(config), "n_s=5": N_S5}
            for blade in args.blades:
                row = blades[blade]
                for arm in arms:
                    name = f"{blade.replace(' ', '_').replace('=', '')}_{arm}"
                    jobs.append(
                        {
                            "length": length,
                            "floor": args.floor,
                            "seed": seed,
                            "blade": blade,
                            "arm": arm,
                            "row": {**row, "velocity": VELOCITY},
                            "bed": str(bed),
                            "ahead": args.ahead,
                            "out": str(workdir / f"L{length:g}" / "runs" / f"bed{seed}" / name),
                        }
                    )
    with ProcessPoolExecutor(args.jobs or len(arms)) as pool:
        table = pd.DataFrame(list(pool.map(one_run, jobs)))
    report(table)


def report(table: pd.DataFrame) -> None:
    for (length, blade), runs in table.groupby(["length", "blade"]):
        off = runs[runs["arm"] == "off"].set_index("seed")
        print(
            f"\n{blade}, bed {length:g} D, {len(off)} beds; off: core-seconds"
            f" {off['core_seconds'].mean():.0f}, steps {off['steps'].mean():.0f}"
        )
        for arm, arm_runs in runs[runs["arm"] != "off"].groupby("arm"):
            report_arm(arm, arm_runs.set_index("seed"), off)


def report_arm(arm: str, on: pd.DataFrame, off: pd.DataFrame) -> None:
    """`arm` against off, paired by bed."""
    print(f"  {arm} - off (95 %), off spread (sd); layer_solid_height in D:")
    diameter = load_config(ROOT / "config/config.yaml")["material"]["sphere_diameter"]
    for m in MEASURES:
        unit = diameter if m == "layer_solid_height" else 1.0
        d = difference(on[m] / unit, off[m] / unit)
        print(
            f"    {m:20s} {d['difference']:+.4f} [{d['lo']:+.4f}, {d['hi']:+.4f}]"
            f"  sd {off[m].std(ddof=1) / unit:.4f}"
        )
    resumed = on["resumed_from_step"].notna().any() or off["resumed_from_step"].notna().any()
    cost = "kept_seconds" if resumed else "core_seconds"
    ratio = off[cost] / on[cost]
    print(
        f"    {cost} off {off[cost].mean():.0f}, {arm} {on[cost].mean():.0f}:"
        f" {ratio.mean():.2f}x fewer (per bed {', '.join(f'{r:.2f}' for r in ratio)});"
        f" steps {on['steps'].mean():.0f}"
    )
    if "early_end_saving" in on:
        saving = [None if pd.isna(v) else round(v, 3) for v in on["early_end_saving"]]
        print(f"    an early end would save (share of the steps, per bed): {saving}")
    print(
        f"    frozen_hits {on['frozen_hits'].tolist()}, frozen_fraction "
        f"{np.round(on['frozen_fraction'].to_numpy(), 3).tolist()}"
    )
    shares = on["frozen_shares"].iloc[0]
    print(
        "    frozen share over the run (first bed, every tenth segment): "
        + ", ".join(f"{s:.2f}" for _, s in shares[::10])
    )


if __name__ == "__main__":
    main()
