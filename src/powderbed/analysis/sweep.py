"""Spreading runs summed up over their replicates (seeds): each blade of the
rod sweep and its optimum (Fig. 6), each (spreader, V) of the grain study (Fig. 11)."""

import numpy as np
import pandas as pd

# phi_s of a straight-edge blade for this rod mix: the number-weighted mean of
# the mono-sized beds of the paper's ref. [1] (Section 3.2)
STRAIGHT_EDGE_PHI = 0.4

SHAPE = ["n_s", "a_s", "b_s", "velocity"]


def sweep_means(table: pd.DataFrame) -> pd.DataFrame:
    """phi_s and epsilon of each blade of the sweep: mean and standard
    deviation over its replicates (seeds), and their count."""
    stats = table.groupby(SHAPE)[["phi_s", "epsilon"]].agg(["mean", "std", "count"])
    stats.columns = [f"{col}_{stat}" for col, stat in stats.columns]
    return stats.reset_index()


def optimum(table: pd.DataFrame) -> dict:
    """The blade of the highest mean phi_s, with its epsilon and replicates."""
    means = sweep_means(table).dropna(subset=["phi_s_mean"])
    if means.empty:
        raise ValueError("the sweep has no run with a measured phi_s")
    best = means.loc[means["phi_s_mean"].idxmax()]
    return {
        **{k: float(best[k]) for k in SHAPE},
        "phi_s": float(best["phi_s_mean"]),
        "phi_s_std": None if np.isnan(best["phi_s_std"]) else float(best["phi_s_std"]),
        "epsilon": float(best["epsilon_mean"]),
        "replicates": int(best["phi_s_count"]),
        "blades_compared": len(means),
        "straight_edge_phi_s": STRAIGHT_EDGE_PHI,
    }



def replicate_stats(table: pd.DataFrame) -> pd.DataFrame:
    """Mean, standard deviation and count of phi_s and epsilon over the
    replicates (seeds) of each (spreader, V) point of the grain study."""
    grains = table[table["mix"] == "grains"]
    if grains.empty:
        raise ValueError("the spreading table holds no grain-study run (mix == 'grains')")
    return grains.groupby(["spreader", "velocity"])[["phi_s", "epsilon"]].agg(
        ["mean", "std", "count"]
    )
