"""One home per config key: every key of the schema has its meaning and unit
there (the knobs their covered range too), and config/README.md's tables are
what the schema and the config files generate."""

from importlib.resources import files

from powderbed.config_reference import render
from powderbed.fidelity import KNOB_RANGES, SCHEMA, schema, schema_keys
from tests.conftest import ROOT


def test_config_readme_is_what_the_schema_and_the_configs_generate():
    assert (ROOT / "config/README.md").read_text() == render(ROOT / "config"), (
        "config/README.md is out of date: run `make config-docs` "
        "(python -m powderbed.config_reference > config/README.md)"
    )


def test_every_key_has_a_description_and_every_value_a_unit():
    keys = list(schema_keys(schema()))
    assert len(keys) > 80
    for key, prop in keys:
        assert prop.get("description"), key
        if "properties" not in prop:  # a value, not a section
            assert prop.get("x-unit"), key


def test_the_covered_ranges_are_the_schemas():
    covered = {key: tuple(p["x-covered"]) for key, p in schema_keys(schema()) if "x-covered" in p}
    assert covered == KNOB_RANGES and len(KNOB_RANGES) == 10
    assert all(lo < hi for lo, hi in KNOB_RANGES.values())


def test_the_schema_is_package_data():
    assert (files("powderbed") / "config.schema.yaml").read_text() == SCHEMA.read_text()
