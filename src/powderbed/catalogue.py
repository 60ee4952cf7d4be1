"""The run catalogue: the results folder of every rule that runs LAMMPS, as a
pattern of the rule's wildcards below the config's results root (its
`results` key: `results` for the default config), in one place.

The rules name their outputs by it (workflow/rules/*.smk) and the cost model
names each run it predicts by it (`powderbed.cost`), so a DEM job's walltime
under a cluster profile is looked up under the folder its own rule writes
(`predicted_runtime` in workflow/rules/common.smk) instead of falling back
to the rule's default when one of the two is renamed; the scene study's
record (`powderbed.record`: its runs' folder; `benchmarks/study_cost.py`:
each recorded run's) finds runs by it too. A spreading run's last part is its spreader's `run_name()`,
formatted from powderbed.spreaders.names (tested).
"""

# a spreading run's folder below its bed's, by spreader
from powderbed.spreaders.names import RUN_NAMES

# where the spreading runs on a bed live: the main job keeps its beds apart
# (beds/), a study's runs are below their bed
MAIN_SPREADING = "spreading/{mix}/seed{seed}"
STUDY_BED = "scene_study/{mix}/L{length}/{scene}/seed{seed}"
TRADEOFF_BED = "tradeoff/{setting}/seed{seed}"

# every DEM rule's run folder
FOLDERS = {
    "rainfall_bed": "beds/{mix}/seed{seed}",
    "spread_blade": f"{MAIN_SPREADING}/{RUN_NAMES['blade']}",
    "spread_roller": f"{MAIN_SPREADING}/{RUN_NAMES['roller']}",
    "shear_flow": "shear/phi~{phi}/rate~{rate}",
    "scene_study_bed": STUDY_BED,
    "scene_study_spread": f"{STUDY_BED}/{RUN_NAMES['blade']}",
    "scene_study_roll": f"{STUDY_BED}/{RUN_NAMES['roller']}",
    "tradeoff_bed": TRADEOFF_BED,
    "tradeoff_spread": f"{TRADEOFF_BED}/run",
}

# the folders at the top of a results root: a config's root below the
# default's (results/NAME, powderbed.prepare.results_root) is named otherwise
TOP_FOLDERS = {pattern.split("/", 1)[0] for pattern in FOLDERS.values()} | {
    "benchmarks",
    "figures",
    "grains",
    "logs",
    "tables",
    "templates",
}

# the spreading rule of each spreader kind, in the main job and in a study
SPREADING_RULES = {
    "main": {"blade": "spread_blade", "roller": "spread_roller"},
    "study": {"blade": "scene_study_spread", "roller": "scene_study_roll"},
}


def folder(rule: str, **wildcards) -> str:
    """The folder of `rule`'s run with these wildcards, below the results
    root (the numbers given as the rules write them: floats, seeds as
    integers)."""
    return FOLDERS[rule].format(**wildcards)


def below_kind(rule: str) -> str:
    """`rule`'s folder pattern below its kind's parent: how its logs and
    benchmarks are named in the kind's folder of them."""
    return relative(rule, FOLDERS[rule])


def relative(rule: str, run_folder: str) -> str:
    """`run_folder` below its kind's parent (beds/, spreading/,
    scene_study/, ...): how the cost model's table names a run."""
    parent = FOLDERS[rule].split("/{", 1)[0]
    return run_folder.removeprefix(f"{parent}/")
