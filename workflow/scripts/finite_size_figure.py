"""Rule finite_size_figure: the scene study's measures against the bed's length."""

import sys

import pandas as pd

from powderbed.figures.finite_size import plot_finite_size

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
plot_finite_size(pd.read_csv(sm.input[0]), sm.output[0], sm.params.diameter)
