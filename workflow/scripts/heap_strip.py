"""Rule heap_strip: a spreading run's frames as a strip of side views."""

import json
import sys
from pathlib import Path

from powderbed.figures.snapshot import plot_frames

sm = snakemake  # noqa: F821 (snakemake is injected)
sys.stderr = open(sm.log[0], "w")
frames = sorted(Path(sm.input.frames).glob("frame.*.dump"), key=lambda p: int(p.suffixes[0][1:]))
plot_frames([*frames, Path(sm.input.dump)], json.loads(open(sm.input.metrics).read()), sm.output[0])
