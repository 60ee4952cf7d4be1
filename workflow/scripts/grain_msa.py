"""Rule grain_msa: sphere sets at every reported S_F, molecule file at the configured one."""

import json
import sys

import pandas as pd

from powderbed.grains.grain import load_mesh, msa_report
from powderbed.grains.molecule import write_molecule

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
mesh = load_mesh(sm.input[0])
grain = sm.wildcards.grain
summaries, tables = [], []
for sf in sorted(set(sm.params.report) | {sm.params.smoothing}):
    template, summary = msa_report(
        mesh, sm.params.cells, sf, sm.params.density, f"grain_{grain}", sm.params.radii
    )
    summaries.append({"grain": grain, **summary})
    # the molecule's spheres in its centre-of-mass frame: what Figs. 9-10 draw
    c = template.centres
    tables.append(
        pd.DataFrame(
            {
                "grain": grain,
                "smoothing": sf,
                "x": c[:, 0],
                "y": c[:, 1],
                "z": c[:, 2],
                "diameter": template.diameters,
            }
        )
    )
    if sf == sm.params.smoothing:
        write_molecule(sm.output.molecule, template)
pd.concat(tables).to_parquet(sm.output.spheres, index=False)
with open(sm.output.summary, "w") as f:
    json.dump(summaries, f, indent=2)
print(json.dumps(summaries, indent=2), file=sys.stderr)
