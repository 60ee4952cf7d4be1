"""Is the layer at rest when the bed is measured? phi_s, the layer measure,
epsilon and the bodies in flight against how long the spreader stands still
after its pass (config `spreading.settle_time`, `grain_study.settle_time`;
docs/results.md, "The settle after the pass"), and what each settle costs.

When a spreader stops, the far end of the measurement box was spread only a
few ms before (2.5 D at 0.2 m/s: 1.25 ms), so that part of the layer is still
moving; and the heap it pushed is thrown on past the bed's end, where a
machine's overflow takes it. Each case is run here from one poured bed of the
default config (the workflow's beds and decks, one rank), once per settle
time, the pass the same in every run; "slower" runs the same case at half
the speed with no settle (the other way to a layer at rest). Printed per run:
steps, wall seconds and their ratio to the run without settle, phi_s (box),
phi_layer_surface, epsilon, bodies in flight over the layer / pushed off the
bed (overflow) / in flight in all.

Usage: python benchmarks/settle_after_pass.py [--workdir DIR] [--cases ...]
       [--settle MS ...] [--slower]
"""

import argparse
import copy
import json
import tempfile
from pathlib import Path

from bench_grain_spreading import grain_molecules
from bench_throughput import ROOT, pour

from powderbed.analysis.bed import measure_spread
from powderbed.config import grain_study_blade, scene, straight_edge
from powderbed.dem.rainfall import pour_bed
from powderbed.dem.summaries import BED_SUMMARY
from powderbed.prepare import load_config
from powderbed.spreaders.blade import blade_run
from powderbed.spreaders.roller import roller_of
from powderbed.spreaders.runs import spread_run

# case: mix, seed, spreader, velocity (m/s); the grain seed is the main job's
# worst bed for flight at 0.2 m/s
CASES = {
    "grains-blade": ("grains", 4243, "blade", 0.2),
    "grains-roller": ("grains", 4242, "roller", 0.2),
    "rods-straight-edge": ("rods", 4242, "straight edge", 0.1),
    "rods-n_s5": ("rods", 4242, "n_s 5", 0.1),
}


def sections_of(config: dict, mix: str, seed: int, settle: float) -> dict:
    s = scene(config, mix, seed)
    sections = {
        k: copy.deepcopy(config[k]) for k in ("material", "contact", "blade", "roller", "run")
    }
    sections.update({k: copy.deepcopy(s[k]) for k in ("domain", "bed", "spreading")})
    sections["spreading"]["settle_time"] = settle
    return sections


def bed_for(config: dict, workdir: Path, mix: str, seed: int) -> Path:
    """The poured bed of `mix` and `seed`, as the workflow pours it."""
    if mix == "rods":
        return pour(config, workdir / "rods", seed)
    out = workdir / "grains" / f"bed{seed}"
    if not (out / BED_SUMMARY).exists():
        (workdir / "grains").mkdir(parents=True, exist_ok=True)
        templates = grain_molecules(config, workdir / "grains")
        sections = sections_of(config, mix, seed, 0.0)
        n = len(templates)
        pour_bed(sections, templates, [1 / n] * n, out, ranks=2)
    return out


def spread_case(config: dict, case: str, bed: Path, out: Path, settle: float, slow: float) -> dict:
    mix, seed, spreader, velocity = CASES[case]
    sections = sections_of(config, mix, seed, settle)
    velocity *= slow
    if not (out / "run.json").exists():
        if spreader == "roller":
            spread_run(sections, roller_of(sections, velocity), bed, out)
        else:
            row = {
                "grains": grain_study_blade(config),
                "rods": straight_edge(config)
                if spreader == "straight edge"
                else next(r for r in config["sweep"] if r["n_s"] == 5.0),
            }[mix]
            blade_run(sections, {**row, "velocity": velocity}, bed, out)
    run = measure_spread(
        out, scene(config, mix, seed)["analysis"], config["material"]["sphere_diameter"]
    )
    return {**json.loads((out / "run.json").read_text()), **run}


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("--workdir", type=Path, default=None)
    parser.add_argument("--cases", nargs="+", choices=sorted(CASES), default=sorted(CASES))
    parser.add_argument("--settle", nargs="+", type=float, default=[0, 5, 10, 15, 20], help="ms")
    parser.add_argument("--slower", action="store_true", help="also each case at V/2, no settle")
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="powderbed-settle-"))
    config = load_config(ROOT / "config/config.yaml")
    for case in args.cases:
        mix, seed, spreader, velocity = CASES[case]
        bed = bed_for(config, workdir, mix, seed)
        runs = [(f"settle {ms:g} ms", ms / 1e3, 1.0) for ms in args.settle]
        if args.slower:
            runs.append(("V/2, settle 0 ms", 0.0, 0.5))
        print(f"\n{case}: {mix} bed seed {seed}, {spreader} at {velocity} m/s, 1 rank")
        print(
            f"  {'run':18s} {'steps':>8s} {'wall s':>7s} {'cost':>5s} {'phi_s':>6s} "
            f"{'phi_ls':>6s} {'eps':>5s}  in flight over layer / overflow / in flight"
        )
        base = None
        for name, settle, slow in runs:
            folder = workdir / case / f"{name.replace(' ', '_').replace('/', '')}"
            r = spread_case(config, case, bed, folder, settle, slow)
            base = base or r["wall_seconds"]
            print(
                f"  {name:18s} {r['steps']:8d} {r['wall_seconds']:7.1f} {r['wall_seconds'] / base:5.2f} "
                f"{r['phi_s']:6.3f} {r['phi_layer_surface']:6.3f} {r['epsilon']:5.2f}  "
                f"{r['n_airborne_layer']:3d} of {r['n_bodies_total'] + r['n_airborne'] - r['n_overflow']:3d}"
                f" / {r['n_overflow']:3d} / {r['n_airborne']:3d}",
                flush=True,
            )


if __name__ == "__main__":
    main()
