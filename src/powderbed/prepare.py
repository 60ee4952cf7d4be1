"""The config a run uses, from the one Snakemake merged: the one function the
Snakefile calls before any rule is read, and the tests call in-process."""

from pathlib import Path

from powderbed.config import check_config
from powderbed.fidelity import SCHEMA, drop_unset, resolve_fidelity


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
