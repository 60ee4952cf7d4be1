"""True volumes of multi-sphere bodies (the union of their spheres), and
which bodies rest on the bed."""

import numpy as np
import pandas as pd
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree


def lens_volume(r1: float, r2: float, d: float) -> float:
    """Volume of the intersection of two spheres of radii r1, r2 at distance d."""
    if d >= r1 + r2:
        return 0.0
    if d <= abs(r1 - r2):
        return 4.0 / 3.0 * np.pi * min(r1, r2) ** 3
    return (
        np.pi
        * (r1 + r2 - d) ** 2
        * (d**2 + 2 * d * r2 - 3 * r2**2 + 2 * d * r1 + 6 * r1 * r2 - 3 * r1**2)
        / (12.0 * d)
    )


def union_volume(centres: np.ndarray, radii: np.ndarray, cells_per_radius: int = 24) -> float:
    """Volume of a union of spheres.

    Exact by inclusion-exclusion when no three spheres overlap pairwise (rods,
    single spheres); otherwise by counting the centres of a fine grid of cells
    (`cells_per_radius` across the smallest radius) inside any sphere.
    """
    centres = np.asarray(centres, float).reshape(-1, 3)
    radii = np.asarray(radii, float).ravel()
    n = len(radii)
    d = np.linalg.norm(centres[:, None, :] - centres[None, :, :], axis=2)
    # spheres that only touch (a rod's ends with overlap D/2, to the digits of
    # a text dump) share no volume: not an overlap, or the union is grid-counted
    overlaps = (d < (radii[:, None] + radii[None, :]) * (1.0 - 1e-9)) & ~np.eye(n, dtype=bool)
    triple = n >= 3 and bool(np.any((overlaps.astype(int) @ overlaps.astype(int)) * overlaps))
    if not triple:
        volume = float(np.sum(4.0 / 3.0 * np.pi * radii**3))
        for i, j in zip(*np.nonzero(np.triu(overlaps))):
            volume -= lens_volume(radii[i], radii[j], d[i, j])
        return volume
    h = radii.min() / cells_per_radius
    lo = (centres - radii[:, None]).min(axis=0)
    hi = (centres + radii[:, None]).max(axis=0)
    axes = [np.arange(lo[k] + h / 2, hi[k], h) for k in range(3)]
    inside = 0
    for x in axes[0]:  # one slab at a time keeps memory flat
        gy, gz = np.meshgrid(axes[1], axes[2], indexing="ij")
        p = np.column_stack([np.full(gy.size, x), gy.ravel(), gz.ravel()])
        dist2 = ((p[:, None, :] - centres[None, :, :]) ** 2).sum(axis=2)
        inside += int(np.any(dist2 <= radii**2, axis=1).sum())
    return inside * h**3


def unwrapped(centres: np.ndarray, period_x: float | None) -> np.ndarray:
    """A body's sphere centres in one piece: each x the minimum image of the
    first sphere's (a body straddling the periodic boundary is written in
    two pieces, which would make two unions)."""
    if not period_x:
        return centres
    out = np.array(centres, float)
    dx = out[:, 0] - out[0, 0]
    out[:, 0] = out[0, 0] + dx - period_x * np.round(dx / period_x)
    return out


def resting_bodies(
    spheres: pd.DataFrame, period_x: float | None, tolerance: float, floor: float = 0.0
) -> np.ndarray:
    """Bodies held up by the floor (at z = `floor`) through a chain of
    contacts: those touching it (z - r < floor + tolerance) and every body
    touching one of them (surface gap < tolerance), repeatedly. The rest are
    in flight (thrown by the spreader) and not part of the bed. Returns their
    body ids."""
    xyz = spheres[["x", "y", "z"]].to_numpy()
    r = spheres["radius"].to_numpy()
    body_codes, bodies = pd.factorize(spheres["body"])
    # cKDTree wraps every axis given a box size: make y and z too wide to wrap
    span = np.ptp(xyz, axis=0) + 4.0 * r.max() + 1.0
    shifted = xyz - xyz.min(axis=0) + 2.0 * r.max()
    if period_x:
        shifted[:, 0] = np.mod(xyz[:, 0], period_x)
        box = [period_x, 2 * span[1], 2 * span[2]]
    else:
        box = None
    pairs = cKDTree(shifted, boxsize=box).query_pairs(
        2.0 * r.max() + tolerance, output_type="ndarray"
    )
    i, j = pairs[:, 0], pairs[:, 1]
    delta = shifted[i] - shifted[j]
    if period_x:
        delta[:, 0] -= period_x * np.round(delta[:, 0] / period_x)
    touching = np.linalg.norm(delta, axis=1) < r[i] + r[j] + tolerance
    a, b = body_codes[i[touching]], body_codes[j[touching]]
    n = len(bodies)
    graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n))
    _, component = connected_components(graph, directed=False)
    on_wall = np.unique(component[body_codes[xyz[:, 2] - r < floor + tolerance]])
    return np.asarray(bodies[np.isin(component, on_wall)])
