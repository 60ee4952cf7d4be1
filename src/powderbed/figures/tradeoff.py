"""The speed-accuracy trade: what each fidelity knob saves, and what it costs."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


def plot_tradeoff(table: pd.DataFrame, path: Path | str) -> None:
    """Left and middle: |change| of phi_s and of epsilon against the cost
    ratio (core-seconds of bed + run over the reference's), a curve per DEM
    knob from the reference, twice the noise as bars (hollow marks: within
    it). Right: the MSA knob, the union's volume and inertia errors against
    spheres per grain relative to the finest S_F."""
    dem = table[table["knob"] != "grains.smoothing"]
    # the reference's row is the one setting that is no knob at a value
    is_reference = dem["setting"] == dem["knob"]
    reference = dem[is_reference].iloc[0]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.4), constrained_layout=True)
    for ax, quantity, label in (
        (axes[0], "phi_s", r"$|\Delta\phi_s|$"),
        (axes[1], "epsilon", r"$|\Delta\epsilon|$"),
    ):
        for knob, group in dem[~is_reference].groupby("knob", sort=False):
            g = pd.concat([reference.to_frame().T, group]).sort_values("core_seconds_ratio")
            x = g["core_seconds_ratio"].astype(float)
            y = g[f"{quantity}_change"].astype(float).abs()
            (line,) = ax.plot(x, y, "-", label=knob)
            ax.errorbar(
                x,
                y,
                yerr=2.0 * g[f"{quantity}_noise"].astype(float),
                fmt="none",
                ecolor=line.get_color(),
                capsize=2,
            )
            beyond = g[f"{quantity}_beyond_noise"].astype(bool)
            ax.plot(x[beyond], y[beyond], "o", color=line.get_color())
            ax.plot(x[~beyond], y[~beyond], "o", mfc="none", color=line.get_color())
        ax.set(
            xscale="log",
            xlabel="cost / reference (core-seconds, bed + run)",
            ylabel=f"{label} against the reference",
            title=f"{label}: filled = beyond 2 x noise",
        )
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    msa = table[table["knob"] == "grains.smoothing"].astype({"sphere_ratio": float})
    for column, label in (("volume_error", "volume"), ("inertia_error", "inertia")):
        axes[2].plot(msa["sphere_ratio"], msa[column].astype(float), "o-", label=label)
    for _, row in msa.iterrows():
        axes[2].annotate(
            f"S_F {row['value']}", (row["sphere_ratio"], row["volume_error"]), fontsize=7
        )
    axes[2].set(
        xscale="log",
        xlabel="spheres per grain / those at the finest S_F",
        ylabel="relative error of the spheres' union",
        title="MSA smoothing factor (one grain)",
    )
    axes[2].grid(alpha=0.3)
    axes[2].legend(fontsize=7)
    fig.savefig(path, dpi=150)
    plt.close(fig)
