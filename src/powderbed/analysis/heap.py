"""The heap a spreader drives, and the bed ahead of it, seen on a run's frames
(the dumps along the way: `run.snapshots`, and the scene study's
`scene_study.snapshots`). Issue 28 asks of each scene for the heap's height as
its front crosses the measurement box, and for how far the bed's bottom layer
slid before the spreader reached it: a floor that holds the bed keeps that
near 0, the smooth wall lets the heap push the whole bed."""

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from powderbed.analysis.bed import floor_bodies, period_x, run_floor
from powderbed.analysis.roughness import surface_heights
from powderbed.dem.dump import Bed, read_dump
from powderbed.dem.spreading import FINAL_DUMP, FRAMES, RUN_SUMMARY
from powderbed.dem.summaries import RunSummary

# the surface profile's cells along y, in D, and the points in each cell
# (across the width, and along y) whose mean height is the cell's: several,
# so that a cell is not read as empty where one line of points falls between
# the spheres' caps
PROFILE_STEP = 0.5
ACROSS, ALONG = 8, 2
# the heap is the surface ahead of the spreader at least this above the
# poured bed's mean surface, in D: a body's height, so that the bed's own
# roughness (epsilon about 0.7 D) is not taken for a heap
HEAP_RISE = 1.0


def spreader_travel(summary: dict, steps_since_start: int) -> float:
    """How far the spreader had moved (m) `steps_since_start` steps into the
    run (`run.json`): at V through the pass, then it stands for the settle."""
    pass_steps = int(np.ceil(summary["duration"] / summary["timestep"]))
    return min(steps_since_start, pass_steps) * summary["timestep"] * summary["velocity"]


@dataclass(frozen=True)
class PassFrames:
    """A run's frames, with what places its spreader in each: the run's
    summary (`run.json`) and first step, and the poured bed it started from."""

    frames: list[Bed]
    first_step: int
    summary: dict
    poured: Bed

    def along(self) -> Iterator[tuple[Bed, float]]:
        """Each frame in order, with where the spreader's lowest point was (m)."""
        start_y = self.summary["spreader_start_y"]
        for frame in sorted(self.frames, key=lambda b: b.step):
            yield frame, start_y + spreader_travel(self.summary, frame.step - self.first_step)


def surface_profile(bed: Bed, y: np.ndarray, step: float) -> np.ndarray:
    """The bed's surface height (m) over each cell [y, y + step) across its
    width: the mean over ACROSS x ALONG points in it (0 where no sphere is
    above a point: the wall)."""
    s = bed.spheres
    x0, x1 = bed.box[0]
    x = x0 + (np.arange(ACROSS) + 0.5) * (x1 - x0) / ACROSS
    along = (np.arange(ALONG) + 0.5) * step / ALONG
    cell_y = (y[:, None] + along[None, :]).ravel()
    points = np.column_stack([np.tile(x, len(cell_y)), np.repeat(cell_y, ACROSS)])
    heights = surface_heights(
        s[["x", "y", "z"]].to_numpy(), s["radius"].to_numpy(), points, period_x(bed)
    )
    return heights.reshape(len(y), ALONG * ACROSS).mean(axis=1)


def heap_span(
    y: np.ndarray, profile: np.ndarray, spreader_y: float, level: float
) -> tuple[float, float] | None:
    """The heap (its first and last cell `y`, m): the first run of cells
    ahead of the spreader's lowest point whose surface `profile` is at or
    above `level`. Under the spreader's head, just ahead of its lowest
    point, the surface lies lower; the heap leans on the head's front. None
    if no cell ahead reaches the level (no heap yet)."""
    high = (y > spreader_y) & (profile >= level)
    if not high.any():
        return None
    start = int(np.argmax(high))
    low = ~high[start:]
    end = start + (int(np.argmax(low)) if low.any() else len(low)) - 1
    return float(y[start]), float(y[end])


def heap_at_box(run: PassFrames, box_y: tuple[float, float], floor: float, diameter: float) -> dict:
    """The heap (`heap_span`) at the first frame whose heap front has
    reached the box's near end `box_y[0]`: its height (`heap_height`, m
    above `floor`: the highest point of its surface profile), where its
    front (its last cell) and the spreader's lowest point were
    (`heap_front_y`, `heap_spreader_y`, m) and the frame's step. The heap is
    the surface ahead of the spreader `HEAP_RISE` D or more above the poured
    bed's mean surface over the box. NaN if no frame shows it there."""
    step = PROFILE_STEP * diameter
    y = np.arange(run.poured.box[1][0], run.poured.box[1][1], step)
    in_box = (y >= box_y[0]) & (y + step <= box_y[1])
    if not in_box.any():
        raise ValueError(
            f"the box along y, {box_y[0]:g}-{box_y[1]:g} m, holds no cell of the poured bed's box"
        )
    level = surface_profile(run.poured, y, step)[in_box].mean() + HEAP_RISE * diameter
    for frame, at in run.along():
        profile = surface_profile(frame, y, step)
        span = heap_span(y, profile, at, level)
        if span is not None and span[1] >= box_y[0]:
            heap = (y >= span[0]) & (y <= span[1])
            return {
                "heap_height": float(profile[heap].max()) - floor,
                "heap_front_y": span[1],
                "heap_spreader_y": at,
                "heap_step": int(frame.step),
            }
    nan = float("nan")
    return {"heap_height": nan, "heap_front_y": nan, "heap_spreader_y": nan, "heap_step": -1}


def slip_ahead(
    run: PassFrames, box_y: tuple[float, float], floor: float, base_type: int | None
) -> dict:
    """How far the bed's bottom layer slid along the floor before the
    spreader reached it: for each body on the floor when poured with its
    centre in `box_y`, its y displacement (m) at the last frame in which it
    was on the floor and the spreader's lowest point had not yet reached
    where it was poured (not where it is: a body the heap drags along would
    stay ahead); the median over them (`slip_ahead`) and their number.
    `floor_slip` is the same bodies' slip to the end of the run, the
    spreader's pass included."""
    before = floor_bodies(run.poured, floor, base_type)
    before = before[(before >= box_y[0]) & (before <= box_y[1])]
    last = pd.Series(np.nan, index=before.index)
    for frame, at in run.along():
        now = floor_bodies(frame, floor, base_type)
        ahead = before.index[before > at].intersection(now.index)
        last.loc[ahead] = now.loc[ahead] - before.loc[ahead]
    moved = last.dropna()
    return {
        "slip_ahead": float(moved.median()) if len(moved) else float("nan"),
        "n_slip_ahead": int(len(moved)),
    }


def measure_heap(
    run_folder: Path | str, analysis: dict, diameter: float, bed_dump: Path | str
) -> dict:
    """`heap_at_box` and `slip_ahead` of a spreading run with frames (its
    `frames/` folder), in the config's `analysis` box, against the poured
    bed's `bed_dump`: lengths in m, as the other measures."""
    folder = Path(run_folder)
    run = RunSummary.read(folder / RUN_SUMMARY)
    frames = [read_dump(path) for path in (folder / FRAMES).glob("frame.*.dump")]
    if not frames:
        raise ValueError(f"{folder / FRAMES}: no frames to see the heap on (run.snapshots 0?)")
    summary = run.to_dict()
    first_step = read_dump(folder / FINAL_DUMP).step - summary["steps"]
    seen = PassFrames(frames, first_step, summary, read_dump(bed_dump))
    box_y = tuple(np.array(analysis["box"]["y"]) * diameter)
    floor, base = run_floor(run, diameter)
    return heap_at_box(seen, box_y, floor, diameter) | slip_ahead(seen, box_y, floor, base)
