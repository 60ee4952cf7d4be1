"""Benchmark of the main job and of a spreading run's throughput.

1. The default main job (`snakemake --cores 2`, default config) from scratch
   in a temporary directory: wall time.
2. One spreading run of that job against a bare run of the same bed (no blade,
   no dump, no analysis) for the same simulated time, in the same process
   environment: atom-steps per second of each and their ratio, counted over
   the particles' atoms (the work both runs share) and over all atoms (as
   LAMMPS counts them, blade spheres included).

Usage: python benchmarks/bench_spreading.py [--workdir DIR] [--reuse]
"""

import argparse
import json
import tempfile
import time
from pathlib import Path

from workflow_run import run_workflow

from powderbed import catalogue
from powderbed.prepare import load_config
from powderbed.spreaders.blade import blade_run

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("--workdir", type=Path, default=None)
    parser.add_argument(
        "--reuse", action="store_true", help="keep finished results, time only what is left"
    )
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="powderbed-bench-"))
    workdir.mkdir(parents=True, exist_ok=True)
    config = load_config(ROOT / "config/config.yaml")

    start = time.perf_counter()
    run_workflow(workdir)
    main_job = time.perf_counter() - start
    print(
        f"main job (default config, --cores 2): {main_job:.0f} s wall"
        + (" (reused results)" if args.reuse else "")
    )

    seed = config["bed"]["seeds"][0]
    spreading = catalogue.MAIN_SPREADING.format(mix="rods", seed=seed)
    runs = sorted((workdir / spreading / "blade").rglob("run.json"))
    blade_run_info = json.loads(runs[-1].read_text())
    bare_dir = workdir / "bench_bare"
    bare_dir.mkdir(exist_ok=True)
    bed = workdir / catalogue.folder("rainfall_bed", mix="rods", seed=seed)
    sections = {
        k: config[k] for k in ("material", "contact", "domain", "spreading", "blade", "run")
    }
    row = {k: blade_run_info[k] for k in ("n_s", "a_s", "b_s", "velocity")}
    bare = blade_run(sections, row, bed, bare_dir, bare=True).to_dict()
    n_particle_atoms = bare["atoms"]
    blade_particles = n_particle_atoms * blade_run_info["steps"] / blade_run_info["wall_seconds"]
    bare_particles = n_particle_atoms * bare["steps"] / bare["wall_seconds"]
    print(f"spreading run {runs[-1].parent.relative_to(workdir)}:")
    print(
        f"  {blade_run_info['atoms']} atoms ({n_particle_atoms} in particles, "
        f"{blade_run_info['n_blade_spheres']} blade spheres), {blade_run_info['steps']} steps, "
        f"{blade_run_info['wall_seconds']:.1f} s on {blade_run_info['ranks']} rank(s)"
    )
    print(
        f"  particle atom-steps/s: spreading {blade_particles:.3e}, bare {bare_particles:.3e}, "
        f"ratio {blade_particles / bare_particles:.2f}"
    )
    print(
        f"  all atom-steps/s:      spreading {blade_run_info['atom_steps_per_second']:.3e}, "
        f"bare {bare['atom_steps_per_second']:.3e}, "
        f"ratio {blade_run_info['atom_steps_per_second'] / bare['atom_steps_per_second']:.2f}"
    )


if __name__ == "__main__":
    main()
