"""Rule grain_stl: SEM image -> closed STL."""

import sys

from powderbed.grains.sem import reconstruct

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
mesh = reconstruct(sm.input[0], sm.params.size)
mesh.export(sm.output[0])
print(f"{len(mesh.faces)} triangles, volume {mesh.volume:.4e} m3", file=sys.stderr)
