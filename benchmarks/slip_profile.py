"""Where along the bed, and at what height, a spreading run moved its bed:
the profile behind a run's one `floor_slip` number (docs/results.md, "The
bottom layer's slip along the bed").

For each run folder and the poured bed it spread, prints:

- the bottom layer's displacement along y (D), pour to end of run, of the
  `floor_displacements` bodies, by SLAB-long stretches of the bed (by where
  each was poured): the median, the largest, and how many bodies;
- the displacement along y and z (D) of all the bed's bodies whose centre
  was poured inside the box, by their height in the poured bed (1 D
  layers): how deep the pass shears the bed;
- the run's `floor_slip` as the workflow measures it (the box's bottom
  layer, the median).

Usage: python benchmarks/slip_profile.py RUN_FOLDER BED_DUMP [RUN_FOLDER BED_DUMP ...]
       [--box 5 20] [--diameter 1e-4]
e.g. the main job's n_s = 5 run on bed 4244:
  python benchmarks/slip_profile.py \\
    "results/spreading/rods/seed4244/blade/n_s~5.0/a_s~10.0/b_s~10.0/velocity~0.1" \\
    results/beds/rods/seed4244/bed.dump
"""

import argparse
from pathlib import Path

import numpy as np

from powderbed.analysis.bed import floor_displacements, floor_slip, run_floor
from powderbed.dem.dump import Bed, read_dump
from powderbed.dem.spreading import FINAL_DUMP, RUN_SUMMARY
from powderbed.dem.summaries import RunSummary

SLAB = 3.0  # [D], the stretches of bed the bottom layer's slip is told by


def body_centres(bed: Bed):
    spheres = bed.spheres[bed.spheres["body"] > 0]
    return spheres.groupby("body")[["y", "z"]].mean()


def profile(run_folder: Path, bed_dump: Path, box: tuple[float, float], diameter: float) -> None:
    run = RunSummary.read(run_folder / RUN_SUMMARY)
    poured, spread = read_dump(bed_dump), read_dump(run_folder / FINAL_DUMP)
    floor, base = run_floor(run, diameter)
    print(f"\n{run_folder} (bed {bed_dump})")

    moved = floor_displacements(poured, spread, floor, base) / diameter
    print(f"  bottom layer, dy by where poured (D), {SLAB:g} D stretches:")
    for start in np.arange(0.0, run.inputs["domain.bed_length"], SLAB):
        slab = moved[moved["y"].between(start, start + SLAB, inclusive="left")]["dy"]
        if len(slab):
            print(
                f"    y {start:5.1f}-{start + SLAB:5.1f}: median {slab.median():+.2f}, "
                f"largest {slab.max():+.2f}, {len(slab)} bodies"
            )

    before, after = body_centres(poured), body_centres(spread)
    both = before.index.intersection(after.index)
    before, shift = before.loc[both] / diameter, (after.loc[both] - before.loc[both]) / diameter
    in_box = before["y"].between(*box)
    print(f"  every body poured in the box (y {box[0]:g}-{box[1]:g} D), by height poured:")
    for bottom in np.arange(0.0, np.ceil(before.loc[in_box, "z"].max())):
        layer = in_box & before["z"].between(bottom, bottom + 1.0, inclusive="left")
        if layer.any():
            print(
                f"    z {bottom:3.0f}-{bottom + 1:3.0f}: median dy {shift.loc[layer, 'y'].median():+.2f}, "
                f"dz {shift.loc[layer, 'z'].median():+.2f}, {int(layer.sum())} bodies"
            )
    slip = floor_slip(poured, spread, (box[0] * diameter, box[1] * diameter), floor, base)
    print(f"  floor_slip {slip['floor_slip'] / diameter:+.3f} D over {slip['n_floor_slip']} bodies")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pairs", nargs="+", help="RUN_FOLDER BED_DUMP, repeated")
    parser.add_argument("--box", nargs=2, type=float, default=[5.0, 20.0], help="[D]")
    parser.add_argument(
        "--diameter", type=float, default=1e-4, help="the rods' sphere diameter D (m)"
    )
    args = parser.parse_args()
    if len(args.pairs) % 2:
        parser.error("give a BED_DUMP after each RUN_FOLDER")
    for run_folder, bed_dump in zip(args.pairs[::2], args.pairs[1::2]):
        profile(Path(run_folder), Path(bed_dump), tuple(args.box), args.diameter)


if __name__ == "__main__":
    main()
