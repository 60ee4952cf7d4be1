"""Bed quality: phi_s over a measurement box and epsilon over the surface."""

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from powderbed.analysis.bodies import resting_bodies, union_volume, unwrapped
from powderbed.analysis.layer import (
    bare_fraction,
    deposited_mass,
    gap_box_packing,
    layer_packing,
)
from powderbed.analysis.roughness import roughness, sample_grid, surface_heights
from powderbed.analysis.voronoi import GHOST_RADII, laguerre_volumes, solid_fraction
from powderbed.dem.base import BASE_HEIGHT
from powderbed.dem.dump import Bed, read_dump
from powderbed.dem.spreading import FINAL_DUMP, RUN_SUMMARY
from powderbed.dem.summaries import RunSummary, base_type

# two bodies touch when their surfaces are closer than this fraction of the
# mean sphere radius (a settled contact overlaps; a flowing one may just part)
CONTACT_GAP = 0.1
# [D]: `phi_s_lifted`'s box starts this far above the floor, leaving the
# bottom layer out. On a flat wall the void between the wall and the bottom
# layer lies wholly in that layer's cells; on the rough base the base's cells
# (not measured) take part of it. The paper's box starts at the wall, so
# phi_s does; phi_s_lifted is how floors compare alike (docs/results.md: the
# wall layer lowers the smooth wall's phi_s by about 0.03 on the 24 D bed).
WALL_LAYER = 1.0
# [D], issue 28: on the default scene the bottom layer of the box slides at
# most this far along the floor (floor_slip, each run's median, pour to end)
SLIP_BOUND = 0.5
# more of the bodies over the layer than this in flight when the bed is
# measured: the layer has not come to rest (spreading.settle_time)
IN_FLIGHT_LIMIT = 0.1
# [D]: the `_bed` footprint is the whole bed less this at each end, where
# the layer is its edge (the bed's slope as poured, where the spreader first
# met it and where the heap left it) rather than a layer
BED_END_MARGIN = 2.0


def period_x(bed: Bed) -> float | None:
    """The bed's period along x (m), None if x is not periodic."""
    return float(bed.box[0][1] - bed.box[0][0]) if bed.periodic[0] else None


@dataclass
class RestingLayer:
    """What a spread bed is measured on: the spheres of the bodies resting on
    the floor (`spheres`), the rough base's (`base`, empty on the wall), the
    floor's top the layer's heights count from (m), the bodies counted out
    (`counts`) and the warnings about them."""

    spheres: pd.DataFrame
    base: pd.DataFrame
    floor: float
    counts: dict
    warnings: list


def resting_layer(
    bed: Bed,
    floor: float | None = None,
    base_type: int | None = None,
    all_bodies: bool = False,
    bed_end: float = np.inf,
) -> RestingLayer:
    """The bodies resting on the floor (at z = `floor`; by default the lowest
    sphere's bottom) through a chain of contacts, or every body with
    `all_bodies`; the base's spheres (atom type `base_type`) apart. Counted
    out: `n_airborne` (in flight), of them `n_airborne_layer` over the layer
    (centre short of `bed_end`, y in m), and `n_overflow` (beyond it). A bed
    where no body rests is refused; warnings where most bodies are airborne
    or more than IN_FLIGHT_LIMIT of those over the layer are in flight."""
    everything = bed.spheres
    if floor is None:
        floor = float((everything["z"] - everything["radius"]).min())
    is_base = (
        everything["type"] == base_type
        if base_type is not None
        else pd.Series(False, everything.index)
    )
    base_bodies = everything.loc[is_base, "body"].unique()
    if all_bodies:
        resting = everything.loc[~is_base, "body"].unique()
    else:
        tolerance = CONTACT_GAP * everything["radius"].mean()
        resting = resting_bodies(everything, period_x(bed), tolerance, floor)
        resting = resting[~np.isin(resting, base_bodies)]
    base = everything[is_base]
    # the layer's heights count from the floor the bed lies on
    layer_floor = float((base["z"] + base["radius"]).max()) if len(base) else floor
    everything = everything[~is_base]
    if len(resting) == 0:
        raise ValueError(
            f"no body rests on the floor at z = {floor:g} (none touches it, nor a body that "
            "does): set the floor (--floor Z) or measure every body (--all-bodies)"
        )
    n_bodies_dumped = everything["body"].nunique()
    warnings = []
    if len(resting) < 0.5 * n_bodies_dumped:
        warnings.append(
            f"{n_bodies_dumped - len(resting)} of {n_bodies_dumped} bodies are airborne (no "
            f"chain of contacts to the floor at z = {floor:g}) and left out; a packing "
            "without contacts is measured whole with --all-bodies"
        )
    centre_y = everything.groupby("body")["y"].mean()
    over_layer = centre_y.index[centre_y.to_numpy() <= bed_end]
    airborne_layer = int((~over_layer.isin(resting)).sum())
    if airborne_layer > IN_FLIGHT_LIMIT * len(over_layer):
        warnings.append(
            f"{airborne_layer} of the {len(over_layer)} bodies over the layer are in flight: "
            "the layer has not come to rest (lengthen spreading.settle_time)"
        )
    return RestingLayer(
        spheres=everything[everything["body"].isin(resting)],
        base=base,
        floor=layer_floor,
        counts={
            "n_airborne": int(n_bodies_dumped - len(resting)),
            "n_airborne_layer": airborne_layer,
            "n_overflow": int(n_bodies_dumped - len(over_layer)),
        },
        warnings=warnings,
    )


def bodies_inside(spheres: pd.DataFrame, box: np.ndarray) -> pd.Index:
    """The bodies whose every sphere centre lies inside `box` (3 x 2, m)."""
    xyz = spheres[["x", "y", "z"]].to_numpy()
    inside = np.all((xyz >= box[:, 0]) & (xyz <= box[:, 1]), axis=1)
    wholly = pd.Series(inside).groupby(spheres["body"].to_numpy()).all()
    return wholly.index[wholly.to_numpy()]


def analyse_bed(
    bed: Bed,
    footprint: np.ndarray | None = None,
    z_range: tuple[float, float | None] = (0.0, None),
    depth: float | None = None,
    n_samples: int = 5000,
    type_volumes: dict[int, float] | None = None,
    mean_volume: float | None = None,
    floor: float | None = None,
    all_bodies: bool = False,
    gap: float | None = None,
    bed_end: float = np.inf,
    base_type: int | None = None,
    *,
    density: float | None = None,
    bed_footprint: np.ndarray | None = None,
    diameter: float | None = None,
    lifted: float | None = None,
) -> dict:
    """Every measure of a bed, each from its function, on the bodies resting
    on the floor (`resting_layer`): the measurement box and the surface
    heights over its footprint (`measurement_box`), the run's one Laguerre
    tessellation of the whole bed (`body_cells`), the paper's phi_s in the
    box and in the box lifted to `lifted` (`interior_packing`), phi_s by the
    spheres' union beside the templates' volumes (`union_packing`), the layer
    measures and the gap box (`layer_measures`), and epsilon (Eq. 11, from
    `n_samples` heights; V_p `mean_volume`, by default the mean body volume).

    `footprint` (2 x 2: x and y ranges) defaults to the full width and the
    bed's length less 15 % at each end. The box spans `z_range`; an open top
    (None) lies `depth` below the mean surface height over the footprint
    (default: two sphere diameters), since Voronoi cells next to free space
    stretch into it and would count it as void. A box that holds no whole
    body has no phi_s: NaN, with a warning and the reason in `phi_s_missing`.

    Bodies resting on the floor (at z = `floor`; by default the lowest
    sphere's bottom) through a chain of contacts are the bed; those in flight
    are counted as `n_airborne`, and `all_bodies` measures every body. Bodies
    beyond `bed_end` (y, m; where the pass ended) are the overflow
    (`n_overflow`). The spheres of atom type `base_type` are a rough base:
    the bottom cells end at theirs and the layer's height counts from their
    top; they are not measured. A body's volume is its template's
    (`type_volumes`, by atom type), else the union of its spheres. `density`
    (kg/m3) gives the layer's mass, `diameter` the bare share's height
    (by default the largest sphere's), and `bed_footprint` (2 x 2) the layer
    measures again over it (suffix `_bed`).
    """
    rest = resting_layer(bed, floor, base_type, all_bodies, bed_end)
    s, warnings = rest.spheres, rest.warnings
    box, h = measurement_box(bed, s, footprint, z_range, depth, n_samples)
    footprint = box[:2]
    cells = body_cells(bed, rest)
    volumes = body_volumes(s, period_x(bed), type_volumes)
    if mean_volume is None:
        mean_volume = float(volumes.mean())
    interior = interior_packing(s, cells, volumes, box, float(h.mean()), lifted)
    if interior["phi_s_missing"]:
        warnings.append(f"phi_s is NaN: {interior['phi_s_missing']}")
    phi_s = {k: interior.pop(k) for k in ("phi_s", "phi_s_missing")}
    n_bodies = interior.pop("n_bodies")
    by_union = {}
    if type_volumes is not None:
        by_union, off = union_packing(s, cells, bed, box, type_volumes)
        warnings += off
    if diameter is None:
        diameter = 2.0 * float(s["radius"].max())
    layer = layer_measures(
        bed,
        rest,
        volumes,
        footprint,
        h,
        n_samples,
        z_range[0],
        gap,
        density,
        diameter,
        bed_footprint,
    )
    return {
        **phi_s,
        **interior,
        **layer,
        # the roughness of Eq. 11
        "epsilon": roughness(h, mean_volume),
        "n_bodies": n_bodies,
        "n_bodies_total": int(len(volumes)),  # resting ones
        **rest.counts,
        # the height of the floor the layer's heights count from (m)
        "floor_height": rest.floor,
        "mean_height": float(h.mean()),
        "n_height_samples": int(len(h)),
        "box": box.tolist(),
        # which volume each body got
        "body_volumes": "templates" if type_volumes is not None else "sphere union",
        **by_union,
        "warnings": warnings,
    }


def measurement_box(
    bed: Bed,
    spheres: pd.DataFrame,
    footprint: np.ndarray | None,
    z_range: tuple[float, float | None],
    depth: float | None,
    n_samples: int,
) -> tuple[np.ndarray, np.ndarray]:
    """The measurement box (3 x 2, m) and the surface heights sampled over
    its footprint (`analyse_bed`'s defaults: the full width and the bed's
    length less 15 % at each end; an open top `depth` below the mean surface,
    by default two sphere diameters)."""
    xyz, r = spheres[["x", "y", "z"]].to_numpy(), spheres["radius"].to_numpy()
    if footprint is None:
        y0, y1 = spheres["y"].min(), spheres["y"].max()
        trim = 0.15 * (y1 - y0)
        footprint = np.array([bed.box[0], [y0 + trim, y1 - trim]])
    xy = sample_grid(tuple(footprint[0]), tuple(footprint[1]), n_samples)
    h = surface_heights(xyz, r, xy, period_x(bed))
    z_top = z_range[1]
    if z_top is None:
        z_top = h.mean() - (4.0 * r.max() if depth is None else depth)
    return np.array([*np.asarray(footprint, float), [z_range[0], z_top]]), h


def body_cells(bed: Bed, rest: RestingLayer) -> pd.Series:
    """Each resting body's Laguerre cell volume (m^3, the sum over its
    spheres), by body: the run's one tessellation of the whole bed, which the
    box's phi_s, the lifted box's and the spheres' union all divide by. The
    rough base's spheres bound the bottom cells; only the bed's are kept."""
    s, base = rest.spheres, rest.base
    r = s["radius"].to_numpy()
    cells = laguerre_volumes(
        np.vstack([s[["x", "y", "z"]].to_numpy(), base[["x", "y", "z"]].to_numpy()]),
        np.concatenate([r, base["radius"].to_numpy()]),
        bed.box,
        bed.periodic,
        ghost_cutoff=GHOST_RADII * r.max(),
    )[: len(s)]
    return pd.Series(cells).groupby(s["body"].to_numpy()).sum()


def _no_body(inside: pd.Index, z: np.ndarray, mean_height: float) -> str:
    """Why a box has no phi_s (empty when it has): a layer too thin to hold a
    body below its surface gives NaN, not a crash."""
    if len(inside):
        return ""
    return (
        f"no body lies wholly inside the box: z {z[0]:.3g} to {z[1]:.3g} m, "
        f"the mean surface at {mean_height:.3g} m"
    )


def _phi(cells: pd.Series, body_volume: pd.Series, bodies: pd.Index) -> float:
    return solid_fraction(cells, body_volume.loc[bodies]) if len(bodies) else np.nan


def interior_packing(
    spheres: pd.DataFrame,
    cells: pd.Series,
    volumes: pd.Series,
    box: np.ndarray,
    mean_height: float,
    lifted: float | None,
) -> dict:
    """The paper's phi_s: the Voronoi solid fraction of the bodies lying
    wholly (every sphere centre) inside `box` (`n_bodies` of them; NaN with
    the reason in `phi_s_missing` when none does), and, given `lifted` (m),
    the same with the box's bottom there (`phi_s_lifted`)."""
    chosen = bodies_inside(spheres, box)
    out = {
        "phi_s": _phi(cells, volumes, chosen),
        "phi_s_missing": _no_body(chosen, box[2], mean_height),
        "n_bodies": int(len(chosen)),
    }
    if lifted is not None:
        z = np.array([lifted, box[2, 1]])
        above = bodies_inside(spheres, np.array([*box[:2], z]))
        out |= {
            "phi_s_lifted": _phi(cells, volumes, above),
            "phi_s_lifted_missing": _no_body(above, z, mean_height),
            "n_bodies_lifted": int(len(above)),
        }
    return out


def union_packing(
    spheres: pd.DataFrame,
    cells: pd.Series,
    bed: Bed,
    box: np.ndarray,
    type_volumes: dict[int, float],
) -> tuple[dict, list[str]]:
    """phi_s with each body's volume the union of its spheres instead of its
    template's (`phi_s_sphere_union`), each atom type's mean union volume, and
    the warnings of the types whose union is off their template volume."""
    unions = body_volumes(spheres, period_x(bed), None)
    body_type = spheres.groupby("body")["type"].first()
    union_of_type = unions.groupby(body_type).mean()
    measured = {
        "phi_s_sphere_union": _phi(cells, unions, bodies_inside(spheres, box)),
        "type_union_volumes": {int(t): float(v) for t, v in union_of_type.items()},
    }
    return measured, volume_warnings(union_of_type, type_volumes, body_type.value_counts())


def layer_measures(
    bed: Bed,
    rest: RestingLayer,
    volumes: pd.Series,
    footprint: np.ndarray,
    heights: np.ndarray,
    n_samples: int,
    bottom: float,
    gap: float | None,
    density: float | None,
    diameter: float,
    bed_footprint: np.ndarray | None,
) -> dict:
    """The layer measures over the box's `footprint` (powderbed.analysis.layer,
    every resting body): the layer packing, its mass per area, the bare share
    of the footprint and the gap box's phi_s (its top the floor's top plus
    `gap`, its own tessellation: powderbed.analysis.layer.gap_box_packing);
    given a `bed_footprint`, the same over it, each key with the suffix `_bed`."""
    s = rest.spheres

    def layer_over(where: np.ndarray, h: np.ndarray) -> dict:
        layer = layer_packing(s, volumes, where, float(h.mean()) - rest.floor, gap)
        return layer | {
            "layer_mass": deposited_mass(layer["layer_solid_height"], density),
            "bare_fraction": bare_fraction(h, rest.floor, diameter),
        }

    layer = layer_over(footprint, heights)
    footprints = {"": footprint}
    if bed_footprint is not None:
        footprints["_bed"] = np.asarray(bed_footprint, float)
        grid = sample_grid(tuple(footprints["_bed"][0]), tuple(footprints["_bed"][1]), n_samples)
        xyz, r = s[["x", "y", "z"]].to_numpy(), s["radius"].to_numpy()
        on_bed = layer_over(footprints["_bed"], surface_heights(xyz, r, grid, period_x(bed)))
        layer |= {f"{key}_bed": value for key, value in on_bed.items()}
    gap_top = rest.floor + gap if gap else None
    return layer | gap_box_packing(
        s, rest.base, volumes, footprints, (bottom, gap_top), bed.box, bed.periodic
    )


def floor_bodies(bed: Bed, floor: float, base_type: int | None) -> pd.Series:
    """The centre y (m) of each body that lies on the floor: its lowest
    sphere within CONTACT_GAP of radius of `floor` (the wall, or the rough
    base's top), by body id; the base's spheres are not bodies."""
    s = bed.spheres
    if base_type is not None:
        s = s[s["type"] != base_type]
    s = s[s["body"] > 0]
    lowest = (s["z"] - s["radius"]).groupby(s["body"]).min()
    tolerance = CONTACT_GAP * s["radius"].mean()
    centre = s.groupby("body")["y"].mean()
    return centre[lowest < floor + tolerance]


def floor_displacements(
    poured: Bed, spread: Bed, floor: float, base_type: int | None
) -> pd.DataFrame:
    """The bodies that lie on the floor (their lowest sphere within
    CONTACT_GAP of radius of `floor`, the wall or the rough base's top) both
    when poured and after the run: by body id, the centre's y when poured
    (`y`, m) and how far it moved along y since (`dy`, m)."""
    before, after = floor_bodies(poured, floor, base_type), floor_bodies(spread, floor, base_type)
    both = before.index.intersection(after.index)
    return pd.DataFrame({"y": before.loc[both], "dy": after.loc[both] - before.loc[both]})


def floor_slip(
    poured: Bed, spread: Bed, box_y: tuple[float, float], floor: float, base_type: int | None
) -> dict:
    """How far the spreader pushed the bed along the floor: the median y
    displacement (m), from the pour to the end of the run, of the
    `floor_displacements` bodies whose centre was inside `box_y` when poured.
    On the smooth wall the heap slides the whole bed (issue 28); a floor that
    holds it keeps this near 0. NaN (with `n_floor_slip` 0) where no such
    body is left."""
    moved = floor_displacements(poured, spread, floor, base_type)
    moved = moved[moved["y"].between(*box_y)]
    return {
        "floor_slip": float(moved["dy"].median()) if len(moved) else np.nan,
        "n_floor_slip": int(len(moved)),
    }


def bed_digest(bed_dump: Path | str) -> str:
    """Which pour a run spread: the digest of the poured bed's dump. Runs
    pair by bed only where they spread the same pour, and a seed poured on
    another machine is another pour (its round-off differs, and the rainfall
    amplifies it), so the record keys a run's bed by its seed and this."""
    return hashlib.sha256(Path(bed_dump).read_bytes()).hexdigest()[:12]


def run_floor(run: RunSummary, diameter: float) -> tuple[float, int | None]:
    """What a run's bed rests on: the floor's height (m; the rough base's
    top, or the wall at 0) and the base's atom type (None on the wall)."""
    if run.inputs["domain.floor"] == "rough":
        return BASE_HEIGHT * diameter, base_type(len(run.type_volumes))
    return 0.0, None


def measure_spread(
    run_folder: Path | str, analysis: dict, diameter: float, bed_dump: Path | str | None = None
) -> dict:
    """phi_s and epsilon of a spreading run's final bed, as the workflow
    measures it: over the config's `analysis` box (y and depth in
    `diameter`s), bodies with their templates' volumes, Eq. 11's V_p the mean
    over the mix, the floor the scene's wall at z = 0 (under the rough base,
    if the run has one), the layer measures over the run's gap and its
    `material.density` (powderbed.analysis.layer), again over the whole bed
    less BED_END_MARGIN at each end (`_bed`), the overflow beyond where the
    pass ended; with the poured bed's `bed_dump`, how far the bed slid
    along the floor (`floor_slip`); and phi_s again with the box's bottom
    WALL_LAYER above the floor (`phi_s_lifted`)."""
    run = RunSummary.read(Path(run_folder) / RUN_SUMMARY)
    bed = read_dump(Path(run_folder) / FINAL_DUMP)
    box = analysis["box"]
    pass_end = run.inputs["domain.bed_length"] + run.inputs["spreading.travel_beyond_bed"]
    floor, base = run_floor(run, diameter)
    slip = {}
    if bed_dump is not None:
        y = np.array(box["y"]) * diameter
        slip = floor_slip(read_dump(bed_dump), bed, (y[0], y[1]), floor, base)
        slip["bed_digest"] = bed_digest(bed_dump)

    ends = np.array([BED_END_MARGIN, run.inputs["domain.bed_length"] - BED_END_MARGIN])
    return slip | analyse_bed(
        bed,
        footprint=np.array([bed.box[0], np.array(box["y"]) * diameter]),
        z_range=(0.0, None),
        depth=box["depth_below_surface"] * diameter,
        n_samples=analysis["height_samples"],
        type_volumes=run.type_volumes,
        mean_volume=run.mean_body_volume,
        floor=0.0,
        gap=run.inputs["spreading.gap"] * diameter,
        bed_end=pass_end * diameter,
        base_type=base,
        density=run.inputs["material.density"],
        bed_footprint=np.array([bed.box[0], ends * diameter]),
        diameter=diameter,
        lifted=floor + WALL_LAYER * diameter,
    )


def body_volumes(
    spheres: pd.DataFrame, period_x: float | None, type_volumes: dict[int, float] | None
) -> pd.Series:
    """Each body's volume, by body: its template's (`type_volumes`, by atom
    type), else the union of its spheres, the body taken in one piece across
    the periodic boundary."""
    if type_volumes is None:
        ordered = spheres.sort_values("body", kind="stable")
        body = ordered["body"].to_numpy()
        xyz, r = ordered[["x", "y", "z"]].to_numpy(), ordered["radius"].to_numpy()
        first = np.flatnonzero(np.r_[True, body[1:] != body[:-1]])
        last = np.r_[first[1:], len(body)]
        volumes = 4.0 / 3.0 * np.pi * r[first] ** 3  # a body of one sphere
        for k in np.flatnonzero(last - first > 1):
            a, b = first[k], last[k]
            volumes[k] = union_volume(unwrapped(xyz[a:b], period_x), r[a:b])
        return pd.Series(volumes, body[first])
    volumes = spheres.groupby("body")["type"].first().map(type_volumes)
    if volumes.isna().any():
        unknown = sorted(set(spheres["type"]) - set(type_volumes))
        raise ValueError(f"atom types {unknown} have no template volume")
    return volumes


# a template whose volume is this far from its spheres' union gives phi_s a
# body volume the contacts do not see (the MSA's covering radii: 23-33 % for
# the paper's grains)
UNION_TOLERANCE = 0.02


def volume_warnings(
    union_of_type: pd.Series, type_volumes: dict[int, float], bodies_of_type: pd.Series
) -> list[str]:
    """A warning naming the atom types whose spheres' union differs from
    their template volume by more than UNION_TOLERANCE (none if none do)."""
    off = {t: union / type_volumes[t] - 1.0 for t, union in union_of_type.items()}
    off = {t: x for t, x in off.items() if abs(x) > UNION_TOLERANCE}
    if not off:
        return []
    listed = ", ".join(
        f"{t} ({100 * x:+.1f} %, {bodies_of_type[t]} bodies)" for t, x in off.items()
    )
    return [
        f"the union of a body's spheres is more than {100 * UNION_TOLERANCE:g} % off its "
        f"template volume for atom types {listed}; phi_s divides by the template volumes, "
        "phi_s_sphere_union by the unions"
    ]
