"""Bed quality: phi_s over a measurement box and epsilon over the surface."""

import numpy as np
import pandas as pd

from powderbed.analysis.bodies import resting_bodies, union_volume
from powderbed.analysis.roughness import roughness, sample_grid, surface_heights
from powderbed.analysis.voronoi import laguerre_volumes, solid_fraction
from powderbed.dem.dump import Bed

# two bodies touch when their surfaces are closer than this fraction of the
# mean sphere radius (a settled contact overlaps; a flowing one may just part)
CONTACT_GAP = 0.1


def _period(bed: Bed) -> float | None:
    return float(bed.box[0][1] - bed.box[0][0]) if bed.periodic[0] else None


def analyse_bed(
    bed: Bed,
    footprint: np.ndarray | None = None,
    z_range: tuple[float, float | None] = (0.0, None),
    depth: float | None = None,
    n_samples: int = 5000,
    type_volumes: dict[int, float] | None = None,
    mean_volume: float | None = None,
) -> dict:
    """phi_s of the bodies lying wholly (every sphere centre) inside the
    measurement box, and epsilon (Eq. 11) from `n_samples` surface heights
    over the box's footprint.

    `footprint` (2 x 2: x and y ranges) defaults to the full width and the
    bed's length less 15 % at each end. The box spans `z_range`; an open top
    (None) lies `depth` below the mean surface height over the footprint
    (default: two sphere diameters), since Voronoi cells next to free space
    stretch into it and would count it as void.

    Only bodies resting on the wall through a chain of contacts are the bed:
    bodies in flight at the end of a run (thrown by the spreader) are left
    out of both measures and counted as `n_airborne`.

    A body's volume is its template's (`type_volumes`, by atom type: the
    stair-step volume of a grain, the exact union of a rod), else the union of
    its spheres. Eq. 11 divides by the cube root of `mean_volume` (V_p),
    by default the mean body volume of the bed.
    """
    everything = bed.spheres
    resting = resting_bodies(everything, _period(bed), CONTACT_GAP * everything["radius"].mean())
    s = everything[everything["body"].isin(resting)]
    xyz = s[["x", "y", "z"]].to_numpy()
    r = s["radius"].to_numpy()
    if footprint is None:
        y0, y1 = s["y"].min(), s["y"].max()
        trim = 0.15 * (y1 - y0)
        footprint = np.array([bed.box[0], [y0 + trim, y1 - trim]])
    xy = sample_grid(tuple(footprint[0]), tuple(footprint[1]), n_samples)
    h = surface_heights(xyz, r, xy, _period(bed))
    z_top = z_range[1]
    if z_top is None:
        z_top = h.mean() - (4.0 * r.max() if depth is None else depth)
    box = np.array([*np.asarray(footprint, float), [z_range[0], z_top]])

    cells = laguerre_volumes(xyz, r, bed.box, bed.periodic, ghost_cutoff=6.0 * r.max())
    inside = np.all((xyz >= box[:, 0]) & (xyz <= box[:, 1]), axis=1)
    by_body = pd.DataFrame({"body": s["body"], "cell": cells, "inside": inside}).groupby("body")
    wholly_inside = by_body["inside"].all()
    chosen = wholly_inside.index[wholly_inside.to_numpy()]
    if type_volumes is None:
        volumes = pd.Series(
            {
                b: union_volume(g[["x", "y", "z"]].to_numpy(), g["radius"].to_numpy())
                for b, g in s.groupby("body")
            }
        )
    else:
        volumes = s.groupby("body")["type"].first().map(type_volumes)
        if volumes.isna().any():
            unknown = sorted(set(s["type"]) - set(type_volumes))
            raise ValueError(f"atom types {unknown} have no template volume")
    if mean_volume is None:
        mean_volume = float(volumes.mean())
    # a layer too thin to hold a body below its surface has no phi_s: NaN, not a crash
    phi = solid_fraction(by_body["cell"].sum(), volumes.loc[chosen]) if len(chosen) else np.nan
    return {
        "phi_s": phi,
        # the roughness of Eq. 11
        "epsilon": roughness(h, mean_volume),
        "n_bodies": int(len(chosen)),
        "n_bodies_total": int(len(volumes)),  # resting ones
        "n_airborne": int(everything["body"].nunique() - len(resting)),
        "mean_height": float(h.mean()),
        "n_height_samples": int(len(h)),
        "box": box.tolist(),
    }
