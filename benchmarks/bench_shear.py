"""Benchmark: what a shear-flow run of the jamming study costs, and what the
stiffness of the bonds that hold a rod together costs and changes.

One point of the default config's grid (its lattice, phi = 0.55, the middle
shear rate, `--strain` units of strain) is run with the configured bond
stiffness and with 1 and 10 k_n. Printed per run: timestep, steps, wall
seconds, microseconds per rod and step, and the steady P* with its standard error; the ratios are against the softest
bonds (1 k_n), measured in the same process. Last, the cost of the default
grid and of config/paper.yaml's, extrapolated from the configured run.

Usage: python benchmarks/bench_shear.py [--workdir DIR] [--strain S] [--phi PHI]
"""

import argparse
import copy
import tempfile
from pathlib import Path

from powderbed.analysis.jamming import dimensionless_pressure
from powderbed.analysis.rheology import read_stress_series, steady_stress
from powderbed.config import shear_templates, shear_timestep_of
from powderbed.dem.scene import Scene
from powderbed.dem.shear import ShearSettings, shear_flow
from powderbed.prepare import load_config

ROOT = Path(__file__).resolve().parents[1]


def run(config: dict, phi: float, rate: float, workdir: Path) -> dict:
    templates, fractions = shear_templates(config)
    info = shear_flow(
        Scene.from_config(config["material"], config["contact"]),
        templates,
        fractions,
        ShearSettings.from_config(config["shear"]),
        phi,
        rate,
        workdir,
    ).to_dict()
    s = steady_stress(read_stress_series(workdir / "stress.txt"))
    k_n = config["contact"]["k_n"]
    steps = info["compression_steps"] + info["shear_steps"]
    return {
        **info,
        "steps": steps,
        "us_per_rod_step": 1e6 * info["wall_seconds"] / (steps * info["n_rods"]),
        "p_star": dimensionless_pressure(s["pressure"], info["d_eqv"], k_n),
        "p_star_error": dimensionless_pressure(s["pressure_error"], info["d_eqv"], k_n),
    }


def grid_cost(config: dict, seconds_per_rod_step: float) -> float:
    """Single-core seconds of a config's whole grid at the measured cost per
    rod and step (compression counted as one unit of strain)."""
    s = config["shear"]
    dt = shear_timestep_of(config)
    steps = sum((s["strain"] + 1.0) / (rate * dt) for rate in s["shear_rates"])
    return steps * len(s["volume_fractions"]) * s["lattice"] ** 3 * seconds_per_rod_step


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workdir", type=Path, default=None)
    parser.add_argument("--strain", type=float, default=3.0)
    parser.add_argument("--phi", type=float, default=0.55)
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="bench_shear_"))
    default = load_config(ROOT / "config/config.yaml")
    config = copy.deepcopy(default)
    config["shear"]["strain"] = args.strain
    rates = sorted(config["shear"]["shear_rates"])
    rate = rates[len(rates) // 2]
    configured = config["shear"]["bond_stiffness"]

    results = {}
    for stiffness in sorted({1.0, configured, 10.0}):
        c = copy.deepcopy(config)
        c["shear"]["bond_stiffness"] = stiffness
        results[stiffness] = run(c, args.phi, rate, workdir / f"bonds{stiffness:g}")
    base = results[1.0]
    print(
        f"shear flow: {base['n_rods']} rods, phi = {args.phi}, gamma-dot = {rate:g} 1/s, "
        f"{args.strain:g} strain after the compression, 1 rank"
    )
    print(
        f"{'bonds [k_n]':>11} {'dt [s]':>10} {'steps':>8} {'wall [s]':>9} {'us/rod/step':>12} "
        f"{'wall ratio':>10} {'P*':>10} {'+/-':>9}"
    )
    for stiffness, r in results.items():
        print(
            f"{stiffness:>11g} {r['timestep']:>10.3g} {r['steps']:>8d} {r['wall_seconds']:>9.1f} "
            f"{r['us_per_rod_step']:>12.3f} {r['wall_seconds'] / base['wall_seconds']:>10.2f} "
            f"{r['p_star']:>10.3g} {r['p_star_error']:>9.2g}"
        )
    per_rod_step = results[configured]["us_per_rod_step"] * 1e-6
    paper = load_config(ROOT / "config/config.yaml", ROOT / "config/paper.yaml")
    for name, c in (("default config", default), ("config/paper.yaml", paper)):
        hours = grid_cost(c, per_rod_step) / 3600
        print(f"{name}: whole grid ~ {hours:.3g} core-hours at the measured cost per rod-step")


if __name__ == "__main__":
    main()
