"""The bed pictures' geometry: where the spreader is drawn, and the surface
height seen from above (no LAMMPS)."""

import numpy as np
import pandas as pd
import pytest

from powderbed.dem.dump import Bed
from powderbed.figures.snapshot import SURFACE_CELL, spreader_outline, surface_heights

D = 1e-4


@pytest.mark.parametrize("spreader", ["blade", "roller"])
def test_the_spreader_is_drawn_with_its_lowest_point_at_the_gap_where_it_stopped(spreader):
    metrics = {
        "spreader": spreader,
        "spreader_start_y": -10 * D,
        "spreader_travel": 30 * D,
        "spreading.gap": 5.0,
        "roller.radius": 6.0,
        **{"n_s": 5.0, "a_s": 10.0, "b_s": 10.0, "blade.top": 21.0},
    }
    outline = spreader_outline(metrics, D)
    lowest = outline[np.argmin(outline[:, 1])]
    assert lowest[1] == pytest.approx(5 * D, rel=1e-6)
    assert lowest[0] == pytest.approx(20 * D, abs=0.3 * D)
    assert spreader_outline({}, D) is None  # a poured bed has none


def test_the_surface_over_a_sphere_is_its_cap_and_wraps_across_the_periodic_x():
    spheres = pd.DataFrame({"x": [0.1 * D], "y": [3 * D], "z": [2 * D], "radius": [D / 2]})
    bed = Bed(
        spheres=spheres,
        box=np.array([[0, 4 * D], [0, 6 * D], [0, 5 * D]]),
        periodic=(True, False, False),
        step=0,
    )
    x_edges, y_edges, heights = surface_heights(bed, D)
    assert np.nanmax(heights) <= 2.5 * D and np.nanmax(heights) > 2.45 * D
    covered = np.isfinite(heights).sum() * (SURFACE_CELL * D) ** 2
    # the sphere's shadow, a disc of radius D/2, to the cells' resolution
    assert covered == pytest.approx(np.pi * (D / 2) ** 2, rel=0.3)
    # the part of the disc across x = 0 lies at the far end of the period
    assert np.isfinite(heights[-1]).any() and np.isfinite(heights[0]).any()
    centre_x = (x_edges[:-1] + x_edges[1:]) / 2
    centre_y = (y_edges[:-1] + y_edges[1:]) / 2
    i, j = np.unravel_index(np.nanargmax(heights), heights.shape)
    assert (
        abs(centre_x[i] - 0.1 * D) <= SURFACE_CELL * D
        and abs(centre_y[j] - 3 * D) <= SURFACE_CELL * D
    )
