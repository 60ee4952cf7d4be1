"""The config a run uses, from the one Snakemake merged: the one function the
Snakefile calls before any rule is read, and the tests call in-process."""

from pathlib import Path

from powderbed.catalogue import TOP_FOLDERS
from powderbed.config import ConfigError, check_config, validate_schema
from powderbed.fidelity import LEVELS_NAME, drop_unset, knob_value, read_yaml, resolve_fidelity

# keys renamed so that one thing has one name (the grain study's scene keys
# are the rod scene's; the scene study's section is named as its target and
# its config file; a study's frames are `snapshots`, as the main job's):
# a config that still sets the old one is refused naming the new one, rather
# than the schema's bare "additional property"
RENAMED = {
    "grain_study.bed_thickness": "grain_study.bed.thickness",
    "grain_study.gap": "grain_study.spreading.gap",
    "grain_study.settle_time": "grain_study.spreading.settle_time",
    "grain_study.analysis_y": "grain_study.analysis.box.y",
    "grain_study.depth_below_surface": "grain_study.analysis.box.depth_below_surface",
    "finite_size": "scene_study",
    "scene_study.frames": "scene_study.snapshots",
    "scene_study.floors": "scene_study.scenes",
    "scene_study.reference_floor": "scene_study.reference_scene",
    "scene_study.grains.floors": "scene_study.grains.scenes",
    "paper_claims.floor": "paper_claims.scene",
}

# keys that set nothing any more, and why
REMOVED = {
    "grains.mc_seed": "Table 2's inertia reference is the mesh's exact inertia, not Monte Carlo",
}


def refuse_renamed(config: dict) -> None:
    """Refuse a key of RENAMED, naming the key that replaced it, and one of
    REMOVED, saying why it went."""
    given = [key for key in [*RENAMED, *REMOVED] if knob_value(config, key) is not None]
    if given:
        raise ConfigError(
            "; ".join(
                f"{key} is now {RENAMED[key]}" if key in RENAMED else f"{key} is gone: {REMOVED[key]}"
                for key in given
            )
            + ": rename or remove it in the config (config/README.md lists every key)"
        )


# the default config's results root; an overlay's own is below it
RESULTS = "results"


def results_root(config: dict, overlays: list[Path | str]) -> None:
    """Give the config its results root (`results`), in place, unless it sets
    one: `results` for the default config alone, `results/NAME` for one with
    overlays, NAME their files' names (`--configfile config/paper.yaml`:
    results/paper), so that two configs never write one run's folder, nor
    resume or discard each other's checkpoints. An overlay whose runs are
    the default's own (config/scene_study.yaml) says `results: results`.
    A root below the default's must not be named as one of its folders."""
    if "results" not in config:
        names = "+".join(Path(p).stem for p in overlays)
        config["results"] = f"{RESULTS}/{names}" if names else RESULTS
    root = Path(str(config["results"]))
    if root.parent == Path(RESULTS) and root.name in TOP_FOLDERS:
        raise ConfigError(
            f"results = {root}: the default config's results/{root.name} holds its own "
            f"runs; name the config's results root otherwise (a `results` key), "
            f"not one of {sorted(TOP_FOLDERS)}"
        )


def prepare_config(
    config: dict, levels_file: Path | str, overlays: list[Path | str] = ()
) -> dict:
    """Turn the merged raw config into the checked one, in place (and return
    it): drop the keys an overlay set to null (refusing a null on a key the
    schema does not mark removable), refuse a renamed key (RENAMED), give it
    its results root (`results_root`, from the `overlays` merged over the
    default), fill the knobs of its fidelity level from `levels_file`,
    validate it against the schema, then check what spans several keys
    (powderbed.config.check_config). Each failure names the key."""
    drop_unset(config)
    refuse_renamed(config)
    results_root(config, overlays)
    resolve_fidelity(config, levels_file)
    validate_schema(config)
    check_config(config)
    return config


def load_config(*paths: Path | str, levels: Path | str | None = None) -> dict:
    """The config a run uses, from these files merged in order as Snakemake
    merges its config files (`snakemake.utils.update_config`: dicts key by
    key, anything else replaced), then prepared (`prepare_config`: an
    overlay's nulls, the results root of the files after the first, the
    fidelity level of `levels`, by default the fidelity.yaml beside the first
    file, the schema and the checks)."""
    from snakemake.utils import update_config

    config: dict = {}
    for path in paths:
        update_config(config, read_yaml(path) or {})
    return prepare_config(config, levels or Path(paths[0]).parent / LEVELS_NAME, paths[1:])
