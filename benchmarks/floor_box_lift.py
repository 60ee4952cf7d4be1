"""phi_s of the scene study's runs with the measurement box's bottom on the
floor and 1 D above it (docs/results.md, "The default 6 D x 24 D bed on both
floors"): lifted, the box leaves the bottom layer out on both floors, so the
smooth wall's and the rough base's phi_s are measured alike.

Usage: python benchmarks/floor_box_lift.py [--runs results/finite_size/L24.0]
       [--box-y 5 20] [--lift 1.0] [--depth 1.0]
"""

import argparse
from pathlib import Path

import numpy as np

from powderbed.analysis.bed import analyse_bed
from powderbed.dem.base import BASE_HEIGHT
from powderbed.dem.dump import read_dump
from powderbed.dem.spreading import FINAL_DUMP, RUN_SUMMARY
from powderbed.dem.summaries import RunSummary, base_type


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=Path, default=Path("results/finite_size/L24.0"))
    parser.add_argument("--box-y", type=float, nargs=2, default=[5.0, 20.0], help="[D]")
    parser.add_argument("--lift", type=float, default=1.0, help="[D] above the floor")
    parser.add_argument(
        "--depth", type=float, default=1.0, help="[D], the box's top below the surface"
    )
    args = parser.parse_args()
    print("floor seed blade: phi_s (bodies) from the floor | lifted")
    for summary in sorted(args.runs.glob(f"*/seed*/blade/*/*/*/*/{RUN_SUMMARY}")):
        run = RunSummary.read(summary)
        d = run.inputs["material.sphere_diameter"]
        bed = read_dump(summary.parent / FINAL_DUMP)
        rough = run.inputs["domain.floor"] == "rough"
        floor = BASE_HEIGHT * d if rough else 0.0
        measured = []
        for lift in (0.0, args.lift):
            m = analyse_bed(
                bed,
                footprint=np.array([bed.box[0], np.array(args.box_y) * d]),
                z_range=(floor + lift * d, None),
                depth=args.depth * d,
                type_volumes=run.type_volumes,
                mean_volume=run.mean_body_volume,
                floor=0.0,
                base_type=base_type(len(run.type_volumes)) if rough else None,
            )
            measured.append(f"{m['phi_s']:.3f} ({m['n_bodies']})")
        blade = (
            "straight edge" if np.isinf(run.spreader["n_s"]) else f"n_s = {run.spreader['n_s']:g}"
        )
        seed = summary.parts[-7]
        print(f"{run.inputs['domain.floor']} {seed} {blade}: {measured[0]} | {measured[1]}")


if __name__ == "__main__":
    main()
