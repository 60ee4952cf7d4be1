"""The README's result tables, as Markdown, from the workflow's tables: the
rod sweep's blades (`blade_summary.csv`) and the roller against the blade in
the grain study (`spreading.parquet`). Copied into the README from a main
job's `results/tables/readme_tables.md`, so that its numbers are that job's
and not typed by hand."""

import numpy as np
import pandas as pd

from powderbed.analysis.sweep import difference, replicate_stats


def _mean(mean: float, half: float) -> str:
    if np.isnan(mean):
        return "n/a"
    return f"{mean:.3f} (no interval)" if np.isnan(half) else f"{mean:.3f} +/- {half:.3f}"


def _interval(d: float, lo: float, hi: float, pairing: str) -> str:
    """A difference and its 95 % interval, marked when it is not paired by bed."""
    if np.isnan(d):
        return ""
    bounds = "no interval" if np.isnan(lo) else f"{lo:+.3f}, {hi:+.3f}"
    return f"{d:+.3f} [{bounds}]" + ("" if pairing == "paired by bed" else " (Welch)")


def _markdown(header: list[str], rows: list[list[str]]) -> str:
    lines = [header, ["---"] * len(header), *rows]
    return "\n".join(f"| {' | '.join(line)} |" for line in lines) + "\n"


def rod_sweep_table(summary: pd.DataFrame) -> str:
    """Each blade of `blade_summary.csv`, the straight edge last: phi_s, its
    paired difference from the straight edge, the layer packing by the gap,
    epsilon (mean +/- 95 % half-width over the beds measured), the bodies
    measured, the beds measured of those run, and the beds a half-width of
    0.01 needs."""
    rows = []
    for _, b in summary.sort_values(["straight_edge", "n_s"]).iterrows():
        name = "straight edge" if b["straight_edge"] else f"n_s = {b['n_s']:g}"
        rows.append(
            [
                name,
                _mean(b["phi_s_mean"], b["phi_s_ci95"]),
                _interval(
                    b.get("phi_s_vs_straight_edge", np.nan),
                    b.get("phi_s_vs_straight_edge_lo", np.nan),
                    b.get("phi_s_vs_straight_edge_hi", np.nan),
                    b.get("vs_straight_edge_pairing", ""),
                ),
                _mean(b["phi_layer_gap_mean"], b["phi_layer_gap_ci95"]),
                _mean(b["epsilon_mean"], b["epsilon_ci95"]),
                f"{b['n_bodies_mean']:.0f} / {b['n_bodies_layer_mean']:.0f}",
                f"{b['beds_phi_s']} / {b['runs']}",
                f"{b['phi_s_beds_needed']:.0f}",
            ]
        )
    header = [
        "blade",
        "phi_s (box)",
        "phi_s - straight edge (paired by bed)",
        "layer packing (by the gap)",
        "epsilon",
        "bodies measured (box / layer)",
        "beds measured / run",
        "beds for +/- 0.01",
    ]
    return _markdown(header, rows)


def grain_study_table(spreading: pd.DataFrame) -> str:
    """At each V of the grain study: phi_s and epsilon of the blade and of
    the roller (mean +/- 95 % half-width over the beds measured, their count)
    and the blade's phi_s minus the roller's, paired by bed."""
    stats = replicate_stats(spreading)
    grains = spreading[spreading["mix"] == "grains"]
    rows = []
    for v in sorted(grains["velocity"].unique()):
        at = {s: stats.loc[(s, v)] for s in ("blade", "roller")}
        by_seed = {
            s: grains[(grains["spreader"] == s) & (grains["velocity"] == v)].set_index("seed")[
                "phi_s"
            ]
            for s in at
        }
        d = difference(by_seed["blade"], by_seed["roller"])
        rows.append(
            [
                f"{v:.2f}",
                *(_mean(at[s][("phi_s", "mean")], at[s][("phi_s", "ci95")]) for s in at),
                _interval(d["difference"], d["lo"], d["hi"], d["pairing"]),
                *(_mean(at[s][("epsilon", "mean")], at[s][("epsilon", "ci95")]) for s in at),
                " / ".join(f"{at[s][('phi_s', 'count')]:.0f}" for s in at),
            ]
        )
    header = [
        "V (m/s)",
        "phi_s blade",
        "phi_s roller",
        "blade - roller (paired)",
        "epsilon blade",
        "epsilon roller",
        "beds measured (blade / roller)",
    ]
    return _markdown(header, rows)


def readme_tables(summary: pd.DataFrame, spreading: pd.DataFrame) -> str:
    return (
        "## Rod sweep\n\n"
        + rod_sweep_table(summary)
        + "\n## Roller against the optimised blade\n\n"
        + grain_study_table(spreading)
    )
