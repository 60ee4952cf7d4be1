"""Which measure ranks spreaders (issue 43, part 2): every layer measure of
the recorded runs (docs/scene_study/runs.csv) over the same beds, its mean,
its bed-to-bed spread, each blade minus the straight edge paired by bed, and
which measure meets the numbers the paper reports (the straight edge's 0.40,
the optimum's 0.58, Fig. 6's range of 0.40-0.58); and the spread of the
layer measures against the footprint they average over (the box's y range,
or the whole bed less its ends).

`chosen_objective` applies the rule the default `analysis.objective` comes
from: the measure shown to be the paper's, where exactly one is; else the
deposited packing, the one a machine's user needs.
"""

import numpy as np
import pandas as pd

from powderbed.analysis.sweep import (
    PAPER_STRAIGHT_EDGE_PHI,
    by_pour,
    difference,
    mean_interval,
)
from powderbed.claims import OPTIMUM, blade_name

# the paper's optimum in Fig. 6e, and the range of its 48 blades (Section 3.2)
PAPER_OPTIMUM_PHI = 0.58
PAPER_FIG6_RANGE = (0.40, 0.58)
# the measures compared (the layer's, LAYER_MEASURES, have a twin over the
# whole bed: `_bed`)
STUDIED = ("phi_s", "phi_s_gap", "phi_layer_gap", "layer_mass", "bare_fraction")
FRACTIONS = ("phi_s", "phi_s_gap", "phi_layer_gap")
LAYER_MEASURES = ("phi_s_gap", "phi_layer_gap", "layer_mass", "bare_fraction")
# what a machine's user needs when no measure is shown to be the paper's
DEPOSITED = "phi_layer_gap"


def _spreader(row) -> str:
    return blade_name((row["n_s"], row["a_s"], row["b_s"]))


def scene_runs(
    record: pd.DataFrame, length: float, scene: str, velocity: float, seeds=None
) -> pd.DataFrame:
    """The record's blade runs on one scene (on `seeds`, by default every
    seed), each named by its blade, its `seed` the pour it spread (by_pour:
    runs pair only on the same pour)."""
    runs = record[
        (record["bed_length"] == length)
        & (record["scene"] == scene)
        & (record["velocity"] == velocity)
        & (record["spreader"].fillna("blade") == "blade")
        & (record["seed"].isin(seeds) if seeds is not None else True)
    ].copy()
    runs["blade"] = runs.apply(_spreader, axis=1)
    return by_pour(runs)


def measure_table(runs: pd.DataFrame, measures=STUDIED) -> pd.DataFrame:
    """A row per (measure, blade) of `runs` (one scene): the beds measured,
    the mean, the bed-to-bed standard deviation, the 95 % interval, and the
    blade minus the straight edge paired by bed with its interval."""
    edge = runs[np.isinf(runs["n_s"])].set_index("seed")
    rows = []
    for measure in measures:
        if measure not in runs:
            continue
        for blade, of_blade in runs.groupby("blade", sort=False):
            m = mean_interval(of_blade[measure])
            row = {
                "measure": measure,
                "blade": blade,
                "beds": m["n"],
                "mean": m["mean"],
                "sd": m["se"] * np.sqrt(m["n"]) if m["n"] >= 2 else np.nan,
                "ci95": m["ci95"],
            }
            if not np.isinf(of_blade["n_s"].iloc[0]) and len(edge):
                d = difference(of_blade.set_index("seed")[measure], edge[measure])
                row |= {"vs_edge": d["difference"], "vs_edge_lo": d["lo"], "vs_edge_hi": d["hi"]}
            rows.append(row)
    return pd.DataFrame(rows)


def paper_match(table: pd.DataFrame, bound: float) -> pd.DataFrame:
    """A row per packing fraction of `table` (measure_table): the straight
    edge's mean minus the paper's 0.40 and the optimum's minus its 0.58,
    each with its verdict: `agrees` where the 95 % interval lies within
    +/- `bound` of the paper's number, `differs` where it excludes it, else
    `not resolved` (`not run` without an interval); the range of the
    blades' means against Fig. 6's 0.40-0.58; the largest bed-to-bed spread."""
    optimum = blade_name(OPTIMUM)
    rows = []
    for measure, of in table[table["measure"].isin(FRACTIONS)].groupby("measure", sort=False):
        by = of.set_index("blade")
        row = {"measure": measure, "largest_sd": of["sd"].max()}
        for name, blade, paper in (
            ("edge", "straight edge", PAPER_STRAIGHT_EDGE_PHI),
            ("optimum", optimum, PAPER_OPTIMUM_PHI),
        ):
            verdict, d, half = "not run", np.nan, np.nan
            if blade in by.index and np.isfinite(by.loc[blade, "ci95"]):
                mean, half = by.loc[blade, ["mean", "ci95"]]
                d = mean - paper
                verdict = (
                    "agrees"
                    if abs(d) + half <= bound
                    else "differs"
                    if abs(d) > half
                    else "not resolved"
                )
            row |= {f"{name}_minus_paper": d, f"{name}_ci95": half, f"{name}_verdict": verdict}
        row["range_lo"], row["range_hi"] = of["mean"].min(), of["mean"].max()
        rows.append(row)
    return pd.DataFrame(rows)


def chosen_objective(match: pd.DataFrame) -> tuple[str, str]:
    """The objective the evidence chooses, and why: the one packing fraction
    that agrees with both of the paper's numbers (paper_match) where no
    other does; else the deposited packing (DEPOSITED)."""
    both = match[(match["edge_verdict"] == "agrees") & (match["optimum_verdict"] == "agrees")]
    if len(both) == 1:
        measure = both["measure"].iloc[0]
        return measure, f"{measure} alone agrees with both the paper's 0.40 and its 0.58"
    return DEPOSITED, (
        "no measure is shown to be the paper's (none agrees with both of its numbers within "
        f"the bound): the deposited packing, {DEPOSITED}, is what a machine's user needs"
    )


def footprint_table(runs: pd.DataFrame) -> pd.DataFrame:
    """The bed-to-bed spread of each layer measure over the box's footprint
    and over the whole bed less its ends (`_bed`): a row per measure, the
    spread pooled over the blades (the root mean square of each blade's
    standard deviation over its beds) and its ratio, and the blades pooled."""
    rows = []
    for measure in LAYER_MEASURES:
        wide = f"{measure}_bed"
        if measure not in runs or wide not in runs:
            continue
        both = runs.dropna(subset=[measure, wide])
        sds = both.groupby("blade")[[measure, wide]].std(ddof=1).dropna()
        if sds.empty:
            continue
        box, bed = (
            float(np.sqrt((sds[measure] ** 2).mean())),
            float(np.sqrt((sds[wide] ** 2).mean())),
        )
        rows.append(
            {
                "measure": measure,
                "blades": len(sds),
                "sd_box": box,
                "sd_bed": bed,
                "ratio": bed / box if box > 0 else np.nan,
            }
        )
    return pd.DataFrame(rows)
