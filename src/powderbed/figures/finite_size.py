"""The scene study's figure: the measures and the blade contrasts against the bed's length, per floor."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402


def _label(row) -> str:
    if np.isinf(row.n_s):
        return f"straight edge {2 * row.a_s:g} D"
    return f"$n_s$={row.n_s:g}, $a_s$={row.a_s:g}D, $b_s$={row.b_s:g}D"


def plot_finite_size(table: pd.DataFrame, path: Path | str) -> None:
    """One column per floor and V: (top) the box's phi_s, (middle) the layer
    packing by the gap, (bottom) each blade's phi_s minus the straight
    edge's, against the bed's length; error bars the 95 % intervals
    (finite_size_table's)."""
    panels = list(table.groupby(["floor", "velocity"], sort=False))
    fig, axes = plt.subplots(
        3,
        len(panels),
        figsize=(4.2 * len(panels), 8.0),
        squeeze=False,
        sharex=True,
        constrained_layout=True,
    )
    for k, ((floor, v), panel) in enumerate(panels):
        for _, g in panel.groupby(["n_s", "a_s", "b_s"]):
            g = g.sort_values("bed_length")
            label = _label(g.iloc[0])
            for ax, column in ((axes[0][k], "phi_s"), (axes[1][k], "phi_layer_gap")):
                ax.errorbar(
                    g["bed_length"],
                    g[f"{column}_mean"],
                    yerr=g[f"{column}_ci95"].fillna(0.0),
                    marker="o",
                    capsize=3,
                    label=label,
                )
            if not np.isinf(g.iloc[0].n_s):
                d = g["phi_s_vs_straight_edge"]
                axes[2][k].errorbar(
                    g["bed_length"],
                    d,
                    yerr=[d - g["phi_s_vs_straight_edge_lo"], g["phi_s_vs_straight_edge_hi"] - d],
                    marker="s",
                    capsize=3,
                    label=label,
                )
        axes[0][k].set(title=f"{floor} floor, V = {v:g} m/s", ylabel=r"$\phi_s$ (box)")
        axes[1][k].set(ylabel=r"$\phi_{layer}$ (by the gap)")
        axes[2][k].axhline(0.0, color="grey", lw=1)
        axes[2][k].set(xlabel="bed length (D)", ylabel=r"$\Delta\phi_s$ vs straight edge")
    axes[0][0].legend(fontsize=7)
    axes[2][0].legend(fontsize=7)
    fig.savefig(path, dpi=150)
    plt.close(fig)
