"""Fidelity levels: one key sets every knob that costs run time.

`fidelity: quick | standard | paper` picks a level of a levels file (the
pipeline's is config/fidelity.yaml, beside its config), which gives each knob
(a dotted key such as `contact.timestep_fraction`) its value. A knob written in
its own section of the config wins over the level, so any single knob can
still be set by hand. Every knob has the range the stability tests cover
(tests/test_stability.py and the scenes of the other tests), the `x-covered` of
its key in the schema (config.schema.yaml, beside this module); a value outside
it is refused, naming the key and the range.

A null in a config removes the key (an overlay's way to drop a default's key),
but only where the schema marks the key `x-removable`; any other null is
refused, naming the key, so that an overlay cannot silently drop a default.
"""

import copy
from functools import cache
from pathlib import Path

import yaml

# the config's schema: type, unit, description and (knobs) covered range of every key
SCHEMA = Path(__file__).with_name("config.schema.yaml")

# the levels file's name: load_config finds it beside the first config file
LEVELS_NAME = "fidelity.yaml"


def schema() -> dict:
    """The config schema, a fresh copy for each caller to read or change."""
    return copy.deepcopy(_parsed_schema())


@cache
def schema_validator():
    """A JSON-schema validator of the config schema, made once per process."""
    from jsonschema import Draft202012Validator

    return Draft202012Validator(_parsed_schema())


@cache
def _parsed_schema() -> dict:
    # parsed once per process: the Snakefile reads the schema once per
    # config it prepares
    return read_yaml(SCHEMA)


def read_yaml(path: Path | str):
    """A YAML file's content, parsed by libyaml: the Snakefile reads the
    schema, the levels and the configs at every start, and the pure-Python
    parser is several times slower."""
    return yaml.load(Path(path).read_text(), Loader=yaml.CSafeLoader)


def schema_keys(node: dict, prefix: str = ""):
    """(dotted key, its schema node) of every property below `node`, in the
    schema's order; the rows of an array of objects are `key[i]`."""
    for name, prop in node.get("properties", {}).items():
        key = f"{prefix}{name}"
        yield key, prop
        yield from schema_keys(prop, f"{key}.")
        if isinstance(prop.get("items"), dict) and "properties" in prop["items"]:
            yield from schema_keys(prop["items"], f"{key}[i].")


def _knob_ranges() -> dict[str, tuple]:
    return {
        key: tuple(prop["x-covered"]) for key, prop in schema_keys(schema()) if "x-covered" in prop
    }


# knob -> (lowest, highest) value the stability tests cover (the schema's x-covered)
KNOB_RANGES = _knob_ranges()


def _removable_keys() -> list[str]:
    keys = []
    for key, prop in schema_keys(schema()):
        if prop.get("x-removable"):
            keys.append(key)
        entries = prop.get("additionalProperties")
        if isinstance(entries, dict) and entries.get("x-removable"):
            keys.append(f"{key}.*")
    return keys


# the keys a null may remove, in the schema's order (`map.*`: any entry of the map)
REMOVABLE = _removable_keys()


class FidelityError(ValueError):
    """An unknown level, a knob outside its covered range or a null where the
    schema does not allow one; names the key."""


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


def fidelity_levels(path: Path | str) -> dict:
    """The levels of a levels file, each checked to name knobs only."""
    levels = read_yaml(path)
    for name, knobs in levels.items():
        unknown = sorted(set(knobs) - set(KNOB_RANGES))
        if unknown:
            raise FidelityError(
                f"{path}: level {name} sets {unknown}, which are not knobs "
                f"(known: {sorted(KNOB_RANGES)})"
            )
    return levels


def resolve_fidelity(config: dict, levels_file: Path | str) -> dict:
    """Fill every knob the config does not set from its fidelity level of
    `levels_file` (in place, and returned); refuse an unknown level."""
    levels = fidelity_levels(levels_file)
    level = config.get("fidelity")
    if level not in levels:
        raise FidelityError(
            f"fidelity = {level!r} is not a level of {Path(levels_file).name}: expected one of "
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


def drop_unset(config: dict) -> dict:
    """Remove every key whose value is null (in place, and returned): an
    overlay removes a key of the config it is merged over by setting it to
    null, since a merge can only add and replace. A null on a key the schema
    does not mark removable is refused, naming every such key."""
    refused = _drop_nulls(config, schema(), "")
    if refused:
        raise FidelityError(
            f"{', '.join(f'{key}: null' for key in refused)} would remove the default's value; "
            f"only keys the schema marks removable may be set to null ({', '.join(REMOVABLE)})"
        )
    return config


def _drop_nulls(config: dict, node: dict, prefix: str) -> list[str]:
    """Drop the removable nulls below `config`, whose schema is `node`;
    the dotted keys of the others."""
    refused = []
    for key, value in list(config.items()):
        entry = _entry_schema(node, key)
        if value is None:
            if entry.get("x-removable"):
                del config[key]
            else:
                refused.append(f"{prefix}{key}")
        elif isinstance(value, dict):
            refused += _drop_nulls(value, entry, f"{prefix}{key}.")
    return refused


def _entry_schema(node: dict, key) -> dict:
    """The schema of entry `key` of a map whose schema is `node`: its
    property, else the map's `additionalProperties` ({} where the schema
    does not know the key: validation names it)."""
    if key in node.get("properties", {}):
        return node["properties"][key]
    entries = node.get("additionalProperties")
    return entries if isinstance(entries, dict) else {}
