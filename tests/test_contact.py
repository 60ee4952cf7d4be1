"""The contact model of Eq. 1-5 on real LAMMPS: restitution, friction, timestep."""

import math

import numpy as np
import pytest

from powderbed.dem.collision import add_sphere, collision_scene, pair_restitution, wall_restitution
from powderbed.dem.contact import MAX_TIMESTEP_FRACTION
from powderbed.prepare import load_config
from tests.conftest import RHO, ROOT, D

SPHERE_MASS = RHO * math.pi / 6 * D**3
# the collisions hold at a fine timestep and at the default config's
FRACTIONS = [0.02, load_config(ROOT / "config/config.yaml")["contact"]["timestep_fraction"]]


def test_eq5_damping_gives_the_restitution(paper_contact):
    # the damped oscillator decays by exp(-gamma t_c / 2) over one collision
    m = 1e-9
    e = math.exp(-paper_contact.gamma_n(m) * paper_contact.collision_time(m) / 2)
    assert e == pytest.approx(0.5, rel=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("fraction", FRACTIONS)
def test_sphere_dropped_on_wall_rebounds_with_restitution(paper_contact, fraction):
    e = wall_restitution(paper_contact, fraction, gap=0.001, diameter=D, density=RHO)
    assert e == pytest.approx(0.5, abs=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("fraction", FRACTIONS)
def test_two_spheres_collide_with_restitution(paper_contact, fraction):
    e = pair_restitution(paper_contact, fraction, gap=0.001, diameter=D, density=RHO)
    assert e == pytest.approx(0.5, abs=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("fraction", FRACTIONS)
def test_sphere_sliding_on_wall_decelerates_at_mu_g(lmp, paper_contact, fraction):
    g = 9.81
    dt = paper_contact.timestep(SPHERE_MASS, fraction)
    collision_scene(lmp, paper_contact, D, dt, gravity=g)
    add_sphere(lmp, (10 * D, 2 * D, D / 2), (0.0, 0.05, 0.0), D, RHO)
    lmp.command("run 2000")  # settle the normal contact under gravity
    times, speeds = [], []
    for k in range(10):
        lmp.command("run 500")
        times.append(k * 500 * dt)
        speeds.append(lmp.numpy.extract_atom("v")[0, 1])
    slope = np.polyfit(times, speeds, 1)[0]
    # still slipping (a rolling sphere keeps 5/7 of its speed)
    assert speeds[-1] > 0.05 * 5 / 7 + 1e-4
    assert -slope == pytest.approx(paper_contact.friction * g, rel=0.02)


@pytest.mark.parametrize("fraction", [0.0, MAX_TIMESTEP_FRACTION * 1.01, 0.5])
def test_timestep_outside_a_safe_fraction_of_tc_is_refused(paper_contact, fraction):
    with pytest.raises(ValueError, match="timestep_fraction"):
        paper_contact.timestep(SPHERE_MASS, fraction)


def test_timestep_is_a_fraction_of_the_lightest_pair_collision(paper_contact):
    dt = paper_contact.timestep(SPHERE_MASS, 0.05)
    assert dt == pytest.approx(0.05 * paper_contact.collision_time(SPHERE_MASS / 2))
    # PEEK rods of D = 1e-4 m collide in about 2e-6 s (design notes)
    assert 1e-6 < paper_contact.collision_time(2 * SPHERE_MASS / 2) < 3e-6
