"""Where a spreading run's bed moves, seen on its frames (`frames/`, dumped by
the scene study's runs: `finite_size.frames`), with no run of its own: the
successor of bed_motion.py for the active window (docs/performance.md, "How
much of the bed is at rest").

The frames hold positions, not velocities: a body is at rest between two
frames when none of its spheres moved farther than REST times the time
between them (at 48 frames over a 96 D pass, 2.3 ms: longer than the
window's `rest_time`, so the share is if anything low). For each pair of
frames it prints, lengths in D:

- the spreader's lowest point and front (the lowest point plus a_s);
- how far ahead of the front the bed moves: where the first 3 D slab along y
  whose bodies' median speed is at most REST starts ("all" where none is);
- how far behind the lowest point the layer still moves, the same way;
- the share of the bodies' spheres at rest: the most the window could freeze.

and the mean share over the run, which bounds the window's saving at
1 / (1 - share).

Usage: python benchmarks/frame_motion.py RUN [RUN ...]   (a run's folder, with run.json and frames/)
"""

import argparse
import json
from pathlib import Path

import numpy as np
import pandas as pd

from powderbed.analysis.heap import spreader_travel
from powderbed.dem.dump import read_dump, read_snapshot
from powderbed.dem.spreading import FINAL_DUMP, FRAMES, RUN_SUMMARY

REST = 1.0e-3  # m/s, the window's rest_speed
SLAB = 3.0  # D


def frame_motion(run: Path) -> pd.DataFrame:
    """A row per pair of consecutive frames (module docstring)."""
    summary = json.loads((run / RUN_SUMMARY).read_text())
    d = summary["material.sphere_diameter"]
    paths = sorted((run / FRAMES).glob("frame.*.dump"), key=lambda p: int(p.name.split(".")[1]))
    first = read_dump(run / FINAL_DUMP).step - summary["steps"]
    rows, before = [], None
    for path in paths:
        table, box = read_snapshot(path)
        # bodies only: the rough base is molecule 0
        table = table[table["mol"] > 0].sort_values("id").set_index("id")
        step = int(path.name.split(".")[1])
        if before is not None:
            seconds = (step - before[1]) * summary["timestep"]
            moved = table[["x", "y", "z"]] - before[0][["x", "y", "z"]]
            period = box[0, 1] - box[0, 0]
            moved["x"] = (moved["x"] + period / 2) % period - period / 2
            table["speed"] = np.linalg.norm(moved.to_numpy(), axis=1) / seconds
            bodies = table.groupby("mol").agg(
                y=("y", "mean"), speed=("speed", "max"), spheres=("y", "size")
            )
            lowest = summary["spreader_start_y"] + spreader_travel(summary, step - first)
            front = lowest + summary.get("a_s", 0.0) * d
            slab = (bodies["y"] / d // SLAB) * SLAB
            resting = bodies.groupby(slab)["speed"].median() <= REST
            ahead = _first(resting[resting.index >= front / d], front / d)
            behind = _first(resting[resting.index + SLAB <= lowest / d][::-1], lowest / d)
            at_rest = bodies["spheres"][bodies["speed"] <= REST].sum() / bodies["spheres"].sum()
            rows.append((step, lowest / d, front / d, ahead, behind, at_rest))
        before = (table, step)
    columns = ["step", "lowest", "front", "moving_ahead", "moving_behind", "at_rest"]
    return pd.DataFrame(rows, columns=columns)


def _first(resting: pd.Series, edge: float) -> float:
    """How far from `edge` (D) the first resting slab of `resting` (slabs
    in order away from the edge) starts: the moving zone's extent; inf if
    none rests."""
    if not resting.any():
        return float("inf")
    return abs(resting.index[resting.to_numpy()][0] - edge)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", type=Path, nargs="+")
    args = parser.parse_args()
    for run in args.runs:
        motion = frame_motion(run)
        print(f"{run}:")
        print(motion.round(2).to_string(index=False))
        share = motion["at_rest"].mean()
        print(f"  at rest on average {share:.2f}: the window saves at most {1 / (1 - share):.2f}x")


if __name__ == "__main__":
    main()
