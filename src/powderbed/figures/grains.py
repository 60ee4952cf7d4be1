"""Figs. 8-10 of the paper: stair-step cells and multi-sphere grains."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

# Figs. 9-10 draw the molecule's spheres, the ones LAMMPS simulates: the
# sphere table's centres with their own diameters. The paper draws its
# covering radii, which with `grains.radii: fitted` belong to other centres
# (the fit moves them) and reach S_F w / 2 beyond the grain.
DRAWN = "diameter"
# high, so the spheres' colours (their diameters) stay readable in the shade
LIGHT = matplotlib.colors.LightSource(azdeg=315, altdeg=65)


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
    """The spheres as shaded surfaces, coloured by diameter, in a cube
    `extent` (µm) wide around the grain, one scale for all panels."""
    xyz = spheres[["x", "y", "z"]].to_numpy() * 1e6
    d = spheres[DRAWN].to_numpy() * 1e6
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 16), np.linspace(0, np.pi, 9))
    unit = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])
    colours = matplotlib.colormaps["viridis"](norm(d))
    for centre, diameter, colour in zip(xyz, d, colours):
        x, y, z = centre[:, None, None] + diameter / 2 * unit
        ax.plot_surface(x, y, z, color=colour, linewidth=0, lightsource=LIGHT)
    centre = (xyz.max(axis=0) + xyz.min(axis=0)) / 2
    _equal_axes(ax, np.vstack([centre - extent / 2, centre + extent / 2]))
    # mplot3d leaves a wide margin round its cube: zoom it to fill the panel
    ax.set_box_aspect((1, 1, 1), zoom=1.9)


def _panel_figure(groups, title_of, path, ncols) -> None:
    groups = list(groups)
    all_d = np.concatenate([g[DRAWN].to_numpy() for _, g in groups]) * 1e6
    norm = matplotlib.colors.Normalize(all_d.min(), all_d.max())
    extent = max(
        float(np.ptp(g[["x", "y", "z"]].to_numpy(), axis=0).max() * 1e6 + g[DRAWN].max() * 1e6)
        for _, g in groups
    )
    nrows = int(np.ceil(len(groups) / ncols))
    height = 3.2 * nrows + 1.0  # inches: the panels, and the colour bar below them
    fig = plt.figure(figsize=(3.2 * ncols, height))
    for k, (key, g) in enumerate(groups):
        ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d")
        _spheres(ax, g, norm, extent)
        ax.set_title(title_of(key, g), fontsize=9)
    fig.subplots_adjust(left=0, right=1, top=1 - 0.25 / height, bottom=1.0 / height, wspace=0)
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap="viridis")
    bar = fig.add_axes((0.2, 0.55 / height, 0.6, 0.12 / height))
    label = f"sphere diameter D (µm); each panel is {extent:.0f} µm wide"
    fig.colorbar(sm, cax=bar, orientation="horizontal", label=label)
    fig.savefig(path, dpi=150)
    plt.close(fig)


def plot_smoothing(spheres: pd.DataFrame, path: Path | str) -> None:
    """Fig. 9: one grain's molecule at each smoothing factor, coloured by diameter."""
    _panel_figure(
        spheres.groupby("smoothing"),
        lambda sf, g: f"$S_F$ = {sf:g}: {len(g)} spheres",
        path,
        ncols=spheres["smoothing"].nunique(),
    )


def plot_grains(spheres: pd.DataFrame, path: Path | str) -> None:
    """Fig. 10: every grain's molecule at one smoothing factor."""
    _panel_figure(
        spheres.groupby("grain"), lambda grain, g: f"{grain}: {len(g)} spheres", path, ncols=3
    )
