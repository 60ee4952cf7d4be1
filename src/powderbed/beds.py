"""A poured bed outside the workflow, for the benchmarks: the config's scene
of a mix and seed (powderbed.config.scene), with overrides, poured by the
rainfall_bed rule's function (powderbed.dem.rainfall.pour_bed) into a folder
of one's own, on the ranks asked for and without the rule's check of grain
molecules against their STLs; a bed already poured there is kept. The
benchmarks' one way to pour."""

from pathlib import Path

from powderbed.config import scene
from powderbed.dem.rainfall import pour_bed
from powderbed.dem.summaries import BED_SUMMARY
from powderbed.fidelity import set_knob
from powderbed.grains.rods import write_rod_molecules


def rod_templates(config: dict, folder: Path) -> list[Path]:
    """The rod mix's molecule files, written in `folder`."""
    m, r = config["material"], config["rods"]
    folder.mkdir(parents=True, exist_ok=True)
    return write_rod_molecules(
        folder, r["aspect_ratios"], m["sphere_diameter"], r["overlap"], m["density"]
    )


def pour_scene_bed(
    config: dict,
    out: Path,
    seed: int,
    mix: str = "rods",
    templates: list[Path] | None = None,
    fractions: list[float] | None = None,
    ranks: int = 2,
    overrides: dict | None = None,
) -> Path:
    """The bed of `mix`'s scene and `seed` in folder `out` (returned), its
    material, contact, domain and bed sections with `overrides` (dotted keys,
    `domain.width: 12.0`) set; the rods' templates and fractions unless given
    (both, or neither)."""
    if (templates is None) != (fractions is None):
        raise ValueError("pour_scene_bed: give both templates and fractions, or neither")
    if not (out / BED_SUMMARY).exists():
        s = scene(config, mix, seed)
        sections = {"material": config["material"], "contact": config["contact"]}
        sections |= {k: s[k] for k in ("domain", "bed")}
        for dotted, value in (overrides or {}).items():
            set_knob(sections, dotted, value)
        if templates is None:
            templates = rod_templates(config, out.parent / "templates")
            fractions = config["rods"]["fractions"]
        pour_bed(sections, templates, fractions, out, ranks=ranks)
    return out
