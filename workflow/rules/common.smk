import functools
import itertools
import json
from pathlib import Path

import numpy as np
import pandas as pd
from snakemake.utils import Paramspace

from powderbed import catalogue
from powderbed.claims import claim_runs, claim_seeds
from powderbed.config import (
    ConfigError,
    blade_runs,
    depth_map_settings,
    grain_study_blade,
    scene,
    straight_edge,
)
from powderbed.cost import predicted_core_minutes, walltime_minutes
from powderbed.prepare import load_config
from powderbed.scene_study import (
    STUDY_KEYS,
    bed_scene,
    reference_scene,
    study_blade_runs,
    study_blade_settings,
    study_mixes,
    study_of,
    study_scene,
)
from powderbed.fingerprint import fingerprint
from powderbed.grains.depth import DEPTH_SUFFIXES
from powderbed.tradeoff import bed_of, run_of, setting_config
from powderbed.tradeoff import settings as tradeoff_settings

# every output of this config lies below its results root (`results`:
# powderbed.prepare.results_root), so that two configs never share a run's
# folder, nor resume or discard each other's checkpoints
RESULTS = config["results"]


def results(path):
    """`path` (a pattern: wildcards stay) below the config's results root."""
    return f"{RESULTS}/{path}"


def as_float(value):
    """Canonical float, so 1 and 1.0 name the same run directory."""
    return float(value)


def code(script):
    """A param: the fingerprint of the package code the rule's script runs,
    so that an edit of that code re-runs the rule (powderbed.fingerprint)."""
    return fingerprint(Path(workflow.basedir) / "workflow" / "scripts" / f"{script}.py")


# DEM rules run LAMMPS as `resources.mpi -n resources.tasks lmp`; a cluster
# profile sets both (workflow/profiles/slurm: srun), locally MPICH's mpiexec
MPI_LAUNCHER = "mpiexec"

ROD_RATIOS = [as_float(a) for a in config["rods"]["aspect_ratios"]]

# what a spreading run uses of `run` (its ranks come from the rule's resources)
RUN_SETTINGS = {k: config["run"][k] for k in ("thermo_interval", "checkpoint_steps")}
# the sweep's and the grain study's runs dump that many frames along the way
SNAPSHOTS = config["run"]["snapshots"]
SPREAD_RUN_SETTINGS = {**RUN_SETTINGS, "snapshots": SNAPSHOTS}


def frames_output(run):
    """A spreading run's frames (a folder) as an output, when the config asks for any."""
    return {"frames": directory(f"{run}/frames")} if SNAPSHOTS else {}


def frames_input(run):
    """A spreading run's frames as the input of its analysis, when it has any:
    the heap's measures (powderbed.analysis.heap) are taken on them."""
    return {"frames": f"{run}/frames"} if SNAPSHOTS else {}


# every row of the sweep table, and the straight edge at each of its V, is one
# blade run on every rod bed
BLADE_RUNS = Paramspace(blade_runs(config).astype(float))

# every (phi, gamma-dot) of the jamming study is one shear-flow run
SHEAR_RUNS = Paramspace(
    pd.DataFrame(
        list(
            itertools.product(
                map(as_float, config["shear"]["volume_fractions"]),
                map(as_float, config["shear"]["shear_rates"]),
            )
        ),
        columns=["phi", "rate"],
    ),
)

# what one shear-flow run uses: the grid's lists would re-run every run whenever
# a point is added
SHEAR_RUN_SETTINGS = {
    k: v
    for k, v in config["shear"].items()
    if k not in ("volume_fractions", "shear_rates")
}


wildcard_constraints:
    ar=r"\d+\.\d+",
    mix=r"rods|grains",
    seed=r"\d+",
    n_s=r"[0-9.eE+-]+|inf",
    a_s=r"[0-9.eE+-]+",
    b_s=r"[0-9.eE+-]+",
    velocity=r"[0-9.eE+-]+",
    length=r"[0-9.eE+-]+",
    scene=r"[A-Za-z0-9_]+",
    phi=r"[0-9.eE+-]+",
    rate=r"[0-9.eE+-]+",
    grain=r"[A-Za-z0-9]+",


def rod_template_files(wildcards=None):
    return expand(results("templates/rod_Ar{ar}.mol"), ar=ROD_RATIOS)


# the main job's beds, every run's folder from the run catalogue
BED = results(catalogue.FOLDERS["rainfall_bed"])
MAIN_SPREADING = results(catalogue.MAIN_SPREADING)

GRAINS = list(config["grains"]["sizes"])
ROD_SEEDS = config["bed"]["seeds"]
GRAIN_SEEDS = config["grain_study"]["seeds"]
GRAIN_BLADE = grain_study_blade(config)
GRAIN_VELOCITIES = [as_float(v) for v in config["grain_study"]["velocities"]]


def bed_inputs(wildcards):
    """Molecule files of a mix; grains also bring the STL each was made from,
    to check the file's mass properties against."""
    if wildcards.mix == "rods":
        return {"templates": rod_template_files(), "stls": []}
    return {
        "templates": expand(results("templates/grain_{grain}.mol"), grain=GRAINS),
        "stls": [grain_stl_path(g) for g in GRAINS],
    }


def bed_fractions(wildcards):
    """Number fractions of the mix: the rod mix, or the grains in equal numbers."""
    if wildcards.mix == "rods":
        return config["rods"]["fractions"]
    return [1.0 / len(GRAINS)] * len(GRAINS)


def active_window(analysis_of):
    """A param function: the active window's settings, with the measurement
    box along y [D] (`analysis_of(wildcards)`'s) when a run may end early;
    no box otherwise, so a changed box re-runs no spreading run."""
    window = config["active_window"]
    if not (window["enabled"] and window["early_end"]):
        return window
    return lambda w: {**window, "box_y": analysis_of(w)["box"]["y"]}


def scene_of(key):
    """A param function: one part of the scene of the run's mix and seed."""
    return lambda wildcards: scene(
        config, wildcards.mix, getattr(wildcards, "seed", None)
    )[key]


def spreading_metrics():
    """Every run of the rod sweep and of the grain study."""
    rods = [
        results(catalogue.folder("spread_blade", mix="rods", seed=seed, **row))
        for seed in ROD_SEEDS
        for row in BLADE_RUNS.dataframe.to_dict("records")
    ]
    grains = [
        run
        for seed in GRAIN_SEEDS
        for velocity in GRAIN_VELOCITIES
        for run in (
            results(
                catalogue.folder(
                    "spread_blade",
                    mix="grains",
                    seed=seed,
                    **GRAIN_BLADE,
                    velocity=velocity,
                )
            ),
            results(
                catalogue.folder(
                    "spread_roller", mix="grains", seed=seed, velocity=velocity
                )
            ),
        )
    ]
    return [f"{run}/metrics.json" for run in rods + grains]


def first_bed_blades(name):
    """The file `name` of each of the sweep's blade runs on the first rod bed."""
    return [
        results(
            f"{catalogue.folder('spread_blade', mix='rods', seed=ROD_SEEDS[0], **row)}/{name}"
        )
        for row in BLADE_RUNS.dataframe.to_dict("records")
    ]


def live_run_folders():
    """The folders of every run (and bed) this config makes, whose
    checkpoints a killed job resumes from; a study's runs by their study's
    folder per setting or scale and seed."""
    folders = [Path(f).parent for f in spreading_metrics()]
    folders += [Path(BED.format(mix="rods", seed=s)) for s in ROD_SEEDS]
    folders += [Path(BED.format(mix="grains", seed=s)) for s in GRAIN_SEEDS]
    folders += [
        Path(results(catalogue.folder("shear_flow", **row)))
        for row in SHEAR_RUNS.dataframe.to_dict("records")
    ]
    if TRADEOFF:
        seeds = TRADEOFF["seeds"]
        folders += [
            Path(TRADEOFF_RUN.format(setting=s, seed=k))
            for s in TRADEOFF_SETTINGS
            for k in seeds
        ]
    if "paper_claims" in config:
        folders += [Path(run) for run in CLAIM_RUNS]
        folders += [
            Path(STUDY_BED.format(**CLAIM_SCENE, seed=k)) for k in claim_seeds(CLAIMS)
        ]
    for mix in STUDY_MIXES:
        study = study_of(config, mix)
        folders += [
            Path(STUDY_BED.format(mix=mix, length=float(x), scene=s, seed=k))
            for x in study["lengths"]
            for s in study["scenes"]
            for k in study["seeds"]
        ]
    return folders


@functools.cache
def _core_minutes(path):
    if not Path(path).exists():
        raise ConfigError(
            f"run.throughputs: {path} does not exist (a finished run's results/tables/throughputs.json)"
        )
    return predicted_core_minutes(config, json.loads(Path(path).read_text()))


def predicted_runtime(rule, fallback):
    """A resource function: the walltime (minutes) of a job of DEM rule
    `rule` on its threads (one per MPI rank), by the cost model from a
    finished run's throughputs (`run.throughputs`), looked up under the
    job's folder in the run catalogue; else, or for a run the model does not
    predict (the tradeoff's), `fallback`."""

    def runtime(wildcards, threads, attempt):
        path = config["run"].get("throughputs")
        if not path:
            return fallback
        run_folder = catalogue.folder(rule, **dict(wildcards.items()))
        core_minutes = _core_minutes(path).get(run_folder)
        return (
            fallback
            if core_minutes is None
            else walltime_minutes(core_minutes, threads)
        )

    return runtime


def snapshots():
    """A picture of every spreading run and of every bed."""
    runs = [f.replace("metrics.json", "snapshot.png") for f in spreading_metrics()]
    if SNAPSHOTS:
        runs += [f.replace("metrics.json", "frames.png") for f in spreading_metrics()]
    beds = [BED.format(mix="rods", seed=s) for s in ROD_SEEDS]
    beds += [BED.format(mix="grains", seed=s) for s in GRAIN_SEEDS]
    return runs + [f"{bed}/bed.png" for bed in beds]


# inputs users bring live beside the Snakefile, whatever --directory says
RESOURCES = Path(workflow.main_snakefile).parent / "resources"

# the overlays whose cost the cost model predicts, each merged over the
# default, and the target it predicts of each: the paper's scale and the
# paper's Fig. 6 grid on the default scene (the main job), and the scene
# study at its full extent (their values are params: an edit of any re-runs
# the prediction; loaded only when the cost model is planned: a plan of
# another target skips their checks)
PREDICTED_TARGETS = {"paper": "all", "grid": "all", "scene_study": "scene_study"}


@functools.cache
def predicted_configs():
    return {
        name: load_config(
            *(
                Path(workflow.main_snakefile).parent / f"config/{f}.yaml"
                for f in ("config", name)
            )
        )
        for name in PREDICTED_TARGETS
    }


def depth_map(grain):
    """A measured height map of the grain in resources/depth/, or None."""
    for suffix in DEPTH_SUFFIXES:
        path = RESOURCES / "depth" / f"{grain}{suffix}"
        if path.exists():
            return path
    return None


def grain_image(wildcards):
    """The grain's height map (resources/depth/) or, else, its SEM image."""
    measured = depth_map(wildcards.grain)
    if measured is not None:
        depth_map_settings(config, wildcards.grain, measured)  # its scale is given
        return str(measured)
    for ext in ("png", "tif", "tiff"):
        path = RESOURCES / "sem" / f"{wildcards.grain}.{ext}"
        if path.exists():
            return str(path)
    raise ValueError(
        f"grains.sizes lists {wildcards.grain} but resources/sem/ holds no "
        f"{wildcards.grain}.png, .tif or .tiff (nor resources/depth/ a height map, nor "
        f"resources/stl/ a {wildcards.grain}.stl)"
    )


def depth_settings(wildcards):
    """The height map's scale, or None for an SEM image."""
    measured = depth_map(wildcards.grain)
    return (
        None
        if measured is None
        else depth_map_settings(config, wildcards.grain, measured)
    )


def grain_stl_path(grain):
    """A user's STL takes the place of the reconstruction."""
    user = RESOURCES / "stl" / f"{grain}.stl"
    return str(user) if user.exists() else results(f"grains/{grain}/grain.stl")


def grain_stl(wildcards):
    return grain_stl_path(wildcards.grain)


# the speed-accuracy trade (workflow/rules/tradeoff.smk), for configs that define it
TRADEOFF = config.get("tradeoff")
TRADEOFF_RUN = results(catalogue.FOLDERS["tradeoff_bed"])
TRADEOFF_SPREAD = results(catalogue.FOLDERS["tradeoff_spread"])
TRADEOFF_SETTINGS = [s.name for s in tradeoff_settings(TRADEOFF)] if TRADEOFF else []


def tradeoff_scene(part):
    """A param function: one section of a setting's config."""
    return lambda w: setting_config(config, w.setting)[part]


def tradeoff_bed(w):
    bed = TRADEOFF_RUN.format(setting=bed_of(TRADEOFF, w.setting), seed=w.seed)
    return {
        "restart": f"{bed}/bed.restart",
        "rigid": f"{bed}/bed.restart.rigid",
        "bed_dump": f"{bed}/bed.dump",
        "bed": f"{bed}/bed.json",
    }


def tradeoff_spread(w):
    """The run a setting's analysis measures, and the bed that run spread
    (for the floor slip: a blade knob's run spreads the reference's bed)."""
    run_setting = run_of(TRADEOFF, w.setting)
    run = TRADEOFF_SPREAD.format(setting=run_setting, seed=w.seed)
    bed = TRADEOFF_RUN.format(setting=bed_of(TRADEOFF, run_setting), seed=w.seed)
    return {
        "dump": f"{run}/final.dump",
        "summary": f"{run}/run.json",
        "bed": f"{bed}/bed.dump",
    }


# the scene study (workflow/rules/scene_study.smk), for configs that define
# it: the rod sweep's scripts on beds of each of `scene_study.lengths` and
# `scene_study.scenes`, and the grain study's on its `grains` section's
STUDY_BED = results(catalogue.FOLDERS["scene_study_bed"])
STUDY_BLADE = results(catalogue.FOLDERS["scene_study_spread"])
STUDY_ROLLER = results(catalogue.FOLDERS["scene_study_roll"])
STUDY_MIXES = study_mixes(config)
# each mix's blade runs on a bed of the study
STUDY_BLADES = {mix: Paramspace(study_blade_runs(config, mix)) for mix in STUDY_MIXES}
# a table's name (results/tables/{name}.csv, ...) and the mix it sums up
STUDY_TABLES = {"scene_study_rods": "rods", "scene_study_grains": "grains"}
# what a study's spreading run uses of `run`: it always dumps frames (the heap's
# measures), `scene_study.snapshots` of them
if "scene_study" in config:
    STUDY_RUN_SETTINGS = {
        **RUN_SETTINGS,
        "snapshots": config["scene_study"]["snapshots"],
    }


# the paper's claims (workflow/rules/claims.smk), for configs that define
# them: their blades on the scene study's beds of the default's bed length
if "paper_claims" in config:
    CLAIMS = config["paper_claims"]
    CLAIM_SCENE = dict(
        mix="rods",
        length=float(config["domain"]["bed_length"]),
        scene=CLAIMS["scene"],
    )
    CLAIM_RUNS = [
        results(catalogue.folder("scene_study_spread", **CLAIM_SCENE, **run))
        for run in claim_runs(CLAIMS, straight_edge(config)).to_dict("records")
    ]
    CLAIM_METRICS = [f"{run}/metrics.json" for run in CLAIM_RUNS]
    CLAIM_BOX_LENGTH = float(
        np.diff(
            study_scene(config, CLAIM_SCENE["length"], CLAIMS["scene"])["analysis"][
                "box"
            ]["y"]
        )[0]
    )


def scene_study_metrics(mix):
    """Every run of the study of `mix`: its blades, and for the grains the
    roller, on every length, scene and seed."""
    study = study_of(config, mix)
    scenes = dict(
        mix=mix,
        length=[float(x) for x in study["lengths"]],
        scene=list(study["scenes"]),
        seed=study["seeds"],
    )
    runs = expand(
        f"{STUDY_BED}/blade/{{params}}/metrics.json",
        **scenes,
        params=STUDY_BLADES[mix].instance_patterns,
    )
    if mix == "grains":
        velocities = [float(v) for v in study["velocities"]]
        runs += expand(f"{STUDY_ROLLER}/metrics.json", **scenes, velocity=velocities)
    return runs


def study_outputs(name):
    """The tables and figure of the study `name` (STUDY_TABLES)."""
    return [
        results(f"tables/{name}.csv"),
        results(f"tables/{name}_vs_reference.csv"),
        results(f"tables/{name}_decision.csv"),
        results(f"figures/{name}.png"),
    ]


def study_bed_file(name):
    """An input function: the file `name` of the bed a run of the study
    spreads, its scene's or the first scene's with the same bed (bed_scene)."""
    return lambda w: f"{STUDY_BED}/{name}".format(
        mix=w.mix,
        length=w.length,
        scene=bed_scene(config, float(w.length), w.scene, w.mix),
        seed=w.seed,
    )


def scene_study_scene(part):
    """A param function: one section of the scene of a run's length and study scene."""
    return lambda w: study_scene(config, float(w.length), w.scene, int(w.seed), w.mix)[
        part
    ]
