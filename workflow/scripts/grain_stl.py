"""Rule grain_stl: SEM image, or measured height map, -> closed STL."""

import sys

from powderbed.grains.depth import height_map_mesh
from powderbed.grains.sem import reconstruct

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
if sm.params.depth is None:
    mesh = reconstruct(sm.input[0], sm.params.size, sm.params.profile)
else:
    mesh = height_map_mesh(sm.input[0], size=sm.params.size, **sm.params.depth)
mesh.export(sm.output[0])
print(f"{len(mesh.faces)} triangles, volume {mesh.volume:.4e} m3", file=sys.stderr)
