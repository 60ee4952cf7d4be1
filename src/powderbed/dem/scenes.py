"""LAMMPS input decks for the scenes of the pipeline, built from small blocks.

A scene includes only what it needs: the rainfall has no spreader, the bare
benchmark scene no blade and no output. Every length is in metres; the decks
are written next to their outputs so a user can rerun or read them.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from powderbed.dem.checkpoint import Segment
from powderbed.dem.contact import ContactModel
from powderbed.dem.guard import Guard
from powderbed.spreaders.roller import ROLLER_DISPLACEMENT, Roller

# Bodies are rigid/small fixes over molecules; the fix ID and the group of
# particle atoms are shared by every scene that continues a bed.
RIGID_FIX = "bodies"
# neighbour-list skin of every scene, in sphere diameters
SKIN = 0.2


def _fmt(v: float) -> str:
    return f"{v:.10g}"


def _common(contact: ContactModel, timestep: float, comm_cutoff: float, skin: float) -> list[str]:
    return [
        *contact.pair_commands(),
        f"neighbor {_fmt(skin)} bin",
        "neigh_modify delay 0 every 1 check yes",
        f"timestep {_fmt(timestep)}",
        f"comm_modify vel yes cutoff {_fmt(comm_cutoff)}",
    ]


def _gravity(g: float) -> list[str]:
    # The spheres overlap, so gravity acts on each body's true mass at its
    # centre of mass through the rigid fix; the gravity fix itself acts on no atom.
    return ["group nothing empty", f"fix gravity nothing gravity {_fmt(g)} vector 0 0 -1"]


def _body_energy(n_bodies: int) -> list[str]:
    return [
        f"compute ke_trans all ke/rigid {RIGID_FIX}",
        f"compute ke_rot all erotate/rigid {RIGID_FIX}",
        f"variable ke_per_body equal (c_ke_trans+c_ke_rot)/{n_bodies}",
    ]


def _dump_command(group: str, name: str) -> str:
    """A text dump of spheres that `powderbed analyse-bed` and OVITO read."""
    return f'write_dump {group} custom {name} id mol type x y z radius modify format float "%.10g"'


def rainfall_deck(
    cloud_data: str,
    cloud_rigid: str,
    n_bodies: int,
    contact: ContactModel,
    timestep: float,
    gravity: float,
    ke_per_body: float,
    check_every: int,
    max_steps: int,
    length: float,
    restart_name: str,
    dump_name: str,
    comm_cutoff: float,
    skin: float,
    guard: Guard,
) -> str:
    """Let a cloud of bodies (a data file and its rigid-body file) fall onto
    the bottom wall, between end walls at y = 0 and `length`, and settle until the kinetic energy per body is below
    `ke_per_body` (J); write the bed as a restart file (LAMMPS writes the
    bodies' `.rigid` file beside it)."""
    return (
        "\n".join(
            [
                f"# powderbed rainfall bed: {n_bodies} rigid bodies fall onto the bottom wall",
                "units si",
                "atom_style sphere",
                "atom_modify map array",
                # periodic in x; neutral in y and at the top: the box follows the bodies
                "boundary p m m",
                "newton off",
                "fix mol all property/atom mol ghost yes",
                f"read_data {cloud_data} fix mol NULL Molecules",
                *_common(contact, timestep, comm_cutoff, skin),
                "neigh_modify exclude molecule/intra all",
                *_gravity(gravity),
                f"fix {RIGID_FIX} all rigid/small molecule infile {cloud_rigid} gravity gravity",
                contact.bottom_wall_command("floor", "all"),
                # the rain falls between end walls, which the spreading run does not
                # have: without them bodies roll off the bed's ends on the floor,
                # where only mu_r slows them, and the bed takes ages to settle
                contact.wall_command("ends", "all", f"yplane 0.0 {_fmt(length)}"),
                *_body_energy(n_bodies),
                "thermo_style custom step atoms v_ke_per_body cpu",
                "thermo_modify lost error flush yes",
                f"thermo {check_every}",
                *guard.commands(),
                "",
                "# fall and settle: stop once the kinetic energy per body is below the threshold",
                f"fix settled all halt {check_every} v_ke_per_body < {_fmt(ke_per_body)} error continue",
                f"run {max_steps}",
                f'if "${{ke_per_body}} > {_fmt(ke_per_body)}" then &',
                f"  \"print 'ERROR: the bed did not settle within {max_steps} steps: kinetic energy "
                f'per body ${{ke_per_body}} J > {_fmt(ke_per_body)} J\'" "quit 3"',
                f"write_restart {restart_name}",
                _dump_command("all", dump_name),
            ]
        )
        + "\n"
    )


@dataclass(frozen=True)
class BladeMotion:
    """A blade of spheres (in a data file, heavy enough that a contact's
    effective mass is the particle's) translating at `velocity` along +y."""

    data_file: str  # LAMMPS data file with the blade's spheres
    velocity: float  # m/s
    y_min: float  # m, the box must reach this far back to hold the blade
    z_max: float  # m, and this high (at least as high as the bed's box)


@dataclass(frozen=True)
class RollerMotion:
    """The counter-rotating roller, its axis starting at y = `axis_y`,
    translating at `velocity` along +y; a region wall, no atoms."""

    roller: Roller
    axis_y: float  # m
    velocity: float  # m/s


def continue_bed_deck(
    restart: str,
    n_types: int,
    n_bodies: int,
    contact: ContactModel,
    timestep: float,
    gravity: float,
    comm_cutoff: float,
    skin: float,
    segment: Segment,
    spreader: BladeMotion | RollerMotion | None,
    dump_name: str | None,
    thermo_every: int,
    guard: Guard,
    ranks: int = 1,
) -> str:
    """One segment of a run continuing a settled bed (`restart`, at step
    `segment.first`): with a spreader and, at the end, a dump when given, or
    bare (the throughput baseline) when not. A segment after the first starts
    from its checkpoint, which already holds the blade and its motion."""
    particle_types = f"1:{n_types}"
    thermo = "step atoms v_ke_per_body cpu"
    restart = str(segment.restart or restart)
    lines = [
        "# powderbed spreading run"
        if spreader
        else "# powderbed bare bed run (throughput baseline)",
        f"read_restart {restart}",
        "fix mol all property/atom mol ghost yes",
        *_common(contact, timestep, comm_cutoff, skin),
        f"group particles type {particle_types}",
        # the wall's per-atom contact history is restored from the restart
        contact.bottom_wall_command("floor", "particles"),
    ]
    if isinstance(spreader, BladeMotion):
        blade, blade_type = spreader, n_types + 1
        if segment.restart is None:
            lines += [
                "",
                "# the blade: a lattice of heavy spheres moved rigidly, never integrated;",
                "# `run 0` claims the contact histories of the restart (change_box needs that)",
                "run 0 post no",
                f"change_box all y final {_fmt(blade.y_min)} $(yhi) "
                f"z final $(zlo) {_fmt(blade.z_max)} units box",
                f"read_data {blade.data_file} add append group blade",
                f"velocity blade set 0 {_fmt(blade.velocity)} 0 units box",
            ]
        lines += [
            f"neigh_modify exclude molecule/intra particles exclude type {blade_type} {blade_type}",
            # a checkpoint holds where the motion started: it carries on from there
            f"fix push blade move linear 0 {_fmt(blade.velocity)} 0",
        ]
    else:
        lines.append("neigh_modify exclude molecule/intra particles")
    if isinstance(spreader, RollerMotion):
        lines += [
            "",
            "# the roller: a moving, turning cylinder region as a granular wall",
            *spreader.roller.lammps_commands(
                contact, "particles", spreader.axis_y, spreader.velocity
            ),
        ]
        thermo += f" v_{ROLLER_DISPLACEMENT}"
    lines += [
        "",
        *_gravity(gravity),
        f"fix {RIGID_FIX} particles rigid/small molecule infile {restart}.rigid gravity gravity",
        *_body_energy(n_bodies),
        f"thermo_style custom {thermo}",
        "thermo_modify lost error flush yes",
        f"thermo {thermo_every}",
        *guard.commands(),
    ]
    if ranks > 1:
        # cut the box where the atoms are, not in its middle: the bed fills only
        # part of it (the blade starts behind it, the box reaches above it), and
        # again as the spreader pushes the heap along (on one rank rebalancing
        # would only reorder the atoms, which changes a chaotic run's digits)
        lines += [
            "balance 1.05 shift yz 20 1.02",
            f"fix rebalance all balance {thermo_every} 1.05 shift yz 20 1.02",
        ]
    lines.append(
        # time-dependent variables (the roller's) count from the run's first step
        f"run {segment.end} upto start {segment.first} stop {segment.last}"
    )
    if dump_name and segment.is_last:
        lines.append(_dump_command("particles", dump_name))
    return "\n".join(lines) + "\n"


def write_sphere_data(
    path: Path | str,
    positions: np.ndarray,
    diameter: float,
    density: float,
    atom_type: int,
    n_types: int,
    box: np.ndarray,
) -> None:
    """A LAMMPS data file (atom style sphere) of equal spheres, no molecule.
    `read_data ... add` grows the simulation box to the file's `box` (3 x 2),
    so it must lie within the box the spheres are added to."""
    lo, hi = box[:, 0], box[:, 1]
    lines = [
        "# powderbed spreader spheres",
        "",
        f"{len(positions)} atoms",
        f"{n_types} atom types",
        "",
        f"{lo[0]:.10g} {hi[0]:.10g} xlo xhi",
        f"{lo[1]:.10g} {hi[1]:.10g} ylo yhi",
        f"{lo[2]:.10g} {hi[2]:.10g} zlo zhi",
        "",
        "Atoms # sphere",
        "",
        *(
            f"{k + 1} {atom_type} {diameter:.10g} {density:.10g} {x:.10g} {y:.10g} {z:.10g}"
            for k, (x, y, z) in enumerate(positions)
        ),
        "",
    ]
    Path(path).write_text("\n".join(lines))
