"""The blow-up guard of every DEM run.

A run whose timestep is too long for its contacts, or whose bodies were
created overlapping, does not fail: its spheres gain energy until they fly
through walls and each other, and LAMMPS carries on to the end with garbage.
Every deck therefore watches, once per collision time (an unstable contact
integration multiplies its energy every collision: at 0.45 t_c a settled bed
throws its bodies apart within 40 steps), the fastest sphere and the mean
kinetic energy per body against bounds derived from the fastest motion the
scene itself drives (the spreader, a fall from the top of the box, the shear
flow), and LAMMPS stops the run as soon as one is exceeded. Lost bodies stop
it too (`thermo_modify lost error`, and rigid/small's own check, on several
ranks, that a body's spheres are all in reach). The error then says which
quantity, its value, the bound, the step and the likely cause.
"""

import math
import re
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

from powderbed.dem.engine import LammpsError

# no sphere of a physical run moves at this many times the scene's own speed
SPEED_FACTOR = 10.0
# nor has the mean body the kinetic energy of a body at this many times it
ENERGY_SPEED_FACTOR = 3.0

LIKELY_CAUSE = (
    "likely cause: a timestep too long for the contact stiffness "
    "(contact.timestep_fraction of the collision time), or bodies created overlapping"
)


def fall_speed(gravity: float, height: float) -> float:
    """Speed of a body fallen `height` from rest."""
    return math.sqrt(2.0 * gravity * height)


def collision_steps(timestep_fraction: float) -> int:
    """Steps in one collision time: how often the guard checks."""
    return max(1, round(1.0 / timestep_fraction))


@dataclass(frozen=True)
class Guard:
    """The bounds of one scene: `scene_speed` [m/s] is the fastest motion it
    drives (`source` says which), `mean_body_mass` [kg] over `n_bodies`."""

    scene_speed: float
    source: str
    mean_body_mass: float
    n_bodies: int
    check_every: int  # steps: one collision time (`collision_steps`)
    group: str = "all"

    @property
    def max_speed(self) -> float:
        return SPEED_FACTOR * self.scene_speed

    @property
    def max_energy_per_body(self) -> float:
        return 0.5 * self.mean_body_mass * (ENERGY_SPEED_FACTOR * self.scene_speed) ** 2

    def commands(self) -> list[str]:
        """LAMMPS commands that stop the run past either bound."""
        return [
            "variable guard_speed atom sqrt(vx*vx+vy*vy+vz*vz)",
            f"compute guard_fastest {self.group} reduce max v_guard_speed",
            f"compute guard_ke {self.group} ke",
            "variable guard_fastest equal c_guard_fastest",
            f"variable guard_energy equal c_guard_ke/{self.n_bodies}",
            f"fix guard_speed all halt {self.check_every} v_guard_fastest > "
            f"{self.max_speed:.10g} error hard message yes",
            f"fix guard_energy all halt {self.check_every} v_guard_energy > "
            f"{self.max_energy_per_body:.10g} error hard message yes",
        ]

    @contextmanager
    def explaining(self) -> Iterator[None]:
        """Around the runs of the scene: their failures said by `explain`."""
        try:
            yield
        except LammpsError as err:
            raise self.explain(err) from err

    def explain(self, error: LammpsError) -> LammpsError:
        """A guard's stop, or LAMMPS losing a blown-up body, said in the
        scene's terms (any other error as it is)."""
        lost = re.search(r"Rigid body atoms \d+ \d+ missing|Lost atoms", str(error))
        if lost is not None:
            step = re.search(r"at step (\d+)", str(error))
            return LammpsError(
                f"blow-up{f', step {step.group(1)}' if step else ''}: spheres moved farther "
                f"than LAMMPS can follow ({lost.group(0)}); {LIKELY_CAUSE}\n{error}"
            )
        halt = re.search(
            r"Fix halt condition for fix-id guard_(speed|energy) met on step (\d+) "
            r"with value (\S+)",
            str(error),
        )
        if halt is None:
            return error
        quantity, step, value = halt.groups()
        if quantity == "speed":
            what = (
                f"the fastest sphere moves at {float(value):.3g} m/s, above "
                f"{SPEED_FACTOR:g} x the scene's speed ({self.scene_speed:.3g} m/s, {self.source})"
            )
        else:
            what = (
                f"the kinetic energy per body is {float(value):.3g} J, above that of the mean "
                f"body at {ENERGY_SPEED_FACTOR:g} x the scene's speed ({self.scene_speed:.3g} "
                f"m/s, {self.source}): {self.max_energy_per_body:.3g} J"
            )
        return LammpsError(f"blow-up guard, step {step}: {what}; {LIKELY_CAUSE}\n{error}")
