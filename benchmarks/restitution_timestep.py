"""The restitution a contact gets at each timestep fraction (why the default
stays at dt = 0.05 t_c; docs/performance.md).

A contact that starts and ends inside a step is integrated with a force
switched on and off between steps, so the rebound depends on where in a step
it starts. For each fraction of the collision time, 12 contacts starting at
12 phases of a step: a sphere dropped on the wall, and two spheres meeting
head-on (the paper's contact: k_n = 1500 N/m, e = 0.5, PEEK spheres of
D = 1e-4 m, no gravity). Prints the range of the measured e and its worst
departure from 0.5; tests/test_contact.py allows 0.02 at one phase.

Usage: python benchmarks/restitution_timestep.py [FRACTION ...]
"""

import math
import sys

import numpy as np

from powderbed.dem.contact import ContactModel
from powderbed.dem.engine import lammps_instance

D, RHO = 1.0e-4, 1300.0
MASS = RHO * math.pi / 6 * D**3
CONTACT = ContactModel(1500.0, 0.5, 2 / 7, 0.5, 0.5, 0.005)
PHASES = 12


def rebound(fraction: float, gap: float, wall: bool) -> float:
    """e of one contact: a sphere at `gap` (in D) from the wall or from another."""
    lmp = lammps_instance()
    dt = CONTACT.timestep(MASS, fraction)
    lmp.commands_list(
        [
            "units si",
            "atom_style sphere",
            "atom_modify map array",
            "boundary p p f",
            f"region box block 0 {20 * D} 0 {20 * D} 0 {20 * D} units box",
            "create_box 1 box",
            "comm_modify vel yes",
            *CONTACT.pair_commands(),
            f"neighbor {0.2 * D} bin",
            f"timestep {dt}",
            "fix integrate all nve/sphere",
            CONTACT.bottom_wall_command("floor", "all"),
        ]
    )
    if wall:
        lmp.commands_list(
            [
                f"create_atoms 1 single {10 * D} {10 * D} {(0.5 + gap) * D} units box",
                f"set type 1 diameter {D} density {RHO}",
                "velocity all set 0 0 -0.2 units box",
                f"run {int(5 * CONTACT.collision_time(MASS) / dt) + 100}",
            ]
        )
        e = lmp.numpy.extract_atom("v")[0, 2] / 0.2
    else:
        lmp.commands_list(
            [
                f"create_atoms 1 single {8 * D} {10 * D} {10 * D} units box",
                f"create_atoms 1 single {(9 + gap) * D} {10 * D} {10 * D} units box",
                f"set type 1 diameter {D} density {RHO}",
                "group a id 1",
                "group b id 2",
                "velocity a set 0.1 0 0 units box",
                "velocity b set -0.1 0 0 units box",
                f"run {int(5 * CONTACT.collision_time(MASS / 2) / dt) + 200}",
            ]
        )
        v = lmp.numpy.extract_atom("v")[:2, 0]
        v = v[np.argsort(lmp.numpy.extract_atom("id")[:2])]
        e = (v[1] - v[0]) / 0.2
    lmp.close()
    return float(e)


def main() -> None:
    fractions = [float(f) for f in sys.argv[1:]] or [0.02, 0.05, 0.06, 0.07, 0.08, 0.1]
    # the spheres approach by 2e-4 D a step at 0.05 t_c: the gaps span a step or more
    gaps = 0.001 + 0.0005 * np.arange(PHASES) / PHASES
    print(f"restitution (set: 0.5) over {PHASES} contact phases")
    for fraction in fractions:
        line = f"  dt = {fraction:g} t_c:"
        for wall, name in ((True, "sphere-wall"), (False, "sphere-sphere")):
            e = np.array([rebound(fraction, g, wall) for g in gaps])
            line += f"  {name} {e.min():.3f}..{e.max():.3f} (worst {np.abs(e - 0.5).max():.3f})"
        print(line)


if __name__ == "__main__":
    main()
