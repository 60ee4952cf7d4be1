"""From the validated config to physical objects, and the checks that span
several keys (the schema checks each key on its own)."""

import math

import numpy as np

from powderbed.dem.contact import ContactModel
from powderbed.grains.rods import spheres_for_aspect_ratio


class ConfigError(ValueError):
    """A config value that cannot work; the message names the key."""


def contact_model(contact: dict) -> ContactModel:
    return ContactModel(
        k_n=contact["k_n"],
        restitution=contact["restitution"],
        kt_over_kn=contact["kt_over_kn"],
        gammat_over_gamman=contact["gammat_over_gamman"],
        friction=contact["friction"],
        rolling_friction=contact["rolling_friction"],
    )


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


def check_config(config: dict) -> None:
    """Refuse combinations of values that no run could use, before any job."""
    rod_mix(config["rods"])
    blade = config["blade"]
    if blade["sphere_spacing"] >= blade["sphere_diameter"]:
        raise ConfigError(
            f"blade.sphere_spacing = {blade['sphere_spacing']} must be below "
            f"blade.sphere_diameter = {blade['sphere_diameter']}, or particles slip between them"
        )
    y_lo, y_hi = config["analysis"]["box"]["y"]
    if not y_lo < y_hi:
        raise ConfigError(f"analysis.box.y = [{y_lo}, {y_hi}] is empty")
    if y_lo < 0 or y_hi > config["domain"]["bed_length"] + blade["travel_beyond_bed"]:
        raise ConfigError(
            f"analysis.box.y = [{y_lo}, {y_hi}] reaches outside the spread layer "
            f"[0, domain.bed_length + blade.travel_beyond_bed]"
        )


def bodies_for_thickness(
    thickness: float, width: float, length: float, packing: float, mean_volume: float
) -> int:
    """Number of bodies that make a bed of `thickness` at solid fraction `packing`."""
    return int(np.ceil(packing * thickness * width * length / mean_volume))
