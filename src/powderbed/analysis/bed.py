"""Bed quality: phi_s over a measurement box and epsilon over the surface."""

import numpy as np
import pandas as pd

from powderbed.analysis.bodies import union_volume
from powderbed.analysis.dump import Bed
from powderbed.analysis.roughness import roughness, sample_grid, surface_heights
from powderbed.analysis.voronoi import laguerre_volumes, solid_fraction


def default_box(bed: Bed) -> np.ndarray:
    """Without a given box: the full width, the bed's length less 15 % at each
    end, and from the bottom to two sphere diameters below the mean surface."""
    s = bed.spheres
    y0, y1 = s["y"].min(), s["y"].max()
    trim = 0.15 * (y1 - y0)
    xy = sample_grid(tuple(bed.box[0]), (y0 + trim, y1 - trim), 2000)
    h = surface_heights(s[["x", "y", "z"]].to_numpy(), s["radius"].to_numpy(), xy, _period(bed))
    top = h.mean() - 4.0 * s["radius"].max()
    return np.array([bed.box[0], [y0 + trim, y1 - trim], [bed.box[2][0], top]])


def _period(bed: Bed) -> float | None:
    return float(bed.box[0][1] - bed.box[0][0]) if bed.periodic[0] else None


def analyse_bed(bed: Bed, box: np.ndarray | None = None, n_samples: int = 5000) -> dict:
    """phi_s of the bodies lying wholly (every sphere centre) inside `box`, and
    epsilon (Eq. 11) from `n_samples` surface heights over the box's x-y extent."""
    s = bed.spheres
    box = default_box(bed) if box is None else np.asarray(box, float)
    xyz = s[["x", "y", "z"]].to_numpy()
    r = s["radius"].to_numpy()
    cells = laguerre_volumes(xyz, r, bed.box, bed.periodic, ghost_cutoff=6.0 * r.max())
    inside = np.all((xyz >= box[:, 0]) & (xyz <= box[:, 1]), axis=1)
    by_body = pd.DataFrame({"body": s["body"], "cell": cells, "inside": inside}).groupby("body")
    wholly_inside = by_body["inside"].all()
    chosen = wholly_inside.index[wholly_inside.to_numpy()]
    if len(chosen) == 0:
        raise ValueError(f"no body lies wholly inside the measurement box {box.tolist()}")
    groups = s.groupby("body")
    volumes = pd.Series(
        {b: union_volume(g[["x", "y", "z"]].to_numpy(), g["radius"].to_numpy()) for b, g in groups}
    )
    phi = solid_fraction(by_body["cell"].sum(), volumes.loc[chosen])
    xy = sample_grid(tuple(box[0]), tuple(box[1]), n_samples)
    h = surface_heights(xyz, r, xy, _period(bed))
    return {
        "phi_s": phi,
        "roughness": roughness(h, float(volumes.mean())),
        "n_bodies": int(len(chosen)),
        "n_bodies_total": int(len(volumes)),
        "mean_height": float(h.mean()),
        "n_height_samples": int(len(h)),
        "box": box.tolist(),
    }
