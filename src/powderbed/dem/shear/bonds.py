"""The bonds that hold a rod's spheres together in the shear flow, and the
timestep they and the contacts allow."""

import math
from dataclasses import dataclass

from powderbed.dem.contact import ContactModel
from powderbed.grains.molecule import Template

# the imposed shear may move neighbours one diameter apart by at most this
# fraction of a diameter per step (the contact must see it coming)
MAX_STRAIN_PER_STEP = 1.0e-3


@dataclass(frozen=True)
class BondModel:
    """The bonds between the spheres of one rod: normal and shear springs
    `stiffness` k_n, bending and twisting springs that give a sphere's own
    rotation the same frequency, all critically damped."""

    stiffness: float  # in units of the contact's k_n

    def coefficients(self, k_n: float, sphere_mass: float, diameter: float) -> str:
        k = self.stiffness * k_n
        # a sphere's own moment of inertia is 0.1 m D^2: rotational springs
        # k D^2 / 10 vibrate like the translational ones
        k_rot = k * diameter**2 / 10.0
        damping = 2.0 * math.sqrt(k * sphere_mass / 2.0)
        damping_rot = damping * diameter**2 / 10.0
        # bonds never break ("break no"), the critical loads only need to be unreachable
        unbreakable = 1.0e30
        return " ".join(
            f"{v:.10g}"
            for v in (
                k,
                k,
                k_rot,
                k_rot,
                *[unbreakable] * 4,
                damping,
                damping,
                damping_rot,
                damping_rot,
            )
        )

    def vibration_time(self, k_n: float, sphere_mass: float, n_spheres: int) -> float:
        """pi / omega_max of a rod's chain of bonds: a sphere has at most two
        bonds, each a normal and a shear spring k (and rotational springs of
        the same frequency), so no mode is faster than sqrt(2 * 2 * 2 k / m)
        (Gershgorin's bound)."""
        if n_spheres < 2:
            return math.inf
        k = self.stiffness * k_n
        bonds_per_sphere = min(2, n_spheres - 1)
        return math.pi / math.sqrt(2.0 * bonds_per_sphere * 2.0 * k / sphere_mass)


def shear_timestep(
    templates: list[Template], contact: ContactModel, bonds: BondModel, fraction: float
) -> float:
    """`fraction` of the shortest of the collision time of the two lightest
    rods and the bond vibration time of any rod."""
    dt = contact.timestep(min(t.props.mass for t in templates), fraction)
    for t in templates:
        n = len(t.centres)
        dt = min(dt, fraction * bonds.vibration_time(contact.k_n, t.props.mass / n, n))
    return dt


def check_shear_rate(shear_rate: float, timestep: float) -> None:
    strain = shear_rate * timestep
    if strain > MAX_STRAIN_PER_STEP:
        raise ValueError(
            f"shear rate {shear_rate:g} 1/s strains the assembly by {strain:.3g} per "
            f"timestep ({timestep:.3g} s): above {MAX_STRAIN_PER_STEP:g}, neighbours "
            "one diameter apart jump past each other's contact; lower the rate"
        )
