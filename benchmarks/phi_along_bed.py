"""phi_s along a finished scene-study run's bed, with no run of its own: the
measurement box cut along y into `--pieces` equal boxes, each measured as
analyse_run measures the whole (powderbed.analysis.bed.measure_spread).

The heap grows as the spreader travels (10-11 D high at a 24 D bed's box,
14 D at a 96 D bed's: docs/results.md), so if the layer depended on the
heap's size, a long bed's layer would change along its pass. Each piece's
phi_s, phi_s_lifted, layer solid height and floor slip are printed (lengths
in D), then the least-squares slope of each against the piece's centre, per
10 D, with its 95 % interval (scipy.stats.linregress). The pieces of one bed
are neighbours, not replicates: the interval takes them as independent,
which they are only roughly (a body's cell can border the next piece).

Usage: python benchmarks/phi_along_bed.py RUN [RUN ...] [--pieces 4]
       (a run's folder under results/finite_size, with metrics.json)
"""

import argparse
import copy
import json
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from powderbed.analysis.bed import measure_spread
from powderbed.finite_size import study_scene
from powderbed.prepare import load_config

ROOT = Path(__file__).resolve().parents[1]


def along(run: Path, pieces: int, config: dict) -> pd.DataFrame:
    """A row per piece of the run's box (module docstring), lengths in D."""
    metrics = json.loads((run / "metrics.json").read_text())
    diameter = config["material"]["sphere_diameter"]
    analysis = study_scene(config, metrics["bed_length"], metrics["floor"])["analysis"]
    # results/finite_size/rods/L{length}/{floor}/seed{seed}/blade/n_s~/a_s~/b_s~/velocity~
    bed_dump = run.parents[4] / "bed.dump"
    edges = np.linspace(*analysis["box"]["y"], pieces + 1)
    rows = []
    for start, end in zip(edges[:-1], edges[1:]):
        piece = copy.deepcopy(analysis)
        piece["box"]["y"] = [float(start), float(end)]
        m = measure_spread(run, piece, diameter, bed_dump)
        rows.append(
            {
                "y_from": start,
                "y_to": end,
                "phi_s": m["phi_s"],
                "phi_s_lifted": m["phi_s_lifted"],
                "n_bodies": m["n_bodies"],
                "layer_solid_height": m["layer_solid_height"] / diameter,
                "floor_slip": m["floor_slip"] / diameter,
            }
        )
    return pd.DataFrame(rows)


def slope_per_10d(pieces: pd.DataFrame, column: str) -> tuple[float, float, float]:
    """The slope of `column` against the pieces' centres, per 10 D, and its
    95 % interval."""
    fit = stats.linregress((pieces["y_from"] + pieces["y_to"]) / 2, pieces[column])
    half = stats.t.ppf(0.975, len(pieces) - 2) * fit.stderr
    return 10 * fit.slope, 10 * (fit.slope - half), 10 * (fit.slope + half)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--pieces", type=int, default=4)
    args = parser.parse_args()
    if args.pieces < 3:
        parser.error(f"--pieces {args.pieces}: a slope's interval needs 3 pieces or more")
    config = load_config(ROOT / "config/config.yaml")
    for run in args.runs:
        pieces = along(run, args.pieces, config)
        print(run)
        print(pieces.to_string(index=False, float_format=lambda x: f"{x:.3f}"))
        for column in ("phi_s", "phi_s_lifted", "layer_solid_height", "floor_slip"):
            s, lo, hi = slope_per_10d(pieces, column)
            print(f"  {column} slope per 10 D: {s:+.4f} [{lo:+.4f}, {hi:+.4f}]")


if __name__ == "__main__":
    main()
