"""One run of the jamming study, in checkpointed segments."""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from powderbed.dem.checkpoint import (
    CHECKPOINT_DIR,
    Segment,
    discard_checkpoints,
    run_in_segments,
    segment_ends,
)
from powderbed.dem.engine import LAMMPS_LOG, loop_stats
from powderbed.dem.guard import Guard, collision_steps
from powderbed.dem.scene import Scene
from powderbed.dem.shear.bonds import BondModel, check_shear_rate, shear_timestep
from powderbed.dem.shear.deck import ASSEMBLY_DATA, ShearPlan, shear_deck
from powderbed.dem.shear.lattice import (
    Assembly,
    check_volume_fraction,
    lattice_assembly,
    write_assembly_data,
)
from powderbed.dem.summaries import ShearSummary
from powderbed.grains.molecule import Template, equivalent_diameter


@dataclass(frozen=True)
class ShearSettings:
    """What every run of the jamming study shares (config `shear`, less its grid)."""

    lattice: int  # rods per side of the starting lattice
    strain: float  # sheared for this many strain units
    sample_strain: float  # strain between stress samples
    bond_stiffness: float  # in units of k_n
    initial_velocity: float  # random rod velocities, in gamma-dot D_eqv
    seed: int

    @classmethod
    def from_config(cls, shear: dict) -> "ShearSettings":
        return cls(
            lattice=int(shear["lattice"]),
            strain=shear["strain"],
            sample_strain=shear["sample_strain"],
            bond_stiffness=shear["bond_stiffness"],
            initial_velocity=shear["initial_velocity"],
            seed=int(shear["seed"]),
        )


# a shear-flow run's files in its folder, beside its deck, data file and LAMMPS's log
STRESS = "stress.txt"
SHEAR_SUMMARY = "run.json"


def shear_plan(
    scene: Scene,
    templates: list[Template],
    fractions: list[float],
    settings: ShearSettings,
    phi: float,
    shear_rate: float,
) -> tuple[ShearPlan, Assembly]:
    """The numbers and the starting lattice of one run; refuses a volume
    fraction it cannot compress to and a shear rate its timestep cannot follow."""
    check_volume_fraction(phi)
    bonds = BondModel(settings.bond_stiffness)
    dt = shear_timestep(templates, scene.contact, bonds, scene.timestep_fraction)
    check_shear_rate(shear_rate, dt)
    rng = np.random.default_rng(settings.seed)
    d_eqv = equivalent_diameter(templates, fractions)
    assembly = lattice_assembly(
        templates, fractions, settings.lattice, settings.initial_velocity * shear_rate * d_eqv, rng
    )
    box = (assembly.volume_solid / phi) ** (1.0 / 3.0)
    steps_per_strain = 1.0 / (shear_rate * dt)
    plan = ShearPlan(
        bonds=bonds,
        body_masses=[t.props.mass for t in templates],
        sphere_counts=[len(t.centres) for t in templates],
        timestep=dt,
        box=box,
        compression_steps=math.ceil(math.log(assembly.box / box) * steps_per_strain),
        shear_steps=math.ceil(settings.strain * steps_per_strain),
        shear_rate=shear_rate,
        sample_every=max(1, round(settings.sample_strain * steps_per_strain)),
    )
    return plan, assembly


def shear_guard(
    scene: Scene, templates: list[Template], assembly: Assembly, shear_rate: float
) -> Guard:
    return Guard(
        # the lattice's box is the largest the run has
        scene_speed=shear_rate * assembly.box,
        source="the shear flow across the box",
        mean_body_mass=float(np.mean([templates[k].props.mass for k in assembly.kind])),
        n_bodies=len(assembly.kind),
        check_every=collision_steps(scene.timestep_fraction),
    )


def shear_flow(
    scene: Scene,
    templates: list[Template],
    fractions: list[float],
    settings: ShearSettings,
    phi: float,
    shear_rate: float,
    out: Path,
) -> ShearSummary:
    """One run of the jamming study: the lattice of `settings.lattice`^3 rods
    compressed to `phi` at a strain rate equal to `shear_rate`, then sheared
    at `shear_rate` for `settings.strain`, in folder `out` (STRESS,
    SHEAR_SUMMARY, the deck, the assembly and LAMMPS's log)."""
    plan, assembly = shear_plan(scene, templates, fractions, settings, phi, shear_rate)
    workdir = Path(out)
    log = workdir / LAMMPS_LOG
    workdir.mkdir(parents=True, exist_ok=True)
    write_assembly_data(workdir / ASSEMBLY_DATA, assembly, templates)
    guard = shear_guard(scene, templates, assembly, shear_rate)

    def deck_of(segment: Segment) -> str:
        stress_part = str(shear_stress_part(workdir, segment.start))
        return shear_deck(scene, plan, segment, stress_part, guard)

    with guard.explaining():
        resumed = run_in_segments(
            deck_of,
            first=0,
            ends=segment_ends(0, plan.last, scene.checkpoint_steps),
            workdir=workdir,
            deck_name="in.shear",
            log=log,
            inputs=[workdir / ASSEMBLY_DATA],
            ranks=scene.ranks,
            launcher=scene.launcher,
            context={"code": scene.code},
        )
    _join_stress_parts(workdir, workdir / STRESS)
    summary = ShearSummary(
        phi=phi,
        shear_rate=shear_rate,
        n_rods=len(assembly.kind),
        box=plan.box,
        volume_solid=assembly.volume_solid,
        d_eqv=equivalent_diameter(templates, fractions),
        timestep=plan.timestep,
        compression_steps=plan.compression_steps,
        shear_steps=plan.shear_steps,
        sample_every=plan.sample_every,
        strain=settings.strain,
        resumed_from_step=resumed,
        **loop_stats(log),
    )
    summary.write(workdir / SHEAR_SUMMARY)
    # only now: a failure before the summary is written resumes from them
    discard_checkpoints(workdir)
    return summary


def shear_stress_part(workdir: Path, start: int) -> Path:
    """The stress samples of the segment starting at `start`."""
    return (workdir / CHECKPOINT_DIR / f"stress.from{start}.txt").resolve()


def _join_stress_parts(workdir: Path, stress_file: Path) -> None:
    """The segments' samples in one file, in order; a sample on a segment
    boundary is its first segment's (the next one writes it again at setup)."""
    parts = sorted(
        (workdir / CHECKPOINT_DIR).glob("stress.from*.txt"),
        key=lambda p: int(p.name.removeprefix("stress.from").removesuffix(".txt")),
    )
    lines, last = [], -1
    for k, part in enumerate(parts):
        for line in part.read_text().splitlines():
            if line.startswith("#"):
                if k == 0:
                    lines.append(line)
            elif int(line.split()[0]) > last:
                lines.append(line)
                last = int(line.split()[0])
    tmp = stress_file.with_suffix(".tmp")
    tmp.write_text("\n".join(lines) + "\n")
    tmp.replace(stress_file)
