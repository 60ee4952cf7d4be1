"""The rainfall bed: a random cloud of a particle mix falls as rigid bodies
onto the bottom wall and settles (Section 2.2, Fig. 2b)."""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from powderbed.dem.base import BASE, base_commands, rough_base
from powderbed.dem.checkpoint import Segment, discard_checkpoints, run_in_segments, segment_ends
from powderbed.dem.dump import read_dump
from powderbed.dem.engine import (
    LAMMPS_LOG,
    LOCAL_LAUNCHER,
    check_molecule_file,
    last_thermo_value,
    loop_stats,
)
from powderbed.dem.guard import Guard, collision_steps, fall_speed
from powderbed.dem.packing import bodies_for_thickness, random_cloud, write_cloud
from powderbed.dem.scene import (
    PARTICLES,
    Scene,
    body_energy_commands,
    common_commands,
    dump_command,
    fmt,
    ghost_cutoff,
    gravity_commands,
)
from powderbed.dem.summaries import BED_DUMP, BED_RESTART, BED_SUMMARY, BedSummary, base_type
from powderbed.grains.grain import check_molecule_against_stl
from powderbed.grains.molecule import read_molecule

# the rainfall cloud starts this loose (solid fraction), a few bed-heights tall
CLOUD_FRACTION = 0.3


@dataclass(frozen=True)
class Pour:
    """How a bed is poured and when it counts as settled (config `bed`)."""

    thickness: float  # m, delta_init: sets the number of bodies
    packing_guess: float  # solid fraction that turns the thickness into bodies
    pour_velocity: float  # m/s, downward, at the start
    ke_per_body: float  # J: settled below this mean kinetic energy per body
    check_interval: float  # s between checks of the criterion
    max_settle_time: float  # s: the rainfall fails if not settled by then
    seed: int

    @classmethod
    def from_config(cls, bed: dict, diameter: float) -> "Pour":
        return cls(
            thickness=bed["thickness"] * diameter,
            packing_guess=bed["packing_guess"],
            pour_velocity=bed["pour_velocity"],
            ke_per_body=bed["ke_per_body"],
            check_interval=bed["check_interval"],
            max_settle_time=bed["max_settle_time"],
            seed=int(bed["seed"]),
        )


def rainfall_bed(
    scene: Scene,
    pour: Pour,
    template_files: list[Path],
    fractions: list[float],
    out: Path,
    reference_stls: list[Path] | None = None,
) -> BedSummary:
    """Rain a random cloud of the mix onto the wall and let it settle, in
    folder `out` (BED_RESTART, BED_DUMP, BED_SUMMARY, the deck and LAMMPS's
    log). Every
    template must be a molecule file LAMMPS reads, and, with `reference_stls`
    (one per template), agree with its STL's mass properties: both are
    checked before anything is poured."""
    workdir = Path(out)
    log = workdir / LAMMPS_LOG
    templates = [read_molecule(f, scene.density) for f in template_files]
    for path, template, stl in zip(
        template_files, templates, reference_stls or [None] * len(templates)
    ):
        check_molecule_file(path)
        if stl is not None:
            check_molecule_against_stl(template, stl, scene.density)
    mean_volume = float(np.dot(fractions, [t.props.volume for t in templates]))
    n_bodies = bodies_for_thickness(
        pour.thickness, scene.width, scene.bed_length, pour.packing_guess, mean_volume
    )
    # the base lies under the poured bed, between the pour's end walls
    base = (
        rough_base(scene.width, scene.bed_length, scene.diameter, pour.seed)
        if scene.rough_base
        else np.empty((0, 3))
    )
    cloud = random_cloud(
        templates,
        fractions,
        n_bodies,
        scene.width,
        scene.bed_length,
        scene.floor,
        CLOUD_FRACTION,
        pour.seed,
    )
    reach = max(t.reach for t in templates)
    top = cloud.com[:, 2].max() + reach
    box = np.array([[0.0, scene.width], [0.0, scene.bed_length], [0.0, top + reach]])
    write_cloud(
        cloud,
        templates,
        scene.width,
        box,
        np.array([0.0, 0.0, -pour.pour_velocity]),
        scene.density,
        workdir / "cloud.data",
        workdir / "cloud.rigid",
        base,
        scene.diameter,
    )
    dt = scene.timestep(templates)
    cutoff = ghost_cutoff(templates, scene.skin)
    guard = Guard(
        scene_speed=pour.pour_velocity + fall_speed(scene.gravity, float(box[2, 1])),
        source="the pour and a fall from the top of the box",
        mean_body_mass=mean_volume * scene.density,
        n_bodies=n_bodies,
        check_every=collision_steps(scene.timestep_fraction),
    )
    max_steps = int(math.ceil(pour.max_settle_time / dt))
    for output in (BED_RESTART, BED_DUMP):
        (workdir / output).unlink(missing_ok=True)  # a bed written before is not this one
    with guard.explaining():
        run_in_segments(
            lambda segment: rainfall_deck(
                scene, pour, segment, dt, scene.comm_cutoff(cutoff, None), guard, len(templates)
            ),
            first=0,
            ends=segment_ends(0, max_steps, scene.checkpoint_steps),
            workdir=workdir,
            deck_name="in.rainfall",
            log=log,
            inputs=[workdir / "cloud.data", workdir / "cloud.rigid"],
            ranks=scene.ranks,
            launcher=scene.launcher,
            finished=(workdir / BED_RESTART).exists,
            context={"code": scene.code},
        )
    # what LAMMPS wrote with the bed, not a count of the runs in a log
    settled_step = read_dump(workdir / BED_DUMP).step
    summary = BedSummary(
        n_bodies=n_bodies,
        n_types=len(templates),
        timestep=dt,
        collision_time=dt / scene.timestep_fraction,
        mean_body_volume=mean_volume,
        type_volumes={k + 1: t.props.volume for k, t in enumerate(templates)},
        templates=[t.name for t in templates],
        box_top=float(box[2, 1]),
        ghost_cutoff=cutoff,
        settled_ke_per_body=last_thermo_value(log, "v_ke_per_body"),
        # the rainfall runs from step 0
        settle_time=settled_step * dt,
        restart_step=settled_step,
        base_spheres=len(base),
        **loop_stats(log),
    )
    summary.write(workdir / BED_SUMMARY)
    # only now: a failure before the summary is written resumes from them
    discard_checkpoints(workdir)
    return summary


def rainfall_deck(
    scene: Scene,
    pour: Pour,
    segment: Segment,
    timestep: float,
    comm_cutoff: float,
    guard: Guard,
    n_types: int,
) -> str:
    """One segment of the pour: the cloud (`cloud.data`, `cloud.rigid`, or
    the segment's checkpoint) falls onto the bottom wall, between end walls
    at y = 0 and the bed's length, until the kinetic energy per body is below
    `pour.ke_per_body`; then the bed is written as a restart file (LAMMPS
    writes the bodies' `.rigid` file beside it) and the run ends. A segment
    that ends unsettled goes on to its checkpoint; the last one fails. The
    bodies are the atoms of the `n_types` templates' types; on a rough base
    the base's spheres stay where they were placed."""
    n_bodies = guard.n_bodies
    check_every = max(1, int(round(pour.check_interval / timestep)))
    ke = fmt(pour.ke_per_body)
    if segment.restart is None:
        start = [
            "units si",
            "atom_style sphere",
            "atom_modify map array",
            # periodic in x; neutral in y and at the top: the box follows the bodies
            "boundary p m m",
            "newton off",
            "fix mol all property/atom mol ghost yes",
            "read_data cloud.data fix mol NULL Molecules",
        ]
        rigid = "cloud.rigid"
    else:
        start = [f"read_restart {segment.restart}", "fix mol all property/atom mol ghost yes"]
        rigid = f"{segment.restart}.rigid"
    lines = [
        f"# powderbed rainfall bed: {n_bodies} rigid bodies fall onto the bottom wall",
        *start,
        *scene.contact.pair_commands(),
        *common_commands(scene, timestep, comm_cutoff),
        "neigh_modify exclude molecule/intra all",
        f"group {PARTICLES} type 1:{n_types}",
        *(base_commands(BASE, base_type(n_types)) if scene.rough_base else []),
        *gravity_commands(scene.gravity),
        scene.rigid_command(PARTICLES, rigid),
        # the wall's per-atom contact history is restored from a checkpoint
        scene.contact.bottom_wall_command("floor", PARTICLES),
        # the rain falls between end walls, which the spreading run does not
        # have: without them bodies roll off the bed's ends on the floor,
        # where only mu_r slows them, and the bed takes ages to settle
        scene.contact.wall_command("ends", PARTICLES, f"yplane 0.0 {fmt(scene.bed_length)}"),
        *body_energy_commands(n_bodies),
        "thermo_style custom step atoms v_ke_per_body cpu",
        "thermo_modify lost error flush yes",
        f"thermo {check_every}",
        *guard.commands(),
        "",
        "# fall and settle: stop once the kinetic energy per body is below the threshold",
        f"fix settled all halt {check_every} v_ke_per_body < {ke} error continue",
        f"run {segment.end} upto",
        f'if "${{ke_per_body}} >= {ke}" then "jump SELF unsettled"',
        f"write_restart {BED_RESTART}",
        dump_command("all", BED_DUMP),
        "quit 0",
        "label unsettled",
    ]
    if segment.is_last:
        lines.append(
            f"print 'ERROR: the bed did not settle within {segment.last} steps: kinetic "
            f"energy per body ${{ke_per_body}} J > {ke} J'"
        )
        lines.append("quit 3")
    return "\n".join(lines) + "\n"


def pour_bed(
    sections: dict,
    template_files: list[Path],
    fractions: list[float],
    out: Path | str,
    reference_stls: list[Path] | None = None,
    ranks: int = 1,
    launcher: str = LOCAL_LAUNCHER,
    checkpoint_steps: int = 0,
    code: str = "",
) -> BedSummary:
    """The rainfall bed of the config's `sections` (material, contact,
    domain, bed) in folder `out`, in segments of `checkpoint_steps` (0: one;
    `code`: Scene.code)."""
    scene = Scene.from_config(
        sections["material"],
        sections["contact"],
        sections["domain"],
        ranks=ranks,
        launcher=launcher,
        checkpoint_steps=checkpoint_steps,
        code=code,
    )
    Path(out).mkdir(parents=True, exist_ok=True)
    return rainfall_bed(
        scene,
        Pour.from_config(sections["bed"], scene.diameter),
        [Path(f) for f in template_files],
        fractions,
        Path(out),
        reference_stls=[Path(s) for s in reference_stls] if reference_stls else None,
    )
