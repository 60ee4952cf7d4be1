"""The analysis of the jamming study on synthetic data with known answers:
the start of the steady state, batch-mean errors, the dimensionless numbers
and the phi_c criterion."""

import math

import numpy as np
import pandas as pd
import pytest

from powderbed.analysis.jamming import (
    critical_volume_fraction,
    dimensionless_pressure,
    dimensionless_shear_rate,
)
from powderbed.analysis.rheology import mean_and_error, steady_state_start
from powderbed.grains.molecule import equivalent_diameter
from powderbed.grains.rods import rod_template
from tests.conftest import RHO, D


def test_steady_state_starts_after_a_decaying_transient():
    rng = np.random.default_rng(0)
    n = 1000
    transient = 20.0 * np.exp(-np.arange(n) / 50.0)  # decays to noise by ~250
    series = 5.0 + transient + rng.normal(0.0, 0.2, n)
    start = steady_state_start(series)
    assert 150 <= start <= 400
    assert steady_state_start(5.0 + rng.normal(0.0, 0.2, n)) < 100  # no transient


def test_batch_mean_error_of_white_noise_is_sigma_over_sqrt_n():
    rng = np.random.default_rng(1)
    values = rng.normal(3.0, 2.0, 10000)
    mean, error = mean_and_error(values)
    assert mean == pytest.approx(3.0, abs=4 * 2.0 / 100)
    assert error == pytest.approx(2.0 / 100, rel=0.5)


def test_equivalent_diameter_of_spheres_is_their_diameter():
    sphere = rod_template(1.0, D, 0.5, RHO)
    assert equivalent_diameter([sphere], [1.0]) == pytest.approx(D, rel=1e-9)
    rods = [rod_template(a, D, 0.5, RHO) for a in (1.5, 2.5)]
    d = equivalent_diameter(rods, [0.5, 0.5])
    v = [t.props.volume for t in rods]
    assert d == pytest.approx(0.5 * sum((6 * x / math.pi) ** (1 / 3) for x in v))


def test_dimensionless_numbers():
    assert dimensionless_pressure(1500.0, 1e-4, 1500.0) == pytest.approx(1e-4)
    # gamma-dot D / sqrt(k / (rho D)) with k / (rho D) = 1 (m/s)^2
    assert dimensionless_shear_rate(1e4, 1e-4, 0.13, 1300.0) == pytest.approx(1.0)


def _curves(phis, rates, jump_at):
    """Bagnold below the jump (P* = phi gamma-dot*^2), a yield stress from it on."""
    rows = []
    for phi in phis:
        for g in rates:
            p = 1e-3 * phi if phi >= jump_at else phi * g**2
            rows.append({"phi": phi, "shear_rate_star": g, "pressure_star": p})
    return pd.DataFrame(rows)


def test_phi_c_criterion_finds_a_known_jump():
    phis = [0.50, 0.55, 0.57, 0.59, 0.61]
    result = critical_volume_fraction(_curves(phis, [1e-3, 3e-3, 1e-2], jump_at=0.59))
    assert result["bracket"] == [0.57, 0.59]
    assert 0.57 <= result["phi_c"] <= 0.59
    assert result["slopes"]["0.57"] == pytest.approx(2.0)
    assert result["slopes"]["0.59"] == pytest.approx(0.0)
    assert result["monotonic"]


def test_phi_c_criterion_says_when_the_grid_does_not_straddle_the_jump():
    rates = [1e-3, 1e-2]
    unjammed = critical_volume_fraction(_curves([0.5, 0.55], rates, jump_at=0.6))
    assert unjammed["phi_c"] is None and unjammed["bracket"] == [0.55, None]
    jammed = critical_volume_fraction(_curves([0.6, 0.62], rates, jump_at=0.5))
    assert jammed["phi_c"] is None and jammed["bracket"] == [None, 0.6]
