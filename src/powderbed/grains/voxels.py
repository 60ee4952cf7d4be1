"""Stair-step discretisation of a closed triangle mesh (Section 4.1, Eq. 8-10).

The bounding box is cut into n^3 cells; a cell is inside when the vertical ray
from its centre crosses the surface an odd number of times. One ray per column
of cells serves the whole column: its crossings with the triangles
(Moller-Trumbore) are found once and every cell centre in the column compares
its height with them. Crossings are counted with the sign of the triangle's
normal (the ray leaves the solid through outward-facing triangles), and a
crossing shared by triangles meeting at an edge or vertex counts once, so rays
through edges and vertices are decided correctly.
"""

from dataclasses import dataclass

import numpy as np

EPS = 1e-12


def moller_trumbore(
    origins: np.ndarray, direction: np.ndarray, v0: np.ndarray, v1: np.ndarray, v2: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Moller & Trumbore (1997), vectorised over pairs: ray k from origins[k]
    along `direction` against triangle (v0[k], v1[k], v2[k]). Returns the ray
    parameter t of each hit and whether it hits (edges and vertices included)."""
    e1, e2 = v1 - v0, v2 - v0
    p = np.cross(direction, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > EPS * np.einsum("ij,ij->i", e1, e1)
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = origins - v0
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    v = (q @ direction) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    tol = 1e-9
    hit = ok & (u >= -tol) & (v >= -tol) & (u + v <= 1.0 + tol)
    return t, hit


@dataclass(frozen=True)
class Cells:
    """A stair-step discretisation: cell centres of the n^3 grid, which are
    inside, and which of those are boundary cells (a face neighbour outside)."""

    origin: np.ndarray  # lower corner of the grid
    width: np.ndarray  # cell widths along x, y, z
    inside: np.ndarray  # bool, n x n x n
    boundary: np.ndarray  # bool, n x n x n (subset of inside)

    @property
    def cell_volume(self) -> float:
        return float(np.prod(self.width))

    def centres(self, mask: np.ndarray) -> np.ndarray:
        idx = np.argwhere(mask)
        return self.origin + (idx + 0.5) * self.width


def discretise(vertices: np.ndarray, faces: np.ndarray, n: int) -> Cells:
    """Cells of the mesh's bounding box, n per direction, inside by ray parity."""
    if n < 10:
        raise ValueError(f"cell count {n} is below 10: too coarse to discretise a grain")
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    width = (hi - lo) / n
    tri = vertices[faces]
    normal_z = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2]
    # columns whose (x, y) centre lies in each triangle's xy bounding box
    ix0 = np.clip(np.ceil((tri[:, :, 0].min(1) - lo[0]) / width[0] - 0.5), 0, n).astype(int)
    ix1 = np.clip(np.floor((tri[:, :, 0].max(1) - lo[0]) / width[0] - 0.5), -1, n - 1).astype(int)
    iy0 = np.clip(np.ceil((tri[:, :, 1].min(1) - lo[1]) / width[1] - 0.5), 0, n).astype(int)
    iy1 = np.clip(np.floor((tri[:, :, 1].max(1) - lo[1]) / width[1] - 0.5), -1, n - 1).astype(int)
    nx, ny = np.maximum(ix1 - ix0 + 1, 0), np.maximum(iy1 - iy0 + 1, 0)
    counts = nx * ny
    t_idx = np.repeat(np.arange(len(faces)), counts)
    local = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    cx = ix0[t_idx] + local % np.maximum(nx[t_idx], 1)
    cy = iy0[t_idx] + local // np.maximum(nx[t_idx], 1)
    origins = np.column_stack(
        [
            lo[0] + (cx + 0.5) * width[0],
            lo[1] + (cy + 0.5) * width[1],
            np.full(len(cx), lo[2] - 1.0),
        ]
    )
    t, hit = moller_trumbore(
        origins, np.array([0.0, 0.0, 1.0]), tri[t_idx, 0], tri[t_idx, 1], tri[t_idx, 2]
    )
    z_hit = origins[hit, 2] + t[hit]
    column = (cx * n + cy)[hit]
    sign = np.sign(normal_z[t_idx[hit]])
    # one crossing per (column, height, direction): triangles sharing the edge
    # or vertex a ray passes through report the same crossing
    key = np.round(z_hit / (width[2] * 1e-6))
    _, first = np.unique(np.column_stack([column, key, sign]), axis=0, return_index=True)
    column, z_hit, sign = column[first], z_hit[first], sign[first]
    # winding number of each cell centre: outward crossings above minus inward
    zc = lo[2] + (np.arange(n) + 0.5) * width[2]
    winding = np.zeros((n * n, n))
    above = z_hit[:, None] > zc[None, :]
    np.add.at(winding, column, above * sign[:, None])
    inside = (np.abs(winding) > 0.5).reshape(n, n, n)
    padded = np.pad(inside, 1)
    interior = inside.copy()
    for axis in range(3):
        for shift in (-1, 1):
            interior &= np.roll(padded, shift, axis=axis)[1:-1, 1:-1, 1:-1]
    return Cells(origin=lo, width=width, inside=inside, boundary=inside & ~interior)


def mass_properties(cells: Cells, density: float) -> dict:
    """Eq. 8 and 9: V = sum of the cell volumes dv; I about the centre of mass
    = rho sum [(r.r) I - r (x) r] dv over the cell centres r."""
    c = cells.centres(cells.inside)
    dv = cells.cell_volume
    volume = len(c) * dv
    com = c.mean(axis=0)
    r = c - com
    inertia = density * dv * (np.eye(3) * np.einsum("ij,ij", r, r) - r.T @ r)
    return {"volume": volume, "mass": density * volume, "com": com, "inertia": inertia}
