"""LAMMPS molecule files for rigid multi-sphere bodies.

LAMMPS assumes a template's spheres do not overlap when it computes mass
properties, so the true mass, centre of mass and inertia go in the header.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class MassProperties:
    """Mass, centre of mass and inertia tensor (about the centre of mass)."""

    mass: float
    volume: float
    com: np.ndarray
    inertia: np.ndarray  # 3x3, kg m^2


@dataclass(frozen=True)
class Template:
    """One rigid body shape: sphere centres and diameters, and its mass properties."""

    name: str
    centres: np.ndarray  # n x 3, m
    diameters: np.ndarray  # n, m
    props: MassProperties

    @property
    def reach(self) -> float:
        """Radius of the sphere about the centre of mass that holds the body."""
        return float(
            np.max(np.linalg.norm(self.centres - self.props.com, axis=1) + self.diameters / 2)
        )


def write_molecule(path: Path | str, template: Template) -> None:
    """Write `template` as a LAMMPS molecule file (atom type 1 for every sphere;
    the `molecule` command's offset keyword gives each template its own type)."""
    n = len(template.diameters)
    p = template.props
    i = p.inertia
    sphere_mass = p.mass / n  # only their sum is used, through the header mass
    lines = [
        f"# powderbed rigid body {template.name}: {n} spheres, volume {p.volume:.10e} m3",
        "",
        f"{n} atoms",
        f"{p.mass:.10e} mass",
        f"{p.com[0]:.10e} {p.com[1]:.10e} {p.com[2]:.10e} com",
        f"{i[0, 0]:.10e} {i[1, 1]:.10e} {i[2, 2]:.10e} "
        f"{i[0, 1]:.10e} {i[0, 2]:.10e} {i[1, 2]:.10e} inertia",
        "",
        "Coords",
        "",
        *(f"{k + 1} {x:.10e} {y:.10e} {z:.10e}" for k, (x, y, z) in enumerate(template.centres)),
        "",
        "Types",
        "",
        *(f"{k + 1} 1" for k in range(n)),
        "",
        "Diameters",
        "",
        *(f"{k + 1} {d:.10e}" for k, d in enumerate(template.diameters)),
        "",
        "Masses",
        "",
        *(f"{k + 1} {sphere_mass:.10e}" for k in range(n)),
        "",
    ]
    Path(path).write_text("\n".join(lines))


def read_molecule(path: Path | str, density: float) -> Template:
    """Read a molecule file with a mass, com and inertia header and Coords and
    Diameters sections; the body's volume is its mass over `density`."""
    path = Path(path)
    header: dict[str, list[float]] = {}
    sections: dict[str, list[list[float]]] = {}
    current = None
    for raw in path.read_text().splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        words = line.split()
        if words[-1] in {"atoms", "mass", "com", "inertia"} and current is None:
            header[words[-1]] = [float(w) for w in words[:-1]]
        elif len(words) == 1 and words[0].isalpha():
            current = words[0]
            sections[current] = []
        elif current is not None:
            sections[current].append([float(w) for w in words[1:]])
    missing = [k for k in ("mass", "com", "inertia") if k not in header]
    missing += [s for s in ("Coords", "Diameters") if s not in sections]
    if missing:
        raise ValueError(f"{path}: molecule file lacks {', '.join(missing)}")
    ixx, iyy, izz, ixy, ixz, iyz = header["inertia"]
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    diameters = np.array(sections["Diameters"])[:, 0]
    mass = header["mass"][0]
    return Template(
        name=path.stem,
        centres=np.array(sections["Coords"]),
        diameters=diameters,
        props=MassProperties(
            mass=mass, volume=mass / density, com=np.array(header["com"]), inertia=inertia
        ),
    )


def equivalent_diameter(templates: list[Template], fractions: list[float]) -> float:
    """D_eqv = sum_i N_i (6 V_i / pi)^(1/3) of a mix (Section 3.1), m."""
    return float(
        sum(
            f * (6.0 * t.props.volume / math.pi) ** (1.0 / 3.0)
            for t, f in zip(templates, fractions)
        )
    )
