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

from dataclasses import dataclass

import numpy as np

from powderbed.dem.contact import ContactModel

# the LAMMPS variable holding the roller's displacement along y (m)
ROLLER_DISPLACEMENT = "roller_dy"


@dataclass(frozen=True)
class Roller:
    radius: float  # m
    angular_velocity: float  # rad/s about +x; > 0 counter-rotates when moving along +y
    gap: float  # m, lowest point above the bottom wall (delta)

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

    def surface_velocity(self, point: np.ndarray, axis_y: float, velocity: float) -> np.ndarray:
        """Velocity (m/s) of the roller's surface at `point` (x, y, z) when its
        axis is at y = `axis_y` and it translates at `velocity` along +y."""
        r = np.asarray(point, float) - [0.0, axis_y, self.axis_z]
        spin = np.cross([self.angular_velocity, 0.0, 0.0], r)
        return spin + [0.0, velocity, 0.0]

    def lammps_commands(
        self, contact: ContactModel, group: str, axis_y: float, velocity: float
    ) -> list[str]:
        """The region and the wall fix, starting with the axis at y = `axis_y`."""
        return [
            # vdisplace counts from the step a run command names as its start
            # (`run N start $(step)`), not from the restart's first step
            f"variable {ROLLER_DISPLACEMENT} equal vdisplace(0.0,{velocity:.10g})",
            f"variable roller_angle equal vdisplace(0.0,{self.angular_velocity:.10g})",
            # rotate's point moves with the region's displacement
            f"region roller cylinder x {axis_y:.10g} {self.axis_z:.10g} {self.radius:.10g} "
            f"INF INF side out move NULL v_{ROLLER_DISPLACEMENT} NULL "
            f"rotate v_roller_angle 0.0 {axis_y:.10g} {self.axis_z:.10g} 1 0 0 units box",
            contact.region_wall_command("roller", group, "roller"),
        ]
