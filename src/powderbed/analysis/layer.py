"""The layer a spreader leaves, over a footprint of the bed (docs/model.md,
"The layer measures"): what it deposits into its nominal thickness
(`layer_packing`), the paper's Voronoi box with its top at the spreader's
lowest point (`gap_box_packing`), its mass per unit area (`deposited_mass`)
and the share of the floor it leaves bare (`bare_fraction`)."""

import numpy as np
import pandas as pd

from powderbed.analysis.voronoi import GHOST_RADII, laguerre_volumes, solid_fraction

# [D]: a point of the footprint is bare where the layer's surface lies at
# most this above the floor's top. On the wall any value below 1/2 gives the
# same share, the area no body lies over (a sphere of D there has its centre
# at least D/2 up). On the rough base a sphere of D resting in a hollow of
# the base's spheres (its centre 1.21 D up where four of them touch in a
# square, 1.32 D where three do) still covers its disc at 0.25 D (99.6 % of
# its radius in the square hollow); only a body sunk into a hole of the base,
# its top within a quarter diameter of the base's, counts as the base's
# roughness, not as a layer on it.
BARE_HEIGHT = 0.25


def layer_packing(
    spheres: pd.DataFrame,
    volumes: pd.Series,
    footprint: np.ndarray,
    surface: float,
    gap: float | None,
) -> dict:
    """The layer's packing fraction as powder-bed experiments measure it:
    the solid volume per unit area of the footprint (every body whose centre,
    the mean of its sphere centres, lies over it: bodies cut by its edges
    count whole or not at all, which cancels on average) divided by the
    layer's height: the spreader's `gap` (`phi_layer_gap`; NaN without one)
    and the mean surface height above the floor, `surface`
    (`phi_layer_surface`)."""
    centres = spheres.groupby("body")[["y"]].mean()["y"]
    over = centres[(centres >= footprint[1][0]) & (centres <= footprint[1][1])].index
    area = float(np.prod(np.diff(footprint, axis=1)))
    solid_height = float(volumes.loc[over].sum()) / area
    return {
        "layer_solid_height": solid_height,
        "phi_layer_gap": solid_height / gap if gap else np.nan,
        "phi_layer_surface": solid_height / surface,
        "n_bodies_layer": int(len(over)),
    }


def deposited_mass(solid_height: float, density: float | None) -> float:
    """The layer's mass per unit area (kg/m2), what a machine's powder dose
    sees: its solid volume per unit footprint area, `solid_height` (m),
    times the particles' `density` (kg/m3); NaN without one."""
    return solid_height * density if density is not None else np.nan


def bare_fraction(heights: np.ndarray, floor: float, diameter: float) -> float:
    """The share of the footprint's surface `heights` (m above the wall, by
    `surface_heights` over the bed's bodies: 0 where none lies, the base's
    spheres not among them) at most BARE_HEIGHT `diameter`s above the
    floor's top, `floor`: where no body covers the floor, the bare patches
    and streaks a user sees. The layer's coverage is 1 - bare_fraction."""
    return float(np.mean(np.asarray(heights) <= floor + BARE_HEIGHT * diameter))


def gap_box_packing(
    spheres: pd.DataFrame,
    base: pd.DataFrame,
    volumes: pd.Series,
    footprints: dict[str, np.ndarray],
    z_range: tuple[float, float | None],
    box: np.ndarray,
    periodic: tuple[bool, bool, bool],
) -> dict:
    """phi_s of the paper's box read literally (Haeri 2017, Section 2.2: the
    box away from both ends and the bed's surface), its top at the
    spreader's lowest point: the Voronoi solid fraction of the bodies wholly
    inside it (every sphere centre) over each of the `footprints` (x and y
    ranges), by the suffix its keys get (`phi_s_gap{suffix}`, with
    `n_bodies_gap{suffix}` and, empty when measured, the reason it is NaN in
    `phi_s_gap{suffix}_missing`). The box spans `z_range`: from the bottom of
    the interior packing's box to the top, the floor's top plus the gap
    (None: no gap given, nothing measured).

    The cells are clipped at the top: the spheres whose centres lie below it
    are tessellated once, for every footprint, in the bed's `box` cut off at
    the top (not periodic in z), so the top layer's cells reach up to the
    top plane and the void between the layer's surface and the spreader
    counts in them. The spheres with centres above the top are left out of
    this tessellation, so the space below the plane that their cells would
    take goes to their neighbours: that is the definition. The `base`'s
    spheres bound the bottom cells; they are not measured. `volumes` are the
    bodies' true volumes, by body."""
    bottom, top = z_range
    if top is None:
        return _no_gap_box(footprints, "no gap given: the box's top is the spreader's lowest point")
    empty = f"no body lies wholly inside the gap box: z {bottom:.3g} to {top:.3g} m"
    below = spheres["z"].to_numpy() < top
    if not below.any():
        return _no_gap_box(footprints, empty)
    bounding = base[base["z"] < top]
    container = np.array(box, float)
    container[2, 1] = top
    xyz = spheres[["x", "y", "z"]].to_numpy()
    tessellated = laguerre_volumes(
        np.vstack([xyz[below], bounding[["x", "y", "z"]].to_numpy()]),
        np.concatenate([spheres["radius"].to_numpy()[below], bounding["radius"].to_numpy()]),
        container,
        (periodic[0], periodic[1], False),
        ghost_cutoff=GHOST_RADII * spheres["radius"].max(),
    )[: int(below.sum())]
    # a sphere above the top has no cell; its body is never wholly inside
    cells = np.zeros(len(spheres))
    cells[below] = tessellated
    body = spheres["body"].to_numpy()
    cell_of_body = pd.Series(cells).groupby(body).sum()
    measured = {}
    for suffix, footprint in footprints.items():
        footprint = np.asarray(footprint, float)
        inside = (
            below
            & (xyz[:, 2] >= bottom)
            & np.all((xyz[:, :2] >= footprint[:, 0]) & (xyz[:, :2] <= footprint[:, 1]), axis=1)
        )
        wholly = pd.Series(inside).groupby(body).all()
        chosen = wholly.index[wholly.to_numpy()]
        measured |= {
            f"phi_s_gap{suffix}": solid_fraction(cell_of_body, volumes.loc[chosen])
            if len(chosen)
            else np.nan,
            f"phi_s_gap{suffix}_missing": "" if len(chosen) else empty,
            f"n_bodies_gap{suffix}": int(len(chosen)),
        }
    return measured


def _no_gap_box(footprints: dict[str, np.ndarray], reason: str) -> dict:
    measured = {}
    for suffix in footprints:
        measured |= {
            f"phi_s_gap{suffix}": np.nan,
            f"phi_s_gap{suffix}_missing": reason,
            f"n_bodies_gap{suffix}": 0,
        }
    return measured
