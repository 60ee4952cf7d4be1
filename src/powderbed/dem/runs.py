"""The LAMMPS runs of the pipeline: rainfall bed and spreading, each a deck
written beside its outputs and run by `engine.run_lammps`."""

import json
import math
from pathlib import Path

import numpy as np

from powderbed.analysis.dump import read_dump
from powderbed.config import bodies_for_thickness
from powderbed.dem.checkpoint import Segment, discard_checkpoints, run_in_segments
from powderbed.dem.contact import contact_model
from powderbed.dem.engine import (
    LOCAL_LAUNCHER,
    check_molecule_file,
    loop_stats,
    run_lammps,
)
from powderbed.dem.guard import Guard, collision_steps, fall_speed
from powderbed.dem.packing import random_cloud, write_cloud
from powderbed.dem.scenes import (
    SKIN,
    BladeMotion,
    RollerMotion,
    continue_bed_deck,
    rainfall_deck,
    write_sphere_data,
)
from powderbed.grains.grain import check_molecule_against_stl
from powderbed.grains.molecule import Template, read_molecule
from powderbed.spreaders.blade import BladeProfile, blade_spheres
from powderbed.spreaders.roller import ROLLER_DISPLACEMENT, Roller

# the rainfall cloud starts this loose (solid fraction), a few bed-heights tall
CLOUD_FRACTION = 0.3
# a blade sphere is this much denser than a particle, so the effective mass of
# a blade contact is the particle's own
BLADE_DENSITY_FACTOR = 1.0e6


def bounding_radius(t: Template) -> float:
    return float(np.max(np.linalg.norm(t.centres - t.props.com, axis=1) + t.diameters / 2))


def ghost_cutoff(templates: list[Template], skin: float) -> float:
    """Ghost atoms must reach from a body's owning atom (rigid/small picks the
    one nearest the centre of mass) to its farthest atom, plus one contact."""
    extent = 0.0
    for t in templates:
        owner = t.centres[np.argmin(np.linalg.norm(t.centres - t.props.com, axis=1))]
        extent = max(extent, float(np.max(np.linalg.norm(t.centres - owner, axis=1))))
    largest = max(t.diameters.max() for t in templates)
    return extent + largest + skin


def timestep(templates: list[Template], contact: dict) -> float:
    lightest = min(t.props.mass for t in templates)
    return contact_model(contact).timestep(lightest, contact["timestep_fraction"])


def rainfall_bed(
    template_files: list[Path],
    fractions: list[float],
    material: dict,
    contact: dict,
    domain: dict,
    bed: dict,
    ranks: int,
    restart: Path,
    dump: Path,
    summary: Path,
    log: Path,
    reference_stls: list[Path] | None = None,
    launcher: str = LOCAL_LAUNCHER,
) -> dict:
    """Rain a random cloud of the mix onto the wall and let it settle; writes
    `restart` (+ `.rigid`), a text dump of the bed, a JSON summary and the
    LAMMPS log. Every template must be a molecule file LAMMPS reads, and,
    with `reference_stls` (one per template), agree with its STL's mass
    properties: both are checked before anything is poured."""
    restart, dump, summary, log = Path(restart), Path(dump), Path(summary), Path(log)
    workdir = restart.parent
    d = material["sphere_diameter"]
    templates = [read_molecule(f, material["density"]) for f in template_files]
    for path, template, stl in zip(
        template_files, templates, reference_stls or [None] * len(templates)
    ):
        check_molecule_file(path)
        if stl is not None:
            check_molecule_against_stl(template, stl, material["density"])
    width, length = domain["width"] * d, domain["bed_length"] * d
    mean_volume = float(np.dot(fractions, [t.props.volume for t in templates]))
    n_bodies = bodies_for_thickness(
        bed["thickness"] * d, width, length, bed["packing_guess"], mean_volume
    )
    cloud = random_cloud(
        templates, fractions, n_bodies, width, length, 0.0, CLOUD_FRACTION, bed["seed"]
    )
    reach = max(bounding_radius(t) for t in templates)
    top = cloud.com[:, 2].max() + reach
    box = np.array([[0.0, width], [0.0, length], [0.0, top + reach]])
    n_atoms = write_cloud(
        cloud,
        templates,
        width,
        box,
        np.array([0.0, 0.0, -bed["pour_velocity"]]),
        material["density"],
        workdir / "cloud.data",
        workdir / "cloud.rigid",
    )
    dt = timestep(templates, contact)
    skin = SKIN * d
    cutoff = ghost_cutoff(templates, skin)
    check_every = max(1, int(round(bed["check_interval"] / dt)))
    guard = Guard(
        scene_speed=bed["pour_velocity"] + fall_speed(material["gravity"], float(box[2, 1])),
        source="the pour and a fall from the top of the box",
        mean_body_mass=mean_volume * material["density"],
        n_bodies=n_bodies,
        check_every=collision_steps(contact["timestep_fraction"]),
    )
    deck = rainfall_deck(
        cloud_data="cloud.data",
        cloud_rigid="cloud.rigid",
        n_bodies=n_bodies,
        contact=contact_model(contact),
        timestep=dt,
        gravity=material["gravity"],
        ke_per_body=bed["ke_per_body"],
        check_every=check_every,
        max_steps=int(math.ceil(bed["max_settle_time"] / dt)),
        length=length,
        restart_name=restart.name,
        dump_name=dump.name,
        comm_cutoff=cutoff,
        skin=skin,
        guard=guard,
    )
    deck_path = workdir / "in.rainfall"
    deck_path.write_text(deck)
    with guard.explaining():
        run_lammps(deck_path, log, ranks=ranks, cwd=workdir, launcher=launcher)
    stats = loop_stats(log)
    info = {
        "n_bodies": n_bodies,
        "n_atoms": n_atoms,
        "n_types": len(templates),
        "timestep": dt,
        "collision_time": dt / contact["timestep_fraction"],
        "mean_body_volume": mean_volume,
        # atom type k + 1 holds template k's spheres
        "type_volumes": {k + 1: t.props.volume for k, t in enumerate(templates)},
        "templates": [t.name for t in templates],
        "box_top": float(box[2, 1]),
        "ghost_cutoff": cutoff,
        "settled_ke_per_body": last_thermo_value(log, "v_ke_per_body"),
        "settle_time": stats["steps"] * dt,
        # the rainfall is one run from step 0: the restart is of its last step
        "restart_step": stats["steps"],
        **stats,
    }
    summary.write_text(json.dumps(info, indent=2))
    return info


def spread_with_blade(
    restart: Path,
    bed_dump: Path,
    bed_summary: Path,
    material: dict,
    contact: dict,
    domain: dict,
    spreading: dict,
    blade: dict,
    run: dict,
    n_s: float,
    a_s: float,
    b_s: float,
    velocity: float,
    dump: Path,
    log: Path,
    summary: Path,
    bare: bool = False,
) -> dict:
    """Spread a settled bed with a super-ellipse blade (a_s, b_s in sphere
    diameters), or with `bare`, run the same bed as long with no blade and no
    output (the throughput baseline)."""
    d = material["sphere_diameter"]
    bed = json.loads(Path(bed_summary).read_text())
    profile = BladeProfile(
        a_s=a_s * d,
        b_s=b_s * d,
        n_s=n_s,
        gap=spreading["gap"] * d,
        height=(blade["top"] - spreading["gap"] - b_s) * d,
    )
    spheres = blade_spheres(
        profile, domain["width"] * d, blade["sphere_diameter"] * d, blade["sphere_spacing"] * d
    )
    # the flat head touches the layer along its whole length: it must clear the bed
    y_start, duration = _start_and_duration(
        bed_dump, spreading, domain, d, profile.gap, profile.a_s, profile.a_s, velocity
    )
    positions = spheres.positions + [0.0, y_start, 0.0]
    motion = None
    if not bare:
        y_min = float(positions[:, 1].min() - spheres.diameter)
        z_max = max(bed["box_top"], float(positions[:, 2].max() + spheres.diameter))
        blade_file = Path(dump).parent / "blade.data"
        write_sphere_data(
            blade_file,
            positions,
            spheres.diameter,
            material["density"] * BLADE_DENSITY_FACTOR,
            atom_type=bed["n_types"] + 1,
            n_types=bed["n_types"] + 1,
            box=np.array([[0.0, domain["width"] * d], [y_min, 0.0], [0.0, z_max]]),
        )
        motion = BladeMotion(data_file=blade_file.name, velocity=velocity, y_min=y_min, z_max=z_max)
    reach = (max(d, spheres.diameter) + spheres.diameter) / 2
    own = {
        "spreader": "blade",
        "n_s": n_s,
        "a_s": a_s,
        "b_s": b_s,
        "velocity": velocity,
        **{f"blade.{k}": v for k, v in blade.items()},
        "n_blade_spheres": 0 if bare else len(positions),
        "spreader_start_y": y_start,
        **_inputs(contact, material, domain, spreading),
    }
    info = _spread(
        restart, bed, contact, material, run, motion, reach, duration, dump, log, own, bare
    )
    Path(summary).write_text(json.dumps(info, indent=2))
    return info


def spread_with_roller(
    restart: Path,
    bed_dump: Path,
    bed_summary: Path,
    material: dict,
    contact: dict,
    domain: dict,
    spreading: dict,
    roller: dict,
    run: dict,
    velocity: float,
    dump: Path,
    log: Path,
    summary: Path,
) -> dict:
    """Spread a settled bed with the counter-rotating roller (radius in sphere
    diameters, angular velocity in rad/s)."""
    d = material["sphere_diameter"]
    bed = json.loads(Path(bed_summary).read_text())
    cylinder = Roller(
        radius=roller["radius"] * d,
        angular_velocity=roller["angular_velocity"],
        gap=spreading["gap"] * d,
    )
    # behind its lowest point the roller rises off the layer: that point must clear the bed
    y_start, duration = _start_and_duration(
        bed_dump, spreading, domain, d, cylinder.gap, cylinder.radius, 0.0, velocity
    )
    motion = RollerMotion(roller=cylinder, axis_y=y_start, velocity=velocity)
    own = {
        "spreader": "roller",
        "velocity": velocity,
        **{f"roller.{k}": v for k, v in roller.items()},
        "spreader_start_y": y_start,
        **_inputs(contact, material, domain, spreading),
    }
    info = _spread(restart, bed, contact, material, run, motion, 0.0, duration, dump, log, own)
    # where LAMMPS moved the roller, to check against V t
    info["spreader_travel"] = last_thermo_value(log, f"v_{ROLLER_DISPLACEMENT}")
    Path(summary).write_text(json.dumps(info, indent=2))
    return info


def _start_and_duration(
    bed_dump: Path,
    spreading: dict,
    domain: dict,
    d: float,
    gap: float,
    ahead: float,
    behind: float,
    velocity: float,
) -> tuple[float, float]:
    """Where the spreader's lowest point starts (y) and how long it travels.

    The front edge (`ahead` of the lowest point) starts `start_clearance`
    behind the rearmost bed sphere reaching above the gap (the poured bed's
    ends slope); the last point touching the layer (`behind` the lowest)
    ends `travel_beyond_bed` past the bed's nominal end."""
    spheres = read_dump(bed_dump).spheres
    tall = spheres[spheres["z"] + spheres["radius"] > gap]
    y_rear = float((tall["y"] - tall["radius"]).min()) if len(tall) else 0.0
    y_start = y_rear - spreading["start_clearance"] * d - ahead
    y_end = (domain["bed_length"] + spreading["travel_beyond_bed"]) * d + behind
    return y_start, (y_end - y_start) / velocity


def _spread(
    restart: Path,
    bed: dict,
    contact: dict,
    material: dict,
    run: dict,
    motion: "BladeMotion | RollerMotion | None",
    reach: float,
    duration: float,
    dump: Path,
    log: Path,
    own: dict,
    bare: bool = False,
) -> dict:
    """Continue the bed for `duration` with the spreader's motion; `reach`
    is the ghost cutoff a spreader's own atoms need (0 for a region wall).
    Returns the run's summary: the spreader's `own` fields, then the bed's
    and LAMMPS's."""
    dump, log = Path(dump), Path(log)
    workdir = dump.parent
    dt = bed["timestep"]
    skin = SKIN * material["sphere_diameter"]
    ranks = run["ranks_spreading"]
    # the workflow adds its MPI launcher to `run`; direct callers run locally
    launcher = run.get("launcher", LOCAL_LAUNCHER)
    thermo_every = max(1, int(round(run["thermo_interval"] / dt)))
    speed, source = _scene_speed(None if bare else motion, material["gravity"], bed["box_top"])
    guard = Guard(
        scene_speed=speed,
        source=source,
        mean_body_mass=bed["mean_body_volume"] * material["density"],
        n_bodies=bed["n_bodies"],
        check_every=collision_steps(contact["timestep_fraction"]),
        group="particles",
    )

    def deck_of(segment: Segment) -> str:
        return continue_bed_deck(
            restart=str(Path(restart).resolve()),
            n_types=bed["n_types"],
            n_bodies=bed["n_bodies"],
            contact=contact_model(contact),
            timestep=dt,
            gravity=material["gravity"],
            comm_cutoff=max(bed["ghost_cutoff"], reach + skin),
            skin=skin,
            segment=segment,
            spreader=None if bare else motion,
            dump_name=None if bare else dump.name,
            thermo_every=thermo_every,
            guard=guard,
            ranks=ranks,
        )

    inputs = [Path(restart), Path(f"{restart}.rigid")]
    if isinstance(motion, BladeMotion):
        inputs.append(workdir / motion.data_file)
    first = bed["restart_step"]
    with guard.explaining():
        resumed = run_in_segments(
            deck_of,
            first=first,
            last=first + int(np.ceil(duration / dt)),
            every=run["checkpoint_steps"],
            workdir=workdir,
            deck_name="in.bare" if bare else "in.spread",
            log=log,
            inputs=inputs,
            ranks=ranks,
            launcher=launcher,
        )
    discard_checkpoints(workdir)
    return {
        **own,
        "bed_bodies_poured": bed["n_bodies"],
        "mean_body_volume": bed["mean_body_volume"],
        "type_volumes": bed["type_volumes"],
        "duration": duration,
        "timestep": dt,
        "resumed_from_step": resumed,
        **loop_stats(log),
    }


def _scene_speed(
    motion: "BladeMotion | RollerMotion | None", gravity: float, top: float
) -> tuple[float, str]:
    """The fastest motion a spreading scene drives, and which it is."""
    speeds = {"a fall from the top of the box": fall_speed(gravity, top)}
    if isinstance(motion, BladeMotion):
        speeds["the blade"] = motion.velocity
    elif isinstance(motion, RollerMotion):
        surface = motion.velocity + motion.roller.angular_velocity * motion.roller.radius
        speeds["the roller's surface"] = surface
    source = max(speeds, key=speeds.get)
    return speeds[source], source


def _inputs(contact: dict, material: dict, domain: dict, spreading: dict) -> dict:
    """Every other input of a run, so each table row is self-contained."""
    return {
        f"{section}.{k}": v
        for section, values in (
            ("contact", contact),
            ("material", material),
            ("domain", domain),
            ("spreading", spreading),
        )
        for k, v in values.items()
    }


def last_thermo_value(log: Path, column: str) -> float:
    """The last value of a thermo column in a LAMMPS log."""
    header, value = None, None
    for line in Path(log).read_text().splitlines():
        words = line.split()
        if line.startswith("Loop time"):  # the run's thermo block ends here
            header = None
        elif column in words:
            header = words
        elif header and len(words) == len(header):
            try:
                value = float(words[header.index(column)])
            except ValueError:
                header = None
    if value is None:
        raise ValueError(f"{log}: no thermo column {column}")
    return value
