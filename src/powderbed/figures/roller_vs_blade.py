"""Fig. 11 of the paper: the roller against the optimised blade, realistic grains."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from powderbed.analysis.sweep import OBJECTIVES, replicate_stats  # noqa: E402


def plot_roller_vs_blade(table: pd.DataFrame, path: Path | str, objective: str) -> None:
    """(a) the `objective` (analysis.objective), (b) the box's phi_s and (c)
    epsilon against V, one line per spreader, the 95 % interval of the mean
    over the replicates as error bars; the legend gives the seeds the
    objective was measured on (a range when some V lost a bed). The paper's
    Fig. 11 is its phi_s; with the box's phi_s as the objective, (a) and (b)
    are one."""
    measures = dict.fromkeys([objective, "phi_s", "epsilon"])
    stats = replicate_stats(table, tuple(measures))
    fig, axes = plt.subplots(
        1, len(measures), figsize=(4.5 * len(measures), 3.6), constrained_layout=True
    )
    for (spreader, group), marker in zip(stats.groupby(level="spreader"), "os"):
        v = group.index.get_level_values("velocity")
        fewest, most = group[(objective, "count")].agg(["min", "max"]).astype(int)
        seeds = f"{fewest}" if fewest == most else f"{fewest}-{most}"
        label = f"{'optimised blade' if spreader == 'blade' else 'roller'} ({seeds} seeds)"
        for ax, col in zip(axes, measures):
            ax.errorbar(
                v,
                group[(col, "mean")],
                yerr=group[(col, "ci95")].fillna(0.0),
                marker=marker,
                capsize=3,
                label=label,
            )
    titles = {
        objective: f"{OBJECTIVES[objective]} (the objective)",
        "phi_s": "phi_s, the box's interior packing",
        "epsilon": "surface roughness (Eq. 11)",
    }
    for ax, col, letter in zip(axes, measures, "abc"):
        ax.set(xlabel="$V$ (m/s)", ylabel=col, title=f"({letter}) {titles[col]}")
        ax.title.set_fontsize(8)
    axes[0].legend(fontsize=8)
    fig.savefig(path, dpi=150)
    plt.close(fig)
