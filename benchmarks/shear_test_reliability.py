"""How often do the shear tests that judge one chaotic realisation fail by
chance? tests/test_shear.py runs the rod mix at phi = 0.3 at two shear rates
a factor 2 apart (64 rods, 8 strain units, lattice seed 5) and asserts
(1) the Bagnold exponent log(P_fast / P_slow) / log 2 is 2 +/- 0.25 and
(2) Eq. 7's steady pressure is LAMMPS's within 3 standard errors, at each
rate. This reruns that pair from other lattice seeds (the same scene, the
same code) and prints each seed's exponent and |Eq. 7 - LAMMPS| / error,
then the fraction of seeds on which each assertion would fail: the tests'
false-failure rate, with its 95 % (Wilson) interval.

Usage: python benchmarks/shear_test_reliability.py [--seeds 1 2 ...] [--workdir DIR]
"""

import argparse
import math
import tempfile
from pathlib import Path

import numpy as np

from powderbed.analysis.rheology import read_stress_series, steady_stress
from powderbed.dem import shear
from powderbed.dem.scene import Scene
from powderbed.grains.rods import rod_template

# tests/test_shear.py's scene and dilute runs
D, RHO = 1e-4, 1300.0
CONTACT = {
    "k_n": 1500.0,
    "restitution": 0.5,
    "kt_over_kn": 2 / 7,
    "gammat_over_gamman": 0.5,
    "friction": 0.5,
    "rolling_friction": 0.005,
    "timestep_fraction": 0.05,
}
ROD_MIX = [(1.5, 0.5), (2.0, 0.3), (2.5, 0.2)]
RATES = (2000.0, 4000.0)
PHI, STRAIN = 0.3, 8.0
EXPONENT_TOLERANCE = 0.25
ERRORS = 3.0


def dilute_pair(workdir: Path, seed: int) -> list[dict]:
    scene = Scene.from_config({"sphere_diameter": D, "density": RHO, "gravity": 0.0}, CONTACT)
    templates = [rod_template(a, D, 0.5, RHO) for a, _ in ROD_MIX]
    settings = shear.ShearSettings.from_config(
        {
            "lattice": 4,
            "strain": STRAIN,
            "sample_strain": 0.01,
            "bond_stiffness": 3.0,
            "initial_velocity": 1.0,
            "seed": seed,
        }
    )
    out = []
    for rate in RATES:
        folder = workdir / f"seed{seed}" / f"rate{rate:g}"
        if not (folder / "stress.txt").exists():
            shear.shear_flow(scene, templates, [f for _, f in ROD_MIX], settings, PHI, rate, folder)
        out.append(steady_stress(read_stress_series(folder / "stress.txt")))
    return out


def wilson(k: int, n: int) -> tuple[float, float]:
    z = 1.96
    centre = (k + z * z / 2) / (n + z * z)
    half = z * math.sqrt(k * (n - k) / n + z * z / 4) / (n + z * z)
    return max(0.0, centre - half), min(1.0, centre + half)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("--seeds", nargs="+", type=int, default=list(range(1, 13)))
    parser.add_argument("--workdir", type=Path, default=None)
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="powderbed-shear-"))
    bagnold_fails, eq7_fails = 0, 0
    print(f"{'seed':>5s} {'exponent':>9s} {'|Eq7-LAMMPS|/error slow':>24s} {'fast':>6s}")
    exponents = []
    for seed in args.seeds:
        slow, fast = dilute_pair(workdir, seed)
        exponent = math.log(fast["pressure"] / slow["pressure"]) / math.log(2.0)
        exponents.append(exponent)
        gaps = [
            abs(s["pressure"] - s["pressure_lammps"]) / s["pressure_error"] for s in (slow, fast)
        ]
        bagnold_fails += abs(exponent - 2.0) > EXPONENT_TOLERANCE
        eq7_fails += any(g >= ERRORS for g in gaps)
        print(f"{seed:5d} {exponent:9.3f} {gaps[0]:24.2f} {gaps[1]:6.2f}", flush=True)
    n = len(args.seeds)
    print(
        f"exponent {np.mean(exponents):.3f} +/- {np.std(exponents, ddof=1):.3f} (sd) over {n} seeds"
    )
    for name, k in (
        ("Bagnold exponent 2 +/- 0.25", bagnold_fails),
        ("Eq. 7 within 3 errors", eq7_fails),
    ):
        lo, hi = wilson(k, n)
        print(f"{name}: fails on {k} of {n} seeds (95 % interval {lo:.2f}-{hi:.2f})")
    print(f"(runs in {workdir})")


if __name__ == "__main__":
    main()
