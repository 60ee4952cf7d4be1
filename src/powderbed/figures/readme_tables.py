"""The README's result tables, as Markdown, from the workflow's tables: the
rod sweep's blades (`blade_summary.csv`) and the roller against the blade in
the grain study (`spreading.parquet`). Copied into the README from a main
job's `results/tables/readme_tables.md`, so that its numbers are that job's
and not typed by hand."""

import numpy as np
import pandas as pd

from powderbed.analysis.sweep import OBJECTIVES, difference, replicate_stats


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


def markdown_table(header: list[str], rows: list[list[str]]) -> str:
    lines = [header, ["---"] * len(header), *rows]
    return "\n".join(f"| {' | '.join(line)} |" for line in lines) + "\n"


def rod_sweep_table(summary: pd.DataFrame) -> str:
    """Each blade of `blade_summary.csv`, the straight edge last: the
    objective the summary ranks by (its `objective` column, named in the
    header), its paired difference from the straight edge, the box's phi_s
    beside it, epsilon (mean +/- 95 % half-width over the beds measured), the
    bodies measured, the beds measured of those run, and the beds a
    half-width of 0.01 of the objective needs."""
    objective = summary["objective"].iloc[0]
    rows = []
    for _, b in summary.sort_values(["straight_edge", "n_s", "a_s", "b_s"]).iterrows():
        name = (
            "straight edge"
            if b["straight_edge"]
            else f"n_s = {b['n_s']:g}, a_s = {b['a_s']:g} D, b_s = {b['b_s']:g} D"
        )
        rows.append(
            [
                name,
                _mean(b[f"{objective}_mean"], b[f"{objective}_ci95"]),
                _interval(
                    b.get("vs_straight_edge", np.nan),
                    b.get("vs_straight_edge_lo", np.nan),
                    b.get("vs_straight_edge_hi", np.nan),
                    b.get("vs_straight_edge_pairing", ""),
                ),
                _mean(b["phi_s_mean"], b["phi_s_ci95"]),
                _mean(b["epsilon_mean"], b["epsilon_ci95"]),
                f"{b['n_bodies_mean']:.0f} / {b['n_bodies_layer_mean']:.0f}",
                f"{b['beds']} / {b['runs']}",
                f"{b['objective_beds_needed']:.0f}",
            ]
        )
    header = [
        "blade",
        f"{OBJECTIVES[objective]} (the objective)",
        f"{objective} - straight edge (paired by bed)",
        "phi_s (box)",
        "epsilon",
        "bodies measured (box / layer)",
        "beds measured / run",
        "beds for +/- 0.01",
    ]
    return markdown_table(header, rows)


def grain_study_table(spreading: pd.DataFrame, objective: str) -> str:
    """At each V of the grain study: the `objective`, phi_s and epsilon of
    the blade and of the roller (mean +/- 95 % half-width over the beds
    measured, their count) and the blade's objective and phi_s minus the
    roller's, paired by bed."""
    measures = dict.fromkeys([objective, "phi_s", "epsilon"])
    stats = replicate_stats(spreading, tuple(measures))
    grains = spreading[spreading["mix"] == "grains"]
    rows = []
    for v in sorted(grains["velocity"].unique()):
        at = {s: stats.loc[(s, v)] for s in ("blade", "roller")}
        runs = {
            s: grains[(grains["spreader"] == s) & (grains["velocity"] == v)].set_index("seed")
            for s in at
        }
        row = [f"{v:.2f}"]
        for measure in measures:
            row += [_mean(at[s][(measure, "mean")], at[s][(measure, "ci95")]) for s in at]
            if measure != "epsilon":
                d = difference(runs["blade"][measure], runs["roller"][measure])
                row.append(_interval(d["difference"], d["lo"], d["hi"], d["pairing"]))
        row.append(" / ".join(f"{at[s][(objective, 'count')]:.0f}" for s in at))
        rows.append(row)
    header = ["V (m/s)"]
    for measure in measures:
        name = f"{measure} (the objective)" if measure == objective else measure
        header += [f"{name} blade", f"{measure} roller"]
        if measure != "epsilon":
            header.append(f"{measure}: blade - roller (paired)")
    header.append("beds measured (blade / roller)")
    return markdown_table(header, rows)


def readme_tables(summary: pd.DataFrame, spreading: pd.DataFrame) -> str:
    """Both tables, on the objective `summary` ranks by."""
    objective = summary["objective"].iloc[0]
    return (
        f"## Rod sweep (ranked by {OBJECTIVES[objective]})\n\n"
        + rod_sweep_table(summary)
        + "\n## Roller against the optimised blade\n\n"
        + grain_study_table(spreading, objective)
    )
