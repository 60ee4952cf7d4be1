"""Rule grain_discretisation: stair-step cells and one row of Table 2."""

import json
import sys

import pandas as pd

from powderbed.grains.grain import load_mesh, table2_row, voxel_report

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
mesh = load_mesh(sm.input[0])
cells, report = voxel_report(mesh, sm.params.cells, sm.params.density)
row = table2_row(mesh, report, sm.params.density)
row["grain"] = sm.wildcards.grain
xyz = cells.centres(cells.inside)
boundary = cells.boundary[cells.inside]
pd.DataFrame({"x": xyz[:, 0], "y": xyz[:, 1], "z": xyz[:, 2], "boundary": boundary}).to_parquet(
    sm.output.cells, index=False
)
with open(sm.output.row, "w") as f:
    json.dump(row, f, indent=2)
print(json.dumps(row, indent=2), file=sys.stderr)
