"""Figs. 8-10 of the paper: stair-step cells and multi-sphere grains."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

# Figs. 9-10 draw the covering spheres, as the paper does (the molecule files
# may use fitted radii: the sphere table's `diameter`)
DRAWN = "covering_diameter"


def _equal_axes(ax, xyz: np.ndarray) -> None:
    centre = (xyz.max(axis=0) + xyz.min(axis=0)) / 2
    half = (xyz.max(axis=0) - xyz.min(axis=0)).max() / 2
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        setter(c - half, c + half)
    ax.set_axis_off()


def plot_cells(cells: pd.DataFrame, path: Path | str) -> None:
    """Fig. 8: the grain's cells, boundary in red and internal in grey, with
    the front half cut away to show the inside."""
    xyz = cells[["x", "y", "z"]].to_numpy() * 1e6
    back = xyz[:, 1] >= np.median(xyz[:, 1])
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    for flag, colour, label in ((True, "tab:red", "boundary"), (False, "0.6", "internal")):
        sel = back & (cells["boundary"].to_numpy() == flag)
        ax.scatter(*xyz[sel].T, s=4, c=colour, marker="s", depthshade=False, label=label)
    _equal_axes(ax, xyz)
    ax.legend(loc="upper left")
    ax.set_title(f"stair-step cells ({len(cells)} inside, front half cut away)")
    fig.savefig(path, dpi=150)
    plt.close(fig)


def _spheres(ax, spheres: pd.DataFrame, norm, extent: float) -> None:
    """Spheres as markers whose size is their diameter on one scale for all
    panels (`extent` in µm spans a panel)."""
    xyz = spheres[["x", "y", "z"]].to_numpy() * 1e6
    d = spheres[DRAWN].to_numpy() * 1e6
    ax.scatter(*xyz.T, s=(d / extent * 150) ** 2, c=d, cmap="viridis", norm=norm, alpha=0.8)
    centre = (xyz.max(axis=0) + xyz.min(axis=0)) / 2
    _equal_axes(ax, np.vstack([centre - extent / 2, centre + extent / 2]))


def _panel_figure(groups, title_of, path, ncols) -> None:
    groups = list(groups)
    all_d = np.concatenate([g[DRAWN].to_numpy() for _, g in groups]) * 1e6
    norm = matplotlib.colors.Normalize(all_d.min(), all_d.max())
    extent = max(
        float(np.ptp(g[["x", "y", "z"]].to_numpy(), axis=0).max() * 1e6 + g[DRAWN].max() * 1e6)
        for _, g in groups
    )
    nrows = int(np.ceil(len(groups) / ncols))
    fig = plt.figure(figsize=(3.2 * ncols, 3.2 * nrows + 0.6))
    for k, (key, g) in enumerate(groups):
        ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d")
        _spheres(ax, g, norm, extent)
        ax.set_title(title_of(key, g), fontsize=9)
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap="viridis")
    fig.colorbar(sm, ax=fig.axes, orientation="horizontal", fraction=0.05, label="D (µm)")
    fig.savefig(path, dpi=150)
    plt.close(fig)


def plot_smoothing(spheres: pd.DataFrame, path: Path | str) -> None:
    """Fig. 9: one grain's MSA at each smoothing factor, coloured by diameter."""
    _panel_figure(
        spheres.groupby("smoothing"),
        lambda sf, g: f"$S_F$ = {sf:g}: {len(g)} spheres",
        path,
        ncols=spheres["smoothing"].nunique(),
    )


def plot_grains(spheres: pd.DataFrame, path: Path | str) -> None:
    """Fig. 10: every grain's MSA at one smoothing factor."""
    _panel_figure(
        spheres.groupby("grain"), lambda grain, g: f"{grain}: {len(g)} spheres", path, ncols=3
    )
