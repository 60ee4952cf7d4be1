"""The scene study's figure: the measures and the spreader contrasts against the bed's length, per scene."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from powderbed.analysis.bed import SLIP_BOUND  # noqa: E402

# (measure, axis label, divided by the sphere diameter)
ROWS = (
    ("phi_s", r"$\phi_s$ (box)", False),
    ("layer_solid_height", "layer solid height (D)", True),
    ("floor_slip", "bottom layer's slip (D)", True),
)


def _kinds(table: pd.DataFrame) -> tuple[list[str], str]:
    """The columns that tell the table's spreaders apart, and the one the
    others are contrasted with: the rods' blades by shape against the
    straight edge; the grain study's blade and roller by kind, the blade
    against the roller."""
    if "n_s" in table:
        return ["n_s", "a_s", "b_s"], "straight_edge"
    return ["spreader"], "roller"


def _label(row) -> str:
    # the grain study's spreaders are named by kind
    if getattr(row, "spreader", None) is not None:
        return row.spreader
    if np.isinf(row.n_s):
        return f"straight edge {2 * row.a_s:g} D"
    return f"$n_s$={row.n_s:g}, $a_s$={row.a_s:g}D, $b_s$={row.b_s:g}D"


def scene_study_figure(table: pd.DataFrame, diameter: float) -> plt.Figure:
    """One column per scene and V, against the bed's length: the box's
    phi_s, the layer's solid height and the bottom layer's slip along the
    floor (lengths over `diameter`; 1 for a table already in D, with the
    slip's bound), and each blade's phi_s minus the straight edge's (the
    grain study's: the blade's minus the roller's). Error bars are the 95 %
    intervals of scene_study_table; each spreader has one colour throughout,
    and the first panel's legend names every spreader."""
    panels = list(table.groupby(["scene", "velocity"], sort=False))
    # a blade keeps its colour in every column, whichever blades a scene ran
    kinds, baseline = _kinds(table)
    shapes = table[kinds].drop_duplicates().sort_values(kinds)
    shapes = list(shapes.itertuples(index=False))
    colour = {tuple(shape): f"C{i}" for i, shape in enumerate(shapes)}
    fig, axes = plt.subplots(
        len(ROWS) + 1,
        len(panels),
        figsize=(4.2 * len(panels), 10.5),
        squeeze=False,
        sharex=True,
        constrained_layout=True,
    )
    for k, ((scene, v), panel) in enumerate(panels):
        for shape, g in panel.groupby(kinds):
            g = g.sort_values("bed_length")
            label = _label(g.iloc[0])
            for ax, (column, _, in_d) in zip(axes[:, k], ROWS):
                scale = diameter if in_d else 1.0
                ax.errorbar(
                    g["bed_length"],
                    g[f"{column}_mean"] / scale,
                    yerr=g[f"{column}_ci95"].fillna(0.0) / scale,
                    marker="o",
                    capsize=3,
                    color=colour[shape],
                    label=label,
                )
            contrast = f"phi_s_vs_{baseline}"
            if contrast in g and g[contrast].notna().any():
                d = g[contrast]
                axes[-1][k].errorbar(
                    g["bed_length"],
                    d,
                    yerr=[d - g[f"{contrast}_lo"], g[f"{contrast}_hi"] - d],
                    marker="s",
                    capsize=3,
                    color=colour[shape],
                    label=label,
                )
        for ax, (_, ylabel, _) in zip(axes[:, k], ROWS):
            ax.set(ylabel=ylabel)
        axes[0][k].set(title=f"{scene}, V = {v:g} m/s")
        axes[2][k].axhline(SLIP_BOUND, color="grey", lw=1, ls="--")
        axes[-1][k].axhline(0.0, color="grey", lw=1)
        ylabel = rf"$\Delta\phi_s$ vs {baseline.replace('_', ' ')}"
        axes[-1][k].set(xlabel="bed length (D)", ylabel=ylabel)
    legend = [
        Line2D([], [], color=colour[tuple(shape)], marker="o", label=_label(shape))
        for shape in shapes
    ]
    axes[0][0].legend(handles=legend, fontsize=7)
    return fig


def plot_scene_study(table: pd.DataFrame, path: Path | str, diameter: float) -> None:
    """scene_study_figure, written to `path`."""
    fig = scene_study_figure(table, diameter)
    fig.savefig(path, dpi=150)
    plt.close(fig)
