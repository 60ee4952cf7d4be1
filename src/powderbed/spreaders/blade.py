"""The super-ellipse blade of Section 3 (Eq. 6) as a wall of fine spheres.

This LAMMPS has neither a super-ellipse region nor mesh walls for granular
particles, so the blade is a rigid lattice of small spheres, moved with
`fix move`, whose envelope follows the exact profile: sphere centres lie one
sphere radius inside the profile, so a particle touching the envelope touches
the profile up to a small bump between neighbouring spheres. The profile is
the lower half of the super-ellipse (the head) continued by straight vertical
faces up to the blade height. Coordinates are in the blade's (y, z) plane,
with the head's centre at y = 0; the blade spans the periodic width in x.
"""

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from powderbed.dem.base import floor_height
from powderbed.dem.engine import thermo_values
from powderbed.dem.scene import Scene, fmt, write_data_file
from powderbed.dem.spreading import PARTICLES, Spreader
from powderbed.dem.summaries import BedSummary, RunSummary
from powderbed.spreaders.names import RUN_NAMES
from powderbed.spreaders.runs import SWEEP_COLUMNS, spread_run

# a blade sphere is this much denser than a particle, so the effective mass of
# a blade contact is the particle's own
BLADE_DENSITY_FACTOR = 1.0e6
# the blade's spheres, beside the run's deck
BLADE_DATA = "blade.data"
# the LAMMPS variable holding the blade's centre of mass along y (m)
BLADE_POSITION = "blade_y"


def superellipse_z(y: np.ndarray, a: float, b: float, n: float) -> np.ndarray:
    """Eq. 6, lower half: z(y) <= 0 with |y/a|^n + |z/b|^n = 1, for |y| <= a."""
    return -b * np.clip(1.0 - np.abs(y / a) ** n, 0.0, None) ** (1.0 / n)


@dataclass(frozen=True)
class BladeProfile:
    a_s: float  # m, half thickness (Eq. 6)
    b_s: float  # m, head height (Eq. 6)
    n_s: float  # shape exponent (Eq. 6)
    gap: float  # m, lowest point above the bottom wall (delta)
    height: float  # m, length of the straight faces above the head (> 0)

    def __post_init__(self):
        if not self.n_s > 0.0:
            raise ValueError(f"blade n_s = {self.n_s}: the super-ellipse exponent must be > 0")
        if not (self.a_s > 0.0 and self.b_s > 0.0):
            raise ValueError(f"blade a_s = {self.a_s}, b_s = {self.b_s}: both must be > 0")
        if not self.height > 0.0:
            raise ValueError(f"blade face height {self.height}: the top must be above the head")

    @property
    def centre_z(self) -> float:
        """Height of the head's centre: its lowest point is `gap` above the wall."""
        return self.gap + self.b_s

    def contains(self, yz: np.ndarray) -> np.ndarray:
        """Whether points (y, z) lie inside the blade."""
        y, z = yz[:, 0], yz[:, 1]
        inside = np.abs(y) <= self.a_s
        head = self.centre_z + superellipse_z(
            np.clip(y, -self.a_s, self.a_s), self.a_s, self.b_s, self.n_s
        )
        return inside & (z >= head) & (z <= self.centre_z + self.height)

    def outline(self, spacing: float) -> tuple[np.ndarray, np.ndarray]:
        """Points along the exact profile, back face top -> head -> front face top,
        about `spacing` apart along the curve, with unit normals pointing out of
        the blade (into the powder)."""
        # the standard parametrisation y = a cos^(2/n), z = b sin^(2/n) crowds
        # points where the curvature concentrates; resampling evens them out
        theta = np.linspace(np.pi, 2.0 * np.pi, 20001)
        c, s = np.cos(theta), np.sin(theta)
        head = np.column_stack(
            [
                self.a_s * np.sign(c) * np.abs(c) ** (2.0 / self.n_s),
                self.b_s * np.sign(s) * np.abs(s) ** (2.0 / self.n_s),
            ]
        )
        if np.isinf(self.n_s):
            # the limit is the rectangle's bottom: its two square corners
            head = np.array(
                [[-self.a_s, 0.0], [-self.a_s, -self.b_s], [self.a_s, -self.b_s], [self.a_s, 0.0]]
            )
        back = np.column_stack([np.full(200, -self.a_s), np.linspace(self.height, 0.0, 200)])
        front = np.column_stack([np.full(200, self.a_s), np.linspace(0.0, self.height, 200)])
        dense = np.vstack([back[:-1], head, front[1:]])
        dense[:, 1] += self.centre_z
        return _resample(dense, spacing)


def _resample(points: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    n = max(2, int(round(s[-1] / spacing)) + 1)
    s_new = np.linspace(0.0, s[-1], n)
    pts = np.column_stack([np.interp(s_new, s, points[:, 0]), np.interp(s_new, s, points[:, 1])])
    tangent = np.gradient(pts, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    # walking back-top -> head -> front-top, the powder lies to the right
    normals = np.column_stack([tangent[:, 1], -tangent[:, 0]])
    return pts, normals


@dataclass(frozen=True)
class BladeSpheres:
    """The blade's spheres in the blade frame: x across the width, (y, z) in
    the profile plane with the head's centre at y = 0."""

    positions: np.ndarray  # n x 3, m
    diameter: float  # m


def blade_spheres(
    profile: BladeProfile, width: float, diameter: float, spacing: float
) -> BladeSpheres:
    """Spheres of `diameter` about `spacing` apart along the profile and across
    the periodic `width`, alternate profile rows staggered by half a spacing."""
    if spacing >= diameter:
        raise ValueError(
            f"blade sphere spacing {spacing} must be below the sphere diameter {diameter}, "
            "or particles fall between the spheres"
        )
    r = diameter / 2.0
    dense, normals = profile.outline(spacing / 8.0)
    centres = dense - r * normals
    # Where the profile bends tighter than r (corners, the small-n_s tip) the
    # inward offset folds over itself; its folded points lie closer than r to
    # some other part of the profile and would poke through it: drop them.
    nearest, _ = cKDTree(dense).query(centres)
    centres = centres[(nearest > r * (1.0 - 1e-3)) & profile.contains(centres)]
    # resample each side of the lowest centre, so that it stays a sphere
    k = int(np.argmin(centres[:, 1]))
    back, _ = _resample(centres[: k + 1], spacing)
    front, _ = _resample(centres[k:], spacing)
    centres = _fill_tip(np.vstack([back, front[1:]]), profile.gap + r, spacing)
    n_x = max(1, int(np.ceil(width / spacing)))
    dx = width / n_x
    rows = []
    for k, (y, z) in enumerate(centres):
        x = (np.arange(n_x) + 0.5 * (k % 2)) * dx
        rows.append(np.column_stack([x, np.full(n_x, y), np.full(n_x, z)]))
    return BladeSpheres(positions=np.vstack(rows), diameter=diameter)


def _fill_tip(centres: np.ndarray, lowest: float, spacing: float) -> np.ndarray:
    """A head ending in a corner or cusp (n_s <= 1) leaves the folded offset
    curve's lowest centre above `lowest`; a short vertical spine of spheres
    below it brings the blade's lowest point down to the gap, as rounded as
    the sphere diameter allows."""
    k = int(np.argmin(centres[:, 1]))
    drop = centres[k, 1] - lowest
    if drop <= 1e-3 * spacing:
        return centres
    n = int(np.ceil(drop / spacing))
    spine = np.column_stack(
        [np.full(n, centres[k, 0]), centres[k, 1] - drop * np.arange(1, n + 1) / n]
    )
    # down the spine and back up, so the profile order stays a walk along it
    return np.vstack([centres[: k + 1], spine, spine[-2::-1], centres[k:]])


def geometric_error(
    profile: BladeProfile, spheres: BladeSpheres, probe_radius: float, width: float
) -> dict[str, float]:
    """How far the sphere envelope departs from the exact profile.

    For probe spheres of `probe_radius` touching the exact profile from the
    powder side at points along it and across one lattice period in x:
    - surface error: (distance from the probe centre to the nearest blade sphere
      centre) - (probe radius + blade sphere radius), the probe's overlap (<0)
      or gap (>0) with the envelope, in m;
    - normal error: angle between the contact normal the probe feels (nearest
      sphere centre -> probe centre) and the exact profile normal, in degrees.
    Points within one blade-sphere diameter of the head/face junctions and of
    the small-n_s tip are reported separately, since no sphere envelope can
    follow a sharp corner.
    """
    r = spheres.diameter / 2.0
    pts, normals = profile.outline(r / 4.0)
    corners = [(-profile.a_s, profile.centre_z), (profile.a_s, profile.centre_z)]
    if profile.n_s <= 1.0:
        corners.append((0.0, profile.gap))
    if np.isinf(profile.n_s):  # the straight edge's square bottom corners
        corners += [(-profile.a_s, profile.gap), (profile.a_s, profile.gap)]
    corner_y, corner_z = np.array(corners).T
    dist_to_corner = np.min(
        np.hypot(pts[:, 0, None] - corner_y[None, :], pts[:, 1, None] - corner_z[None, :]), axis=1
    )
    xs = np.linspace(0.0, min(width, 4.0 * spheres.diameter), 9)
    probe = np.array([[x, *(p + probe_radius * nrm)] for x in xs for p, nrm in zip(pts, normals)])
    normal3 = np.array([[0.0, *nrm] for _ in xs for nrm in normals])
    smooth = np.tile(dist_to_corner > spheres.diameter, len(xs))
    # periodic in x: images one width either side
    images = np.vstack([spheres.positions + [dx, 0.0, 0.0] for dx in (-width, 0.0, width)])
    d, idx = cKDTree(images).query(probe)
    surface = d - (probe_radius + r)
    felt = (probe - images[idx]) / d[:, None]
    angle = np.degrees(np.arccos(np.clip(np.sum(felt * normal3, axis=1), -1.0, 1.0)))
    return {
        "surface_error_max": float(np.max(np.abs(surface[smooth]))),
        "surface_error_rms": float(np.sqrt(np.mean(surface[smooth] ** 2))),
        "bumpiness": float(surface[smooth].max() - surface[smooth].min()),
        "normal_error_max_deg": float(angle[smooth].max()),
        "normal_error_rms_deg": float(np.sqrt(np.mean(angle[smooth] ** 2))),
        "corner_surface_error_max": float(np.max(np.abs(surface[~smooth])))
        if (~smooth).any()
        else 0.0,
        "corner_normal_error_max_deg": float(angle[~smooth].max()) if (~smooth).any() else 0.0,
    }


@dataclass(frozen=True)
class SuperEllipseBlade(Spreader):
    """The super-ellipse blade as a spreader: its sphere lattice across the
    periodic `width`, moved rigidly with `fix move`, never integrated."""

    profile: BladeProfile
    sphere_diameter: float  # m
    sphere_spacing: float  # m
    width: float  # m, the periodic width it spans
    velocity: float  # m/s
    recorded: dict = field(default_factory=dict)  # its config values, for the run's summary

    kind = "blade"

    @classmethod
    def from_config(
        cls, row: dict, blade: dict, gap: float, domain: dict, diameter: float
    ) -> "SuperEllipseBlade":
        """The blade of a sweep `row` (n_s, a_s, b_s, velocity) with the
        config's `blade` section; a_s, b_s, the gap and the domain in sphere
        diameters."""
        n_s, a_s, b_s, velocity = (float(row[k]) for k in SWEEP_COLUMNS)
        d = diameter
        profile = BladeProfile(
            a_s=a_s * d, b_s=b_s * d, n_s=n_s, gap=gap * d, height=(blade["top"] - gap - b_s) * d
        )
        return cls(
            profile=profile,
            sphere_diameter=blade["sphere_diameter"] * d,
            sphere_spacing=blade["sphere_spacing"] * d,
            width=domain["width"] * d,
            velocity=velocity,
            recorded={
                "n_s": n_s,
                "a_s": a_s,
                "b_s": b_s,
                "velocity": velocity,
                **{f"blade.{k}": v for k, v in blade.items()},
            },
        )

    @property
    def gap(self) -> float:
        return self.profile.gap

    # the flat head touches the layer along its whole length: it must clear the bed
    @property
    def ahead(self) -> float:
        return self.profile.a_s

    @property
    def behind(self) -> float:
        return self.profile.a_s

    @cached_property
    def spheres(self) -> BladeSpheres:
        return blade_spheres(self.profile, self.width, self.sphere_diameter, self.sphere_spacing)

    def fastest_motion(self) -> tuple[float, str]:
        return self.velocity, "the blade"

    def ghost_reach(self, particle_diameter: float) -> float:
        # a particle's contact with a blade sphere
        return (max(particle_diameter, self.sphere_diameter) + self.sphere_diameter) / 2

    def atom_count(self) -> int:
        return len(self.spheres.positions)

    def run_name(self) -> str:
        r = self.recorded
        return RUN_NAMES["blade"].format(
            **{k: float(r[k]) for k in ("n_s", "a_s", "b_s", "velocity")}
        )

    def fields(self) -> dict:
        return {"spreader": self.kind, **self.recorded, "n_blade_spheres": self.atom_count()}

    def _placed(self, start_y: float, bed: BedSummary) -> tuple[np.ndarray, float, float]:
        """Its spheres with the lowest point at y = `start_y`, and how far back
        (y) and high (z) the box must reach to hold them."""
        positions = self.spheres.positions + [0.0, start_y, 0.0]
        y_min = float(positions[:, 1].min() - self.sphere_diameter)
        z_max = max(bed.box_top, float(positions[:, 2].max() + self.sphere_diameter))
        return positions, y_min, z_max

    def prepare(self, workdir: Path, start_y: float, scene: Scene, bed: BedSummary) -> list[Path]:
        positions, y_min, z_max = self._placed(start_y, bed)
        path = Path(workdir) / BLADE_DATA
        atom_type = bed.n_types + 1
        density = scene.density * BLADE_DENSITY_FACTOR
        write_data_file(
            path,
            "spreader spheres",
            "sphere",
            atom_type,
            np.array([[0.0, self.width], [y_min, 0.0], [0.0, z_max]]),
            [
                f"{k + 1} {atom_type} {fmt(self.sphere_diameter)} {fmt(density)} "
                f"{fmt(x)} {fmt(y)} {fmt(z)}"
                for k, (x, y, z) in enumerate(positions)
            ],
        )
        return [path]

    def commands(
        self, scene: Scene, start_y: float, bed: BedSummary, first_segment: bool
    ) -> list[str]:
        lines = []
        if first_segment:
            _, y_min, z_max = self._placed(start_y, bed)
            lines += [
                "",
                "# the blade: a lattice of heavy spheres moved rigidly, never integrated;",
                "# `run 0` claims the contact histories of the restart (change_box needs that)",
                "run 0 post no",
                f"change_box all y final {fmt(y_min)} $(yhi) z final $(zlo) {fmt(z_max)} units box",
                f"read_data {BLADE_DATA} add append group blade",
                f"velocity blade set 0 {fmt(self.velocity)} 0 units box",
            ]
        return lines + [
            *self._own_commands(bed),
            # a checkpoint holds where the motion started: it carries on from there
            f"fix push blade move linear 0 {fmt(self.velocity)} 0",
        ]

    def hold_commands(
        self, scene: Scene, start_y: float, held_y: float, bed: BedSummary
    ) -> list[str]:
        return [
            *self._own_commands(bed),
            # no fix moves it and none integrates it: it stays where it stopped
            "velocity blade set 0 0 0 units box",
        ]

    def _own_commands(self, bed: BedSummary) -> list[str]:
        blade_type = bed.n_types + 1
        return [
            f"neigh_modify exclude molecule/intra {PARTICLES} exclude type {blade_type} {blade_type}",
            f"variable {BLADE_POSITION} equal xcm(blade,y)",
        ]

    def thermo_columns(self) -> list[str]:
        return [f"v_{BLADE_POSITION}"]

    def measured(self, log: Path, hold_from: int) -> dict:
        # where LAMMPS moved the blade, to check against V t, and held it
        # (NaN: the run ended before its hold, the active window's early end)
        y = thermo_values(log, f"v_{BLADE_POSITION}")
        held = [b for s, b in zip(thermo_values(log, "Step"), y) if s >= hold_from]
        return {
            "spreader_travel": y[-1] - y[0],
            "spreader_held_y": float(np.mean(held)) if held else float("nan"),
            "spreader_hold_drift": float(np.ptp(held)) if held else float("nan"),
        }


def blade_of(sections: dict, row: dict) -> SuperEllipseBlade:
    """The blade of one sweep row (n_s, a_s, b_s, velocity) with the config's `blade`."""
    return SuperEllipseBlade.from_config(
        row,
        blade=sections["blade"],
        # the config's gap counts from the floor: the rough base's top, or the wall
        gap=sections["spreading"]["gap"] + floor_height(sections["domain"]),
        domain=sections["domain"],
        diameter=sections["material"]["sphere_diameter"],
    )


def blade_run(sections: dict, row: dict, bed: Path | str, out: Path | str, **job) -> RunSummary:
    """One blade run of a sweep `row`: `spread_run` (`job`: ranks, launcher,
    bare) with the blade of `blade_of`."""
    return spread_run(sections, blade_of(sections, row), bed, out, **job)
