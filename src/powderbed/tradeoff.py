"""The speed-accuracy trade, measured.

One reference spreading case (`tradeoff.case`) is run with every fidelity knob
at the most accurate value this machine allows (`tradeoff.reference`), then
with each knob alone at cheaper values (`tradeoff.cheaper`), on the same
replicate seeds. Per setting: the cost (wall time and atom-steps of its bed
and its run) as a ratio to the reference's, measured in the same run, and the
change of phi_s and epsilon against the reference with its noise, the
standard error of the difference of the two means over the seeds; a change
within twice that is marked as noise. The MSA knob (S_F) is measured on one
grain without DEM: spheres per grain (the cost of a DEM run grows with them)
against the volume and inertia errors of the spheres' union.
"""

import copy
from dataclasses import dataclass

import numpy as np
import pandas as pd

from powderbed.analysis.sweep import mean_interval, missing_beds
from powderbed.fidelity import FidelityError, check_knob, set_knob

REFERENCE = "reference"
# a knob of these changes the bed (poured anew), only the blade, or only the analysis
BED_KNOBS = ("contact.timestep_fraction", "domain.width", "domain.bed_length", "bed.ke_per_body")
BLADE_KNOBS = ("blade.sphere_diameter", "blade.sphere_spacing")
ANALYSIS_KNOBS = ("analysis.box.y", "analysis.box.depth_below_surface")
MEASURED_KNOBS = BED_KNOBS + BLADE_KNOBS + ANALYSIS_KNOBS
# a change beyond this many standard errors of the difference is not noise
NOISE_SIGMAS = 2.0


@dataclass(frozen=True)
class Setting:
    """The reference, or one knob at one cheaper value."""

    name: str
    knob: str | None
    value: object


def _label(value) -> str:
    values = value if isinstance(value, list) else [value]
    return "_".join(f"{float(v):g}" for v in values)


def settings(tradeoff: dict) -> list[Setting]:
    """The reference first, then each knob's cheaper values in config order."""
    out = [Setting(REFERENCE, None, None)]
    for knob, values in tradeoff["cheaper"].items():
        out += [Setting(f"{knob}~{_label(v)}", knob, v) for v in values]
    return out


def setting(tradeoff: dict, name: str) -> Setting:
    for s in settings(tradeoff):
        if s.name == name:
            return s
    raise ValueError(f"no tradeoff setting {name!r}")


def check_tradeoff(config: dict) -> None:
    """Refuse knobs the target does not measure and values outside the
    covered ranges, naming the key."""
    tradeoff = config["tradeoff"]
    for section in ("reference", "cheaper"):
        for knob, values in tradeoff[section].items():
            if knob not in MEASURED_KNOBS:
                raise FidelityError(
                    f"tradeoff.{section}: {knob} is not a knob the tradeoff target runs "
                    f"(it runs {list(MEASURED_KNOBS)}; grains.smoothing is tradeoff.smoothing)"
                )
            for value in values if section == "cheaper" else [values]:
                check_knob(f"tradeoff.{section}.{knob}", knob, value)
    for s in settings(tradeoff)[1:]:
        if s.knob not in tradeoff["reference"]:
            raise FidelityError(f"tradeoff.cheaper.{s.knob} has no value in tradeoff.reference")


def setting_config(config: dict, name: str) -> dict:
    """The config of one setting: the reference's knobs, then the setting's."""
    tradeoff = config["tradeoff"]
    out = copy.deepcopy(config)
    for knob, value in tradeoff["reference"].items():
        set_knob(out, knob, value)
    s = setting(tradeoff, name)
    if s.knob is not None:
        set_knob(out, s.knob, s.value)
    return out


def bed_of(tradeoff: dict, name: str) -> str:
    """The setting whose bed this setting spreads (its own if it changes it)."""
    return name if setting(tradeoff, name).knob in BED_KNOBS else REFERENCE


def run_of(tradeoff: dict, name: str) -> str:
    """The setting whose run this setting analyses (its own unless only the analysis differs)."""
    return REFERENCE if setting(tradeoff, name).knob in ANALYSIS_KNOBS else name


def tradeoff_table(
    metrics: list[dict], beds: dict[tuple[str, int], dict], tradeoff: dict
) -> pd.DataFrame:
    """One row per setting: its cost over the seeds (bed + run) and the change
    of phi_s and epsilon against the reference, with their noise, over the
    beds each was measured on (`beds_<measure>`; the rest named with why in
    `missing_<measure>`, missing_beds). `metrics`
    are the analysed runs (with `setting` and `seed`), `beds` the bed
    summaries by (bed setting, seed)."""
    runs = pd.DataFrame(metrics)

    def cost(name: str, column: str) -> float:
        """Mean over the seeds of the bed's and the run's cost."""
        mine = runs[runs["setting"] == run_of(tradeoff, name)]
        per_seed = [
            _cost(row)[column] + _cost(beds[(bed_of(tradeoff, name), int(row["seed"]))])[column]
            for _, row in mine.iterrows()
        ]
        return float(np.mean(per_seed))

    reference = runs[runs["setting"] == REFERENCE]
    rows = []
    for s in settings(tradeoff):
        mine = runs[runs["setting"] == s.name]
        row = {
            "setting": s.name,
            "knob": s.knob or REFERENCE,
            "value": _label(s.value) if s.knob else "",
            "n_seeds": len(mine),
            "atoms": float(runs[runs["setting"] == run_of(tradeoff, s.name)]["atoms"].mean()),
        }
        for column in ("core_seconds", "atom_steps"):
            row[column] = cost(s.name, column)
            row[f"{column}_ratio"] = row[column] / cost(REFERENCE, column)
        for quantity in ("phi_s", "epsilon"):
            a, b = mean_interval(mine[quantity]), mean_interval(reference[quantity])
            # one bed has no spread to measure the noise by: it counts none
            noise = float(np.hypot(np.nan_to_num(a["se"]), np.nan_to_num(b["se"])))
            change = a["mean"] - b["mean"]
            row[quantity] = a["mean"]
            row[f"{quantity}_change"] = change
            row[f"{quantity}_noise"] = noise
            row[f"{quantity}_beyond_noise"] = bool(abs(change) > NOISE_SIGMAS * noise)
            row[f"beds_{quantity}"] = a["n"]
            row[f"missing_{quantity}"] = missing_beds(
                mine, quantity, f"the tradeoff setting {s.name}"
            )
        rows.append(row)
    return pd.DataFrame(rows)


def _cost(summary) -> dict:
    """Core-seconds and atom-steps of one LAMMPS run from its summary."""
    return {
        "core_seconds": float(summary["wall_seconds"]) * int(summary["ranks"]),
        "atom_steps": float(summary["atoms"]) * float(summary["steps"]),
    }


def msa_rows(msa: list[dict]) -> pd.DataFrame:
    """The MSA knob's rows: the finest S_F is its reference; a DEM run's cost
    grows with the spheres per body, so their ratio is the cost ratio."""
    table = pd.DataFrame(msa).sort_values("smoothing")
    finest = table.iloc[0]
    return pd.DataFrame(
        {
            "setting": [f"grains.smoothing~{v:g}" for v in table["smoothing"]],
            "knob": "grains.smoothing",
            "value": [f"{v:g}" for v in table["smoothing"]],
            "n_spheres": table["n_spheres"].to_numpy(),
            "sphere_ratio": table["n_spheres"].to_numpy() / finest["n_spheres"],
            "msa_seconds": table["msa_seconds"].to_numpy(),
            "volume_error": table["volume_error"].to_numpy(),
            "inertia_error": table["inertia_error"].to_numpy(),
        }
    )
