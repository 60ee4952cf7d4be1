"""Rule rod_template: one rod's molecule file."""

import sys

from powderbed.grains.molecule import write_molecule
from powderbed.grains.rods import rod_template

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (snakemake is injected)
sm = snakemake  # noqa: F821
template = rod_template(
    float(sm.wildcards.ar), sm.params.diameter, sm.params.overlap, sm.params.density
)
write_molecule(sm.output[0], template)
print(f"{template.name}: mass {template.props.mass:.6e} kg", file=sys.stderr)
