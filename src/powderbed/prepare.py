"""The config a run uses, from the one Snakemake merged: the one function the
Snakefile calls before any rule is read, and the tests call in-process."""

from pathlib import Path

from powderbed.config import check_config
from powderbed.fidelity import LEVELS_NAME, SCHEMA, drop_unset, resolve_fidelity


def prepare_config(config: dict, levels_file: Path | str) -> dict:
    """Turn the merged raw config into the checked one, in place (and return
    it): drop the keys an overlay set to null (refusing a null on a key the
    schema does not mark removable), fill the knobs of its fidelity level from
    `levels_file`, validate it against the schema, then check what
    spans several keys (powderbed.config.check_config). Each failure names
    the key."""
    from snakemake.utils import validate

    drop_unset(config)
    resolve_fidelity(config, levels_file)
    validate(config, str(SCHEMA))
    check_config(config)
    return config


def load_config(*paths: Path | str, levels: Path | str | None = None) -> dict:
    """The config a run uses, from these files merged in order as Snakemake
    merges its config files (`snakemake.utils.update_config`: dicts key by
    key, anything else replaced), then prepared (`prepare_config`: an
    overlay's nulls, the fidelity level of `levels`, by default the
    fidelity.yaml beside the first file, the schema and the checks)."""
    import yaml
    from snakemake.utils import update_config

    config: dict = {}
    for path in paths:
        update_config(config, yaml.safe_load(Path(path).read_text()) or {})
    return prepare_config(config, levels or Path(paths[0]).parent / LEVELS_NAME)
