"""Benchmark: what a realistic-grain spreading run costs beside a rod run.

Both beds are poured in the grain study's domain of the default config with
the same number of bodies (the rod bed's thickness is chosen for that), then
spread by the grain study's optimised blade at its lowest velocity. Printed:
wall seconds per body and per simulated second of each run and their ratio,
with atoms per body and timesteps, all measured here in the same process.

Usage: python benchmarks/bench_grain_spreading.py [--workdir DIR] [--config FILE]
"""

import argparse
import json
import tempfile
from pathlib import Path

from powderbed.beds import pour_scene_bed
from powderbed.config import grain_study_blade, scene
from powderbed.dem.summaries import BED_SUMMARY, BedSummary
from powderbed.grains.grain import msa_report
from powderbed.grains.molecule import read_molecule, write_molecule
from powderbed.grains.rods import write_rod_molecules
from powderbed.grains.sem import reconstruct
from powderbed.prepare import load_config
from powderbed.spreaders.blade import blade_run

ROOT = Path(__file__).resolve().parents[1]


def grain_molecules(config: dict, folder: Path) -> list[Path]:
    """The molecule files of the configured grains, as the pipeline makes them."""
    g, density = config["grains"], config["material"]["density"]
    paths = []
    for name, size in g["sizes"].items():
        path = folder / f"grain_{name}.mol"
        if not path.exists():
            mesh = reconstruct(ROOT / "resources/sem" / f"{name}.png", size)
            template, _ = msa_report(
                mesh, g["cells"], g["smoothing"], density, f"grain_{name}", g["radii"]
            )
            write_molecule(path, template)
        paths.append(path)
    return paths


def pour_and_spread(config, name, templates, fractions, thickness, workdir) -> dict:
    """A bed of `templates` in the grain study's scene, `thickness` D thick,
    and the grain study's blade across it at its slowest V."""
    seed = config["grain_study"]["seeds"][0]
    out = pour_scene_bed(
        config,
        workdir / name,
        seed,
        mix="grains",
        templates=templates,
        fractions=fractions,
        ranks=1,
        overrides={"bed.thickness": thickness},
    )
    poured = BedSummary.read(out / BED_SUMMARY)
    s = scene(config, "grains", seed)
    sections = {
        "material": config["material"],
        "contact": config["contact"],
        "domain": s["domain"],
        "spreading": s["spreading"],
        "blade": config["blade"],
        "run": config["run"],
    }
    blade = grain_study_blade(config)
    row = {**blade, "velocity": min(config["grain_study"]["velocities"])}
    run = blade_run(sections, row, bed=out, out=out / "run").to_dict()
    cost = run["wall_seconds"] / (poured.n_bodies * run["duration"])
    return {**run, "bodies": poured.n_bodies, "particle_atoms": poured.atoms, "cost": cost}


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("--workdir", type=Path, default=None)
    parser.add_argument("--config", type=Path, default=ROOT / "config/config.yaml")
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="powderbed-grain-bench-"))
    workdir.mkdir(parents=True, exist_ok=True)
    # a config other than the default is an overlay on it
    config = load_config(ROOT / "config/config.yaml", args.config)
    density = config["material"]["density"]

    grains = grain_molecules(config, workdir)
    n = len(grains)
    study = scene(config, "grains")
    grain = pour_and_spread(
        config, "grains", grains, [1 / n] * n, study["bed"]["thickness"], workdir
    )
    # the rod bed's thickness that pours as many bodies as the grain bed
    m, r = config["material"], config["rods"]
    rods = write_rod_molecules(
        workdir, r["aspect_ratios"], m["sphere_diameter"], r["overlap"], m["density"]
    )
    fractions = config["rods"]["fractions"]
    rod_volume = sum(f * read_molecule(p, density).props.volume for f, p in zip(fractions, rods))
    grain_volume = json.loads((workdir / "grains/bed.json").read_text())["mean_body_volume"]
    rod = pour_and_spread(
        config,
        "rods",
        rods,
        fractions,
        study["bed"]["thickness"] * rod_volume / grain_volume,
        workdir,
    )
    print("one spreading run, optimised blade of the grain study, 1 rank each:")
    for name, r in (("grains 1-6", grain), ("rod mix", rod)):
        print(
            f"  {name:10s}: {r['bodies']} bodies, {r['particle_atoms'] / r['bodies']:.1f} spheres/body "
            f"(+{r['n_blade_spheres']} blade spheres), "
            f"dt {r['timestep']:.3e} s, {r['steps']} steps, {r['wall_seconds']:.1f} s wall, "
            f"{r['cost']:.3e} s per body per simulated second"
        )
    print(f"  ratio grains / rods: {grain['cost'] / rod['cost']:.2f}")


if __name__ == "__main__":
    main()
