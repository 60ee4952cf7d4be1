"""How close to the surface the Voronoi box may reach: the bias of phi_s
against the box top's depth below the mean surface (docs/results.md,
"How deep the box sits"; config `analysis.box.depth_below_surface`).

Beds whose answer is known: replicate poured beds of the default rod scene
(poured here on two ranks, as in bench_throughput.py) cut at a height H,
every body whose centre lies above H removed. A body's radical Voronoi cell
next to the new free surface stretches into the void above it; in the uncut
bed the same body's cell is bounded by the bodies above. So for a box whose
top lies `depth` below the cut bed's mean surface, the phi_s of the cut bed
minus the phi_s of the uncut bed over the same box and the same bodies is the
bias the free surface puts on the measure, all else equal. Cuts: flat at H,
and rough (H plus a random height per body, uniform over +/- ROUGH), the
spread layer's surface being rough. Printed: the bias (mean, and its range
over beds and cuts) and the bodies measured, per depth.

Usage: python benchmarks/box_depth_bias.py [--workdir DIR] [--beds N]
"""

import argparse
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
from bench_throughput import ROOT, SEEDS, pour

from powderbed.analysis.bed import analyse_bed, body_volumes
from powderbed.analysis.voronoi import GHOST_RADII, laguerre_volumes, solid_fraction
from powderbed.dem.dump import Bed, read_dump
from powderbed.dem.summaries import BED_DUMP, BED_SUMMARY, BedSummary
from powderbed.prepare import load_config

DEPTHS = (0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0)  # D
CUTS = (5.0, 7.0)  # H, D above the floor (the poured beds are ~10 D thick)
ROUGH = 1.0  # D
SAMPLES = 2000  # surface heights for the mean surface


def cut(bed: Bed, height: float, rough: float, rng: np.random.Generator) -> Bed:
    """The bed without the bodies whose centre (mean of their sphere centres)
    lies above `height` (plus, per body, a uniform random +/- `rough`)."""
    centres = bed.spheres.groupby("body")["z"].mean()
    limit = height + rng.uniform(-rough, rough, len(centres))
    kept = centres.index[centres.to_numpy() <= limit]
    return Bed(
        spheres=bed.spheres[bed.spheres["body"].isin(kept)],
        box=bed.box,
        periodic=bed.periodic,
        step=bed.step,
    )


def cells_by_body(bed: Bed) -> pd.Series:
    s = bed.spheres
    xyz, r = s[["x", "y", "z"]].to_numpy(), s["radius"].to_numpy()
    cells = laguerre_volumes(xyz, r, bed.box, bed.periodic, ghost_cutoff=GHOST_RADII * r.max())
    return pd.Series(cells, index=s["body"].to_numpy()).groupby(level=0).sum()


def bias(
    bed: Bed,
    cells: pd.Series,
    cut_bed: Bed,
    cut_cells: pd.Series,
    depth: float,
    footprint: np.ndarray,
    types: dict,
) -> tuple[float, int]:
    """phi_s of the cut bed over the workflow's box `depth` below its mean
    surface, minus the phi_s of the same bodies with their cells in the uncut
    bed (`cells`; `cut_cells` theirs in the cut bed); and how many bodies that is."""
    options = {"n_samples": SAMPLES, "type_volumes": types, "floor": 0.0, "all_bodies": True}
    box = np.array(analyse_bed(cut_bed, footprint, depth=depth, **options)["box"])
    s = cut_bed.spheres
    inside = np.all(
        (s[["x", "y", "z"]].to_numpy() >= box[:, 0]) & (s[["x", "y", "z"]].to_numpy() <= box[:, 1]),
        axis=1,
    )
    wholly = pd.Series(inside, index=s["body"].to_numpy()).groupby(level=0).all()
    chosen = wholly.index[wholly.to_numpy()]
    if len(chosen) == 0:
        return np.nan, 0
    period = float(bed.box[0][1] - bed.box[0][0])
    volumes = body_volumes(s, period, types).loc[chosen]
    return solid_fraction(cut_cells, volumes) - solid_fraction(cells, volumes), len(chosen)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workdir", type=Path, default=None, help="reuses the beds it holds")
    parser.add_argument("--beds", type=int, default=len(SEEDS))
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="powderbed-depth-"))
    config = load_config(ROOT / "config/config.yaml")
    d = config["material"]["sphere_diameter"]
    rng = np.random.default_rng(7)
    rows = {depth: [] for depth in DEPTHS}
    for seed in SEEDS[: args.beds]:
        folder = pour(config, workdir / "beds", seed)
        bed = read_dump(folder / BED_DUMP)
        summary = BedSummary.read(folder / BED_SUMMARY)
        length = bed.spheres["y"].max() - bed.spheres["y"].min()
        y0 = bed.spheres["y"].min()
        footprint = np.array([bed.box[0], [y0 + 0.15 * length, y0 + 0.85 * length]])
        cells = cells_by_body(bed)
        for height in CUTS:
            for rough in (0.0, ROUGH):
                cut_bed = cut(bed, height * d, rough * d, rng)
                cut_cells = cells_by_body(cut_bed)
                for depth in DEPTHS:
                    rows[depth].append(
                        bias(
                            bed,
                            cells,
                            cut_bed,
                            cut_cells,
                            depth * d,
                            footprint,
                            summary.type_volumes,
                        )
                    )
    n = len(rows[DEPTHS[0]])
    print(
        f"{args.beds} beds x {len(CUTS)} heights x flat/rough (+/- {ROUGH:g} D) = {n} cut "
        f"beds; phi_s(cut) - phi_s(uncut) over the same box and bodies:"
    )
    print("| depth below the mean surface (D) | bias: mean | range | bodies measured (mean) |")
    print("| --- | --- | --- | --- |")
    for depth, values in rows.items():
        b = np.array([v[0] for v in values])
        bodies = np.mean([v[1] for v in values])
        print(
            f"| {depth:g} | {np.nanmean(b):+.4f} | {np.nanmin(b):+.4f} .. {np.nanmax(b):+.4f} "
            f"| {bodies:.0f} |"
        )


if __name__ == "__main__":
    main()
