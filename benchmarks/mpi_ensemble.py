"""Do 2 MPI ranks give the phi_s distribution of 1? The ensemble statement
that tests/test_mpi.py leaves out: one run on 2 ranks is another realisation
of the chaotic flow than the same run on 1, so only many beds can say whether
the decomposition biases the answer.

Each seed pours a bed of the test suite's rod scene (tests/conftest.py
ROD_SCENE: 6 D x 14 D, 6 D thick, gap 4 D; the test config otherwise), which
the blade of its last sweep row spreads once on 1 rank and once on 2; phi_s
(box 2-12 D, from the surface down) and the bodies pushed off the bed
(n_overflow) are measured as the workflow measures them. Printed: each bed's pair, then the 2 - 1 rank differences paired by bed
with their 95 % interval, beside the spread between beds.

Usage: python benchmarks/mpi_ensemble.py [--seeds 11 12 ...] [--workdir DIR]
"""

import argparse
import tempfile
from pathlib import Path

import pandas as pd

from powderbed.analysis.bed import measure_spread
from powderbed.analysis.sweep import difference, mean_interval
from powderbed.config import scene
from powderbed.dem.rainfall import pour_bed
from powderbed.dem.spreading import RUN_SUMMARY
from powderbed.dem.summaries import BED_SUMMARY
from powderbed.grains.rods import write_rod_molecules
from powderbed.prepare import load_config
from powderbed.spreaders.blade import blade_run

ROOT = Path(__file__).resolve().parents[1]
# tests/conftest.py's ROD_SCENE, and the box its tests measure
SCENE = {
    "domain": {"width": 6.0, "bed_length": 14.0, "floor": "smooth"},
    "bed": {"thickness": 6.0},
    "spreading": {"gap": 4.0},
    "analysis": {"box": {"y": [2.0, 12.0], "depth_below_surface": 0.0}},
}


def rod_scene_config() -> dict:
    config = load_config(ROOT / "config/config.yaml", ROOT / ".test/config/config.yaml")
    for section, values in SCENE.items():
        config[section] = {**config[section], **values}
    return config


def sections_of(config: dict, seed: int) -> dict:
    s = scene(config, "rods", seed)
    sections = {k: config[k] for k in ("material", "contact", "blade", "run")}
    return {**sections, **{k: s[k] for k in ("domain", "bed", "spreading")}}


def bed_of(config: dict, workdir: Path, seed: int) -> Path:
    out = workdir / f"bed{seed}"
    if not (out / BED_SUMMARY).exists():
        m, r = config["material"], config["rods"]
        (workdir / "templates").mkdir(parents=True, exist_ok=True)
        templates = write_rod_molecules(
            workdir / "templates",
            r["aspect_ratios"],
            m["sphere_diameter"],
            r["overlap"],
            m["density"],
        )
        pour_bed(sections_of(config, seed), templates, r["fractions"], out)
    return out


def spread(config: dict, workdir: Path, seed: int, ranks: int) -> dict:
    out = workdir / f"seed{seed}_ranks{ranks}"
    if not (out / RUN_SUMMARY).exists():
        out.mkdir(parents=True, exist_ok=True)
        row = config["sweep"][-1]
        blade_run(sections_of(config, seed), row, bed_of(config, workdir, seed), out, ranks=ranks)
    m = measure_spread(out, config["analysis"], config["material"]["sphere_diameter"])
    return {"phi_s": m["phi_s"], "n_overflow": m["n_overflow"], "n_bodies": m["n_bodies"]}


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("--seeds", nargs="+", type=int, default=list(range(11, 21)))
    parser.add_argument("--workdir", type=Path, default=None)
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="powderbed-mpi-"))
    config = rod_scene_config()
    rows = []
    print(f"{'seed':>5s} {'phi_s 1':>8s} {'phi_s 2':>8s} {'overflow 1':>10s} {'overflow 2':>10s}")
    for seed in args.seeds:
        one, two = (spread(config, workdir, seed, ranks) for ranks in (1, 2))
        rows.append({"seed": seed, **{f"{k}_1": v for k, v in one.items()}})
        rows[-1].update({f"{k}_2": v for k, v in two.items()})
        print(
            f"{seed:5d} {one['phi_s']:8.4f} {two['phi_s']:8.4f} "
            f"{one['n_overflow']:10d} {two['n_overflow']:10d}",
            flush=True,
        )
    table = pd.DataFrame(rows).set_index("seed")
    for measure in ("phi_s", "n_overflow"):
        d = difference(table[f"{measure}_2"], table[f"{measure}_1"])
        spread_1 = mean_interval(table[f"{measure}_1"])
        print(
            f"{measure}: 2 - 1 ranks {d['difference']:+.4f} [{d['lo']:+.4f}, {d['hi']:+.4f}] "
            f"({d['pairing']}, {d['n']} beds); 1 rank over beds {spread_1['mean']:.4f} "
            f"+/- {spread_1['ci95']:.4f} (sd {spread_1['se'] * spread_1['n'] ** 0.5:.4f})"
        )
    print(f"(runs in {workdir})")


if __name__ == "__main__":
    main()
