"""True volumes of multi-sphere bodies (the union of their spheres)."""

import numpy as np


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
    overlaps = (d < radii[:, None] + radii[None, :]) & ~np.eye(n, dtype=bool)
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
