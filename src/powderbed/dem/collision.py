"""Single contacts on real LAMMPS, to measure what the contact model gives: a
sphere against the bottom wall, or two spheres head-on, alone in a small box
(tests/test_contact.py, benchmarks/restitution_timestep.py at 429d18c)."""

import numpy as np

from powderbed.dem.contact import ContactModel
from powderbed.dem.engine import lammps_instance

# a contact is over this many collision times after it starts (then 200 steps of flight)
COLLISION_TIMES = 5


def collision_scene(
    lmp, contact: ContactModel, diameter: float, timestep: float, gravity: float = 0.0
) -> None:
    """A 20 D box, periodic in x and y, with the bottom wall at z = 0 and
    spheres integrated freely under the model's contacts."""
    size = 20 * diameter
    lmp.commands_list(
        [
            "units si",
            "atom_style sphere",
            "atom_modify map array",
            "boundary p p f",
            f"region box block 0 {size} 0 {size} 0 {size} units box",
            "create_box 1 box",
            "comm_modify vel yes",
            *contact.pair_commands(),
            f"neighbor {0.2 * diameter} bin",
            f"timestep {timestep}",
            "fix integrate all nve/sphere",
            contact.bottom_wall_command("floor", "all"),
        ]
    )
    if gravity:
        lmp.command(f"fix g all gravity {gravity} vector 0 0 -1")


def add_sphere(lmp, xyz, velocity, diameter: float, density: float) -> int:
    """One more sphere at `xyz` moving at `velocity`; returns its atom id."""
    lmp.command(f"create_atoms 1 single {xyz[0]} {xyz[1]} {xyz[2]} units box")
    k = lmp.get_natoms()
    lmp.commands_list(
        [
            f"group sphere{k} id {k}",
            f"set atom {k} diameter {diameter} density {density}",
            f"velocity sphere{k} set {velocity[0]} {velocity[1]} {velocity[2]} units box",
        ]
    )
    return k


def wall_restitution(
    contact: ContactModel, fraction: float, gap: float, diameter: float, density: float
) -> float:
    """e of a sphere dropped at 0.2 m/s onto the wall from `gap` (in D) above
    it, with dt = `fraction` of the collision time of two spheres."""
    mass = density * np.pi / 6 * diameter**3
    dt = contact.timestep(mass, fraction)
    lmp = lammps_instance()
    try:
        collision_scene(lmp, contact, diameter, dt)
        above = (10 * diameter, 10 * diameter, (0.5 + gap) * diameter)
        add_sphere(lmp, above, (0, 0, -0.2), diameter, density)
        lmp.command(f"run {int(COLLISION_TIMES * contact.collision_time(mass) / dt) + 200}")
        return float(lmp.numpy.extract_atom("v")[0, 2] / 0.2)
    finally:
        lmp.close()


def pair_restitution(
    contact: ContactModel, fraction: float, gap: float, diameter: float, density: float
) -> float:
    """e of two spheres meeting head-on at 0.1 m/s each from `gap` (in D)
    apart, with dt = `fraction` of their collision time."""
    mass = density * np.pi / 6 * diameter**3
    dt = contact.timestep(mass, fraction)
    lmp = lammps_instance()
    try:
        collision_scene(lmp, contact, diameter, dt)
        centre = 10 * diameter
        add_sphere(lmp, (8 * diameter, centre, centre), (0.1, 0, 0), diameter, density)
        add_sphere(lmp, ((9 + gap) * diameter, centre, centre), (-0.1, 0, 0), diameter, density)
        lmp.command(f"run {int(COLLISION_TIMES * contact.collision_time(mass / 2) / dt) + 200}")
        v = lmp.numpy.extract_atom("v")[:2, 0]
        v = v[np.argsort(lmp.numpy.extract_atom("id")[:2])]
        return float((v[1] - v[0]) / 0.2)
    finally:
        lmp.close()
