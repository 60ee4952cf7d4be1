"""Rule fig11_roller_vs_blade: the objective, phi_s and epsilon against V for both spreaders."""

import sys

import pandas as pd

from powderbed.figures.roller_vs_blade import plot_roller_vs_blade

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
plot_roller_vs_blade(pd.read_parquet(sm.input[0]), sm.output[0], sm.params.objective)
