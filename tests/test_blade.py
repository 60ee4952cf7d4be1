"""The blade of spheres against the exact super-ellipse profile (Eq. 6)."""

import numpy as np
import pytest

from powderbed.spreaders.blade import BladeProfile, blade_spheres, geometric_error, superellipse_z
from tests.conftest import D


def _blade(n_s, spacing=0.5 * D, a=10 * D, b=10 * D):
    p = BladeProfile(a_s=a, b_s=b, n_s=n_s, gap=5 * D, height=10 * D)
    return p, blade_spheres(p, 6 * D, D, spacing)


def test_profile_satisfies_eq6():
    y = np.linspace(-10 * D, 10 * D, 101)
    z = superellipse_z(y, 10 * D, 4 * D, 2.5)
    assert np.allclose(np.abs(y / (10 * D)) ** 2.5 + np.abs(z / (4 * D)) ** 2.5, 1.0)


@pytest.mark.parametrize("n_s", [0.5, 1.0, 2.0, 5.0, np.inf])
def test_lowest_point_sits_at_the_gap(n_s):
    _, s = _blade(n_s)
    assert (s.positions[:, 2] - s.diameter / 2).min() == pytest.approx(5 * D, abs=1e-3 * D)


@pytest.mark.parametrize("n_s", [2.0, 5.0])
def test_smooth_heads_follow_the_profile(n_s):
    p, s = _blade(n_s)
    e = geometric_error(p, s, probe_radius=D / 2, width=6 * D)
    # spheres of D spaced D/2: bumps of about s^2 / (4 d) = D/16 between them
    assert e["bumpiness"] < 0.07 * D
    assert e["surface_error_max"] < 0.07 * D
    assert e["normal_error_max_deg"] < 20.0


def test_the_straight_edge_is_a_square_edged_plate():
    """n_s = inf: a plate 2 a_s thick whose flat bottom lies at the gap: the
    envelope's faces at y = +/- a_s, its bottom at z = gap from face to face."""
    a = 1.5 * D
    p, s = _blade(np.inf, spacing=0.25 * D, a=a, b=a)
    r = s.diameter / 2
    y, z = s.positions[:, 1], s.positions[:, 2]
    assert (y - r).min() == pytest.approx(-a, abs=1e-3 * D)
    assert (y + r).max() == pytest.approx(a, abs=1e-3 * D)
    bottom = np.abs(z - (5 * D + r)) < 1e-3 * D
    # the bottom row of spheres reaches both square corners (to within a radius)
    assert y[bottom].min() <= -a + r + 0.25 * D and y[bottom].max() >= a - r - 0.25 * D
    e = geometric_error(p, s, probe_radius=D / 2, width=6 * D)
    assert e["surface_error_max"] < 0.07 * D and e["normal_error_max_deg"] < 20.0
    # Eq. 6's limit: a large n_s is nearly the same flat bottom
    y = np.linspace(-0.9 * a, 0.9 * a, 19)
    assert np.allclose(
        superellipse_z(y, a, a, 200.0), superellipse_z(y, a, a, np.inf), atol=0.01 * a
    )


def test_error_shrinks_with_spacing():
    coarse = geometric_error(*_blade(5.0, spacing=0.5 * D), probe_radius=D / 2, width=6 * D)
    fine = geometric_error(*_blade(5.0, spacing=0.25 * D), probe_radius=D / 2, width=6 * D)
    assert fine["bumpiness"] < 0.5 * coarse["bumpiness"]
    assert fine["normal_error_max_deg"] < 0.7 * coarse["normal_error_max_deg"]


def test_spheres_stay_inside_the_blade():
    for n_s in (0.5, 1.0, 2.0, 5.0, np.inf):
        p, s = _blade(n_s)
        assert p.contains(s.positions[:, 1:]).all()


def test_blade_spans_the_periodic_width_evenly():
    _, s = _blade(2.0)
    xs = np.unique(np.round(s.positions[:, 0] / D, 9))
    gaps = np.diff(np.concatenate([xs, [xs[0] + 6]]))
    assert gaps.max() <= 0.5 + 1e-9


@pytest.mark.parametrize("n_s", [0.0, -1.0])
def test_non_positive_exponent_is_refused(n_s):
    with pytest.raises(ValueError, match="n_s"):
        BladeProfile(a_s=D, b_s=D, n_s=n_s, gap=5 * D, height=D)


def test_spacing_wider_than_spheres_is_refused():
    p = BladeProfile(a_s=10 * D, b_s=10 * D, n_s=2, gap=5 * D, height=D)
    with pytest.raises(ValueError, match="spacing"):
        blade_spheres(p, 6 * D, D, 1.2 * D)
