"""The counter-rotating roller of Section 4.2 as a LAMMPS region wall.

The roller is a smooth cylinder along the periodic x axis: a `cylinder`
region (infinite along x, so it has no end caps to meet at the periodic
boundary) that `fix wall/gran/region` turns into a granular wall with the
particles' contact model. The region translates along +y at V and turns about
its own axis; LAMMPS gives each contact the wall's velocity at the contact
point, V + omega x (contact - axis), so the particles feel the roller's true
surface velocity. No atoms represent it.

Sign convention: the roller travels along +y and `angular_velocity` is its
spin about +x (right-handed). A roller rolling on the bed without slip would
spin at -V / R; a counter-rotating roller spins the other way (omega > 0):
its front face moves up, lifting the heap, and its lowest point moves forward
at V + omega R, faster than the roller itself.
"""

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from powderbed.dem.base import floor_height
from powderbed.dem.contact import ContactModel
from powderbed.dem.engine import last_thermo_value, thermo_values
from powderbed.dem.scene import Scene, fmt
from powderbed.dem.spreading import PARTICLES, Spreader
from powderbed.dem.summaries import BedSummary
from powderbed.spreaders.names import RUN_NAMES

# the LAMMPS variable holding the roller's displacement along y (m)
ROLLER_DISPLACEMENT = "roller_dy"
# where the wall's contacts put the roller's axis (m; 0 with no contact), and
# how many contacts that is: LAMMPS's own account of where the region is,
# independent of the motion the deck asks for
ROLLER_AXIS = "roller_axis_y"
ROLLER_CONTACTS = "roller_contacts"
# the particles' own bodies: the roller is a wall, it has no atoms to exclude
EXCLUSIONS = f"neigh_modify exclude molecule/intra {PARTICLES}"


@dataclass(frozen=True)
class Roller(Spreader):
    radius: float  # m
    angular_velocity: float  # rad/s about +x; > 0 counter-rotates when moving along +y
    gap: float  # m, lowest point above the bottom wall (delta)
    velocity: float = 0.0  # m/s along +y
    recorded: dict = field(default_factory=dict)  # its config values, for the run's summary

    kind = "roller"

    @classmethod
    def from_config(cls, velocity: float, roller: dict, gap: float, diameter: float) -> "Roller":
        """The config's `roller` (radius in sphere diameters) at `gap` [D]."""
        return cls(
            radius=roller["radius"] * diameter,
            angular_velocity=roller["angular_velocity"],
            gap=gap * diameter,
            velocity=velocity,
            recorded={"velocity": velocity, **{f"roller.{k}": v for k, v in roller.items()}},
        )

    def __post_init__(self):
        if self.radius < self.gap:
            raise ValueError(
                f"roller radius {self.radius:g} m is smaller than the gap {self.gap:g} m"
            )
        if self.angular_velocity < 0.0:
            raise ValueError(
                f"roller angular velocity {self.angular_velocity:g} rad/s < 0 rolls the "
                "roller forward like a wheel; a counter-rotating roller needs omega >= 0"
            )

    @property
    def axis_z(self) -> float:
        """Height of the axis: the lowest point is `gap` above the wall."""
        return self.gap + self.radius

    # behind its lowest point the roller rises off the layer: that point must clear the bed
    @property
    def ahead(self) -> float:
        return self.radius

    @property
    def behind(self) -> float:
        return 0.0

    def fastest_motion(self) -> tuple[float, str]:
        return self.velocity + self.angular_velocity * self.radius, "the roller's surface"

    def run_name(self) -> str:
        return RUN_NAMES["roller"].format(velocity=float(self.velocity))

    def fields(self) -> dict:
        return {"spreader": self.kind, **self.recorded}

    def surface_velocity(self, point: np.ndarray, axis_y: float) -> np.ndarray:
        """Velocity (m/s) of the roller's surface at `point` (x, y, z) when its
        axis is at y = `axis_y`."""
        r = np.asarray(point, float) - [0.0, axis_y, self.axis_z]
        spin = np.cross([self.angular_velocity, 0.0, 0.0], r)
        return spin + [0.0, self.velocity, 0.0]

    def commands(
        self, scene: Scene, start_y: float, bed: BedSummary, first_segment: bool
    ) -> list[str]:
        return [
            EXCLUSIONS,
            "",
            "# the roller: a moving, turning cylinder region as a granular wall",
            *self.lammps_commands(scene.contact, PARTICLES, start_y),
        ]

    def hold_commands(
        self, scene: Scene, start_y: float, held_y: float, bed: BedSummary
    ) -> list[str]:
        return [
            EXCLUSIONS,
            "",
            "# the roller stands still where its pass ended, no longer turning",
            # the thermo column keeps the distance it travelled
            f"variable {ROLLER_DISPLACEMENT} equal {fmt(held_y - start_y)}",
            # the same fix ID: the wall's contact histories carry on from the checkpoint
            *self._wall(scene.contact, PARTICLES, held_y, motion=""),
        ]

    def thermo_columns(self) -> list[str]:
        return [f"v_{ROLLER_DISPLACEMENT}", f"v_{ROLLER_CONTACTS}", f"v_{ROLLER_AXIS}"]

    def measured(self, log: Path, hold_from: int) -> dict:
        # how far LAMMPS moved the roller, to check against V t; where its
        # contacts put it while it is held (NaN: nothing touched it then)
        steps = thermo_values(log, "Step")
        contacts = thermo_values(log, f"v_{ROLLER_CONTACTS}")
        axis = thermo_values(log, f"v_{ROLLER_AXIS}")
        held = [y for s, n, y in zip(steps, contacts, axis) if s >= hold_from and n > 0]
        return {
            "spreader_travel": last_thermo_value(log, f"v_{ROLLER_DISPLACEMENT}"),
            "spreader_held_y": float(np.mean(held)) if held else float("nan"),
            "spreader_hold_drift": float(np.ptp(held)) if held else float("nan"),
        }

    def lammps_commands(self, contact: ContactModel, group: str, axis_y: float) -> list[str]:
        """The region and the wall fix, starting with the axis at y = `axis_y`."""
        return [
            # vdisplace counts from the step a run command names as its start
            # (`run N start $(step)`), not from the restart's first step
            f"variable {ROLLER_DISPLACEMENT} equal vdisplace(0.0,{fmt(self.velocity)})",
            f"variable roller_angle equal vdisplace(0.0,{fmt(self.angular_velocity)})",
            # rotate's point moves with the region's displacement
            *self._wall(
                contact,
                group,
                axis_y,
                motion=f"move NULL v_{ROLLER_DISPLACEMENT} NULL "
                f"rotate v_roller_angle 0.0 {fmt(axis_y)} {fmt(self.axis_z)} 1 0 0 ",
            ),
        ]

    def _wall(self, contact: ContactModel, group: str, axis_y: float, motion: str) -> list[str]:
        """The cylinder region, its axis at y = `axis_y` (`motion`: its move and
        rotate keywords, if any), the granular wall fix on it, and the axis
        measured from the wall's contacts (ROLLER_AXIS)."""
        return [
            f"region roller cylinder x {fmt(axis_y)} {fmt(self.axis_z)} {fmt(self.radius)} "
            f"INF INF side out {motion}units box",
            contact.region_wall_command("roller", group, "roller") + " contacts",
            *self._axis_from_contacts(group),
        ]

    def _axis_from_contacts(self, group: str) -> list[str]:
        """The axis lies R from each contact point on the wall, opposite the
        touching sphere's centre: averaged over the contacts (f_roller[1] is 1
        in contact, [6], [7] the contact point's y and z)."""
        touching, cy, cz = "f_roller[1]", "f_roller[6]", "f_roller[7]"
        # 1 - touching keeps the distance of a sphere out of contact from 0
        distance = f"sqrt((y-{cy})^2+(z-{cz})^2+1-{touching})"
        return [
            f"variable roller_touch atom {touching}",
            f"variable roller_touch_axis atom {touching}*({cy}-{fmt(self.radius)}*(y-{cy})/{distance})",
            f"compute roller_touches {group} reduce sum v_roller_touch v_roller_touch_axis",
            f"variable {ROLLER_CONTACTS} equal c_roller_touches[1]",
            # (n == 0) keeps the mean of no contacts from dividing by 0
            f"variable {ROLLER_AXIS} equal "
            "c_roller_touches[2]/(c_roller_touches[1]+(c_roller_touches[1]==0))",
        ]


def roller_of(sections: dict, velocity: float) -> Roller:
    """The config's `roller` at `velocity`."""
    return Roller.from_config(
        float(velocity),
        sections["roller"],
        # the config's gap counts from the floor: the rough base's top, or the wall
        gap=sections["spreading"]["gap"] + floor_height(sections["domain"]),
        diameter=sections["material"]["sphere_diameter"],
    )
