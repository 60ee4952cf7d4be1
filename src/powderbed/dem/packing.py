"""The rainfall's starting cloud: bodies of a mix at random positions and
orientations, none touching another, above the bottom wall.

LAMMPS's `fix pour` places bodies by their bounding spheres and, in a thin
periodic slab, needs a cloud many bed-heights tall (and its insertion costs
seconds per batch); placing them here by exact sphere-sphere checks gives a
cloud a few bed-heights tall, deterministic for a seed.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from powderbed.dem.scene import write_data_file
from powderbed.dem.summaries import base_type
from powderbed.grains.molecule import Template


@dataclass(frozen=True)
class Cloud:
    kinds: np.ndarray  # template index per body
    com: np.ndarray  # n x 3, m, x wrapped into [0, width)
    rotations: Rotation  # body frame -> space frame, one per body


def random_cloud(
    templates: list[Template],
    fractions: list[float],
    n_bodies: int,
    width: float,
    length: float,
    z_floor: float,
    solid_fraction: float,
    seed: int,
) -> Cloud:
    """Random sequential addition of `n_bodies` (kinds drawn by number
    fraction) over x in [0, width) (periodic), y in [0, length], z above
    `z_floor`, in a layer tall enough to hold them at `solid_fraction`; the
    layer grows when a body finds no room."""
    rng = np.random.default_rng(seed)
    kinds = rng.choice(len(templates), size=n_bodies, p=np.asarray(fractions) / np.sum(fractions))
    local = [t.centres - t.props.com for t in templates]
    radii = [t.diameters / 2 for t in templates]
    reach = max(t.reach for t in templates)
    volume = sum(templates[k].props.volume for k in kinds)
    height = volume / (solid_fraction * width * length)
    cell = 2 * reach
    grid: dict[tuple[int, int, int], list[int]] = {}
    placed_xyz: list[np.ndarray] = []
    placed_r: list[float] = []
    com = np.empty((n_bodies, 3))
    rots = Rotation.random(n_bodies, random_state=rng.integers(2**31))
    nx = max(1, int(width // cell))
    for b, k in enumerate(kinds):
        offsets = rots[b].apply(local[k])
        for attempt in range(1, 100_001):
            c = rng.uniform(
                [0.0, reach, z_floor + reach], [width, length - reach, z_floor + reach + height]
            )
            spheres = c + offsets
            if not _overlaps(spheres, radii[k], grid, placed_xyz, placed_r, cell, width, nx):
                break
            if attempt % 200 == 0:
                height *= 1.05
        else:
            raise RuntimeError("random_cloud: no room for body {b} after 100000 attempts")
        com[b] = c
        for p, r in zip(spheres, radii[k]):
            key = _cell(p, cell, width, nx)
            grid.setdefault(key, []).append(len(placed_xyz))
            placed_xyz.append(p)
            placed_r.append(float(r))
    com[:, 0] %= width
    return Cloud(kinds=kinds, com=com, rotations=rots)


def _cell(p: np.ndarray, cell: float, width: float, nx: int) -> tuple[int, int, int]:
    return (int((p[0] % width) // (width / nx)), int(p[1] // cell), int(p[2] // cell))


def _overlaps(spheres, radii, grid, placed_xyz, placed_r, cell, width, nx) -> bool:
    for p, r in zip(spheres, radii):
        ix, iy, iz = _cell(p, cell, width, nx)
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in grid.get(((ix + dx) % nx, iy + dy, iz + dz), ()):
                        q = placed_xyz[j]
                        ddx = (p[0] - q[0] + width / 2) % width - width / 2
                        if (
                            ddx**2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2
                            < (r + placed_r[j]) ** 2
                        ):
                            return True
    return False


def write_cloud(
    cloud: Cloud,
    templates: list[Template],
    width: float,
    box: np.ndarray,
    velocity: np.ndarray,
    density: float,
    data_path: Path | str,
    rigid_path: Path | str,
    base: np.ndarray | None = None,
    base_diameter: float = 0.0,
) -> int:
    """Write the cloud as a LAMMPS data file (atom style sphere with molecule
    IDs, template k's spheres of atom type k + 1) and a rigid fix's
    `infile` with each body's true mass, centre of mass and inertia in the
    space frame (LAMMPS would otherwise assume its spheres do not overlap).
    The type after the templates' is the spreader's; the rough base's
    spheres (`base` centres, of `base_diameter`; molecule 0, at rest) take the
    next. Returns the number of atoms."""
    atoms, mols, vels, body_lines = [], [], [], []
    aid = 0
    base = np.empty((0, 3)) if base is None else base
    for b, (k, c, rot) in enumerate(zip(cloud.kinds, cloud.com, cloud.rotations)):
        t = templates[k]
        for p, dia in zip(c + rot.apply(t.centres - t.props.com), t.diameters):
            aid += 1
            image = int(np.floor(p[0] / width))
            atoms.append(
                f"{aid} {k + 1} {dia:.10g} {density:.10g} {p[0] - image * width:.10g} "
                f"{p[1]:.10g} {p[2]:.10g} {image} 0 0"
            )
            mols.append(f"{aid} {b + 1}")
            vels.append(f"{aid} {velocity[0]:.10g} {velocity[1]:.10g} {velocity[2]:.10g} 0 0 0")
        m = rot.as_matrix()
        inertia = m @ t.props.inertia @ m.T
        body_lines.append(
            f"{b + 1} {t.props.mass:.10g} {c[0]:.10g} {c[1]:.10g} {c[2]:.10g} "
            f"{inertia[0, 0]:.10g} {inertia[1, 1]:.10g} {inertia[2, 2]:.10g} "
            f"{inertia[0, 1]:.10g} {inertia[0, 2]:.10g} {inertia[1, 2]:.10g} "
            f"{velocity[0]:.10g} {velocity[1]:.10g} {velocity[2]:.10g} 0 0 0 0 0 0"
        )
    for p in base:
        aid += 1
        atoms.append(
            f"{aid} {base_type(len(templates))} {base_diameter:.10g} {density:.10g} "
            f"{p[0]:.10g} {p[1]:.10g} {p[2]:.10g} 0 0 0"
        )
        mols.append(f"{aid} 0")
        vels.append(f"{aid} 0 0 0 0 0 0")
    write_data_file(
        data_path,
        "rainfall cloud",
        "sphere",
        base_type(len(templates)) if len(base) else len(templates) + 1,
        box,
        atoms,
        sections={"Velocities": vels, "Molecules": mols},
    )
    Path(rigid_path).write_text(
        "# body-ID mass xcm ycm zcm ixx iyy izz ixy ixz iyz vxcm vycm vzcm lx ly lz ixcm iycm izcm\n"
        f"{len(body_lines)}\n" + "\n".join(body_lines) + "\n"
    )
    return aid


def bodies_for_thickness(
    thickness: float, width: float, length: float, packing: float, mean_volume: float
) -> int:
    """Number of bodies that make a bed of `thickness` at solid fraction `packing`."""
    return int(np.ceil(packing * thickness * width * length / mean_volume))
