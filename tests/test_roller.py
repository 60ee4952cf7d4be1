"""The roller on real LAMMPS: a sphere held under it feels the right normal
force and the roller's true surface velocity, also where it straddles the
periodic boundary the roller's region spans."""

import math

import numpy as np
import pytest

from powderbed.spreaders.roller import Roller
from tests.conftest import RHO, D

SPHERE_MASS = RHO * math.pi / 6 * D**3
RADIUS = 5 * D
OVERLAP = 0.01 * D
WIDTH = 6 * D


def _box(contact, length: float, dt: float) -> list[str]:
    """An empty box, periodic in x, `length` along y, for spheres of molecules
    (the roller's hold excludes a molecule's own pairs)."""
    return [
        "units si",
        "atom_style sphere",
        "atom_modify map array",
        "boundary p f f",
        f"region box block 0 {WIDTH} 0 {length} 0 {20 * D} units box",
        "create_box 1 box",
        "fix mol all property/atom mol ghost yes",
        "comm_modify vel yes",
        *contact.pair_commands(),
        f"neighbor {0.2 * D} bin",
        f"timestep {dt}",
    ]


def _sphere_under_roller(lmp, contact, x, omega, velocity):
    """One sphere resting on nothing, held still (never integrated), its top
    `OVERLAP` into the roller whose axis is right above it."""
    roller = Roller(radius=RADIUS, angular_velocity=omega, gap=D - OVERLAP, velocity=velocity)
    dt = contact.timestep(SPHERE_MASS, 0.02)
    lmp.commands_list(
        [
            *_box(contact, 20 * D, dt),
            f"create_atoms 1 single {x} {10 * D} {D / 2} units box",
            f"set atom 1 diameter {D} density {RHO}",
            *roller.lammps_commands(contact, "all", axis_y=10 * D),
            "run 0",
        ]
    )
    return roller, dt


def _force(lmp):
    return lmp.numpy.extract_atom("f")[0].copy()


@pytest.mark.slow
@pytest.mark.parametrize("x", [3 * D, 0.01 * D, WIDTH - 0.01 * D])
def test_roller_presses_down_with_the_spring_force(lmp, paper_contact, x):
    _sphere_under_roller(lmp, paper_contact, x, omega=0.0, velocity=0.0)
    lmp.command("run 5")
    f = _force(lmp)
    assert np.all(np.isfinite(f))
    assert f[2] == pytest.approx(-paper_contact.k_n * OVERLAP, rel=1e-6)
    assert abs(f[0]) < 1e-9 * abs(f[2]) and abs(f[1]) < 1e-9 * abs(f[2])


@pytest.mark.slow
@pytest.mark.parametrize("x", [3 * D, 0.01 * D])
def test_roller_drags_at_its_surface_velocity(lmp, paper_contact, x):
    omega, velocity = 40.0, 0.01  # counter-rotating: bottom moves at V + omega R
    roller, dt = _sphere_under_roller(lmp, paper_contact, x, omega, velocity)
    expected = roller.surface_velocity([x, 10 * D, D - OVERLAP], 10 * D)
    assert expected[1] == pytest.approx(velocity + omega * RADIUS)
    # while the contact sticks, the tangential spring stretches at the
    # relative velocity: the force grows at k_t times the surface velocity
    lmp.command("run 10")
    f0 = _force(lmp)
    lmp.command("run 100")
    f1 = _force(lmp)
    rate = (f1 - f0) / (100 * dt * paper_contact.k_t)
    assert rate[1] == pytest.approx(expected[1], rel=2e-3)
    assert abs(rate[0]) < 1e-6 * expected[1]


@pytest.mark.slow
@pytest.mark.parametrize("x", [3 * D, 0.01 * D])
def test_sliding_under_the_roller_feels_coulomb_friction(lmp, paper_contact, x):
    _sphere_under_roller(lmp, paper_contact, x, omega=40.0, velocity=0.0)
    lmp.command("run 20000")
    f = _force(lmp)
    f_n = paper_contact.k_n * OVERLAP
    assert f[2] == pytest.approx(-f_n, rel=1e-9)
    assert f[1] == pytest.approx(paper_contact.friction * f_n, rel=1e-9)
    assert abs(f[0]) < 1e-9 * f_n


def _spheres_around_the_roller(lmp, contact, roller: Roller, axis_y: float) -> float:
    """Two spheres held still (never integrated), `OVERLAP` into the roller
    whose axis is at `axis_y`: one right below it, one in front at 45 degrees."""
    dt = contact.timestep(SPHERE_MASS, 0.02)
    reach = roller.radius + D / 2 - OVERLAP
    front = (axis_y + reach / math.sqrt(2), roller.axis_z - reach / math.sqrt(2))
    lmp.commands_list(
        [
            *_box(contact, 40 * D, dt),
            f"create_atoms 1 single {3 * D} {axis_y} {roller.axis_z - reach} units box",
            f"create_atoms 1 single {3 * D} {front[0]} {front[1]} units box",
            f"set group all diameter {D} density {RHO}",
            "set atom 1 mol 1",
            "set atom 2 mol 2",
            "group particles type 1",
        ]
    )
    return dt


def _roller_axis(lmp) -> tuple[float, float]:
    """The roller's axis (y) from its contacts, and how many there are."""
    return lmp.extract_variable("roller_axis_y"), lmp.extract_variable("roller_contacts")


def _at(y: float):
    # the contact points put the axis within a few 1e-8 D of where it is (measured 2.4e-8 D)
    return pytest.approx(y, rel=0.0, abs=1e-6 * D)


@pytest.mark.slow
def test_the_roller_s_contacts_place_it_where_it_moves_and_where_it_is_held(lmp, paper_contact):
    """LAMMPS's own account of the region: the axis found from the wall's
    contact points follows V t during the pass, and stays put in the hold."""
    from types import SimpleNamespace

    start, held = 10 * D, 10.5 * D
    roller = Roller(radius=RADIUS, angular_velocity=40.0, gap=D, velocity=0.01)
    scene = SimpleNamespace(contact=paper_contact)
    dt = _spheres_around_the_roller(lmp, paper_contact, roller, start)
    lmp.commands_list([*roller.commands(scene, start, None, True), "run 0"])
    assert _roller_axis(lmp) == (_at(start), 2)
    lmp.command("run 200 start 0")
    # 1e-4 D moved, well inside the contacts' overlap, and 100 times the precision
    assert _roller_axis(lmp) == (_at(start + 0.01 * 200 * dt), 2)

    lmp.command("clear")
    _spheres_around_the_roller(lmp, paper_contact, roller, held)
    lmp.commands_list([*roller.hold_commands(scene, start, held, None), "run 0"])
    assert _roller_axis(lmp) == (_at(held), 2)
    for _ in range(3):
        lmp.command("run 1000")
        assert _roller_axis(lmp) == (_at(held), 2)


@pytest.mark.parametrize(
    "radius, omega, match", [(2 * D, 10.0, "smaller than the gap"), (10 * D, -5.0, "wheel")]
)
def test_roller_refuses_a_radius_below_the_gap_or_forward_rolling(radius, omega, match):
    with pytest.raises(ValueError, match=match):
        Roller(radius=radius, angular_velocity=omega, gap=5 * D)
