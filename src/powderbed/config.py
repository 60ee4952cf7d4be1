"""From the validated config to physical objects, and the checks that span
several keys (the schema checks each key on its own)."""

import copy
import math
from pathlib import Path

import pandas as pd

from powderbed.claims import chosen_claims, claim_blades
from powderbed.dem import shear
from powderbed.dem.base import floor_height
from powderbed.dem.contact import contact_model
from powderbed.fidelity import (
    FidelityError,
    check_knob_ranges,
    knob_value,
    schema_validator,
    set_knob,
)
from powderbed.grains.rods import rod_template, spheres_for_aspect_ratio
from powderbed.spreaders.runs import SWEEP_COLUMNS
from powderbed.tradeoff import check_tradeoff


class ConfigError(ValueError):
    """A config value that cannot work; the message names the key."""


def _numbers(node, key: str = ""):
    """(dotted key, value) of every number in a config, list entries as `key[i]`."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _numbers(v, f"{key}.{k}" if key else str(k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _numbers(v, f"{key}[{i}]")
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield key, node


def validate_schema(config: dict, where: str = "") -> None:
    """Refuse a config the schema (config.schema.yaml) does not allow, or with
    a number that is NaN or infinite (JSON Schema's bounds let both through:
    NaN compares false with every bound), naming the key after `where`."""
    from jsonschema.exceptions import best_match

    for key, value in _numbers(config):
        if not math.isfinite(value):
            raise ConfigError(f"{where}{key} = {value}: not a finite number")
    error = best_match(schema_validator().iter_errors(config))
    if error is not None:
        key = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in error.absolute_path)
        raise ConfigError(f"{where}{key.lstrip('.') or 'the config'}: {error.message}")


def rod_mix(rods: dict) -> list[tuple[float, float]]:
    """(aspect ratio, number fraction) pairs of the rod mix."""
    ratios, fractions = rods["aspect_ratios"], rods["fractions"]
    if len(ratios) != len(fractions):
        raise ConfigError(
            f"rods.fractions has {len(fractions)} entries but rods.aspect_ratios has {len(ratios)}"
        )
    if not ratios or sum(fractions) <= 0:
        raise ConfigError("rods: the particle mix is empty (no aspect ratio with a fraction > 0)")
    if not math.isclose(sum(fractions), 1.0, abs_tol=1e-6):
        raise ConfigError(f"rods.fractions sum to {sum(fractions):g}, not 1")
    if len(set(ratios)) != len(ratios):
        raise ConfigError(f"rods.aspect_ratios repeats a value: {ratios}")
    for ar in ratios:
        try:
            spheres_for_aspect_ratio(ar, rods["overlap"])
        except ValueError as err:
            raise ConfigError(f"rods.aspect_ratios: {err}") from err
    return [(float(a), float(f)) for a, f in zip(ratios, fractions) if f > 0]


# L_y of the paper's Table 1 (0.04 m) in D: the length its optimum blade
# (a_s = 100 D) was found for; a shorter configured bed scales that blade down
PAPER_BED_LENGTH = 400.0

MIXES = ("rods", "grains")


def check_config(config: dict) -> None:
    """Refuse combinations of values that no run could use, before any job."""
    check_knob_ranges(config)
    if "tradeoff" in config:
        check_tradeoff(config)
    longest, width = max(config["rods"]["aspect_ratios"]), config["domain"]["width"]
    if longest >= width:
        raise ConfigError(
            f"rods.aspect_ratios: a rod of A_r {longest:g} is at least as long as the bed is "
            f"wide (domain.width = {width:g} D, periodic): it would touch its own periodic image"
        )
    rod_mix(config["rods"])
    sweep_table(config)
    blade = config["blade"]
    if blade["sphere_spacing"] >= blade["sphere_diameter"]:
        raise ConfigError(
            f"blade.sphere_spacing = {blade['sphere_spacing']} must be below "
            f"blade.sphere_diameter = {blade['sphere_diameter']}, or particles slip between them"
        )
    for mix, key in (("rods", "analysis.box.y"), ("grains", "grain_study.analysis.box.y")):
        s = scene(config, mix)
        y_lo, y_hi = s["analysis"]["box"]["y"]
        end = s["domain"]["bed_length"] + s["spreading"]["travel_beyond_bed"]
        if not y_lo < y_hi:
            raise ConfigError(f"{key} = [{y_lo}, {y_hi}] is empty")
        if y_lo < 0 or y_hi > end:
            raise ConfigError(
                f"{key} = [{y_lo}, {y_hi}] reaches outside the spread layer [0, {end:g}] "
                "(bed length + spreading.travel_beyond_bed)"
            )
    # the gap counts from the floor, blade.top from the wall
    rods_floor = floor_height(config["domain"])
    grains_floor = floor_height(config["grain_study"]["domain"])
    heads = [
        ("sweep.b_s", rods_floor + config["spreading"]["gap"] + sweep_table(config)["b_s"].max()),
        (
            "grain_study.blade.b_s",
            grains_floor + config["grain_study"]["spreading"]["gap"] + grain_study_blade(config)["b_s"],
        ),
    ]
    for key, head_top in heads:
        if not blade["top"] > head_top:
            raise ConfigError(
                f"blade.top = {blade['top']} D is not above the blade's head "
                f"(floor + gap + {key} = {head_top:g} D)"
            )
    _check_shear(config)
    _check_window(config)
    _check_dam(config)
    _check_scenes(config)
    if "paper_claims" in config:
        _check_claims(config)
    roller, gap = config["roller"], config["grain_study"]["spreading"]["gap"]
    if roller["radius"] < grains_floor + gap:
        raise ConfigError(
            f"roller.radius = {roller['radius']} D is smaller than the height it spreads at "
            f"(grain_study.spreading.gap = {gap} D above a floor {grains_floor:g} D up)"
        )
    if roller["angular_velocity"] < 0:
        raise ConfigError(
            f"roller.angular_velocity = {roller['angular_velocity']} rad/s: a negative spin "
            "rolls the roller forward like a wheel; a counter-rotating roller needs >= 0 "
            "(its front face moves up)"
        )


def _check_claims(config: dict) -> None:
    """The claims' ids are the package's, and their scene one of the scene
    study's, whose runs they share."""
    claims = config["paper_claims"]
    try:
        chosen_claims(claims["claims"])
    except ValueError as err:
        raise ConfigError(str(err)) from err
    scenes = config.get("scene_study", {}).get("scenes", {})
    if claims["scene"] not in scenes:
        raise ConfigError(
            f"paper_claims.scene = {claims['scene']!r} is not one of scene_study.scenes "
            f"({', '.join(scenes) or 'no scene_study section'}): the claims' runs are the "
            "scene study's"
        )
    overrides = scenes[claims["scene"]]
    floor = {"floor": overrides.get("domain.floor", config["domain"]["floor"])}
    head = floor_height(floor) + overrides.get("spreading.gap", config["spreading"]["gap"])
    head += claim_blades(claims["claims"], straight_edge(config), claims["velocity"])["b_s"].max()
    if not config["blade"]["top"] > head:
        raise ConfigError(
            f"blade.top = {config['blade']['top']} D is not above the head of the blades of "
            f"paper_claims.claims (floor + gap + their largest b_s = {head:g} D)"
        )
    unknown = [c for c in claims.get("more_seeds", {}) if c not in claims["claims"]]
    if unknown:
        raise ConfigError(
            f"paper_claims.more_seeds: {unknown} are not among paper_claims.claims "
            f"({', '.join(claims['claims'])})"
        )


def _check_dam(config: dict) -> None:
    """The dam must leave a sphere's room under each spreader's lowest point
    (both mixes share it)."""
    for key in ("spreading.gap", "grain_study.spreading.gap"):
        _check_dam_room(config["spreading"]["dam_height"], knob_value(config, key), key)


def _check_dam_room(height: float, gap: float, gap_key: str) -> None:
    if height > gap - 1.0:
        raise ConfigError(
            f"spreading.dam_height = {height} D leaves less than one D under the "
            f"spreader ({gap_key} = {gap} D): a sphere on the dam would be crushed against it"
        )


# the scene sections a scene of the scene study (`scene_study.scenes`) may override
SCENE_SECTIONS = ("domain", "bed", "spreading")


def _check_scenes(config: dict) -> None:
    """Each scene of the scene study overrides keys the rod scene has, and
    the config with its overrides set passes every check of the top level."""
    study = config.get("scene_study")
    if not study:
        return
    if study["reference_scene"] not in study["scenes"]:
        raise ConfigError(
            f"scene_study.reference_scene = {study['reference_scene']!r} is not one of "
            f"scene_study.scenes ({', '.join(study['scenes'])})"
        )
    rods = scene(config, "rods")
    for name, overrides in study["scenes"].items():
        for dotted in overrides:
            section, _, key = dotted.partition(".")
            if section not in SCENE_SECTIONS or key not in rods[section]:
                raise ConfigError(
                    f"scene_study.scenes.{name}: {dotted!r} is not a key of the rod scene's "
                    f"{', '.join(SCENE_SECTIONS)} sections"
                )
        if overrides.get("domain.floor", "smooth") not in ("smooth", "rough"):
            raise ConfigError(
                f"scene_study.scenes.{name}: domain.floor = {overrides['domain.floor']!r} "
                "is neither smooth nor rough"
            )
        # the dam's room, the blade's top and the rest, as at the top level
        _check_scene_as_top_level(config, name, overrides)
    if "grains" in study:
        _check_grain_scenes(config)


def _check_scene_as_top_level(config: dict, name: str, overrides: dict) -> None:
    """A scene's overrides set at the top level of the config, and that
    config checked as the top level is (the schema, finite numbers, every
    check across keys: the blade's top above floor + gap + the largest b_s
    among them), the message naming the scene."""
    where = f"scene_study.scenes.{name}: "
    top = copy.deepcopy({k: v for k, v in config.items() if k not in ("scene_study", "paper_claims")})
    for dotted, value in overrides.items():
        set_knob(top, dotted, value)
    validate_schema(top, where)
    try:
        check_config(top)
    except (ConfigError, FidelityError) as err:
        raise ConfigError(f"{where}{err}") from err


def _check_grain_scenes(config: dict) -> None:
    """The grain study's scene study names scenes of `scene_study.scenes`,
    the reference scene among them, and on each its blade (the grain
    study's, unscaled) and the roller fit the scene: the blade's top above
    its head, the roller's radius at least the height it spreads at."""
    study, grains = config["scene_study"], config["scene_study"]["grains"]
    unknown = [f for f in grains["scenes"] if f not in study["scenes"]]
    if unknown:
        raise ConfigError(
            f"scene_study.grains.scenes: {', '.join(unknown)} not among "
            f"scene_study.scenes ({', '.join(study['scenes'])})"
        )
    if study["reference_scene"] not in grains["scenes"]:
        raise ConfigError(
            f"scene_study.grains.scenes ({', '.join(grains['scenes'])}) lacks the "
            f"reference scene scene_study.reference_scene = {study['reference_scene']!r}"
        )
    head = config["grain_study"]["blade"]["b_s"]
    for name in grains["scenes"]:
        overrides = study["scenes"][name]
        domain = {"floor": overrides.get("domain.floor", config["grain_study"]["domain"]["floor"])}
        gap = overrides.get("spreading.gap", config["grain_study"]["spreading"]["gap"])
        height = floor_height(domain) + gap
        if not grains["blade_top"] > height + head:
            raise ConfigError(
                f"scene_study.grains.blade_top = {grains['blade_top']} D is not above the "
                f"grain study's blade head in the {name} scene (floor + gap + "
                f"grain_study.blade.b_s = {height + head:g} D)"
            )
        if config["roller"]["radius"] < height:
            raise ConfigError(
                f"roller.radius = {config['roller']['radius']} D is smaller than the height "
                f"it spreads at in the grain scene study's {name} scene ({height:g} D)"
            )


def _check_window(config: dict) -> None:
    """The active window's margin must cover what the fastest spreader
    travels between two regroups (a body it pushes moves as fast)."""
    window = config["active_window"]
    if window["early_end"] and not window["enabled"]:
        raise ConfigError(
            "active_window.early_end = true needs active_window.enabled = true: "
            "a run ends early on the window's frozen bodies"
        )
    if not window["enabled"]:
        return
    speeds = [*sweep_table(config)["velocity"], *config["grain_study"]["velocities"]]
    travel = max(speeds) * window["interval"] / config["material"]["sphere_diameter"]
    if window["margin"] < travel:
        raise ConfigError(
            f"active_window.margin = {window['margin']} D is less than the fastest spreader "
            f"(V = {max(speeds):g} m/s) travels in active_window.interval = "
            f"{window['interval']} s ({travel:.3g} D): a body it pushes could reach a frozen one"
        )


def sweep_table(config: dict) -> pd.DataFrame:
    """The rod sweep, one row per blade run; refuses a row that repeats
    another (the same run twice), naming both as the schema's errors do
    (sweep[0] is the first row)."""
    table = pd.DataFrame(config["sweep"], columns=SWEEP_COLUMNS).astype(float)
    repeats = table[table.duplicated(keep=False)]
    for _, group in repeats.groupby(SWEEP_COLUMNS):
        rows = " and ".join(f"sweep[{i}]" for i in group.index)
        values = ", ".join(f"{k} = {v:g}" for k, v in group.iloc[0].items())
        raise ConfigError(f"{rows} are the same run ({values}): keep one")
    return table


# Eq. 6 with n_s -> infinity is a rectangle: the straight-edge blade, a flat
# plate with a square bottom edge (a_s = b_s = half its thickness)
STRAIGHT_EDGE_N_S = math.inf


def straight_edge(config: dict) -> dict:
    """The straight-edge blade's n_s, a_s and b_s (`blade.straight_edge_thickness`)."""
    half = config["blade"]["straight_edge_thickness"] / 2.0
    return {"n_s": STRAIGHT_EDGE_N_S, "a_s": half, "b_s": half}


def blade_runs(config: dict) -> pd.DataFrame:
    """Every blade run of the rod sweep: the sweep's rows, then the straight
    edge at each of the sweep's velocities."""
    sweep = sweep_table(config)
    edges = pd.DataFrame(
        [{**straight_edge(config), "velocity": v} for v in sorted(sweep["velocity"].unique())],
        columns=SWEEP_COLUMNS,
    )
    return pd.concat([sweep, edges], ignore_index=True).drop_duplicates(ignore_index=True)


def shear_templates(config: dict) -> tuple[list, list[float]]:
    """The rod templates of the mix and their number fractions."""
    material, overlap = config["material"], config["rods"]["overlap"]
    mix = rod_mix(config["rods"])
    templates = [
        rod_template(a, material["sphere_diameter"], overlap, material["density"]) for a, _ in mix
    ]
    return templates, [f for _, f in mix]


def shear_timestep_of(config: dict) -> float:
    """The timestep of the config's shear-flow runs (bonded rods)."""
    templates, _ = shear_templates(config)
    return shear.shear_timestep(
        templates,
        contact_model(config["contact"]),
        shear.BondModel(config["shear"]["bond_stiffness"]),
        config["contact"]["timestep_fraction"],
    )


def _check_shear(config: dict) -> None:
    for phi in config["shear"]["volume_fractions"]:
        try:
            shear.check_volume_fraction(phi)
        except ValueError as err:
            raise ConfigError(f"shear.volume_fractions: {err}") from err
    dt = shear_timestep_of(config)
    for rate in config["shear"]["shear_rates"]:
        try:
            shear.check_shear_rate(rate, dt)
        except ValueError as err:
            raise ConfigError(f"shear.shear_rates: {err}") from err


def scene(config: dict, mix: str, seed: int | None = None) -> dict:
    """Domain, bed, spreading and analysis settings of one particle mix: the
    rod sweep uses the top-level keys, the realistic grains `grain_study`'s."""
    if mix not in MIXES:
        raise ConfigError(f"unknown particle mix {mix!r}: expected one of {MIXES}")
    domain, bed = dict(config["domain"]), dict(config["bed"])
    spreading, analysis = dict(config["spreading"]), dict(config["analysis"])
    # how spreaders are ranked is not how a run is measured: a changed
    # objective re-runs no analysis
    analysis.pop("objective", None)
    if mix == "grains":
        study = config["grain_study"]
        domain = dict(study["domain"])
        # its keys are the rod scene's, over the rods' values
        bed.update(study["bed"])
        spreading.update(study["spreading"])
        analysis["box"] = dict(study["analysis"]["box"])
    # a bed's parameters are its own seed's, not the list's (adding a seed
    # must not re-pour the others)
    bed.pop("seeds", None)
    if seed is not None:
        bed["seed"] = int(seed)
    return {"domain": domain, "bed": bed, "spreading": spreading, "analysis": analysis}


def grain_study_blade(config: dict) -> dict:
    """The optimised blade of the grain study, its a_s and b_s scaled by the
    configured bed length over the paper's where the bed is shorter."""
    study = config["grain_study"]
    scale = min(1.0, study["domain"]["bed_length"] / PAPER_BED_LENGTH)
    b = study["blade"]
    # rounded, since the values name the runs' directories
    return {
        "n_s": float(b["n_s"]),
        "a_s": round(b["a_s"] * scale, 6),
        "b_s": round(b["b_s"] * scale, 6),
    }


def depth_map_settings(config: dict, grain: str, path: Path | str) -> dict:
    """The pixel size and height scale (m) of `grain`'s height map at `path`,
    from `grains.depth_maps`; refused, naming the key, when not given."""
    settings = (config["grains"].get("depth_maps") or {}).get(grain)
    if not settings:
        raise ConfigError(
            f"{path} is a height map: its scale goes in grains.depth_maps.{grain} "
            "(pixel_size and height_scale, m)"
        )
    return {"pixel_size": settings["pixel_size"], "height_scale": settings["height_scale"]}
