"""Fidelity levels: one key sets every knob that costs run time.

`fidelity: quick | standard | paper` picks a level of config/fidelity.yaml,
which gives each knob (a dotted key such as `contact.timestep_fraction`) its
value. A knob written in its own section of the config wins over the level,
so any single knob can still be set by hand. Every knob has the range the stability tests cover
(tests/test_stability.py and the scenes of the other tests); a value outside
it is refused, naming the key and the range.
"""

import copy
from pathlib import Path

import yaml

from powderbed.dem.contact import MAX_TIMESTEP_FRACTION

# the pipeline runs from its clone: the levels sit in its config/ folder
LEVELS_FILE = Path(__file__).resolve().parents[2] / "config" / "fidelity.yaml"

# knob -> (lowest, highest) value the stability tests cover
KNOB_RANGES = {
    # energy bounded in an undamped gas at the edge (tests/test_stability.py)
    "contact.timestep_fraction": (1e-3, MAX_TIMESTEP_FRACTION),
    # [D]: the narrowest periodic width a test spreads (grain scenes); the paper's is 24.6
    "domain.width": (4.0, 50.0),
    # [D]: the shortest poured bed of a test; the paper's is 400
    "domain.bed_length": (8.0, 800.0),
    # [D]: the Voronoi measurement box along the bed (lower and upper end), and
    # how far below the mean surface its top lies (its bottom is the wall)
    "analysis.box.y": (0.0, 800.0),
    "analysis.box.depth_below_surface": (0.0, 3.0),
    # [D]: blade spheres (the coarsest and the finest blade a test builds)
    "blade.sphere_diameter": (0.5, 2.0),
    "blade.sphere_spacing": (0.25, 1.0),
    # J: mean kinetic energy per body below which a bed counts as settled
    "bed.ke_per_body": (1e-16, 1e-12),
    # S_F of the grains' multi-sphere approximation: 1 is the finest (hundreds of spheres)
    "grains.smoothing": (1.0, 10.0),
    # rods per side of the shear study's lattice (27 to 27,000 rods)
    "shear.lattice": (3, 30),
}


class FidelityError(ValueError):
    """An unknown level or a knob outside its covered range; names the key."""


def knob_value(config: dict, dotted: str):
    """The value at a dotted key, None where the config has none."""
    node = config
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def set_knob(config: dict, dotted: str, value) -> None:
    *parents, last = dotted.split(".")
    node = config
    for part in parents:
        if not isinstance(node.get(part), dict):
            node[part] = {}
        node = node[part]
    node[last] = copy.deepcopy(value)


def fidelity_levels(path: Path = LEVELS_FILE) -> dict:
    """The levels, each checked to name knobs only."""
    levels = yaml.safe_load(Path(path).read_text())
    for name, knobs in levels.items():
        unknown = sorted(set(knobs) - set(KNOB_RANGES))
        if unknown:
            raise FidelityError(
                f"{path}: level {name} sets {unknown}, which are not knobs "
                f"(known: {sorted(KNOB_RANGES)})"
            )
    return levels


def resolve_fidelity(config: dict, levels_file: Path = LEVELS_FILE) -> dict:
    """Fill every knob the config does not set from its fidelity level (in
    place, and returned); refuse an unknown level."""
    levels = fidelity_levels(levels_file)
    level = config.get("fidelity")
    if level not in levels:
        raise FidelityError(
            f"fidelity = {level!r} is not a level of {levels_file.name}: expected one of "
            f"{sorted(levels)}"
        )
    for knob, value in levels[level].items():
        if knob_value(config, knob) is None:
            set_knob(config, knob, value)
    return config


def check_knob(key: str, knob: str, value) -> None:
    """Refuse a value of `knob` (a list: each of its entries), given at
    config key `key`, outside the range the stability tests cover."""
    lo, hi = KNOB_RANGES[knob]
    if not all(lo <= v <= hi for v in (value if isinstance(value, list) else [value])):
        raise FidelityError(
            f"{key} = {value} is outside the range the stability tests cover, [{lo:g}, {hi:g}]"
        )


def check_knob_ranges(config: dict) -> None:
    """Refuse a knob outside the range the stability tests cover."""
    for knob in KNOB_RANGES:
        value = knob_value(config, knob)
        if value is not None:  # the schema says what is missing
            check_knob(knob, knob, value)


def _merge(base: dict, update: dict) -> dict:
    """Snakemake's merge of config files: dicts key by key, anything else replaced."""
    for key, value in update.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            _merge(base[key], value)
        else:
            base[key] = copy.deepcopy(value)
    return base


def load_config(*paths: Path | str) -> dict:
    """The config Snakemake builds from these files, merged in order, with
    its fidelity level applied."""
    config: dict = {}
    for path in paths:
        _merge(config, yaml.safe_load(Path(path).read_text()) or {})
    return resolve_fidelity(config)
