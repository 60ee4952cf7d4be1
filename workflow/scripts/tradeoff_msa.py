"""Rule tradeoff_msa: spheres per grain, and the union's errors, per S_F."""

import json
import sys
import time

from powderbed.grains.grain import load_mesh, msa_report, sphere_union_vs_stl

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
mesh = load_mesh(sm.input[0])
rows = []
for smoothing in sm.params.smoothing:
    start = time.perf_counter()
    template, _ = msa_report(
        mesh, sm.params.cells, smoothing, sm.params.density, "grain", sm.params.radii
    )
    rows.append(
        {
            "smoothing": smoothing,
            "n_spheres": len(template.centres),
            "msa_seconds": time.perf_counter() - start,
            **sphere_union_vs_stl(template, mesh),
        }
    )
with open(sm.output[0], "w") as f:
    json.dump(rows, f, indent=2)
print(json.dumps(rows, indent=2), file=sys.stderr)
