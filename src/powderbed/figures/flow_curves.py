"""Fig. 5 of the paper: flow curves of the rod mix and the critical volume fraction."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402


def plot_flow_curves(curves: pd.DataFrame, phi_c: dict, path: Path | str) -> None:
    """P* against gamma-dot*, log-log, one curve per phi with the steady
    averages' standard errors; the phi that bracket phi_c drawn bold."""
    fig, ax = plt.subplots(figsize=(5.5, 4.2), constrained_layout=True)
    bracket = [b for b in phi_c["bracket"] if b is not None]
    colours = plt.cm.viridis_r(
        [i / max(1, curves["phi"].nunique() - 1) for i in range(curves["phi"].nunique())]
    )
    for (phi, group), colour in zip(curves.groupby("phi"), colours):
        g = group.sort_values("shear_rate_star")
        ax.errorbar(
            g["shear_rate_star"],
            g["pressure_star"],
            yerr=g["pressure_star_error"].fillna(0.0),
            marker="o",
            color=colour,
            lw=2.5 if phi in bracket else 1.0,
            capsize=2,
            label=rf"$\phi$ = {phi:g}",
        )
    if phi_c["phi_c"] is not None:
        title = (
            rf"$\phi_c \approx$ {phi_c['phi_c']:.3f} (between {bracket[0]:g} and {bracket[1]:g})"
        )
    else:
        title = r"$\phi_c$ not bracketed by this grid " + f"(bracket {phi_c['bracket']})"
    ax.set(
        xscale="log",
        yscale="log",
        xlabel=r"$\dot\gamma^* = \dot\gamma D_{eqv} / \sqrt{\kappa_n / (\rho_s D_{eqv})}$",
        ylabel=r"$P^* = P D_{eqv} / \kappa_n$",
        title=title,
    )
    # the grid spans about a decade: label its rates, not the crowded minor ticks
    rates = sorted(curves["shear_rate_star"].unique())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks(rates, [f"{r:.2g}" for r in rates])
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=150)
    plt.close(fig)
