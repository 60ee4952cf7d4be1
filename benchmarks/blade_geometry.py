"""Geometric error of the sphere blade against the exact super-ellipse profile,
for the default config's blade and sweep (figures recorded in the README).

Usage: python benchmarks/blade_geometry.py [CONFIG]
"""

import sys
from pathlib import Path

from powderbed.config import sweep_table
from powderbed.prepare import load_config
from powderbed.spreaders.blade import BladeProfile, blade_spheres, geometric_error

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    # a config other than the default is an overlay on it
    config = load_config(ROOT / "config/config.yaml", *sys.argv[1:2])
    d = config["material"]["sphere_diameter"]
    b = config["blade"]
    width = config["domain"]["width"] * d
    print(
        f"blade spheres {b['sphere_diameter']} D spaced {b['sphere_spacing']} D; probe sphere D/2; errors in D"
    )
    print(
        "n_s  a_s  b_s  spheres  surface max  surface rms  bumpiness  normal max  normal rms  "
        "corner surface max  corner normal max"
    )
    shapes = sweep_table(config)[["n_s", "a_s", "b_s"]].drop_duplicates()
    for n_s, a_s, b_s in shapes.itertuples(index=False):
        p = BladeProfile(
            a_s=a_s * d,
            b_s=b_s * d,
            n_s=n_s,
            gap=config["spreading"]["gap"] * d,
            height=(b["top"] - config["spreading"]["gap"] - b_s) * d,
        )
        s = blade_spheres(p, width, b["sphere_diameter"] * d, b["sphere_spacing"] * d)
        e = geometric_error(p, s, probe_radius=d / 2, width=width)
        print(
            f"{n_s:<4g} {a_s:<4g} {b_s:<4g} {len(s.positions):7d}  {e['surface_error_max'] / d:11.3f}  "
            f"{e['surface_error_rms'] / d:11.3f}  {e['bumpiness'] / d:9.3f}  "
            f"{e['normal_error_max_deg']:8.1f}°  {e['normal_error_rms_deg']:8.1f}°  "
            f"{e['corner_surface_error_max'] / d:18.3f}  {e['corner_normal_error_max_deg']:16.1f}°"
        )


if __name__ == "__main__":
    main()
