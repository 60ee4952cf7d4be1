"""The simple-shear flow of Section 3.1: a fully periodic box of rods, no
gravity, no walls, compressed to a solid fraction phi and sheared with
Lees-Edwards boundaries (a triclinic box tilting in xy, velocities remapped).

Why the rods are bonded spheres here, not rigid bodies: in this LAMMPS
(2025.7.22) `fix deform ... remap v` shifts the velocity of an *atom* that
crosses the sheared y boundary, but `fix rigid/small` recomputes its atoms'
velocities from the body's, which is never shifted, and gives the atoms of a
body straddling the boundary the velocity of the body's centre, off by
gamma-dot L_y from the flow around them (tests/test_shear.py shows both). So
each rod is its spheres held together by stiff `bpm/rotational` bonds
between neighbours along it (normal, shear, bending and twisting springs),
integrated as free spheres: LAMMPS remaps each one. The rod keeps the geometry and mass of the rigid template; its inertia is
that of its spheres' masses (M / n each); its compliance is the bonds'.
"""

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from powderbed.analysis.jamming import equivalent_diameter
from powderbed.dem.checkpoint import (
    CHECKPOINT_DIR,
    Segment,
    discard_checkpoints,
    run_in_segments,
)
from powderbed.dem.contact import ContactModel, contact_model
from powderbed.dem.engine import LOCAL_LAUNCHER, loop_stats
from powderbed.dem.guard import Guard, collision_steps
from powderbed.dem.scenes import SKIN
from powderbed.grains.molecule import Template

# a lattice site holds any rod in any orientation with this clearance [D]
LATTICE_CLEARANCE = 0.1
# the imposed shear may move neighbours one diameter apart by at most this
# fraction of a diameter per step (the contact must see it coming)
MAX_STRAIN_PER_STEP = 1.0e-3
# random close packing of equal spheres; random packings of rods of aspect
# ratio 1-2.5 are denser (Williams & Philipse 2003), so no phi at or above it
# is asked of this mix by mistake
RANDOM_CLOSE_PACKING = 0.64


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


def check_volume_fraction(phi: float) -> None:
    if not 0.0 < phi < RANDOM_CLOSE_PACKING:
        raise ValueError(
            f"volume fraction {phi:g} is outside (0, {RANDOM_CLOSE_PACKING}): at or above "
            "random close packing the rods cannot be compressed without crushing overlaps"
        )


@dataclass(frozen=True)
class Assembly:
    """Rods on a cubic lattice: sphere positions, their rod and rod type."""

    positions: np.ndarray  # (n_atoms, 3) m
    body: np.ndarray  # (n_atoms,) rod index from 0
    kind: np.ndarray  # (n_rods,) template index
    velocities: np.ndarray  # (n_rods, 3) m/s, each rod's translation
    box: float  # m, cube side
    volume_solid: float  # m^3, sum of the rods' volumes


def lattice_assembly(
    templates: list[Template],
    fractions: list[float],
    per_side: int,
    velocity_scale: float,
    rng: np.random.Generator,
) -> Assembly:
    """per_side^3 rods (number fractions as close as whole numbers allow, in
    random order) at the sites of a cubic lattice spaced so that no two can
    touch whatever their orientation; random orientations, and random
    velocities of standard deviation `velocity_scale` per component."""
    n_rods = per_side**3
    counts = np.floor(np.asarray(fractions) * n_rods).astype(int)
    # the largest remainders take the rods the rounding left over
    remainders = np.asarray(fractions) * n_rods - counts
    counts[np.argsort(-remainders)[: n_rods - counts.sum()]] += 1
    kind = rng.permutation(np.repeat(np.arange(len(templates)), counts))

    reach = max(
        float(np.max(np.linalg.norm(t.centres - t.props.com, axis=1) + t.diameters / 2))
        for t in templates
    )
    spacing = 2.0 * reach + LATTICE_CLEARANCE * max(t.diameters.max() for t in templates)
    grid = (np.arange(per_side) + 0.5) * spacing
    sites = np.stack(np.meshgrid(grid, grid, grid, indexing="ij"), axis=-1).reshape(-1, 3)

    positions, body = [], []
    for rod, (site, k) in enumerate(zip(sites, kind)):
        local = templates[k].centres - templates[k].props.com
        positions.append(site + local @ _random_rotation(rng).T)
        body.append(np.full(len(local), rod))
    return Assembly(
        positions=np.concatenate(positions),
        body=np.concatenate(body),
        kind=kind,
        velocities=rng.normal(0.0, velocity_scale, size=(n_rods, 3)),
        box=per_side * spacing,
        volume_solid=float(sum(templates[k].props.volume for k in kind)),
    )


def _random_rotation(rng: np.random.Generator) -> np.ndarray:
    """A rotation matrix uniform over orientations (QR of a Gaussian matrix)."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def write_assembly_data(path: Path | str, assembly: Assembly, templates: list[Template]) -> None:
    """A LAMMPS data file (atom style bpm/sphere, triclinic box so it can be
    sheared): atom type and bond type k + 1 for template k; each sphere
    carries 1/n of its rod's mass; neighbours along the rod (the template's
    order) are bonded."""
    a = assembly
    atoms, velocities, bonds = [], [], []
    for i, (x, rod) in enumerate(zip(a.positions, a.body)):
        t = templates[a.kind[rod]]
        d = float(t.diameters[0])
        density = t.props.mass / len(t.centres) / (math.pi / 6.0 * d**3)
        atoms.append(
            f"{i + 1} {rod + 1} {a.kind[rod] + 1} {d:.10g} {density:.10g} "
            f"{x[0]:.10g} {x[1]:.10g} {x[2]:.10g}"
        )
        v = a.velocities[rod]
        velocities.append(f"{i + 1} {v[0]:.10g} {v[1]:.10g} {v[2]:.10g} 0 0 0")
    for rod in range(len(a.kind)):
        members = np.flatnonzero(a.body == rod) + 1
        bonds += [(a.kind[rod] + 1, i, j) for i, j in zip(members[:-1], members[1:])]
    n_types = len(templates)
    lines = [
        f"# powderbed shear assembly: {len(a.kind)} bonded rods",
        "",
        f"{len(atoms)} atoms",
        f"{n_types} atom types",
        f"{len(bonds)} bonds",
        f"{n_types} bond types",
        "",
        f"0 {a.box:.10g} xlo xhi",
        f"0 {a.box:.10g} ylo yhi",
        f"0 {a.box:.10g} zlo zhi",
        "0 0 0 xy xz yz",
        "",
        "Atoms # bpm/sphere",
        "",
        *atoms,
        "",
        "Velocities",
        "",
        *velocities,
        "",
    ]
    if bonds:  # single spheres have none, and an empty section is an error
        lines += ["Bonds", "", *(f"{n + 1} {t} {i} {j}" for n, (t, i, j) in enumerate(bonds)), ""]
    Path(path).write_text("\n".join(lines))


def stress_commands(shear_rate: float) -> list[str]:
    """Eq. 7 as LAMMPS variables, sigma = (sum over contacts of r_pq F_pq +
    sum over rods of m_p v'_p v'_p) / V, compressive positive.

    Collisional part: with X_p a rod's centre of mass and x_i its spheres,
    r_pq = (x_i - x_j) + (X_p - x_i) - (X_q - x_j), so the sum over contacts
    is the spheres' pair virial plus sum_i (X_p - x_i) f_i^pair; the bonds
    inside a rod sum to zero force, which turns that into LAMMPS's whole
    virial (pair + bond) plus sum_i (X_p - x_i) f_i with f_i the total force.
    Kinetic part: v'_p is the rod's velocity about the imposed profile
    u_x = gamma-dot (y - ylo), the mass-weighted mean of its spheres'
    v_i - u(y_i) (the same in every periodic image, unlike v_i).
    LAMMPS's own pressure with the streaming velocity removed (temp/deform)
    is recorded beside it: for single spheres the two are the same.
    """
    gd = f"{shear_rate:.10g}"
    components = [
        ("xx", 1, 1),
        ("yy", 2, 2),
        ("zz", 3, 3),
        ("xy", 1, 2),
        ("xz", 1, 3),
        ("yz", 2, 3),
    ]
    axes = {1: "x", 2: "y", 3: "z"}
    lines = [
        "compute rod all chunk/atom molecule",
        "compute unwrapped all property/atom xu yu zu",
        "compute com all com/chunk rod",
        "compute com_at all chunk/spread/atom rod c_com[*]",
        "variable m atom mass",
        f"variable px atom mass*(vx-{gd}*(y-ylo))",
        "variable py atom mass*vy",
        "variable pz atom mass*vz",
        "compute momentum all reduce/chunk rod sum v_m v_px v_py v_pz",
        "compute momentum_at all chunk/spread/atom rod c_momentum[*]",
    ]
    for i, ax in axes.items():
        lines += [
            f"variable v{ax} atom c_momentum_at[{i + 1}]/c_momentum_at[1]",
            f"variable d{ax} atom c_com_at[{i}]-c_unwrapped[{i}]",
        ]
    sums = []
    for name, a, b in components:
        lines += [
            f"variable k_{name} atom mass*v_v{axes[a]}*v_v{axes[b]}",
            f"variable a_{name} atom v_d{axes[a]}*f{axes[b]}",
        ]
        sums += [f"v_k_{name}", f"v_a_{name}"]
    lines += [
        f"compute sums all reduce sum {' '.join(sums)}",
        "compute virial all pressure NULL virial",
        "compute streaming all temp/deform",
        "compute lammps_pressure all pressure streaming",
    ]
    for k, (name, _, _) in enumerate(components):
        lines += [
            f"variable coll_{name} equal c_virial[{k + 1}]+c_sums[{2 * k + 2}]/vol",
            f"variable kin_{name} equal c_sums[{2 * k + 1}]/vol",
        ]
    return lines


STRESS_COLUMNS = [
    *(f"{part}_{c}" for part in ("coll", "kin") for c in ("xx", "yy", "zz", "xy", "xz", "yz")),
    *(f"lammps_{c}" for c in ("xx", "yy", "zz", "xy", "xz", "yz")),
]


def shear_deck(
    data_file: str,
    body_masses: list[float],
    sphere_counts: list[int],
    diameter: float,
    contact: ContactModel,
    bonds: BondModel,
    timestep: float,
    box: float,
    compression_steps: int,
    shear_rate: float,
    sample_every: int,
    stress_file: str,
    segment: Segment,
    guard: Guard,
) -> str:
    """One segment of a run that compresses the lattice homogeneously to a
    cube of side `box` (steps 0 to `compression_steps`), then shears it at
    `shear_rate` with Lees-Edwards boundaries (to `segment.last`), writing
    Eq. 7's stress (and LAMMPS's pressure) every `sample_every` steps to
    `stress_file`. A segment after the first starts from its checkpoint,
    which holds the bonds' reference state (so their style is not set again)
    and the deformation so far."""
    cols = " ".join(
        f"v_{part}_{c}" for part in ("coll", "kin") for c in ("xx", "yy", "zz", "xy", "xz", "yz")
    )
    lines = ["# powderbed shear flow: bonded rods, fully periodic, no gravity, no walls"]
    if segment.restart is None:
        lines += [
            "units si",
            "atom_style bpm/sphere",
            "atom_modify map array",
            "boundary p p p",
            "newton off",
            # bonded spheres do not touch each other (what bpm/rotational
            # requires); nor do the other spheres of one rod
            "special_bonds lj 0 1 1 coul 1 1 1",
            f"read_data {data_file}",
        ]
    else:
        lines.append(f"read_restart {segment.restart}")
    lines += [
        "neigh_modify exclude molecule/intra all",
        *contact.bonded_body_pair_commands(body_masses),
    ]
    # bodies of one sphere have no bonds, nor a bond style
    if segment.restart is None and max(sphere_counts) > 1:
        lines += ["bond_style bpm/rotational break no smooth no"] + [
            f"bond_coeff {k + 1} {bonds.coefficients(contact.k_n, m / n, diameter)}"
            for k, (m, n) in enumerate(zip(body_masses, sphere_counts))
        ]
    lines += [
        f"neighbor {SKIN * diameter:.10g} bin",
        "neigh_modify delay 0 every 1 check yes",
        "comm_modify vel yes",
        f"timestep {timestep:.10g}",
        "fix integrate all nve/bpm/sphere",
        "thermo_style custom step time atoms vol pxx pyy pzz pxy cpu",
        "thermo_modify lost error flush yes",
        f"thermo {max(1, segment.last // 50)}",
        *guard.commands(),
    ]
    # a deform fix defined again after a restart takes up the deformation where
    # the checkpoint left it (LAMMPS keeps the box it started from); the run's
    # start and stop are the whole phase's
    if segment.start < compression_steps:
        lines += [
            "",
            "# 1. homogeneous compression to the target solid fraction",
            f"fix compress all deform 1 x final 0 {box:.10g} y final 0 {box:.10g} "
            f"z final 0 {box:.10g} remap x",
            f"run {min(segment.end, compression_steps)} upto start 0 stop {compression_steps}",
        ]
    if segment.start < compression_steps < segment.end:
        lines.append("unfix compress")
    if segment.end > compression_steps or segment.is_last:
        lines += ["", "# 2. simple shear, Lees-Edwards: the box tilts in xy, velocities remapped"]
        if segment.start <= compression_steps:
            lines.append(
                f"velocity all ramp vx 0 {shear_rate * box:.10g} y 0 {box:.10g} sum yes units box"
            )
        lines += [
            f"fix shear all deform 1 xy erate {shear_rate:.10g} remap v",
            *stress_commands(shear_rate),
            f"variable strain equal {shear_rate * timestep:.10g}*(step-{compression_steps})",
            f"fix stress all ave/time {sample_every} 1 {sample_every} v_strain {cols} "
            f"c_lammps_pressure[*] file {stress_file}",
            f"run {segment.end} upto start {compression_steps} stop {segment.last}",
        ]
    return "\n".join(lines) + "\n"


def shear_flow(
    templates: list[Template],
    fractions: list[float],
    contact: dict,
    shear: dict,
    phi: float,
    shear_rate: float,
    stress_file: Path | str,
    log: Path | str,
    summary: Path | str,
    ranks: int = 1,
    launcher: str = LOCAL_LAUNCHER,
    checkpoint_steps: int = 0,
) -> dict:
    """One run of the jamming study: the lattice of `shear['lattice']`^3 rods
    compressed to `phi` at a strain rate equal to `shear_rate`, then sheared
    at `shear_rate` for `shear['strain']`. Writes LAMMPS's deck and data file
    beside `stress_file` and a summary of the run."""
    check_volume_fraction(phi)
    model = contact_model(contact)
    bonds = BondModel(shear["bond_stiffness"])
    dt = shear_timestep(templates, model, bonds, contact["timestep_fraction"])
    check_shear_rate(shear_rate, dt)

    rng = np.random.default_rng(shear["seed"])
    d_eqv = equivalent_diameter(templates, fractions)
    assembly = lattice_assembly(
        templates, fractions, shear["lattice"], shear["initial_velocity"] * shear_rate * d_eqv, rng
    )
    box = (assembly.volume_solid / phi) ** (1.0 / 3.0)
    steps_per_strain = 1.0 / (shear_rate * dt)
    compression_steps = math.ceil(math.log(assembly.box / box) * steps_per_strain)
    shear_steps = math.ceil(shear["strain"] * steps_per_strain)
    sample_every = max(1, round(shear["sample_strain"] * steps_per_strain))

    stress_file = Path(stress_file)
    workdir = stress_file.parent
    workdir.mkdir(parents=True, exist_ok=True)
    write_assembly_data(workdir / "assembly.data", assembly, templates)
    last = compression_steps + shear_steps
    guard = Guard(
        # the lattice's box is the largest the run has
        scene_speed=shear_rate * assembly.box,
        source="the shear flow across the box",
        mean_body_mass=float(np.mean([templates[k].props.mass for k in assembly.kind])),
        n_bodies=len(assembly.kind),
        check_every=collision_steps(contact["timestep_fraction"]),
    )

    def deck_of(segment: Segment) -> str:
        return shear_deck(
            data_file="assembly.data",
            body_masses=[t.props.mass for t in templates],
            sphere_counts=[len(t.centres) for t in templates],
            diameter=float(max(t.diameters.max() for t in templates)),
            contact=model,
            bonds=bonds,
            timestep=dt,
            box=box,
            compression_steps=compression_steps,
            shear_rate=shear_rate,
            sample_every=sample_every,
            stress_file=str(_stress_part(workdir, segment.start)),
            segment=segment,
            guard=guard,
        )

    with guard.explaining():
        resumed = run_in_segments(
            deck_of,
            first=0,
            last=last,
            every=checkpoint_steps,
            workdir=workdir,
            deck_name="in.shear",
            log=log,
            inputs=[workdir / "assembly.data"],
            ranks=ranks,
            launcher=launcher,
        )
    _join_stress_parts(workdir, stress_file)
    discard_checkpoints(workdir)
    stats = loop_stats(log)
    info = {
        "phi": phi,
        "shear_rate": shear_rate,
        "n_rods": len(assembly.kind),
        "n_spheres": len(assembly.positions),
        "box": box,
        "volume_solid": assembly.volume_solid,
        "d_eqv": d_eqv,
        "timestep": dt,
        "compression_steps": compression_steps,
        "shear_steps": shear_steps,
        "sample_every": sample_every,
        "strain": shear["strain"],
        "ranks": ranks,
        "wall_time": stats["wall_seconds"],
        "steps": stats["steps"],
        "resumed_from_step": resumed,
    }
    Path(summary).write_text(json.dumps(info, indent=2))
    return info


def _stress_part(workdir: Path, start: int) -> Path:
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
