"""Rule paper_claims_table: the paper's Fig. 6 claims answered on the objective."""

import json
import sys

import pandas as pd

from powderbed.claims import answer_claims

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
runs = pd.DataFrame([json.loads(open(path).read()) for path in sm.input])
claims, contrasts = answer_claims(
    runs,
    sm.params.claims,
    objective=sm.params.objective,
    straight_edge=sm.params.straight_edge,
    velocity=sm.params.velocity,
    bound=sm.params.bound,
    box_length=sm.params.box_length,
)
claims.to_csv(sm.output.claims, index=False)
contrasts.to_csv(sm.output.contrasts, index=False)
print(claims.to_string(), file=sys.stderr)
print(contrasts.to_string(), file=sys.stderr)
