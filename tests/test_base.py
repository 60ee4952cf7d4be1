"""The rough base's geometry (powderbed.dem.base): one layer of spheres of D
on the wall, none overlapping, with no hole a sphere of D reaches the wall
through."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from powderbed.dem.base import BASE_HEIGHT, floor_height, rough_base
from tests.conftest import D

WIDTH, LENGTH = 6.0 * D, 24.0 * D


@pytest.fixture(scope="module")
def base():
    return rough_base(WIDTH, LENGTH, D, seed=3)


def _nearest_centre(centres: np.ndarray, spacing: float) -> np.ndarray:
    """The distance from each point of a grid `spacing` apart over the bed
    (y trimmed by a radius at each end) to the nearest centre, across the
    periodic width."""
    xs = np.arange(0.0, WIDTH, spacing)
    ys = np.arange(D / 2, LENGTH - D / 2, spacing)
    grid = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    # the y extent is three lengths: nothing wraps along y
    tree = cKDTree(centres[:, :2], boxsize=[WIDTH, 3 * LENGTH])
    return tree.query(grid)[0]


def test_the_base_rests_on_the_wall_within_the_bed_without_overlaps(base):
    assert np.all(base[:, 2] == D / 2)
    assert np.all((base[:, 0] >= 0) & (base[:, 0] < WIDTH))
    assert np.all((base[:, 1] >= 0) & (base[:, 1] <= LENGTH))
    tree = cKDTree(base[:, :2], boxsize=[WIDTH, 3 * LENGTH])
    assert len(tree.query_pairs(D * (1 - 1e-9))) == 0  # across the periodic width too


def test_no_hole_in_the_base_lets_a_sphere_reach_the_wall(base):
    """Where a point of the plane is D or more from every centre, a sphere of
    D could stand on the wall. Random sequential addition to saturation
    leaves no such point but in holes narrower than its candidates' spacing."""
    distance = _nearest_centre(base, 0.02 * D)
    assert distance.max() < 1.1 * D
    assert np.mean(distance >= D) < 1e-3
    # a random close monolayer: below the jamming coverage of random
    # sequential addition (0.547), far above a sparse one's
    area = WIDTH * (LENGTH + D)  # centres reach both ends
    coverage = len(base) * np.pi * D**2 / 4 / area
    assert 0.50 < coverage < 0.547


def test_the_base_is_a_function_of_its_seed(base):
    assert np.array_equal(base, rough_base(WIDTH, LENGTH, D, seed=3))
    assert not np.array_equal(base[:10], rough_base(WIDTH, LENGTH, D, seed=4)[:10])


def test_heights_count_from_the_base_s_top_on_a_rough_floor():
    assert floor_height({"floor": "rough"}) == BASE_HEIGHT == 1.0
    assert floor_height({"floor": "smooth"}) == 0.0
