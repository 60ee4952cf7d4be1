"""Rule readme_tables: the README's result tables from the job's tables."""

import sys
from pathlib import Path

import pandas as pd

from powderbed.figures.readme_tables import readme_tables

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
text = readme_tables(pd.read_csv(sm.input.summary), pd.read_parquet(sm.input.spreading))
Path(sm.output[0]).write_text(text)
print(text, file=sys.stderr)
