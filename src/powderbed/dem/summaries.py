"""The summaries the DEM stages hand on, one class each: a poured bed, a
spreading run, a shear-flow run. Each writes and reads its JSON file, so a key
has one spelling from the run that measures it to the table that shows it.

Every summary carries its LAMMPS run's cost the same way (`LoopCost`):
wall_seconds, ranks, steps, atoms (as LAMMPS counts them at the end) and
atom_steps_per_second.
"""

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path


class _Summary:
    """JSON in and out for a flat dataclass of JSON values."""

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    def write(self, path: Path | str) -> None:
        Path(path).write_text(json.dumps(self.to_dict(), indent=2))

    @classmethod
    def from_dict(cls, values: dict):
        return cls(**values)

    @classmethod
    def read(cls, path: Path | str):
        return cls.from_dict(json.loads(Path(path).read_text()))


@dataclass(frozen=True)
class LoopCost(_Summary):
    """Wall time and work of the LAMMPS runs in one log (`engine.loop_stats`);
    every summary starts with them."""

    wall_seconds: float
    ranks: int
    steps: int
    atoms: int
    atom_steps_per_second: float


def base_type(n_types: int) -> int:
    """The rough base's atom type in a bed of `n_types` body types."""
    return n_types + 2


# a bed's files in its folder (LAMMPS writes the restart's `.rigid` beside it)
BED_RESTART = "bed.restart"
BED_DUMP = "bed.dump"
BED_SUMMARY = "bed.json"


@dataclass(frozen=True)
class BedSummary(LoopCost):
    """A poured and settled bed (`bed.json`)."""

    n_bodies: int
    n_types: int
    timestep: float  # s
    collision_time: float  # s
    mean_body_volume: float  # m3, over the bodies poured
    type_volumes: dict[int, float]  # atom type k + 1 holds template k's spheres; m3
    templates: list[str]
    box_top: float  # m
    ghost_cutoff: float  # m
    settled_ke_per_body: float  # J
    settle_time: float  # s
    restart_step: int  # the step the restart file holds
    base_spheres: int = 0  # the rough base's (0: the smooth wall)

    @property
    def base_type(self) -> int:
        """The atom type of the rough base's spheres: after the bodies' types
        and the spreader's, `n_types` + 1."""
        return base_type(self.n_types)

    @classmethod
    def from_dict(cls, values: dict) -> "BedSummary":
        # JSON object keys are strings
        types = {int(k): v for k, v in values["type_volumes"].items()}
        return cls(**{**values, "type_volumes": types})


# the fields every spreading run has, whatever its spreader
_RUN_FIELDS = (
    "bed_bodies_poured",
    "mean_body_volume",
    "type_volumes",
    "duration",
    "timestep",
    "resumed_from_step",
    *(f.name for f in dataclasses.fields(LoopCost)),
)


@dataclass(frozen=True)
class RunSummary(LoopCost):
    """A spreading run (`run.json`): the spreader's own fields (`spreader`
    first: its kind), every other input as `section.key`, then the bed's and
    LAMMPS's figures. Written flat, one row of the spreading table."""

    spreader: dict
    inputs: dict
    bed_bodies_poured: int
    mean_body_volume: float
    type_volumes: dict[int, float]
    duration: float  # s of simulated spreading
    timestep: float
    resumed_from_step: int | None
    extra: dict = field(default_factory=dict)  # what LAMMPS measured of the spreader

    def to_dict(self) -> dict:
        own = {k: getattr(self, k) for k in _RUN_FIELDS}
        return {**self.spreader, **self.inputs, **own, **self.extra}

    @classmethod
    def from_dict(cls, values: dict) -> "RunSummary":
        own = {k: values[k] for k in _RUN_FIELDS}
        own["type_volumes"] = {int(k): v for k, v in own["type_volumes"].items()}
        rest = {k: v for k, v in values.items() if k not in own}
        inputs = {k: v for k, v in rest.items() if k.split(".")[0] in INPUT_SECTIONS}
        extra = {k: rest.pop(k) for k in list(rest) if k in EXTRA_FIELDS}
        spreader = {k: v for k, v in rest.items() if k not in inputs}
        return cls(spreader=spreader, inputs=inputs, extra=extra, **own)


# config sections a run records as `section.key`
INPUT_SECTIONS = ("contact", "material", "domain", "spreading")
# measured by LAMMPS about the spreader: how far it travelled (m), where it
# stood after its pass (y, m: the blade's centre of mass; the roller's axis,
# from its contacts, NaN with none) and how far it moved meanwhile (m); and
# of the active window (powderbed.dem.window): the hits on frozen bodies and
# the mean share of spheres frozen (0 and 0.0 without it)
EXTRA_FIELDS = (
    "spreader_travel",
    "spreader_held_y",
    "spreader_hold_drift",
    "frozen_hits",
    "frozen_fraction",
)


@dataclass(frozen=True)
class ShearSummary(LoopCost):
    """A shear-flow run of the jamming study (`run.json` beside its stress)."""

    phi: float
    shear_rate: float  # 1/s
    n_rods: int
    box: float  # m, the compressed cube's side
    volume_solid: float  # m3
    d_eqv: float  # m
    timestep: float
    compression_steps: int
    shear_steps: int
    sample_every: int
    strain: float
    resumed_from_step: int | None
