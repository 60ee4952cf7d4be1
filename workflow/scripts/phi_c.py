"""Rule phi_c: the critical volume fraction from the flow curves."""

import json
import sys

import pandas as pd

from powderbed.analysis.jamming import critical_volume_fraction

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
result = critical_volume_fraction(pd.read_parquet(sm.input[0]))
open(sm.output[0], "w").write(json.dumps(result, indent=2))
print(json.dumps(result, indent=2), file=sys.stderr)
