"""Rule grain_figures: Figs. 8-10 from the cell and sphere tables."""

import sys

import pandas as pd

from powderbed.figures.grains import plot_cells, plot_grains, plot_smoothing

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
spheres = pd.concat(pd.read_parquet(p) for p in sm.input.spheres)
plot_cells(pd.read_parquet(sm.input.cells), sm.output.fig08)
plot_smoothing(spheres[spheres["grain"] == sm.params.grains[0]], sm.output.fig09)
plot_grains(spheres[spheres["smoothing"] == sm.params.smoothing], sm.output.fig10)
