"""Surface roughness of a bed, Eq. 11."""

import numpy as np
from scipy.spatial import cKDTree


def sample_grid(xlim: tuple[float, float], ylim: tuple[float, float], n: int) -> np.ndarray:
    """About `n` points on a regular grid over the rectangle, as square as the
    rectangle allows (cell-centred, so no point lies on its edges)."""
    lx, ly = xlim[1] - xlim[0], ylim[1] - ylim[0]
    if n < 1:
        raise ValueError(f"{n} surface height samples: at least 1 is needed")
    if not (lx > 0 and ly > 0):
        raise ValueError(
            f"the footprint x [{xlim[0]:g}, {xlim[1]:g}] m, y [{ylim[0]:g}, {ylim[1]:g}] m "
            "has no area (one body, or a --box of no extent)"
        )
    nx = max(1, int(round(np.sqrt(n * lx / ly))))
    ny = max(1, int(np.ceil(n / nx)))
    x = xlim[0] + (np.arange(nx) + 0.5) * lx / nx
    y = ylim[0] + (np.arange(ny) + 0.5) * ly / ny
    gx, gy = np.meshgrid(x, y, indexing="ij")
    return np.column_stack([gx.ravel(), gy.ravel()])


def surface_heights(
    centres: np.ndarray, radii: np.ndarray, points: np.ndarray, period_x: float | None = None
) -> np.ndarray:
    """Height of the bed's top surface above each (x, y) point: the highest
    sphere surface met by a vertical ray, 0 (the bottom wall) where none is.
    `period_x` makes the bed periodic in x."""
    centres = np.asarray(centres, float)
    radii = np.asarray(radii, float)
    if period_x:
        shifts = (-period_x, 0.0, period_x)
        centres = np.vstack([centres + [s, 0.0, 0.0] for s in shifts])
        radii = np.tile(radii, 3)
    tree = cKDTree(centres[:, :2])
    heights = np.zeros(len(points))
    for k, near in enumerate(tree.query_ball_point(points, radii.max())):
        if not near:
            continue
        near = np.asarray(near)
        d2 = ((centres[near, :2] - points[k]) ** 2).sum(axis=1)
        cover = d2 < radii[near] ** 2
        if cover.any():
            near, d2 = near[cover], d2[cover]
            heights[k] = np.max(centres[near, 2] + np.sqrt(radii[near] ** 2 - d2))
    return heights


def roughness(heights: np.ndarray, mean_body_volume: float) -> float:
    """Eq. 11: epsilon = sqrt(<(h - <h>)^2>) / V_p^(1/3)."""
    heights = np.asarray(heights, float)
    return float(
        np.sqrt(np.mean((heights - heights.mean()) ** 2)) / mean_body_volume ** (1.0 / 3.0)
    )
