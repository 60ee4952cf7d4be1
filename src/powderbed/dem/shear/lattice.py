"""The shear flow's starting assembly: rods on a cubic lattice, none
touching, as a LAMMPS data file of bonded spheres."""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from powderbed.dem.scene import write_data_file
from powderbed.grains.molecule import Template

# a lattice site holds any rod in any orientation with this clearance [D]
LATTICE_CLEARANCE = 0.1
# random close packing of equal spheres; random packings of rods of aspect
# ratio 1-2.5 are denser (Williams & Philipse 2003), so no phi at or above it
# is asked of this mix by mistake
RANDOM_CLOSE_PACKING = 0.64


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

    reach = max(t.reach for t in templates)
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
    write_data_file(
        path,
        f"shear assembly: {len(a.kind)} bonded rods",
        "bpm/sphere",
        n_types,
        np.array([[0.0, a.box]] * 3),
        atoms,
        sections={"Velocities": velocities},
        # single spheres have no bonds
        bonds=(n_types, [f"{n + 1} {t} {i} {j}" for n, (t, i, j) in enumerate(bonds)]),
        triclinic=True,
    )
