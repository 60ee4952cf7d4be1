"""The spring-dashpot contact model of Section 2.1 (Eq. 1-5) and the timestep.

LAMMPS's `granular` pair style with `damping coeff_restitution` computes the
normal damping of every contact from its own effective mass exactly as Eq. 5
does, so the coefficient of restitution, not gamma_n, is the model's input.
"""

import math
from dataclasses import dataclass

# Ten steps per collision is the least that resolves a linear spring-dashpot
# contact; the configured fraction must stay at or below this.
MAX_TIMESTEP_FRACTION = 0.1


@dataclass(frozen=True)
class ContactModel:
    k_n: float  # N/m, normal spring constant
    restitution: float  # E, normal coefficient of restitution
    kt_over_kn: float  # k_t / k_n (2/7 in the paper)
    gammat_over_gamman: float  # gamma_t / gamma_n (1/2 in the paper)
    friction: float  # mu_c, Coulomb friction
    rolling_friction: float  # mu_r, bottom wall only (Eq. 3)

    @property
    def k_t(self) -> float:
        return self.kt_over_kn * self.k_n

    def gamma_n(self, m_eff: float) -> float:
        """Eq. 5: normal damping constant (1/s) for effective mass m_eff."""
        ln_e = math.log(self.restitution)
        return math.sqrt(4.0 * self.k_n * ln_e**2 / (m_eff * (math.pi**2 + ln_e**2)))

    def collision_time(self, m_eff: float) -> float:
        """Duration of a binary collision, pi / sqrt(k_n/m* - gamma_n^2/4)."""
        return math.pi / math.sqrt(self.k_n / m_eff - self.gamma_n(m_eff) ** 2 / 4.0)

    def timestep(self, lightest_body_mass: float, fraction: float) -> float:
        """`fraction` of the shortest collision time, that of two of the lightest
        bodies (m* = m / 2); refuses fractions that do not resolve a collision."""
        if not 0.0 < fraction <= MAX_TIMESTEP_FRACTION:
            raise ValueError(
                f"contact.timestep_fraction = {fraction}: the timestep must be a "
                f"fraction in (0, {MAX_TIMESTEP_FRACTION}] of the collision time "
                "or collisions are not resolved"
            )
        return fraction * self.collision_time(lightest_body_mass / 2.0)

    def damping_coefficient(self, m_eff: float) -> float:
        """Eq. 1's normal damping force per unit normal velocity, gamma_n m* (kg/s)."""
        return self.gamma_n(m_eff) * m_eff

    def _model_args(self, rolling: bool, m_eff: float | None = None) -> str:
        # Hookean normal force with Eq. 5 damping per contact; linear tangential
        # spring with history, damping gamma_t = x gamma_n, Coulomb limit mu_c.
        # LAMMPS derives the damping from the restitution and each contact's
        # effective mass, unless m_eff fixes it (bodies it does not know as such).
        if m_eff is None:
            normal, damping = f"{self.restitution:.10g}", "coeff_restitution"
        else:
            normal, damping = f"{self.damping_coefficient(m_eff):.10g}", "velocity"
        args = (
            f"hooke {self.k_n:.10g} {normal} "
            f"tangential linear_history {self.k_t:.10g} {self.gammat_over_gamman:.10g} "
            f"{self.friction:.10g} damping {damping}"
        )
        if rolling:
            # Spring-dashpot-slider rolling resistance: once the rolling spring
            # saturates the torque is mu_r R |F_n| against the relative rolling,
            # Eq. 3; the spring only removes Eq. 3's chatter at standstill.
            args += f" rolling sds {self.k_t:.10g} 0.0 {self.rolling_friction:.10g}"
        return args

    def pair_commands(self) -> list[str]:
        """Particle-particle contacts (no rolling resistance between particles)."""
        return ["pair_style granular", f"pair_coeff * * {self._model_args(rolling=False)}"]

    def bonded_body_pair_commands(self, body_masses: list[float]) -> list[str]:
        """Contacts between bodies of bonded spheres, atom type k + 1 making up
        bodies of mass body_masses[k]. LAMMPS sees only the spheres, so each
        pair of body types gets the damping Eq. 5 gives the bodies' m*."""
        lines = ["pair_style granular"]
        for i, m_i in enumerate(body_masses):
            for j in range(i, len(body_masses)):
                m_eff = m_i * body_masses[j] / (m_i + body_masses[j])
                lines.append(f"pair_coeff {i + 1} {j + 1} {self._model_args(False, m_eff)}")
        return lines

    def bottom_wall_command(self, fix_id: str, group: str) -> str:
        """The rigid bottom wall at z = 0, with rolling resistance (Eq. 3)."""
        return self.wall_command(fix_id, group, "zplane 0.0 NULL", rolling=True)

    def wall_command(self, fix_id: str, group: str, planes: str, rolling: bool = False) -> str:
        """Flat walls (`planes` as fix wall/gran takes them) with this contact model."""
        return f"fix {fix_id} {group} wall/gran granular {self._model_args(rolling)} {planes}"

    def region_wall_command(self, fix_id: str, group: str, region: str) -> str:
        """A wall on the surface of a (moving) region, without rolling resistance."""
        return f"fix {fix_id} {group} wall/gran/region granular {self._model_args(False)} region {region}"


def contact_model(contact: dict) -> ContactModel:
    """The model of the config's `contact` section."""
    return ContactModel(
        k_n=contact["k_n"],
        restitution=contact["restitution"],
        kt_over_kn=contact["kt_over_kn"],
        gammat_over_gamman=contact["gammat_over_gamman"],
        friction=contact["friction"],
        rolling_friction=contact["rolling_friction"],
    )
