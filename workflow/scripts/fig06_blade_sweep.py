"""Rule fig06_blade_sweep: the objective over the rod sweep (Fig. 6)."""

import sys

import pandas as pd

from powderbed.figures.blade_sweep import plot_blade_sweep

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
table = pd.read_parquet(sm.input[0])
plot_blade_sweep(table[table["mix"] == "rods"], sm.output[0], sm.params.objective)
