"""Rule shear_stress: steady-state averages of one shear-flow run."""

import json
import sys

from powderbed.analysis.jamming import dimensionless_pressure, dimensionless_shear_rate
from powderbed.analysis.rheology import read_stress_series, steady_stress
from powderbed.dem.summaries import ShearSummary

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
run = ShearSummary.read(sm.input.summary)
result = {
    "phi": run.phi,
    "shear_rate": run.shear_rate,
    "n_rods": run.n_rods,
    "d_eqv": run.d_eqv,
    # the run's cost, for the cost model
    "atoms": run.atoms,
    "steps": run.compression_steps + run.shear_steps,
    "wall_seconds": run.wall_seconds,
    "ranks": run.ranks,
    **steady_stress(read_stress_series(sm.input.stress)),
}
k_n, d = sm.params.k_n, run.d_eqv
result["pressure_star"] = dimensionless_pressure(result["pressure"], d, k_n)
result["pressure_star_error"] = dimensionless_pressure(result["pressure_error"], d, k_n)
result["shear_rate_star"] = dimensionless_shear_rate(run.shear_rate, d, k_n, sm.params.density)
open(sm.output[0], "w").write(json.dumps(result, indent=2))
print(json.dumps(result, indent=2), file=sys.stderr)
