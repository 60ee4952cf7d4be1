"""The heap's measures on synthetic frames (no LAMMPS): where the heap's
front is, its height as the front reaches the box, and how far the bottom
layer slid before the spreader reached it."""

import numpy as np
import pandas as pd
import pytest

from powderbed.analysis.heap import PassFrames, heap_at_box, heap_span, slip_ahead, spreader_travel
from powderbed.dem.dump import Bed

D = 1e-4
WIDTH, LENGTH = 4, 40  # D
V, DT = 0.1, 1e-7  # m/s, s: the spreader moves 1 D in 10,000 steps
SUMMARY = {"spreader_start_y": 0.0, "velocity": V, "timestep": DT, "duration": 0.04}


def lattice(y0: float, y1: float, layers: int, z0: float = 0.0) -> pd.DataFrame:
    """Spheres of D on a square lattice over the whole width, between y0 and
    y1 (D), `layers` high from z0 (D): each sphere its own body."""
    x, y, z = np.meshgrid(
        np.arange(WIDTH) + 0.5, np.arange(y0, y1) + 0.5, z0 + np.arange(layers) + 0.5, indexing="ij"
    )
    return pd.DataFrame({"x": x.ravel() * D, "y": y.ravel() * D, "z": z.ravel() * D})


def bed(parts: list[pd.DataFrame], step: int) -> Bed:
    spheres = pd.concat(parts, ignore_index=True)
    spheres["radius"] = D / 2
    spheres["body"] = np.arange(1, len(spheres) + 1)
    spheres["type"] = 1
    return Bed(
        spheres=spheres,
        box=np.array([[0, WIDTH * D], [-5 * D, (LENGTH + 5) * D], [0, 30 * D]]),
        periodic=(True, False, False),
        step=step,
    )


def test_the_spreader_moves_at_v_through_the_pass_then_stands():
    assert spreader_travel(SUMMARY, 1000) == pytest.approx(1000 * DT * V)
    assert spreader_travel(SUMMARY, 10**6) == pytest.approx(0.04 * V)


def test_the_heap_is_the_first_run_of_high_surface_ahead_of_the_spreader():
    y = np.arange(20.0)
    # under the head (5-6) the surface is low, the heap leans on its front (7-10)
    profile = np.where((y >= 7) & (y < 11), 6.0, 2.0)
    assert heap_span(y, profile, spreader_y=4.5, level=3.0) == (7.0, 10.0)
    # a heap over the whole bed ahead ends at its last point
    assert heap_span(y, np.full(20, 6.0), spreader_y=4.5, level=3.0) == (5.0, 19.0)
    # behind the spreader is not the heap; no heap yet
    assert heap_span(y, np.where(y < 4, 6.0, 2.0), spreader_y=4.5, level=3.0) is None


def heap_frames() -> tuple[Bed, list[Bed]]:
    """A bed 3 D thick; frames every 20,000 steps (2 D of the spreader's
    travel) with the layer 1 D thick behind and under the spreader's head
    (to 2 D ahead of it) and a heap 4 D higher than the bed over the next 4 D."""
    poured = bed([lattice(0, LENGTH, 3)], 0)
    frames = []
    for step in range(0, 200_001, 20_000):
        at = round(spreader_travel(SUMMARY, step) / D)
        parts = [lattice(0, at + 2, 1), lattice(at + 2, at + 6, 7)]
        parts.append(lattice(at + 6, LENGTH, 3))
        frames.append(bed(parts, step))
    return poured, frames


def test_the_heap_is_measured_at_the_first_frame_its_front_reaches_the_box():
    poured, frames = heap_frames()
    heap = heap_at_box(PassFrames(frames, 0, SUMMARY, poured), (15 * D, 30 * D), 0.0, D)
    # the front (6 D ahead of the spreader) reaches y = 15 D with the spreader at 10 D
    assert heap["heap_spreader_y"] == pytest.approx(10 * D)
    assert heap["heap_front_y"] == pytest.approx(16 * D, abs=0.5 * D)
    assert heap["heap_step"] == 100_000
    # seven spheres of D high: their mean cap over the width, a little under 7 D
    assert 6.5 * D < heap["heap_height"] <= 7 * D
    # a box the front never reaches in these frames (the spreader stops at 20 D)
    assert np.isnan(
        heap_at_box(PassFrames(frames, 0, SUMMARY, poured), (30 * D, 38 * D), 0.0, D)["heap_height"]
    )
    with pytest.raises(ValueError, match="box"):
        heap_at_box(PassFrames(frames, 0, SUMMARY, poured), (80 * D, 90 * D), 0.0, D)


def test_the_slip_ahead_is_the_bottom_layers_before_the_spreader_reaches_it():
    """The bottom layer ahead of the spreader is pushed 0.3 D; once the
    spreader has passed where a body was poured, the body is pushed 2 D
    more, some of it ahead of the spreader again: only the 0.3 D counts."""
    poured = bed([lattice(0, LENGTH, 1)], 0)
    frames = []
    for step in range(0, 400_001, 20_000):
        at = spreader_travel(SUMMARY, step) / D
        s = lattice(0, LENGTH, 1)
        passed = s["y"] / D < at
        s.loc[~passed, "y"] += 0.3 * D if step else 0.0
        s.loc[passed, "y"] += 2.3 * D
        frames.append(bed([s], step))
    slip = slip_ahead(PassFrames(frames, 0, SUMMARY, poured), (10 * D, 30 * D), 0.0, None)
    assert slip["slip_ahead"] == pytest.approx(0.3 * D)
    assert slip["n_slip_ahead"] == 20 * WIDTH
