"""Fig. 11 of the paper: the roller against the optimised blade, realistic grains."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from powderbed.analysis.sweep import replicate_stats  # noqa: E402


def plot_roller_vs_blade(table: pd.DataFrame, path: Path | str) -> None:
    """(a) phi_s and (b) epsilon against V, one line per spreader, the 95 %
    interval of the mean over the replicates as error bars; the legend gives
    the seeds phi_s was measured on (a range when some V lost a bed)."""
    stats = replicate_stats(table)
    fig, (ax_phi, ax_eps) = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for (spreader, group), marker in zip(stats.groupby(level="spreader"), "os"):
        v = group.index.get_level_values("velocity")
        fewest, most = group[("phi_s", "count")].agg(["min", "max"]).astype(int)
        seeds = f"{fewest}" if fewest == most else f"{fewest}-{most}"
        label = f"{'optimised blade' if spreader == 'blade' else 'roller'} ({seeds} seeds)"
        for ax, col in ((ax_phi, "phi_s"), (ax_eps, "epsilon")):
            ax.errorbar(
                v,
                group[(col, "mean")],
                yerr=group[(col, "ci95")].fillna(0.0),
                marker=marker,
                capsize=3,
                label=label,
            )
    ax_phi.set(xlabel="$V$ (m/s)", ylabel=r"$\phi_s$", title="(a) solid fraction")
    ax_eps.set(xlabel="$V$ (m/s)", ylabel=r"$\epsilon$", title="(b) surface roughness (Eq. 11)")
    ax_phi.legend(fontsize=8)
    fig.savefig(path, dpi=150)
    plt.close(fig)
