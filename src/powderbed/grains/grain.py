"""One grain from mesh to rigid-body template: the stair-step report of
Table 2 and the multi-sphere template whose mass properties come from the
stair-step integration (Eq. 8-9), not from its spheres."""

from pathlib import Path

import numpy as np
import trimesh

from powderbed.grains.molecule import MassProperties, Template
from powderbed.grains.msa import RADII, SphereSet, fit_spheres, greedy_cover, union_errors
from powderbed.grains.voxels import Cells, discretise, mass_properties


class MeshError(ValueError):
    """A mesh that does not bound a solid; names the file."""


def load_mesh(path: Path | str) -> trimesh.Trimesh:
    """Read an STL and refuse one that is not a closed, consistently oriented
    surface around a positive volume."""
    path = Path(path)
    try:
        mesh = trimesh.load_mesh(path, process=True)
    except (OSError, ValueError) as err:
        raise MeshError(f"{path}: cannot read as a mesh ({err})") from err
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise MeshError(f"{path}: holds no triangle mesh")
    if not mesh.is_watertight:
        raise MeshError(f"{path}: the mesh is not watertight (it has open edges)")
    if not mesh.is_winding_consistent:
        raise MeshError(f"{path}: the mesh is not consistently oriented")
    if not mesh.volume > 0:
        raise MeshError(f"{path}: the mesh encloses no volume (inside out?)")
    return mesh


def voxel_report(mesh: trimesh.Trimesh, n: int, density: float) -> tuple[Cells, dict]:
    """Cells and their mass properties (Eq. 8-9) beside the Eq. 10 volume
    (trimesh's: the divergence theorem over the closed mesh's triangles)."""
    cells = discretise(mesh.vertices, mesh.faces, n)
    p = mass_properties(cells, density)
    return cells, {
        "volume": p["volume"],
        "volume_stl": float(mesh.volume),
        "mass": p["mass"],
        "com": p["com"].tolist(),
        "inertia": p["inertia"].tolist(),
        "n_internal": int((cells.inside & ~cells.boundary).sum()),
        "n_boundary": int(cells.boundary.sum()),
        "n_cells": n,
        "cell_width": cells.width.tolist(),
    }


def table2_row(mesh: trimesh.Trimesh, report: dict, density: float) -> dict:
    """The paper's Table 2 columns for one grain, from its cells'
    `voxel_report`: volume error against Eq. 10 (x 1e4) and inertia errors in
    the 2- and inf-norms (x 1e3) against the closed mesh's exact inertia
    about its centre of mass (trimesh's; the paper's reference is Monte
    Carlo, whose own error this one has not)."""
    inertia = np.array(report["inertia"])
    exact = density * np.asarray(mesh.moment_inertia)
    return {
        **report,
        "volume_error_x1e4": abs(report["volume_stl"] - report["volume"])
        / report["volume_stl"]
        * 1e4,
        "inertia_error_2norm_x1e3": np.linalg.norm(inertia - exact, 2)
        / np.linalg.norm(exact, 2)
        * 1e3,
        "inertia_error_infnorm_x1e3": np.linalg.norm(inertia - exact, np.inf)
        / np.linalg.norm(exact, np.inf)
        * 1e3,
    }


def msa_template(cells: Cells, spheres: SphereSet, density: float, name: str) -> Template:
    """The rigid-body template: the MSA's spheres (as given), mass,
    centre of mass and inertia from the stair-step cells."""
    p = mass_properties(cells, density)
    return Template(
        name=name,
        centres=spheres.centres - p["com"],
        diameters=2.0 * spheres.radii,
        props=MassProperties(
            mass=p["mass"], volume=p["volume"], com=np.zeros(3), inertia=p["inertia"]
        ),
    )


# The fit chooses each sphere to leave the fewest of the n^3 cells wrong, so
# counted on those same cells its union looks better than it is. Scored again
# on the grain re-discretised with FINE times the cells per direction, whose
# cell centres (at odd quarters of a fit cell) are none of the fit's, the
# union meets cells it was not fitted to, and the grain's stair-step surface
# lies FINE times closer to the mesh.
FINE = 2


def msa_report(
    mesh: trimesh.Trimesh,
    n: int,
    smoothing: float,
    density: float,
    name: str,
    radii: str = "fitted",
) -> tuple[Template, dict]:
    """Template and summary of one grain's MSA at smoothing factor
    `smoothing`, its spheres' radii `radii` (RADII). The summary has the union's volume,
    excess and deficit against the n^3 cells the spheres were chosen and
    fitted on, for both kinds of radii, and the molecule's (`_fine`) against
    the grain's cells on a grid of FINE x n per direction."""
    if radii not in RADII:
        raise ValueError(f"radii {radii!r}: expected one of {RADII}")
    cells = discretise(mesh.vertices, mesh.faces, n)
    covering = greedy_cover(cells, smoothing)
    spheres = fit_spheres(cells, covering) if radii == "fitted" else covering
    template = msa_template(cells, spheres, density, name)
    union = union_errors(cells, spheres)
    covering_union = union if spheres is covering else union_errors(cells, covering)
    fine = union_errors(discretise(mesh.vertices, mesh.faces, FINE * n), spheres)
    return (
        template,
        {
            "n_spheres": len(spheres.radii),
            "smoothing": smoothing,
            "radii": radii,
            "volume": template.props.volume,
            "mass": template.props.mass,
            "inertia": template.props.inertia.tolist(),
            "union_volume": union["union_volume"],
            "union_excess": union["excess"],
            "union_deficit": union["deficit"],
            "covering_union_excess": covering_union["excess"],
            "covering_union_deficit": covering_union["deficit"],
            "fine_cells": FINE * n,
            "union_volume_fine": fine["union_volume"],
            "union_excess_fine": fine["excess"],
            "union_deficit_fine": fine["deficit"],
            "r_min": float(spheres.radii.min()),
            "r_max": float(spheres.radii.max()),
        },
    )


# A template's header comes from its stair-step cells, so it differs from the
# STL's exact mass properties by the discretisation error (Table 2: below
# 0.2 % in volume and 0.5 % in inertia at 50 cells a side); more than this
# means the molecule file does not describe that grain.
MOLECULE_TOLERANCE = 0.05


def molecule_vs_stl(template: Template, mesh: trimesh.Trimesh, density: float) -> dict:
    """Relative differences between a template's mass and inertia (about its
    centre of mass) and the exact ones of the closed mesh it was made from.
    The template lies in its own centre-of-mass frame, the mesh in the STL's:
    both quantities are independent of that shift."""
    p = template.props
    mass = density * mesh.volume
    inertia = density * np.asarray(mesh.moment_inertia)
    return {
        "mass": abs(p.mass - mass) / mass,
        "inertia": float(np.linalg.norm(p.inertia - inertia) / np.linalg.norm(inertia)),
    }


def check_molecule_against_stl(template: Template, stl: Path | str, density: float) -> dict:
    """Refuse a template whose mass properties disagree with its STL."""
    errors = molecule_vs_stl(template, load_mesh(stl), density)
    bad = {k: v for k, v in errors.items() if v > MOLECULE_TOLERANCE}
    if bad:
        listed = ", ".join(f"{k} off by {100 * v:.2g} %" for k, v in bad.items())
        raise ValueError(
            f"{template.name}: mass properties disagree with {stl} ({listed}; "
            f"at most {100 * MOLECULE_TOLERANCE:g} % allowed)"
        )
    return errors


def sphere_union_vs_stl(template: Template, mesh: trimesh.Trimesh, n: int = 96) -> dict:
    """Relative volume and inertia errors of the union of a template's spheres
    (the shape its contacts see; its header's mass properties are the
    stair-step cells') against the closed mesh it approximates, per unit
    density. The union is measured by counting the points of an n^3 grid
    over its bounding box (resolution error ~ 1/n of the surface layer)."""
    c, r = np.asarray(template.centres), template.diameters / 2.0
    lo, hi = (c - r[:, None]).min(axis=0), (c + r[:, None]).max(axis=0)
    h = (hi - lo) / n
    axes = [lo[k] + (np.arange(n) + 0.5) * h[k] for k in range(3)]
    inside = np.zeros((n, n, n), dtype=bool)
    for centre, radius in zip(c, r):  # each sphere marks the grid points of its own box
        first = np.maximum(np.floor((centre - radius - lo) / h).astype(int), 0)
        last = np.minimum(np.ceil((centre + radius - lo) / h).astype(int), n)
        x, y, z = (axes[k][first[k] : last[k]] - centre[k] for k in range(3))
        ball = x[:, None, None] ** 2 + y[None, :, None] ** 2 + z[None, None, :] ** 2 <= radius**2
        inside[first[0] : last[0], first[1] : last[1], first[2] : last[2]] |= ball
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    p = grid[inside]
    cell = float(np.prod(h))
    volume = len(p) * cell
    rel = p - p.mean(axis=0)
    inertia = cell * (np.einsum("ij,ij->i", rel, rel).sum() * np.eye(3) - rel.T @ rel)
    stl_vol = mesh.volume
    stl_inertia = np.asarray(mesh.moment_inertia)
    return {
        "volume_error": abs(volume - stl_vol) / stl_vol,
        "inertia_error": float(np.linalg.norm(inertia - stl_inertia) / np.linalg.norm(stl_inertia)),
    }
