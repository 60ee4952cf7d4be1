"""Radical (Laguerre) Voronoi cells of spheres, from LAMMPS's voro++, and the
solid fraction of Section 2.2.

A rigid body's cell is the union of its spheres' cells; the bed's solid
fraction over a set of bodies is the sum of their true volumes over the sum of
their cells.
"""

import numpy as np
import pandas as pd

from powderbed.dem.engine import lammps_instance

# the ghost cutoff, in sphere radii, at which the cells of a bed with a free
# surface sum to the box (tests/test_analysis.py): at 6 they miss 7e-5 of it
GHOST_RADII = 12.0


def laguerre_volumes(
    positions: np.ndarray,
    radii: np.ndarray,
    box: np.ndarray,
    periodic: tuple[bool, bool, bool],
    ghost_cutoff: float,
) -> np.ndarray:
    """Volume of each sphere's radical Voronoi cell inside `box` (3 x 2).

    `ghost_cutoff` must span many sphere radii (GHOST_RADII): voro++ in LAMMPS
    sees only the ghost atoms within it, and cells next to free space are cut
    there. voro++ works in the units it is given and loses accuracy with
    lengths of 1e-4: the cells are computed in units of the largest diameter.
    """
    n = len(radii)
    unit = 2.0 * float(np.max(radii))
    positions, box = _inside(np.asarray(positions, float), np.asarray(box, float), periodic)
    positions, box, radii, ghost_cutoff = (
        positions / unit,
        box / unit,
        np.asarray(radii, float) / unit,
        ghost_cutoff / unit,
    )
    lmp = lammps_instance()
    try:
        bflags = " ".join("p" if p else "f" for p in periodic)
        lmp.commands_list(
            [
                "units si",
                "atom_style sphere",
                "atom_modify map array",
                f"boundary {bflags}",
                "region box block " + " ".join(f"{v:.17g}" for v in box.ravel()),
                "create_box 1 box",
                f"comm_modify cutoff {ghost_cutoff:.17g}",
            ]
        )
        created = lmp.create_atoms(
            n,
            list(range(1, n + 1)),
            [1] * n,
            np.ascontiguousarray(positions, float).ravel().tolist(),
        )
        if created != n:
            raise ValueError(f"{n - created} of {n} spheres lie outside the box {box.tolist()}")
        lmp.numpy.extract_atom("radius")[:n] = radii
        lmp.commands_list(
            [
                "variable r atom radius",
                "compute cells all voronoi/atom radius v_r",
                "run 0",
            ]
        )
        volumes = np.array(lmp.numpy.extract_compute("cells", 1, 2)[:n, 0], dtype=float)
        ids = np.array(lmp.numpy.extract_atom("id")[:n])
        out = np.empty(n)
        out[ids - 1] = volumes
        return out * unit**3
    finally:
        lmp.close()


def _inside(positions: np.ndarray, box: np.ndarray, periodic) -> tuple[np.ndarray, np.ndarray]:
    """Wrap periodic coordinates into the box and widen non-periodic bounds to
    hold every centre (a text dump rounds both)."""
    positions, box = positions.copy(), box.copy()
    for k in range(3):
        lo, hi = box[k]
        if periodic[k]:
            positions[:, k] = lo + np.mod(positions[:, k] - lo, hi - lo)
        else:
            pad = 1e-9 * (hi - lo)
            box[k] = [min(lo, positions[:, k].min() - pad), max(hi, positions[:, k].max() + pad)]
    return positions, box


def solid_fraction(cell_volumes: pd.Series, body_volumes: pd.Series) -> float:
    """phi_s = sum of the bodies' true volumes / sum of their Voronoi cells;
    both series are indexed by body."""
    return float(body_volumes.sum() / cell_volumes.loc[body_volumes.index].sum())
