"""Rod-shaped particles of Section 2.1: n overlapping spheres on a line.

A rod of aspect ratio A_r is made of n spheres of diameter D whose centres are
D - l apart (l = overlap), so A_r = 1 + (n - 1)(1 - l / D). The spheres overlap,
so the rod's mass properties are those of the union, not of n separate spheres;
the union is a solid of revolution about the rod axis, which makes its volume
and inertia exact one-dimensional integrals.
"""

from pathlib import Path

import numpy as np
from scipy.integrate import quad

from powderbed.grains.molecule import MassProperties, Template, write_molecule


def spheres_for_aspect_ratio(aspect_ratio: float, overlap: float) -> int:
    """Number of spheres giving `aspect_ratio` when neighbours overlap by
    `overlap` diameters; refuses ratios no whole number of spheres gives."""
    if not 0.0 <= overlap < 1.0:
        raise ValueError(f"rod overlap {overlap} must be in [0, 1) sphere diameters")
    n = 1.0 + (aspect_ratio - 1.0) / (1.0 - overlap)
    if n < 1.0 - 1e-9 or abs(n - round(n)) > 1e-9:
        raise ValueError(
            f"aspect ratio {aspect_ratio} is not reachable with overlap {overlap}: "
            f"it needs {n:.3f} spheres, not a whole number"
        )
    return int(round(n))


def rod_sphere_centres(n_spheres: int, diameter: float, overlap: float) -> np.ndarray:
    """Sphere centres along x, centred on the origin (n x 3)."""
    spacing = diameter * (1.0 - overlap)
    x = (np.arange(n_spheres) - (n_spheres - 1) / 2.0) * spacing
    return np.column_stack([x, np.zeros(n_spheres), np.zeros(n_spheres)])


def rod_mass_properties(
    n_spheres: int, diameter: float, overlap: float, density: float
) -> MassProperties:
    """Exact mass properties of the union of the rod's spheres.

    With r(x) the union's radius at axial position x (the largest of the
    spheres' radii there): V = int pi r^2, I_axis = rho int pi r^4 / 2,
    I_perp = rho int (pi r^4 / 4 + pi r^2 x^2) about the centre.
    """
    centres = rod_sphere_centres(n_spheres, diameter, overlap)[:, 0]
    radius = diameter / 2.0

    def r2(x: float) -> float:
        return max(0.0, float(np.max(radius**2 - (x - centres) ** 2)))

    # integrate piecewise between the kinks of r(x): sphere ends and the
    # midpoints where neighbouring spheres' surfaces cross
    kinks = np.concatenate([centres - radius, centres + radius, (centres[1:] + centres[:-1]) / 2.0])
    kinks = np.unique(kinks)

    def integral(f) -> float:
        return sum(
            quad(f, a, b, epsabs=0.0, epsrel=1e-12)[0] for a, b in zip(kinks[:-1], kinks[1:])
        )

    volume = integral(lambda x: np.pi * r2(x))
    i_axis = density * integral(lambda x: np.pi * r2(x) ** 2 / 2.0)
    i_perp = density * integral(lambda x: np.pi * r2(x) ** 2 / 4.0 + np.pi * r2(x) * x**2)
    return MassProperties(
        mass=density * volume,
        volume=volume,
        com=np.zeros(3),
        inertia=np.diag([i_axis, i_perp, i_perp]),
    )


def rod_template(aspect_ratio: float, diameter: float, overlap: float, density: float) -> Template:
    """The rigid-body template of a rod of `aspect_ratio`."""
    n = spheres_for_aspect_ratio(aspect_ratio, overlap)
    return Template(
        name=f"rod_Ar{float(aspect_ratio)}",
        centres=rod_sphere_centres(n, diameter, overlap),
        diameters=np.full(n, diameter),
        props=rod_mass_properties(n, diameter, overlap, density),
    )


def write_rod_molecules(
    folder: Path, aspect_ratios: list[float], diameter: float, overlap: float, density: float
) -> list[Path]:
    """A molecule file `rod_Ar{A_r}.mol` in `folder` for each aspect ratio, as
    the workflow names them."""
    paths = []
    for ar in aspect_ratios:
        template = rod_template(ar, diameter, overlap, density)
        path = Path(folder) / f"{template.name}.mol"
        write_molecule(path, template)
        paths.append(path)
    return paths
