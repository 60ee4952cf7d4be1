"""Fig. 6 of the paper: bed quality against the blade's shape exponent n_s."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


def plot_blade_sweep(table: pd.DataFrame, path: Path | str) -> None:
    """(a) phi_s and (b) epsilon against n_s, one line per (a_s, b_s, V);
    replicates of a point are averaged and their spread drawn as error bars."""
    fig, (ax_phi, ax_eps) = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for (a_s, b_s, v), group in table.groupby(["a_s", "b_s", "velocity"]):
        stats = group.groupby("n_s")[["phi_s", "roughness"]].agg(["mean", "std"]).fillna(0.0)
        label = f"$a_s$={a_s:g}D, $b_s$={b_s:g}D, V={v:g} m/s"
        for ax, col in ((ax_phi, "phi_s"), (ax_eps, "roughness")):
            ax.errorbar(
                stats.index,
                stats[(col, "mean")],
                yerr=stats[(col, "std")],
                marker="o",
                capsize=3,
                label=label,
            )
    ax_phi.set(xlabel="$n_s$", ylabel=r"$\phi_s$", title="(a) solid fraction")
    ax_eps.set(xlabel="$n_s$", ylabel=r"$\epsilon$", title="(b) surface roughness (Eq. 11)")
    ax_phi.legend(fontsize=7)
    fig.savefig(path, dpi=150)
    plt.close(fig)
