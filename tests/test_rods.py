"""Rod templates: the union's mass properties, against an independent count."""

import numpy as np
import pytest

from powderbed.grains.molecule import read_molecule, write_molecule
from powderbed.grains.rods import (
    rod_mass_properties,
    rod_sphere_centres,
    rod_template,
    spheres_for_aspect_ratio,
)
from tests.conftest import RHO, D


@pytest.mark.parametrize("ar, n", [(1.5, 2), (2.0, 3), (2.5, 4)])
def test_aspect_ratio_sets_sphere_count(ar, n):
    assert spheres_for_aspect_ratio(ar, 0.5) == n
    c = rod_sphere_centres(n, D, 0.5)
    length = c[:, 0].max() - c[:, 0].min() + D
    assert length / D == pytest.approx(ar)


def test_unreachable_aspect_ratio_is_refused():
    with pytest.raises(ValueError, match="1.7"):
        spheres_for_aspect_ratio(1.7, 0.5)


def _grid_mass_properties(centres, radius, density, h):
    """Independent: count cells of a fine grid inside any sphere."""
    lo = centres.min(axis=0) - radius
    hi = centres.max(axis=0) + radius
    axes = [np.arange(lo[k] + h / 2, hi[k], h) for k in range(3)]
    g = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    inside = np.zeros(len(g), bool)
    for c in centres:
        inside |= ((g - c) ** 2).sum(axis=1) <= radius**2
    p = g[inside]
    volume = inside.sum() * h**3
    com = p.mean(axis=0)
    r = p - com
    inertia = density * h**3 * (np.eye(3) * (r**2).sum() - r.T @ r)
    return volume, com, inertia


@pytest.mark.parametrize("n", [2, 3, 4])
def test_union_mass_properties_match_a_grid_count(n):
    props = rod_mass_properties(n, D, 0.5, RHO)
    volume, com, inertia = _grid_mass_properties(rod_sphere_centres(n, D, 0.5), D / 2, RHO, D / 120)
    assert props.volume == pytest.approx(volume, rel=2e-3)
    assert np.allclose(props.com, com, atol=1e-3 * D)
    assert np.allclose(props.inertia, inertia, rtol=5e-3, atol=5e-3 * inertia.max())


def test_overlap_is_not_counted_twice():
    # two spheres half a diameter apart: the lens shared is removed once
    props = rod_mass_properties(2, D, 0.5, RHO)
    sphere = np.pi / 6 * D**3
    r, d = D / 2, D / 2
    lens = np.pi * (2 * r - d) ** 2 * (d**2 + 4 * d * r) / (12 * d)
    assert props.volume == pytest.approx(2 * sphere - lens, rel=1e-9)
    assert props.volume < 2 * sphere


@pytest.mark.slow
def test_molecule_file_round_trip_and_lammps_reads_it(tmp_path, lmp):
    t = rod_template(2.5, D, 0.5, RHO)
    path = tmp_path / "rod.mol"
    write_molecule(path, t)
    back = read_molecule(path, RHO)
    assert back.props.mass == pytest.approx(t.props.mass, rel=1e-9)
    assert np.allclose(back.props.inertia, t.props.inertia, rtol=1e-9)
    assert back.props.volume == pytest.approx(t.props.volume, rel=1e-9)
    lmp.commands_list(
        [
            "units si",
            "atom_style sphere",
            "region b block 0 1 0 1 0 1",
            "create_box 1 b",
            f"molecule rod {path}",
        ]
    )
    assert lmp.has_id("molecule", "rod")
