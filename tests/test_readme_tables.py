"""The README's result tables (powderbed.figures.readme_tables), from
synthetic workflow tables whose numbers are known."""

import warnings

import numpy as np
import pandas as pd
import pytest

from powderbed.analysis.sweep import blade_summary
from powderbed.figures.readme_tables import grain_study_table, rod_sweep_table


def _rod_runs() -> pd.DataFrame:
    """A blade 0.01 above the straight edge on each of three beds; its third
    bed has no phi_s."""
    rows = []
    for seed, edge in zip((1, 2, 3), (0.50, 0.52, 0.54)):
        for n_s, a_s, phi in ((2.0, 10.0, edge + 0.01), (np.inf, 1.0, edge)):
            rows.append(
                {
                    "mix": "rods",
                    "seed": seed,
                    "n_s": n_s,
                    "a_s": a_s,
                    "b_s": a_s,
                    "velocity": 0.1,
                    "phi_s": np.nan if (n_s == 2.0 and seed == 3) else phi,
                    "phi_s_missing": "no body in the box" if (n_s == 2.0 and seed == 3) else "",
                    "epsilon": 0.7,
                    "phi_layer_gap": 0.4,
                    "phi_layer_surface": 0.6,
                    "n_bodies": 50,
                    "n_bodies_layer": 100,
                }
            )
    return pd.DataFrame(rows)


def test_the_rod_table_gives_each_blade_its_interval_and_its_beds(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        summary = blade_summary(_rod_runs(), objective="phi_s")
    # as the workflow hands it on: through the CSV
    summary.to_csv(tmp_path / "blade_summary.csv", index=False)
    lines = rod_sweep_table(pd.read_csv(tmp_path / "blade_summary.csv")).splitlines()
    assert lines[0].startswith("| blade | phi_s, the box's interior packing (the objective) |")
    assert len(lines) == 4
    blade, edge = lines[2], lines[3]
    # the two beds measured, paired with the straight edge's: +0.010, no spread
    assert blade.startswith(
        "| n_s = 2, a_s = 10 D, b_s = 10 D | 0.520 +/- 0.127 | +0.010 [+0.010, +0.010] |"
    )
    assert "| 2 / 3 |" in blade and "| 3 / 3 |" in edge
    assert edge.startswith("| straight edge | 0.520 +/- 0.050 |  |")


def test_the_rod_table_ranks_by_the_objective_and_keeps_the_box_beside_it(tmp_path):
    """With the deposited packing as the objective, the table's first
    measure and the difference are the objective's (the blade's lead twice
    phi_s's, on all three beds), the box's phi_s next to them."""
    runs = _rod_runs()
    edge = runs["seed"].map({1: 0.40, 2: 0.42, 3: 0.44})
    runs["phi_layer_gap"] = edge + np.where(runs["n_s"] == 2.0, 0.02, 0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        summary = blade_summary(runs, objective="phi_layer_gap")
    lines = rod_sweep_table(summary).splitlines()
    assert lines[0].startswith(
        "| blade | phi_layer_gap, the deposited packing (by the gap) (the objective) | "
        "phi_layer_gap - straight edge (paired by bed) | phi_s (box) |"
    )
    # seed 3's gap measure stands where its phi_s did not: 0.42, 0.44, 0.46
    assert lines[2].startswith(
        "| n_s = 2, a_s = 10 D, b_s = 10 D | 0.440 +/- 0.050 | +0.020 [+0.020, +0.020] "
        "| 0.520 +/- 0.127 |"
    )
    assert "| 3 / 3 |" in lines[2]


def _grain_runs(roller_seeds=(1, 2, 3)) -> pd.DataFrame:
    rows = [
        {
            "mix": "grains",
            "spreader": s,
            "velocity": v,
            "seed": k,
            "phi_s": phi + dv,
            "epsilon": 0.7,
        }
        for v, dv in ((0.1, 0.0), (0.2, -0.02))
        for k, phi in zip((1, 2, 3), (0.50, 0.53, 0.56))
        for s in ("blade", "roller")
        if s == "blade" or k in roller_seeds
    ]
    rows = [{**r, "phi_s": r["phi_s"] + (0.01 if r["spreader"] == "blade" else 0.0)} for r in rows]
    return pd.DataFrame(rows)


@pytest.mark.parametrize("roller_seeds, pairing", [((1, 2, 3), ""), ((1,), " (Welch)")])
def test_the_grain_table_pairs_the_blade_with_the_roller_by_bed(roller_seeds, pairing):
    lines = grain_study_table(_grain_runs(roller_seeds), "phi_s").splitlines()
    assert len(lines) == 4 and lines[2].startswith("| 0.10 | 0.540 +/- 0.075 |")
    if pairing:
        assert lines[2].endswith("| 3 / 1 |")
        # one roller bed: no interval to give
        assert (
            "| 0.500 (no interval) |" in lines[2] and "| +0.040 [no interval] (Welch) |" in lines[2]
        )
    else:
        assert "| +0.010 [+0.010, +0.010] |" in lines[2] and lines[3].endswith("| 3 / 3 |")
