"""What every DEM run of a config shares, and the deck blocks and data files
the scenes are built from.

A scene includes only what it needs: the rainfall has no spreader, the bare
benchmark scene no spreader and no output, the shear flow no walls and no
gravity. Every length is in metres; decks are written next to their outputs
so a user can rerun or read them.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from powderbed.dem.base import BASE_HEIGHT
from powderbed.dem.contact import ContactModel, contact_model
from powderbed.dem.engine import LOCAL_LAUNCHER
from powderbed.dem.window import ActiveWindow
from powderbed.grains.molecule import Template

# Bodies are rigid fixes over molecules; the fix ID is shared by every scene
# that continues a bed.
RIGID_FIX = "bodies"
# the group of the bed's particle atoms (neither a spreader's atoms nor the rough base's)
PARTICLES = "particles"
# neighbour-list skin of every scene, in sphere diameters
SKIN = 0.2


def fmt(v: float) -> str:
    """A number as every deck and data file writes it."""
    return f"{v:.10g}"


@dataclass(frozen=True)
class Scene:
    """The contact model, material, domain and MPI set-up of a config's DEM
    runs; lengths in metres."""

    contact: ContactModel
    timestep_fraction: float  # dt / t_c
    diameter: float  # m, D: the spheres the rods are made of, the unit of the config's lengths
    density: float  # kg/m3
    gravity: float  # m/s2, along -z
    width: float  # m, L_x, periodic
    bed_length: float  # m, the poured bed along y
    ranks: int = 1
    launcher: str = LOCAL_LAUNCHER
    thermo_interval: float = 1.0e-3  # s of simulated time between thermo lines
    checkpoint_steps: int = 0  # steps a segment of a long run; 0: one segment
    snapshots: int = 0  # dumps a spreading run writes along the way (`run.snapshots`)
    window: ActiveWindow | None = None  # a spreading run's active window (None: off)
    rough_base: bool = False  # the bed lies on fixed spheres (`domain.floor: rough`)
    # the fingerprint of the package code the run's rule runs (its `code`
    # param): part of a checkpoint's key, so that no run resumes under other code
    code: str = ""

    @classmethod
    def from_config(
        cls,
        material: dict,
        contact: dict,
        domain: dict | None = None,
        *,
        ranks: int = 1,
        launcher: str = LOCAL_LAUNCHER,
        thermo_interval: float = 1.0e-3,
        checkpoint_steps: int = 0,
        snapshots: int = 0,
        window: dict | None = None,
        code: str = "",
    ) -> "Scene":
        """From the config's sections (`domain` in sphere diameters; the shear
        flow has none: its box comes from phi)."""
        d = material["sphere_diameter"]
        return cls(
            contact=contact_model(contact),
            timestep_fraction=contact["timestep_fraction"],
            diameter=d,
            density=material["density"],
            gravity=material["gravity"],
            width=domain["width"] * d if domain else float("nan"),
            bed_length=domain["bed_length"] * d if domain else float("nan"),
            ranks=ranks,
            launcher=launcher,
            thermo_interval=thermo_interval,
            checkpoint_steps=checkpoint_steps,
            snapshots=snapshots,
            window=ActiveWindow.from_config(window, d),
            rough_base=bool(domain) and domain["floor"] == "rough",
            code=code,
        )

    @property
    def floor(self) -> float:
        """The floor's height above the wall (m): the rough base's top, or 0."""
        return BASE_HEIGHT * self.diameter if self.rough_base else 0.0

    @property
    def skin(self) -> float:
        return SKIN * self.diameter

    @property
    def rigid_style(self) -> str:
        """On one rank `fix rigid`: its bodies are global, so ghost atoms need
        reach only as far as a contact, and a spreading run is 12 % faster
        than with rigid/small (benchmarks/bench_throughput.py). On several
        ranks rigid/small: each rank integrates its own bodies, where
        rigid's per-step sums over every body would not scale."""
        return "rigid" if self.ranks == 1 else "rigid/small"

    def rigid_command(self, group: str, infile: Path | str) -> str:
        """The bodies' fix: the molecules of `group`, their mass properties
        (and, continuing a run, their velocities) from `infile`."""
        style = self.rigid_style
        return f"fix {RIGID_FIX} {group} {style} molecule infile {infile} gravity gravity"

    def comm_cutoff(self, body_reach: float, contact_reach: float | None) -> float | None:
        """How far ghost atoms reach: a contact (None: the pair style's own
        reach), and with rigid/small across a body (`body_reach`,
        `ghost_cutoff`)."""
        if self.rigid_style == "rigid":
            return contact_reach
        return max(body_reach, contact_reach or 0.0)

    def timestep(self, templates: list[Template]) -> float:
        """The configured fraction of the collision time of the two lightest bodies."""
        lightest = min(t.props.mass for t in templates)
        return self.contact.timestep(lightest, self.timestep_fraction)


def ghost_cutoff(templates: list[Template], skin: float) -> float:
    """Under rigid/small ghost atoms must reach from a body's owning atom (the
    one nearest the centre of mass) to its farthest atom, plus one contact."""
    extent = 0.0
    for t in templates:
        owner = t.centres[np.argmin(np.linalg.norm(t.centres - t.props.com, axis=1))]
        extent = max(extent, float(np.max(np.linalg.norm(t.centres - owner, axis=1))))
    largest = max(t.diameters.max() for t in templates)
    return extent + largest + skin


def common_commands(scene: Scene, timestep: float, comm_cutoff: float | None) -> list[str]:
    """Neighbour lists, the timestep and ghost velocities, after the pair
    style; `comm_cutoff` None leaves the ghost cutoff to the pair style's reach."""
    comm = "comm_modify vel yes" + (f" cutoff {fmt(comm_cutoff)}" if comm_cutoff else "")
    return [
        f"neighbor {fmt(scene.skin)} bin",
        "neigh_modify delay 0 every 1 check yes",
        f"timestep {fmt(timestep)}",
        comm,
    ]


def gravity_commands(g: float) -> list[str]:
    # The spheres overlap, so gravity acts on each body's true mass at its
    # centre of mass through the rigid fix; the gravity fix itself acts on no atom.
    return ["group nothing empty", f"fix gravity nothing gravity {fmt(g)} vector 0 0 -1"]


def body_energy_commands(n_bodies: int) -> list[str]:
    return [
        f"compute ke_trans all ke/rigid {RIGID_FIX}",
        f"compute ke_rot all erotate/rigid {RIGID_FIX}",
        f"variable ke_per_body equal (c_ke_trans+c_ke_rot)/{n_bodies}",
    ]


def dump_command(group: str, name: str) -> str:
    """A text dump of spheres that `powderbed analyse-bed` and OVITO read."""
    return f'write_dump {group} custom {name} id mol type x y z radius modify format float "%.10g"'


def write_data_file(
    path: Path | str,
    title: str,
    style: str,
    n_types: int,
    box: np.ndarray,
    atoms: list[str],
    sections: dict[str, list[str]] | None = None,
    bonds: tuple[int, list[str]] | None = None,
    triclinic: bool = False,
) -> None:
    """A LAMMPS data file: `atoms` rows of atom style `style` in a `box`
    (3 x 2), then each of `sections` that has rows (Velocities, Molecules);
    `bonds` (number of bond types, rows) adds the bond counts and section.
    `read_data ... add` grows the simulation box to the file's box, so that
    must lie within the box the atoms are added to."""
    counts = [f"{len(atoms)} atoms", f"{n_types} atom types"]
    if bonds is not None:
        counts += [f"{len(bonds[1])} bonds", f"{bonds[0]} bond types"]
    lines = [
        f"# powderbed {title}",
        "",
        *counts,
        "",
        *(f"{fmt(lo)} {fmt(hi)} {a}lo {a}hi" for (lo, hi), a in zip(box, "xyz")),
        *(["0 0 0 xy xz yz"] if triclinic else []),
        "",
        f"Atoms # {style}",
        "",
        *atoms,
        "",
    ]
    named = dict(sections or {})
    if bonds is not None:
        named["Bonds"] = bonds[1]
    for name, rows in named.items():
        if rows:  # an empty section is an error to LAMMPS
            lines += [name, "", *rows, ""]
    Path(path).write_text("\n".join(lines))
