"""Bad configs are refused before any job, naming the key: in-process, through
the one function the Snakefile prepares its config with (two of these cases
also run end to end in tests/test_workflow.py). The overlays merged over the
default are configs the pipeline runs."""

import copy
import re

import pytest
import yaml

from powderbed.config import ConfigError
from powderbed.fidelity import FidelityError, set_knob
from powderbed.prepare import REMOVED, RENAMED, load_config, prepare_config
from tests.conftest import ROOT, TEST_CONFIG

LEVELS = ROOT / "config/fidelity.yaml"


def edit(config, dotted, value):
    """A copy of `config` with the value at a dotted key (list entries by
    index) set, or removed where `value` is None."""
    config = copy.deepcopy(config)
    *path, key = dotted.split(".")
    node = config
    for p in path:
        node = node[int(p)] if isinstance(node, list) else node[p]
    if value is None:
        del node[key]
    else:
        node[key] = value
    return config


@pytest.mark.parametrize(
    "overlay",
    [
        None,
        "config/paper.yaml",
        "config/grid.yaml",
        "config/scene_study.yaml",
        ".test/config/config.yaml",
    ],
)
def test_the_default_and_each_overlay_on_it_are_valid_configs(overlay):
    files = [ROOT / "config/config.yaml"] + ([ROOT / overlay] if overlay else [])
    # load_config prepares (validates and checks) what it merges
    load_config(*files)


def test_the_raw_test_config_prepares_to_what_the_tests_use():
    """The Snakefile's path: the merged raw config, its nulls still in."""
    import yaml
    from snakemake.utils import update_config

    raw = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    update_config(raw, yaml.safe_load((ROOT / ".test/config/config.yaml").read_text()))
    assert raw["grains"]["sizes"]["grain3"] is None  # an overlay's null removes a key
    assert prepare_config(raw, LEVELS) == TEST_CONFIG
    assert sorted(TEST_CONFIG["grains"]["sizes"]) == ["grain1", "grain2"]


@pytest.mark.parametrize(
    "dotted, value, named",
    [
        ("contact.k_nn", 1500.0, "k_nn"),  # misspelt key
        # one step past the edge the stability test covers (0.1 t_c): refused
        ("contact.timestep_fraction", 0.101, "contact.timestep_fraction = 0.101 is outside"),
        ("grains.smoothing", 0.9, "grains.smoothing = 0.9 is outside the range the stability"),
        ("shear.lattice", 2, "[3, 30]"),
        ("domain.width", 3.0, "domain.width"),
        ("fidelity", "fastest", "fidelity = 'fastest' is not a level"),
        ("spreading.gap", 0.5, "gap"),
        ("roller.radius", 1.0, "roller.radius"),
        ("roller.angular_velocity", -10.0, "roller.angular_velocity"),
        ("grain_study.analysis.box.y", [1.0, 50.0], "grain_study.analysis.box.y"),
        ("grain_study.seeds", [], "seeds"),
        ("sweep.1.n_s", 0.0, "sweep[1].n_s: 0.0 is less than or equal to the minimum"),
        ("sweep.1.n_s", "two", "sweep[1].n_s: 'two' is not of type"),  # a non-numeric value
        ("sweep.1.velocity", None, "sweep[1]: 'velocity' is a required property"),  # a missing column
        ("rods.fractions", [0.0, 0.0, 0.0], "empty"),
        ("rods.aspect_ratios", [], "aspect_ratios"),
        ("rods.aspect_ratios", [1.5, 1.7, 2.5], "1.7"),
        ("blade.sphere_spacing", 1.5, "sphere_spacing"),
        ("shear.volume_fractions", [0.4, 0.7], "random close packing"),
        ("shear.shear_rates", [2000.0, 1.0e6], "shear.shear_rates"),
        ("shear.bond_stiffness", 0.5, "bond_stiffness"),
        ("active_window.early_end", True, "active_window.early_end = true needs"),
        ("spreading.dam_height", 2.5, "(spreading.gap = 3.0 D)"),
        ("spreading.dam_height", -1.0, "dam_height"),
        ("active_window.rest_speed", 0.0, "rest_speed"),
        ("domain.floor", "rugged", "'rugged' is not one of ['smooth', 'rough']"),
        # a rod as long as the periodic width is wide: refused before any rod is built
        ("rods.aspect_ratios", [1.5, 2.0, 1e300], "rods.aspect_ratios: a rod of A_r 1e+300"),
        ("rods.aspect_ratios", [1.5, 2.0, 5.0], "as long as the bed is wide (domain.width = 5 D"),
        ("scene_study.reference_scene", "glass", "scene_study.reference_scene = 'glass'"),
        ("scene_study.scenes", {"smooth": {"domain.flor": "rough"}}, "'domain.flor' is not a key"),
        ("scene_study.scenes", {"smooth": {"domain.floor": "x"}}, "domain.floor = 'x' is neither"),
        ("scene_study.scenes", {"smooth": {"spreading.dam_height": 2.5}}, "scenes.smooth: spread"),
        ("scene_study.grains.scenes", ["smooth", "glass"], "grains.scenes: glass not among"),
        ("scene_study.grains.scenes", ["rough"], "lacks the reference scene"),
        # the test grain study's gap is 4 D: the head reaches 54 D, 55 D on the rough base
        ("scene_study.grains.blade_top", 55.0, "head in the rough scene"),
        ("scene_study.grains.lengths", [], "scene_study.grains.lengths: [] should be non-empty"),
        ("roller.radius", 4.5, "grain scene study's rough scene (5 D)"),
    ],
)
def test_bad_config_is_refused_naming_the_key(dotted, value, named):
    with pytest.raises(Exception) as refused:
        prepare_config(edit(TEST_CONFIG, dotted, value), LEVELS)
    assert named in str(refused.value)


@pytest.mark.parametrize(
    "dotted, value, named",
    [
        ("paper_claims.claims", ["1", "6"], "paper_claims.claims: ['6'] are not claims"),
        ("paper_claims.scene", "glass", "paper_claims.scene = 'glass' is not one of"),
        # claim 4a's b_s = 50 D blade stands above the default's top (21 D)
        ("paper_claims.claims", ["4a"], "largest b_s = 56 D"),
        ("paper_claims.seeds", [101], "paper_claims"),
        ("paper_claims.more_seeds", {"4b": [104]}, "more_seeds: ['4b'] are not among"),
        ("analysis.objective", "epsilon", "analysis"),
    ],
)
def test_bad_claims_or_objective_are_refused_naming_the_key(dotted, value, named):
    default = load_config(ROOT / "config/config.yaml")
    with pytest.raises(Exception) as refused:
        prepare_config(edit(default, dotted, value), LEVELS)
    assert named in str(refused.value)


@pytest.mark.parametrize("old, new", RENAMED.items())
def test_a_renamed_key_is_refused_naming_its_new_name(old, new):
    """An old overlay merged over the default: refused before the schema,
    which would only say that the key is not allowed (its section made
    where the test config has none: paper_claims)."""
    config = copy.deepcopy(TEST_CONFIG)
    set_knob(config, old, 1.0)
    with pytest.raises(Exception, match=rf"{re.escape(old)} is now {re.escape(new)}"):
        prepare_config(config, LEVELS)


def test_a_removed_key_is_refused_saying_why():
    with pytest.raises(Exception, match=r"grains.mc_seed is gone: .*exact inertia"):
        prepare_config(edit(TEST_CONFIG, "grains.mc_seed", 7), LEVELS)


def test_an_active_window_margin_short_of_a_spreader_s_travel_between_regroups_is_refused():
    window = edit(TEST_CONFIG, "active_window.enabled", True)
    assert prepare_config(window, LEVELS)["active_window"]["enabled"]
    # the test sweep's fastest spreader, 0.5 m/s, crosses 2.5 D in 5e-4 s
    with pytest.raises(Exception, match=r"active_window.margin = 2.4 D is less than .* \(2.5 D\)"):
        prepare_config(edit(window, "active_window.margin", 2.4), LEVELS)
    assert prepare_config(edit(window, "active_window.margin", 2.5), LEVELS)


def test_a_repeated_sweep_row_is_refused_naming_both_rows():
    config = copy.deepcopy(TEST_CONFIG)
    config["sweep"].append(dict(config["sweep"][0]))
    last = len(config["sweep"]) - 1
    with pytest.raises(Exception, match=rf"sweep\[0\] and sweep\[{last}\] are the same run"):
        prepare_config(config, LEVELS)


@pytest.mark.parametrize(
    "overlay, named",
    [
        ("bed: {seeds: null}", "bed.seeds: null"),  # required: validation would say only "missing"
        ("analysis: {box: {y: null}}", "analysis.box.y: null"),
        ("tradeoff: null", "tradeoff: null"),  # optional: validation would not notice it gone
        ("bed: {seedz: null}", "bed.seedz: null"),  # a misspelt key
    ],
)
def test_a_null_on_a_key_the_schema_does_not_mark_removable_is_refused_naming_it(
    overlay, named, tmp_path
):
    """In Python and on the Snakefile's path (the merged raw config), before
    anything runs; the message lists what a null may remove."""
    import yaml
    from snakemake.utils import update_config

    path = tmp_path / "overlay.yaml"
    path.write_text(overlay)
    refusal = rf"{re.escape(named)} would remove .*removable .*grains\.sizes\.\*"
    with pytest.raises(FidelityError, match=refusal):
        load_config(ROOT / "config/config.yaml", path)
    raw = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    update_config(raw, yaml.safe_load(overlay))
    with pytest.raises(FidelityError, match=re.escape(named)):
        prepare_config(raw, LEVELS)


def test_every_renamed_key_names_a_key_of_the_schema_and_the_old_one_none():
    """RENAMED and REMOVED stay true to the schema: the new names exist, the
    old ones do not (a key renamed back would be refused for ever)."""
    from powderbed.fidelity import SCHEMA

    schema = yaml.safe_load(SCHEMA.read_text())

    def exists(dotted: str) -> bool:
        node = schema
        for part in dotted.split("."):
            node = node.get("properties", {}).get(part)
            if node is None:
                return False
        return True

    assert all(exists(new) for new in RENAMED.values())
    assert not any(exists(old) for old in [*RENAMED, *REMOVED])


def _numbers_of(node, path=()):
    """The path (keys and list indices) of every number in a config."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _numbers_of(value, (*path, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _numbers_of(value, (*path, i))
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield path


NUMBERS = list(_numbers_of(TEST_CONFIG))


def _named(path) -> str:
    return "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in path).lstrip(".")


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")], ids=str)
def test_every_number_refuses_nan_and_inf_naming_its_key(bad):
    """Each number of the test config in turn set to NaN or +/- inf: refused
    before any check could divide by it, naming the key (JSON Schema's
    bounds let NaN through: it compares false with every bound)."""
    assert len(NUMBERS) > 100
    for path in NUMBERS:
        config = copy.deepcopy(TEST_CONFIG)
        node = config
        for part in path[:-1]:
            node = node[part]
        node[path[-1]] = bad
        with pytest.raises(Exception, match=rf"^{re.escape(_named(path))} = {bad}: not a finite"):
            prepare_config(config, LEVELS)


@pytest.mark.parametrize(
    "overrides, named",
    [
        ({"domain.bed_length": -5.0}, "domain.bed_length: -5.0 is less than or equal to"),
        ({"bed.thickness": -3.0}, "bed.thickness: -3.0 is less than or equal to"),
        ({"domain.width": 0.1}, "domain.width = 0.1 is outside the range"),
        ({"spreading.dam_height": -5.0}, "spreading.dam_height: -5.0 is less than the minimum"),
        ({"domain.width": "wide"}, "domain.width: 'wide' is not of type 'number'"),
        ({"spreading.gap": float("nan")}, "spreading.gap = nan: not a finite number"),
        # the test blade's top is 12 D: a 30 D gap puts its head above it
        ({"spreading.gap": 30.0}, "blade.top = 12.0 D is not above the blade's head"),
    ],
)
def test_a_scene_s_overrides_are_checked_as_the_top_level_naming_the_scene(overrides, named):
    config = copy.deepcopy(TEST_CONFIG)
    config["scene_study"]["scenes"]["rough"] = {"domain.floor": "rough", **overrides}
    # (a NaN is found by the walk over the whole config, under its full key)
    with pytest.raises(Exception, match=rf"^scene_study\.scenes\.rough(: |\.){re.escape(named)}"):
        prepare_config(config, LEVELS)


@pytest.mark.parametrize(
    "overlays, root",
    [
        ((), "results"),
        (("config/paper.yaml",), "results/paper"),
        (("config/grid.yaml",), "results/grid"),
        # its runs are the default's: it says so
        (("config/scene_study.yaml",), "results"),
        (("config/paper.yaml", ".test/config/cluster.yaml"), "results/paper+cluster"),
    ],
)
def test_each_config_writes_in_a_results_root_of_its_own(overlays, root):
    config = load_config(ROOT / "config/config.yaml", *(ROOT / o for o in overlays))
    assert config["results"] == root


def test_a_results_root_named_as_one_of_the_default_s_folders_is_refused(tmp_path):
    overlay = tmp_path / "beds.yaml"
    overlay.write_text("bed: {seeds: [7]}\n")
    with pytest.raises(ConfigError, match=r"results = results/beds: the default config's results/beds"):
        load_config(ROOT / "config/config.yaml", overlay)
    overlay.write_text("results: results/mine\nbed: {seeds: [7]}\n")
    assert load_config(ROOT / "config/config.yaml", overlay)["results"] == "results/mine"


@pytest.mark.parametrize("root", ["../elsewhere", "results/../x", "results/", "my results", ""])
def test_a_results_root_leaving_the_tree_or_not_a_path_is_refused_naming_the_key(root):
    with pytest.raises(ConfigError, match=r"^results"):
        prepare_config(edit(TEST_CONFIG, "results", root), LEVELS)


def test_the_refused_root_names_are_every_folder_the_rules_write_at_a_root_s_top():
    """The check of `results_root` knows each folder the rules write below a
    root (read from the rules' `results(...)` patterns)."""
    from powderbed.catalogue import FOLDERS, TOP_FOLDERS

    rules = [ROOT / "Snakefile", *(ROOT / "workflow/rules").glob("*.smk")]
    written = {m for f in rules for m in re.findall(r'results\(f?"([a-z_]+)/', f.read_text())}
    catalogued = {pattern.split("/")[0] for pattern in FOLDERS.values()}
    assert written | catalogued == TOP_FOLDERS
