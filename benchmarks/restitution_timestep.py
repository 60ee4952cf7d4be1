"""The restitution a contact gets at each timestep fraction (why the default
stays at dt = 0.05 t_c; docs/performance.md).

A contact that starts and ends inside a step is integrated with a force
switched on and off between steps, so the rebound depends on where in a step
it starts. For each fraction of the collision time, 12 contacts starting at
12 phases of a step: a sphere dropped on the wall, and two spheres meeting
head-on (the default config's contact and material: the paper's k_n = 1500
N/m, e = 0.5, PEEK spheres of D = 1e-4 m; no gravity). Prints the range of
the measured e and its worst departure from the set e; tests/test_contact.py
allows 0.02 at one phase.

Usage: python benchmarks/restitution_timestep.py [FRACTION ...]
"""

import sys
from pathlib import Path

import numpy as np

from powderbed.dem.collision import pair_restitution, wall_restitution
from powderbed.dem.contact import contact_model
from powderbed.prepare import load_config

CONFIG = load_config(Path(__file__).resolve().parents[1] / "config/config.yaml")
CONTACT = contact_model(CONFIG["contact"])
D, RHO = CONFIG["material"]["sphere_diameter"], CONFIG["material"]["density"]
PHASES = 12


def main() -> None:
    fractions = [float(f) for f in sys.argv[1:]] or [0.02, 0.05, 0.06, 0.07, 0.08, 0.1]
    # the spheres approach by 2e-4 D a step at 0.05 t_c: the gaps span a step or more
    gaps = 0.001 + 0.0005 * np.arange(PHASES) / PHASES
    print(f"restitution (set: {CONTACT.restitution:g}) over {PHASES} contact phases")
    for fraction in fractions:
        line = f"  dt = {fraction:g} t_c:"
        for measure, name in (
            (wall_restitution, "sphere-wall"),
            (pair_restitution, "sphere-sphere"),
        ):
            e = np.array([measure(CONTACT, fraction, g, D, RHO) for g in gaps])
            line += f"  {name} {e.min():.3f}..{e.max():.3f} (worst {np.abs(e - CONTACT.restitution).max():.3f})"
        print(line)


if __name__ == "__main__":
    main()
