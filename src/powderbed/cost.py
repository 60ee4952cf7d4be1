"""The cost model: core-hours of every run of a config (the paper's), predicted
from the throughput measured in a finished run of another (the default).

A run costs atoms x steps / (atom-steps per core-second), the throughput of
its kind (bed, blade run, roller run of each mix; shear-flow run) measured in the
finished run. Atoms and steps of a predicted run come from its config the way
the pipeline makes them: a bed's bodies from its thickness (spheres per body
and mean body volume as measured for that mix), a spreading run's steps from
the spreader's travel over the bed at V (the blade's spheres added to its
atoms), a shear run's from its strain, compression and timestep. A bed's
settling steps are taken as measured (the same drop height in D).

With the active window (config `active_window`), a spreading run leaves its
frozen bodies out of the integration. `window_bound` says how much that can
save at most on a config's runs: nothing ahead of the spreader freezes (the
bed ahead slides on the smooth floor: `active_window.ahead`), so at best the
layer the spreader leaves freezes as it is laid, and a frozen sphere costs
nothing. The layer's share of the bed's spheres is measured in the finished
run (`layer_shares`); what the window freezes in practice is below that
(benchmarks/bench_active_window.py, docs/performance.md).
"""

import functools
import math

import numpy as np
import pandas as pd

from powderbed import catalogue
from powderbed.claims import claim_runs
from powderbed.config import (
    blade_runs,
    grain_study_blade,
    scene,
    shear_templates,
    shear_timestep_of,
    straight_edge,
)
from powderbed.dem.packing import bodies_for_thickness
from powderbed.dem.shear import lattice_assembly
from powderbed.dem.spreading import Pass, Spreader
from powderbed.scene_study import (
    bed_scene,
    study_blade_runs,
    study_blade_settings,
    study_mixes,
    study_of,
    study_scene,
)
from powderbed.spreaders.blade import BladeProfile, SuperEllipseBlade, blade_spheres
from powderbed.spreaders.roller import Roller


def throughputs(spreading: pd.DataFrame, flow_curves: pd.DataFrame, beds: dict) -> dict:
    """Atom-steps per core-second of each kind of run, summed over the
    finished runs of that kind (total atom-steps over total core-seconds)."""

    def rate(atom_steps, core_seconds) -> float:
        return float(np.sum(atom_steps) / np.sum(core_seconds))

    out = {}
    # a blade's atoms are cheaper than a particle's (moved, never integrated,
    # no contacts among themselves): blade and roller runs are kinds apart
    for (mix, spreader), group in spreading.groupby(["mix", "spreader"]):
        out[f"spread_{mix}_{spreader}"] = rate(
            group["atoms"] * group["steps"], group["wall_seconds"] * group["ranks"]
        )
    for mix, summaries in beds.items():
        out[f"bed_{mix}"] = rate(
            [b["atoms"] * b["steps"] for b in summaries],
            [b["wall_seconds"] * b["ranks"] for b in summaries],
        )
    out["shear"] = rate(
        flow_curves["atoms"] * flow_curves["steps"],
        flow_curves["wall_seconds"] * flow_curves["ranks"],
    )
    return out


def _bed(config: dict, s: dict, measured_bed: dict) -> dict:
    """Atoms and steps of a bed of scene `s` (powderbed.config.scene's sections)."""
    n_bodies = bodies_for_thickness(
        s["bed"]["thickness"],
        s["domain"]["width"],
        s["domain"]["bed_length"],
        s["bed"]["packing_guess"],
        measured_bed["mean_body_volume"] / config["material"]["sphere_diameter"] ** 3,
    )
    # the rough base's spheres are among a bed's atoms, and in proportion to
    # its bodies, since both scale with the floor's area
    spheres_per_body = measured_bed["atoms"] / measured_bed["n_bodies"]
    return {"atoms": int(round(n_bodies * spheres_per_body)), "steps": measured_bed["steps"]}


def _spreader_steps(
    config: dict, s: dict, spreader: Spreader, timestep: float
) -> tuple[float, float]:
    """Steps of the spreader's pass over a bed of scene `s` (its rear taken at
    y = 0), and of the settle after it."""
    travel = Pass.from_config(s["spreading"], s["domain"], config["material"]["sphere_diameter"])
    duration = (spreader.end_y(travel) - spreader.start_y(0.0, travel)) / spreader.velocity
    return duration / timestep, travel.settle / timestep


def _blade(config: dict, s: dict, row: dict, settings: dict | None = None) -> SuperEllipseBlade:
    """The blade of `row` (n_s, a_s, b_s, V) in scene `s`, of `config`'s
    `blade` settings or `settings`."""
    return SuperEllipseBlade.from_config(
        row,
        config["blade"] if settings is None else settings,
        s["spreading"]["gap"],
        s["domain"],
        config["material"]["sphere_diameter"],
    )


class _Runs:
    """The rows of a prediction: one per run, named by the folder its rule
    writes (powderbed.catalogue), its core-hours from the throughput of its
    kind."""

    def __init__(self, rates: dict):
        self.rates = rates
        self.rows = []

    def add(
        self,
        kind: str,
        mix: str | None,
        rule: str,
        folder: str,
        atoms: int,
        steps: float,
        rate_key: str,
        settle_steps: float = 0.0,
    ) -> None:
        core_seconds = atoms * steps / self.rates[rate_key]
        self.rows.append(
            {
                "kind": kind,
                "mix": mix,
                "run": catalogue.relative(rule, folder),
                "rule": rule,
                "folder": folder,
                "atoms": int(atoms),
                "steps": int(math.ceil(steps)),
                "settle_steps": int(math.ceil(settle_steps)),
                "atom_steps_per_core_second": self.rates[rate_key],
                "core_hours": core_seconds / 3600.0,
            }
        )

    def add_spread(
        self,
        config: dict,
        s: dict,
        mix: str,
        where: str,
        base: str,
        bed: dict,
        spreader: Spreader,
        dt: float,
    ) -> None:
        """A spreading run of the main job or a study (`where`, a key of
        catalogue.SPREADING_RULES) below the folder `base`."""
        pass_steps, settle_steps = _spreader_steps(config, s, spreader, dt)
        self.add(
            f"spread_{spreader.kind}",
            mix,
            catalogue.SPREADING_RULES[where][spreader.kind],
            f"{base}/{spreader.run_name()}",
            bed["atoms"] + _atoms(spreader),
            pass_steps + settle_steps,
            f"spread_{mix}_{spreader.kind}",
            settle_steps,
        )

    def table(self) -> pd.DataFrame:
        return pd.DataFrame(self.rows)


@functools.cache
def _blade_atoms(profile: BladeProfile, width: float, diameter: float, spacing: float) -> int:
    return len(blade_spheres(profile, width, diameter, spacing).positions)


def _atoms(spreader: Spreader) -> int:
    """A spreader's atoms, a blade's counted once per shape: the cost model
    asks for the same blade on every bed and at every V, and each count
    builds its lattice (4 of the cost model's 5 s on the test config)."""
    if isinstance(spreader, SuperEllipseBlade):
        return _blade_atoms(
            spreader.profile, spreader.width, spreader.sphere_diameter, spreader.sphere_spacing
        )
    return spreader.atom_count()


def predicted_runs(config: dict, measured_beds: dict, rates: dict) -> pd.DataFrame:
    """One row per run of `config`'s main job (`snakemake all`): kind, mix,
    run (its folder below its kind's: rods/seed1/blade/...), rule, folder
    (powderbed.catalogue), atoms, steps, core-hours."""
    runs = _Runs(rates)
    d = config["material"]["sphere_diameter"]
    seeds = {"rods": config["bed"]["seeds"], "grains": config["grain_study"]["seeds"]}
    scenes = {mix: scene(config, mix) for mix in seeds}
    beds = {mix: _bed(config, scenes[mix], measured_beds[mix][0]) for mix in seeds}
    for mix, mix_seeds in seeds.items():
        for seed in mix_seeds:
            runs.add(
                "bed",
                mix,
                "rainfall_bed",
                catalogue.folder("rainfall_bed", mix=mix, seed=seed),
                beds[mix]["atoms"],
                beds[mix]["steps"],
                f"bed_{mix}",
            )
    dt = {mix: measured_beds[mix][0]["timestep"] for mix in seeds}

    def add_spread(mix: str, seed: int, spreader: Spreader) -> None:
        base = catalogue.MAIN_SPREADING.format(mix=mix, seed=seed)
        runs.add_spread(config, scenes[mix], mix, "main", base, beds[mix], spreader, dt[mix])

    for seed in seeds["rods"]:
        for r in blade_runs(config).itertuples(index=False):
            add_spread("rods", seed, _blade(config, scenes["rods"], r._asdict()))
    blade = grain_study_blade(config)
    study = config["grain_study"]
    for seed in seeds["grains"]:
        for v in study["velocities"]:
            v = float(v)
            grain_blade = _blade(config, scenes["grains"], {**blade, "velocity": v})
            add_spread("grains", seed, grain_blade)
            roller = Roller.from_config(v, config["roller"], study["spreading"]["gap"], d)
            add_spread("grains", seed, roller)

    templates, fractions = shear_templates(config)
    shear = config["shear"]
    dt_shear = shear_timestep_of(config)
    lattice = lattice_assembly(
        templates, fractions, shear["lattice"], 0.0, np.random.default_rng(0)
    )
    for phi in shear["volume_fractions"]:
        compression = math.log(lattice.box / (lattice.volume_solid / phi) ** (1.0 / 3.0))
        for rate in shear["shear_rates"]:
            steps = (shear["strain"] + compression) / (rate * dt_shear)
            runs.add(
                "shear_flow",
                None,
                "shear_flow",
                catalogue.folder("shear_flow", phi=float(phi), rate=float(rate)),
                len(lattice.positions),
                steps,
                "shear",
            )
    return runs.table()


def predicted_study_runs(config: dict, measured_beds: dict, rates: dict) -> pd.DataFrame:
    """One row per run of `config`'s scene studies (`snakemake scene_study`),
    as `predicted_runs`' rows, each run named by its folder under
    results/scene_study/: for each mix studied (the rods; the grains where
    the config has `scene_study.grains`), a bed of each length, scene that
    pours its own (powderbed.scene_study.bed_scene) and seed, and every
    spreader of the mix's study on each length, scene and seed (the rods'
    blades; the grain study's blade and the roller). A mix's beds' and
    runs' throughputs are the main job's, whatever the length and scene."""
    runs = _Runs(rates)
    d = config["material"]["sphere_diameter"]
    for mix in study_mixes(config):
        study = study_of(config, mix)
        measured = measured_beds[mix][0]
        blades = study_blade_runs(config, mix).to_dict("records")
        settings = study_blade_settings(config, mix)
        for length in study["lengths"]:
            for name in study["scenes"]:
                s = study_scene(config, float(length), name, mix=mix)
                bed = _bed(config, s, measured)
                pours = bed_scene(config, float(length), name, mix) == name
                for seed in study["seeds"]:
                    bed_folder = catalogue.folder(
                        "scene_study_bed", mix=mix, length=float(length), scene=name, seed=seed
                    )
                    if pours:
                        runs.add(
                            "bed",
                            mix,
                            "scene_study_bed",
                            bed_folder,
                            bed["atoms"],
                            bed["steps"],
                            f"bed_{mix}",
                        )
                    spreaders = [_blade(config, s, row, settings) for row in blades]
                    if mix == "grains":
                        gap = s["spreading"]["gap"]
                        spreaders += [
                            Roller.from_config(float(v), config["roller"], gap, d)
                            for v in study["velocities"]
                        ]
                    for spreader in spreaders:
                        runs.add_spread(
                            config, s, mix, "study", bed_folder, bed, spreader, measured["timestep"]
                        )
    return runs.table()


def predicted_claim_runs(config: dict, measured_beds: dict, rates: dict) -> pd.DataFrame:
    """One row per run of `snakemake paper_claims`, as `predicted_study_runs`'
    rows and named alike: a bed of each of its seeds in its scene at the
    default's bed length (unless its scene spreads another's pours) and
    every blade of its claims on each, with the claims' further seeds
    (powderbed.claims.claim_runs; the scene study's runs where the two share
    a folder)."""
    runs = _Runs(rates)
    claims = config["paper_claims"]
    length, name = float(config["domain"]["bed_length"]), claims["scene"]
    s = study_scene(config, length, name)
    measured = measured_beds["rods"][0]
    bed = _bed(config, s, measured)
    for seed, blades in claim_runs(claims, straight_edge(config)).groupby("seed", sort=False):
        bed_folder = catalogue.folder(
            "scene_study_bed", mix="rods", length=length, scene=name, seed=seed
        )
        if bed_scene(config, length, name) == name:
            runs.add(
                "bed", "rods", "scene_study_bed", bed_folder, bed["atoms"], bed["steps"], "bed_rods"
            )
        for row in blades.drop(columns="seed").to_dict("records"):
            blade = _blade(config, s, row, config["blade"])
            runs.add_spread(config, s, "rods", "study", bed_folder, bed, blade, measured["timestep"])
    return runs.table()


def layer_shares(spreading: pd.DataFrame, beds: dict, config: dict) -> dict[str, float]:
    """Per mix, the share of its bed's spheres in the layer a spreader leaves:
    the layer's solid height (mean over the finished runs of the mix) over
    the poured bed's (its bodies' volume over the bed's area)."""
    out = {}
    for mix, runs in spreading.groupby("mix"):
        bed = beds[mix][0]
        domain = scene(config, mix)["domain"]
        area = domain["width"] * domain["bed_length"] * config["material"]["sphere_diameter"] ** 2
        out[mix] = float(
            runs["layer_solid_height"].mean() * area / (bed["n_bodies"] * bed["mean_body_volume"])
        )
    return out


def window_bound(runs: pd.DataFrame, shares: dict[str, float]) -> pd.Series:
    """The fewest core-hours each of `predicted_runs`' runs could take with
    the active window: a spreading run's layer (its mix's share of the
    spheres) frozen as the spreader lays it, so over the pass half of it on
    average and during the settle all of it, at no cost; other runs as they are."""
    spread = runs["kind"].str.startswith("spread_")
    share = runs["mix"].map(shares).where(spread, 0.0)
    passing = runs["steps"] - runs["settle_steps"]
    frozen = share * (0.5 * passing + runs["settle_steps"]) / runs["steps"]
    return runs["core_hours"] * (1.0 - frozen)


# a DEM job's walltime request: its predicted core-hours over its ranks, times
# this (parallel efficiency below one, the 15 % between runs, a slower node),
# and never under RUNTIME_FLOOR minutes
RUNTIME_SAFETY = 2.0
RUNTIME_FLOOR = 10


def predicted_core_minutes(config: dict, measured: dict) -> dict[str, float]:
    """Core-minutes of every run of `config`, its main job's, its scene
    study's and its paper claims', by its results folder (the catalogue's),
    from `measured` (a finished run's `throughputs.json`: rates and beds; a
    config without the optional sections has only its main job's)."""
    beds, rates = measured["beds"], measured["rates"]
    tables = [predicted_runs(config, beds, rates)]
    if config.get("scene_study"):
        tables.append(predicted_study_runs(config, beds, rates))
    if config.get("paper_claims"):
        tables.append(predicted_claim_runs(config, beds, rates))
    return {
        folder: 60.0 * hours
        for table in tables
        for folder, hours in zip(table["folder"], table["core_hours"])
    }


def walltime_minutes(core_minutes: float, ranks: int) -> int:
    """The walltime to request for a run of `core_minutes` on `ranks`."""
    return max(RUNTIME_FLOOR, math.ceil(RUNTIME_SAFETY * core_minutes / ranks))
