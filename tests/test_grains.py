"""Stair-step discretisation (Eq. 8-10), Moller-Trumbore and the greedy MSA."""

import numpy as np
import pandas as pd
import pytest
import trimesh
from mpl_toolkits.mplot3d import Axes3D

from powderbed.analysis.bodies import lens_volume
from powderbed.grains.grain import msa_report, table2_row, voxel_report
from powderbed.grains.msa import (
    FIT_PASSES,
    dense_greedy_cover,
    fit_spheres,
    greedy_cover,
    union_errors,
)
from powderbed.grains.voxels import discretise, mass_properties, moller_trumbore


def _sphere():
    return trimesh.creation.icosphere(subdivisions=5, radius=1.0)


def _box():
    return trimesh.creation.box(extents=(2.0, 1.0, 0.5))


def _capsule():
    return trimesh.creation.capsule(height=1.0, radius=0.5, count=[48, 48])


def test_moller_trumbore_on_known_rays():
    v0, v1, v2 = (np.array([[0.0, 0, 0]]), np.array([[1.0, 0, 0]]), np.array([[0.0, 1, 0]]))
    up = np.array([0.0, 0.0, 1.0])
    cases = {
        (0.2, 0.2): True,  # interior
        (0.5, 0.5): True,  # on the hypotenuse edge
        (0.0, 0.0): True,  # through a vertex
        (0.6, 0.6): False,  # outside
        (-0.1, 0.5): False,
    }
    for (x, y), expected in cases.items():
        t, hit = moller_trumbore(np.array([[x, y, -2.0]]), up, v0, v1, v2)
        assert hit[0] == expected, (x, y)
        if expected:
            assert t[0] == pytest.approx(2.0)
    # a ray parallel to the triangle's plane never hits
    _, hit = moller_trumbore(np.array([[0.2, 0.2, 0.0]]), np.array([1.0, 0, 0]), v0, v1, v2)
    assert not hit[0]


def test_rays_through_edges_and_vertices_keep_parity():
    # a box whose mesh edges and vertices line up with the cell columns
    m = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    cells = discretise(m.vertices, m.faces, 10)
    assert cells.inside.all()  # every column crossing correctly counted


@pytest.mark.parametrize(
    "make, exact_volume, exact_izz",
    [
        (_box, 1.0, (2.0**2 + 1.0**2) / 12.0),
        (_sphere, 4.0 / 3.0 * np.pi, 2.0 / 5.0 * 4.0 / 3.0 * np.pi),
        (_capsule, None, None),
    ],
)
def test_stair_step_volume_and_inertia_converge(make, exact_volume, exact_izz):
    m = make()
    volume = exact_volume or m.volume
    izz = exact_izz or m.moment_inertia[2, 2]
    errors = []
    for n in (20, 40, 80):
        p = mass_properties(discretise(m.vertices, m.faces, n), 1.0)
        errors.append((abs(p["volume"] - volume) / volume, abs(p["inertia"][2, 2] - izz) / izz))
    assert errors[-1][0] < 0.01 and errors[-1][1] < 0.02
    assert errors[-1][0] <= errors[0][0] + 1e-12
    assert errors[-1][1] <= errors[0][1] + 1e-12


@pytest.mark.parametrize("n", [10, 20])
def test_table2_errors_of_a_box_are_its_cells_own_inertia(n):
    """The bounding box of a box is the box: its n^3 cells fill it (no
    volume error), and point masses at their centres miss each cell's own
    inertia, (h^2 / 12) per axis against the box's L^2 / 12, so every
    component of Eq. 9 is (1 - 1/n^2) of the exact one: an error of 1/n^2
    in any norm against the mesh's exact inertia."""
    box = _box()
    row = table2_row(box, voxel_report(box, n, density=1.0)[1], density=1.0)
    assert row["volume_error_x1e4"] == pytest.approx(0.0, abs=1e-9)
    assert row["inertia_error_2norm_x1e3"] == pytest.approx(1e3 / n**2, rel=1e-9)
    assert row["inertia_error_infnorm_x1e3"] == pytest.approx(1e3 / n**2, rel=1e-9)


def test_boundary_cells_are_the_skin():
    m = _sphere()
    c = discretise(m.vertices, m.faces, 30)
    internal = c.inside & ~c.boundary
    assert c.boundary.sum() > 0 and internal.sum() > c.boundary.sum()
    # no internal cell touches an outside cell
    outside = np.pad(~c.inside, 1, constant_values=True)
    for axis in range(3):
        for shift in (-1, 1):
            assert not (internal & np.roll(outside, shift, axis)[1:-1, 1:-1, 1:-1]).any()


def test_too_few_cells_are_refused():
    m = _box()
    with pytest.raises(ValueError, match="below 10"):
        discretise(m.vertices, m.faces, 9)


@pytest.fixture(scope="module")
def capsule_cells():
    m = _capsule()
    return discretise(m.vertices, m.faces, 30)


def test_msa_covers_every_cell(capsule_cells):
    c = capsule_cells
    for sf in (1.0, 3.0, 5.0):
        s = greedy_cover(c, sf)
        pts = c.centres(c.inside)
        d = np.linalg.norm(pts[:, None, :] - s.centres[None, :, :], axis=2)
        assert (d <= s.radii[None, :] + 1e-9).any(axis=1).all()


def test_sphere_count_falls_with_smoothing(capsule_cells):
    counts = [len(greedy_cover(capsule_cells, sf).radii) for sf in (1.0, 3.0, 5.0)]
    assert counts[0] > counts[1] >= counts[2] >= 1


@pytest.mark.slow
def test_lazy_greedy_matches_the_dense_matrix_greedy(capsule_cells):
    """The paper's algorithm on its N x N_int matrix chooses the same spheres."""
    for sf in (1.0, 3.0):
        lazy = greedy_cover(capsule_cells, sf)
        dense = dense_greedy_cover(capsule_cells, sf)
        assert len(lazy.radii) == len(dense.radii)
        assert np.allclose(np.sort(lazy.radii), np.sort(dense.radii))


def test_smoothing_below_one_is_refused(capsule_cells):
    with pytest.raises(ValueError, match="smoothing"):
        greedy_cover(capsule_cells, 0.5)


def test_the_covering_union_holds_every_cell_and_its_volume_is_counted(capsule_cells):
    c = capsule_cells
    s = greedy_cover(c, 3.0)
    errors = union_errors(c, s)
    assert errors["deficit"] == 0.0 and errors["excess"] > 0.05
    cells_volume = c.inside.sum() * c.cell_volume
    assert errors["union_volume"] == pytest.approx(cells_volume * (1 + errors["excess"]), rel=1e-12)


@pytest.mark.parametrize("make", [_sphere, _box, _capsule])
@pytest.mark.parametrize("smoothing", [3.0, 5.0])
def test_fitted_radii_keep_the_grains_volume_and_shape(make, smoothing):
    """The covering radii overshoot the surface by S_F w / 2; fitted, the
    spheres' union has the cells' volume to within 5 % (measured: at most
    3.9 % off, the flat box at S_F 5) and at most half the covering union's
    wrong cells (measured 0.21-0.47x)."""
    m = make()
    cells = discretise(m.vertices, m.faces, 40)
    covering = greedy_cover(cells, smoothing)
    fitted = fit_spheres(cells, covering)
    # each sweep moves a centre by at most one cell along one axis
    moved = np.abs(fitted.centres - covering.centres) / cells.width
    assert np.allclose(moved, np.round(moved)) and (moved.sum(axis=1) <= FIT_PASSES + 1e-9).all()
    w = float(cells.width.max())
    assert (fitted.radii >= covering.core_radii + w / 2 - 1e-12).all()
    assert (fitted.radii <= covering.radii + 1e-12).all()
    before, after = union_errors(cells, covering), union_errors(cells, fitted)
    volume = cells.inside.sum() * cells.cell_volume
    assert after["union_volume"] == pytest.approx(volume, rel=0.05)
    assert after["excess"] + after["deficit"] <= 0.5 * (before["excess"] + before["deficit"])


def test_at_smoothing_one_there_is_nothing_to_fit(capsule_cells):
    covering = greedy_cover(capsule_cells, 1.0)
    assert fit_spheres(capsule_cells, covering) is covering


def test_fig10_draws_each_grain_across_most_of_its_panel(tmp_path):
    """Six 200 µm rods of five spheres: in every panel of the 2 x 3 grid the
    drawn grain spans at least half the panel's width."""
    from PIL import Image

    from powderbed.figures.grains import plot_grains

    x = np.linspace(-80e-6, 80e-6, 5)
    spheres = pd.DataFrame(
        {
            "grain": np.repeat([f"grain{k}" for k in range(1, 7)], 5),
            "x": np.tile(x, 6),
            "y": 0.0,
            "z": 0.0,
            "diameter": 40e-6,
        }
    )
    plot_grains(spheres, tmp_path / "fig10.png")
    image = np.asarray(Image.open(tmp_path / "fig10.png").convert("L"))
    panels = image[: int(image.shape[0] * 6.4 / 7.4)]  # above the colour bar's inch
    for row in np.array_split(panels, 2, axis=0):
        for panel in np.array_split(row, 3, axis=1):
            # below the panel's title
            drawn = np.nonzero((panel[panel.shape[0] // 10 :] < 200).any(axis=0))[0]
            assert np.ptp(drawn) > 0.5 * panel.shape[1]


@pytest.mark.parametrize("n", [20, 30, 40])
def test_the_fine_grid_scores_the_union_closer_to_its_exact_errors(n):
    """At S_F 5 the unit sphere's molecule is one ball, centred on a cell
    centre (half a cell off the sphere's along each axis, n being even), so
    its union's excess and deficit against the sphere are lens volumes.
    Counted on the (2n)^3 cells they fall within 0.0025 of them (measured at
    most 0.0016), each closer than on the n^3 cells the ball was fitted on
    (off by up to 0.008 at these n)."""
    mesh = _sphere()
    template, summary = msa_report(mesh, n, 5.0, 1.0, "sphere")
    assert summary["n_spheres"] == 1 and summary["fine_cells"] == 2 * n
    com = mass_properties(discretise(mesh.vertices, mesh.faces, n), 1.0)["com"]
    r = template.diameters[0] / 2.0
    common = lens_volume(1.0, r, float(np.linalg.norm(template.centres[0] + com)))
    ball = 4.0 / 3.0 * np.pi
    exact = {"excess": (ball * r**3 - common) / ball, "deficit": (ball - common) / ball}
    for key, value in exact.items():
        fit, fine = summary[f"union_{key}"], summary[f"union_{key}_fine"]
        assert abs(fine - value) <= 0.0025, key
        assert abs(fine - value) < abs(fit - value), key
    assert summary["union_volume_fine"] == pytest.approx(ball * r**3, rel=0.01)


def test_figs_9_and_10_draw_every_sphere_with_its_own_centre_and_diameter(tmp_path, monkeypatch):
    """Each panel draws its group's spheres, each at its row's centre with its
    row's `diameter` (the molecule's), never the table's other diameters."""
    from powderbed.figures.grains import plot_grains, plot_smoothing

    drawn = []  # (axes, centre, radius) of every sphere drawn, in µm
    surface = Axes3D.plot_surface

    def record(ax, x, y, z, **kwargs):
        # the surfaces' first and last rows are the poles
        top, bottom = (np.array([a[k, 0] for a in (x, y, z)]) for k in (0, -1))
        drawn.append((ax, (top + bottom) / 2, np.linalg.norm(top - bottom) / 2))
        return surface(ax, x, y, z, **kwargs)

    monkeypatch.setattr(Axes3D, "plot_surface", record)
    rng = np.random.default_rng(0)
    n = 24
    spheres = pd.DataFrame(
        {
            "grain": np.repeat(["grain1", "grain2"], n // 2),
            "smoothing": np.tile(np.repeat([1.0, 3.0, 5.0], 4), 2),
            "x": rng.uniform(-50e-6, 50e-6, n),
            "y": rng.uniform(-50e-6, 50e-6, n),
            "z": rng.uniform(-20e-6, 20e-6, n),
            "diameter": rng.uniform(10e-6, 30e-6, n),
        }
    )
    # another set's diameters beside the molecule's, which the figures must not draw
    spheres["covering_diameter"] = 1.3 * spheres["diameter"]
    # as the rule draws them: Fig. 9 one grain at every S_F, Fig. 10 one S_F
    figures = (
        (plot_smoothing, spheres[spheres["grain"] == "grain1"], "smoothing"),
        (plot_grains, spheres[spheres["smoothing"] == 5.0], "grain"),
    )
    for plot, table, by in figures:
        drawn.clear()
        plot(table, tmp_path / "fig.png")
        panels = list(dict.fromkeys(ax for ax, _, _ in drawn))
        groups = [g for _, g in table.groupby(by)]
        assert len(panels) == len(groups)
        for ax, g in zip(panels, groups):
            centres = np.array([c for a, c, _ in drawn if a is ax])
            radii = np.array([r for a, _, r in drawn if a is ax])
            np.testing.assert_allclose(centres, g[["x", "y", "z"]].to_numpy() * 1e6)
            np.testing.assert_allclose(radii, g["diameter"].to_numpy() / 2 * 1e6)
