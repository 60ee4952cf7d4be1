"""Throughput of a spreading run, and what each speed-up buys (docs/performance.md).

On replicate beds of the default rod scene (config/config.yaml; poured here
on two ranks at today's timestep), one run after another on one core each,
of the default n_s = 5 blade run:

- r: the bed without its spreader for the same simulated time (the floor, the
  rigid bodies, the guard), as today's code runs it: the reference;
- a: the run as it was before the speed-ups (the code of BASE_COMMIT, checked
  out beside the runs, with TODAY's config values);
- each candidate speed-up alone that is not this code's (a config value on
  the base code);
- c: this code with today's config values: every speed-up kept.

For each it prints particle atom-steps per core-second (blade spheres not
counted), simulated body-seconds per core-second (bodies x simulated time:
this counts a longer timestep), both as ratios to a and to r, and phi_s and
epsilon (the workflow's measure) as mean +/- standard deviation over the
beds. Every figure is measured in this one invocation; run it alone on the
machine.

Usage: python benchmarks/bench_throughput.py [--workdir DIR] [--beds N] [--only r,a,...]
(the base code is a git worktree in DIR/base: `git worktree prune` once DIR is gone)
"""

import argparse
import copy
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from powderbed.analysis.bed import measure_spread
from powderbed.beds import pour_scene_bed
from powderbed.config import scene
from powderbed.dem.summaries import BED_SUMMARY, BedSummary, RunSummary
from powderbed.fidelity import set_knob
from powderbed.prepare import load_config

ROOT = Path(__file__).resolve().parents[1]
SEEDS = (101, 102, 103)
# the code before the speed-ups (its spreading run takes its own timestep)
BASE_COMMIT = "4536427a957d6c98ea3333cdcf9498eec43e547a"
# the config values the speed-ups replaced (none is kept: see VARIANTS)
TODAY = {"contact.timestep_fraction": 0.05}
# variant: (code: "base" or "this", config values, bare). Measured and not
# kept: dt = 0.1 t_c (a contact's restitution off by up to 0.04,
# benchmarks/restitution_timestep.py at 429d18c); the others in docs/performance.md
# (freezing the bed ahead of the blade: that bed slides, benchmarks/bed_motion.py at 429d18c).
# c: this code's one kept speed-up, `fix rigid` on one rank
# (powderbed.dem.scene.Scene.rigid_style).
VARIANTS = {
    "r": ("base", TODAY, True),
    "a": ("base", TODAY, False),
    "dt 0.1 t_c": ("base", {"contact.timestep_fraction": 0.1}, False),
    "c": ("this", TODAY, False),
}
CHILD = """
import json, sys
from powderbed.spreaders.blade import blade_run
job = json.loads(sys.argv[1])
blade_run(job["sections"], job["row"], job["bed"], job["out"], ranks=1, bare=job["bare"])
"""


def with_values(sections: dict, values: dict) -> dict:
    """A copy of `sections` with `values` (dotted keys) set."""
    changed = copy.deepcopy(sections)
    for dotted, value in values.items():
        set_knob(changed, dotted, value)
    return changed


def base_code(workdir: Path) -> Path:
    """BASE_COMMIT's source, checked out in `workdir`."""
    tree = workdir / "base"
    if not tree.exists():
        subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree), BASE_COMMIT],
            check=True,
        )
    return tree / "src"


def run(config: dict, code: Path, values: dict, bed: Path, out: Path, bare: bool) -> dict:
    """One run of `code` (skipped when `out` holds it) on one core: its
    throughput and, spread, its bed's measures."""
    sections = {k: config[k] for k in ("material", "contact", "blade", "run")}
    sections.update({k: scene(config, "rods")[k] for k in ("domain", "spreading")})
    sections = with_values(sections, values)
    row = next(r for r in config["sweep"] if r["n_s"] == 5.0)
    summary_file = out / "run.json"
    if not summary_file.exists():
        job = {"sections": sections, "row": row, "bed": str(bed), "out": str(out), "bare": bare}
        env = {**os.environ, "PYTHONPATH": str(code), "OMP_NUM_THREADS": "1"}
        subprocess.run([sys.executable, "-c", CHILD, json.dumps(job)], check=True, env=env)
    summary = RunSummary.read(summary_file)
    bodies = BedSummary.read(bed / BED_SUMMARY)
    figures = {
        "particle_atom_steps_per_s": bodies.atoms * summary.steps / summary.wall_seconds,
        "body_seconds_per_s": bodies.n_bodies * summary.duration / summary.wall_seconds,
        "wall_seconds": summary.wall_seconds,
        "steps": summary.steps,
    }
    if not bare:
        diameter = config["material"]["sphere_diameter"]
        metrics = measure_spread(out, scene(config, "rods")["analysis"], diameter)
        figures.update(phi_s=metrics["phi_s"], epsilon=metrics["epsilon"])
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workdir", type=Path, default=None, help="reuses the runs it holds")
    parser.add_argument("--beds", type=int, default=len(SEEDS))
    parser.add_argument(
        "--only", default=None, help="comma-separated variants (r, a, c, candidates)"
    )
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="powderbed-throughput-"))
    config = load_config(ROOT / "config/config.yaml")
    seeds = SEEDS[: args.beds]
    variants = VARIANTS
    if args.only:
        variants = {k: v for k, v in variants.items() if k in args.only.split(",")}
    code = {"base": base_code(workdir), "this": ROOT / "src"}
    beds = {
        seed: pour_scene_bed(config, workdir / "beds" / f"bed{seed}", seed, overrides=TODAY)
        for seed in seeds
    }
    results = {}
    for name, (version, values, bare) in variants.items():
        folder = workdir / "runs" / name.replace(" ", "_")
        results[name] = [
            run(config, code[version], values, beds[s], folder / f"bed{s}", bare) for s in seeds
        ]
        (workdir / "throughput.json").write_text(json.dumps(results, indent=2))
    print(f"{len(seeds)} beds (seeds {', '.join(map(str, seeds))}), one core per run, in {workdir}")
    mean = {n: {k: np.mean([r[k] for r in rs]) for k in rs[0]} for n, rs in results.items()}
    for name, rs in results.items():
        m = mean[name]
        line = (
            f"  {name:12s} {m['particle_atom_steps_per_s'] / 1e6:6.2f} M particle atom-steps/s"
            f" {m['body_seconds_per_s']:7.3f} body-s/s"
        )
        for ref in ("a", "r"):
            if ref in mean and ref != name:
                line += (
                    f" | vs {ref}: {m['particle_atom_steps_per_s'] / mean[ref]['particle_atom_steps_per_s']:.2f}x"
                    f" atom-steps, {m['body_seconds_per_s'] / mean[ref]['body_seconds_per_s']:.2f}x body-s"
                )
        if "phi_s" in rs[0]:
            phi, eps = [r["phi_s"] for r in rs], [r["epsilon"] for r in rs]
            line += (
                f" | phi_s {np.mean(phi):.3f} +/- {np.std(phi, ddof=1) if len(phi) > 1 else 0:.3f}"
                f", epsilon {np.mean(eps):.3f} +/- {np.std(eps, ddof=1) if len(eps) > 1 else 0:.3f}"
            )
        print(line)


if __name__ == "__main__":
    main()
