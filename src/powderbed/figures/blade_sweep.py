"""Figs. 3 and 6 of the paper: the blade profiles of the sweep, and the bed's
solid fraction over the sweep with its optimum."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from powderbed.analysis.sweep import (  # noqa: E402
    OBJECTIVES,
    PAPER_STRAIGHT_EDGE_PHI,
    blade_summary,
    optimum,
)
from powderbed.spreaders.blade import BladeProfile  # noqa: E402

LETTERS = "abcdefghijklmnop"


def _shapes(means: pd.DataFrame) -> list[float]:
    """The n_s run at several (a_s, b_s): the paper's panels (a)-(e); an n_s
    run at one (a_s, b_s) only (the paper's extra 7.5-15) is in its last panel."""
    pairs = means.groupby("n_s")[["a_s", "b_s"]].apply(lambda g: len(g.drop_duplicates()))
    return sorted(pairs[pairs > 1].index)


def fig6_layout(summary: pd.DataFrame) -> str:
    """`paper` when some n_s of the sweep is run at several (a_s, b_s), as the
    paper's grid is (a panel per n_s, phi_s against b_s, then phi_s against
    n_s at the best blade); else `n_s`: one panel of phi_s against n_s, a
    line per (a_s, b_s, V), which is all a sweep of n_s alone can show."""
    return "paper" if _shapes(summary[~summary["straight_edge"]]) else "n_s"


def _errorbars(ax, rows: pd.DataFrame, x: str, measure: str, **style) -> None:
    """`measure` of `rows` against column `x`, error bars the 95 % interval of the mean."""
    rows = rows.sort_values(x)
    ax.errorbar(
        rows[x],
        rows[f"{measure}_mean"],
        yerr=rows[f"{measure}_ci95"].fillna(0.0),
        capsize=3,
        **style,
    )


def plot_blade_sweep(table: pd.DataFrame, path: Path | str, objective: str) -> None:
    """Fig. 6 (`fig6_layout`) of the `objective` (the paper's phi_s axis,
    labelled with the measure shown): with the paper's grid, one panel per
    n_s against b_s, a line per (a_s, V) (the paper's (a)-(e)), and a last
    panel against n_s at the best (a_s, b_s, V) (the paper's (f)); a sweep of
    n_s alone is the last panel only, a line per (a_s, b_s, V). Error bars:
    the 95 % interval of the mean over the beds. On each panel the straight
    edge measured on the same beds (mean and 95 % band, per V) and the
    paper's straight-edge value."""
    summary = blade_summary(table, objective=objective)
    label = OBJECTIVES[objective]
    means = summary[~summary["straight_edge"]]
    edges = summary[summary["straight_edge"]]
    if fig6_layout(summary) == "n_s":
        fig, ax = plt.subplots(figsize=(5.0, 3.6), constrained_layout=True)
        for (a_s, b_s, v), g in means.groupby(["a_s", "b_s", "velocity"]):
            _errorbars(
                ax,
                g,
                "n_s",
                objective,
                marker="s",
                label=f"$a_s$={a_s:g}D, $b_s$={b_s:g}D, V={v:g} m/s",
            )
        ax.set(xscale="log", xlabel="$n_s$ (Eq. 6)", ylabel=label)
        ax.set_xticks(
            sorted(means["n_s"].unique()), [f"{n:g}" for n in sorted(means["n_s"].unique())]
        )
        ax.minorticks_off()
        _straight_edges(ax, edges, objective)
        ax.legend(fontsize=6)
        ax.set_title(f"{label} against the head's shape (95 % intervals)", fontsize=8)
        fig.savefig(path, dpi=150)
        plt.close(fig)
        return
    best = optimum(table, objective=objective)
    shapes = _shapes(means)
    fig, axes = plt.subplots(
        1,
        len(shapes) + 1,
        figsize=(2.6 * (len(shapes) + 1), 3.2),
        sharey=True,
        constrained_layout=True,
    )
    for ax, n_s, letter in zip(axes, shapes, LETTERS):
        for (a_s, v), g in means[means["n_s"] == n_s].groupby(["a_s", "velocity"]):
            _errorbars(ax, g, "b_s", objective, marker="o", label=f"$a_s$={a_s:g}D, V={v:g} m/s")
        ax.set(title=f"({letter}) $n_s$ = {n_s:g}", xlabel="$b_s$ (D)")
    at_best = means[
        (means["a_s"] == best["a_s"])
        & (means["b_s"] == best["b_s"])
        & (means["velocity"] == best["velocity"])
    ]
    last = axes[-1]
    _errorbars(last, at_best, "n_s", objective, marker="s", color="k")
    last.set(
        title=f"({LETTERS[len(shapes)]}) $a_s$={best['a_s']:g}D, $b_s$={best['b_s']:g}D",
        xlabel="$n_s$ (Eq. 6)",
    )
    for ax in axes:
        _straight_edges(ax, edges, objective)
    axes[0].set_ylabel(label)
    axes[0].legend(fontsize=6)
    fig.savefig(path, dpi=150)
    plt.close(fig)


def _straight_edges(ax, edges: pd.DataFrame, measure: str) -> None:
    """The straight edge measured on the same beds (mean and 95 % band of
    `measure`, per V) and the paper's straight-edge value."""
    for _, e in edges.dropna(subset=[f"{measure}_mean"]).iterrows():
        mean, half = e[f"{measure}_mean"], e[f"{measure}_ci95"]
        half = 0.0 if np.isnan(half) else half
        ax.axhspan(mean - half, mean + half, color="tab:red", alpha=0.12, lw=0)
        ax.axhline(
            mean,
            color="tab:red",
            lw=1,
            label=f"straight edge {2 * e['a_s']:g}D, V={e['velocity']:g} m/s (measured)",
        )
    ax.axhline(PAPER_STRAIGHT_EDGE_PHI, color="grey", ls="--", lw=1, label="straight edge (paper)")


def plot_profiles(shapes: pd.DataFrame, gap: float, path: Path | str) -> None:
    """Fig. 3: the head profile (Eq. 6) of every (n_s, a_s, b_s) of the
    sweep, one panel per (a_s, b_s), lengths in D, the wall at z = 0."""
    pairs = shapes[["a_s", "b_s"]].drop_duplicates().sort_values(["a_s", "b_s"])
    fig, axes = plt.subplots(
        1, len(pairs), figsize=(3.2 * len(pairs), 3.0), squeeze=False, constrained_layout=True
    )
    for ax, (a_s, b_s) in zip(axes[0], pairs.itertuples(index=False)):
        for n_s in sorted(shapes[(shapes["a_s"] == a_s) & (shapes["b_s"] == b_s)]["n_s"]):
            profile = BladeProfile(a_s=a_s, b_s=b_s, n_s=n_s, gap=gap, height=0.5 * b_s)
            points, _ = profile.outline(spacing=a_s / 200)
            ax.plot(points[:, 0], points[:, 1], label=f"$n_s$ = {n_s:g}")
        ax.axhline(0.0, color="k", lw=1)
        ax.set(
            title=f"$a_s$ = {a_s:g} D, $b_s$ = {b_s:g} D",
            xlabel="y (D)",
            ylabel="z (D)",
            aspect="equal",
        )
    axes[0][0].legend(fontsize=6)
    fig.savefig(path, dpi=150)
    plt.close(fig)
