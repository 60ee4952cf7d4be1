"""Pictures of a bed: a spreading run's final layer (or a poured bed) seen
from the side, with the spreader where it stopped and the measurement box,
and from above, as the height of its surface."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from powderbed.analysis.heap import spreader_travel  # noqa: E402
from powderbed.analysis.sweep import OBJECTIVES  # noqa: E402
from powderbed.dem.dump import Bed, read_dump  # noqa: E402
from powderbed.spreaders.blade import BladeProfile  # noqa: E402

# the top view's cells, in sphere diameters
SURFACE_CELL = 0.25


def spreader_outline(metrics: dict, diameter: float) -> np.ndarray | None:
    """The spreader's profile (y, z) in m where it stood at the end of the
    run: the blade's super-ellipse head and faces, or the roller's circle;
    None for a poured bed."""
    kind = metrics.get("spreader")
    if kind is None:
        return None
    y_end = metrics["spreader_start_y"] + metrics["spreader_travel"]
    gap = metrics["spreading.gap"] * diameter
    if kind == "roller":
        radius = metrics["roller.radius"] * diameter
        angle = np.linspace(0.0, 2.0 * np.pi, 181)
        return np.column_stack([y_end + radius * np.sin(angle), gap + radius * (1 - np.cos(angle))])
    a_s, b_s = metrics["a_s"] * diameter, metrics["b_s"] * diameter
    profile = BladeProfile(
        a_s=a_s,
        b_s=b_s,
        n_s=metrics["n_s"],
        gap=gap,
        height=metrics["blade.top"] * diameter - gap - b_s,
    )
    points, _ = profile.outline(diameter / 4.0)
    return points + np.array([y_end, 0.0])


def surface_heights(bed: Bed, diameter: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The height of the highest sphere surface above the centre of each cell
    of the bed's x-y plane (NaN where none): cell edges along x and y and the
    heights (m), x by y. x is periodic."""
    s = bed.spheres
    cell = SURFACE_CELL * diameter
    x0, period = bed.box[0, 0], bed.box[0, 1] - bed.box[0, 0]
    nx = max(1, int(round(period / cell)))
    x_edges = x0 + np.arange(nx + 1) * period / nx
    y_edges = np.arange(s["y"].min() - diameter, s["y"].max() + diameter + cell, cell)
    heights = np.full((nx, len(y_edges) - 1), -np.inf)
    x, y, z, r = (s[k].to_numpy() for k in ("x", "y", "z", "radius"))
    ix, iy = (
        np.floor((x - x0) / (period / nx)).astype(int),
        np.floor((y - y_edges[0]) / cell).astype(int),
    )
    reach = int(np.ceil(r.max() / cell)) + 1
    for dx in range(-reach, reach + 1):
        for dy in range(-reach, reach + 1):
            cx, cy = ix + dx, iy + dy
            centre_x = x0 + (cx + 0.5) * period / nx
            centre_y = y_edges[0] + (cy + 0.5) * cell
            # the nearest image of the sphere across the periodic x
            gap_x = (centre_x - x + period / 2) % period - period / 2
            rho2 = gap_x**2 + (centre_y - y) ** 2
            hit = (rho2 <= r**2) & (cy >= 0) & (cy < heights.shape[1])
            top = z[hit] + np.sqrt(r[hit] ** 2 - rho2[hit])
            np.maximum.at(heights, (cx[hit] % nx, cy[hit]), top)
    heights[np.isinf(heights)] = np.nan
    return x_edges, y_edges, heights


def _extent(bed: Bed, metrics: dict, d: float) -> tuple[float, float, float]:
    """The side view's y range and top (m): the bed, and the spreader's head."""
    s = bed.spheres
    y_lo, y_hi = s["y"].min() - 2 * d, s["y"].max() + 2 * d
    z_hi = max(s["z"].max() + s["radius"].max(), 1.0 * d)
    outline = spreader_outline(metrics, d)
    if outline is not None:
        y_lo, y_hi = min(y_lo, outline[:, 0].min()), max(y_hi, outline[:, 0].max())
        z_hi = max(z_hi, min(outline[:, 1].max(), z_hi + 6 * d))
    return y_lo, y_hi, z_hi


def _side_view(ax, bed: Bed, metrics: dict, d: float, extent: tuple) -> None:
    """y-z: every sphere a disc coloured by its body's type, the spreader's
    outline, the measurement box and the mean surface, in sphere diameters."""
    s = bed.spheres
    types = s["type"].to_numpy() if "type" in s else np.ones(len(s), int)
    ax.add_collection(
        EllipseCollection(
            2 * s["radius"].to_numpy() / d,
            2 * s["radius"].to_numpy() / d,
            np.zeros(len(s)),
            units="xy",
            offsets=np.column_stack([s["y"], s["z"]]) / d,
            offset_transform=ax.transData,
            facecolors=plt.get_cmap("tab10")((types - 1) % 10),
            edgecolors="none",
            alpha=0.6,
        )
    )
    outline = spreader_outline(metrics, d)
    if outline is not None:
        ax.plot(*(outline / d).T, color="k", lw=1.5, label=metrics["spreader"])
    if "box" in metrics:
        (_, _), (b_y0, b_y1), (b_z0, b_z1) = np.asarray(metrics["box"]) / d
        box = Rectangle((b_y0, b_z0), b_y1 - b_y0, b_z1 - b_z0, fill=False, ec="tab:red", lw=1.2)
        box.set_label("measurement box")
        ax.add_patch(box)
        ax.axhline(metrics["mean_height"] / d, color="0.4", ls="--", lw=1, label="mean surface")
    ax.axhline(0.0, color="k", lw=0.8)
    y_lo, y_hi, z_hi = extent
    ax.set_xlim(y_lo / d, y_hi / d)
    ax.set_ylim(-0.5, z_hi / d + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("y (D)")
    ax.set_ylabel("z (D)")


def plot_snapshot(bed: Bed, metrics: dict | None, diameter: float, title: str, path) -> None:
    """The side view (`_side_view`) above a top view (x-y: the surface
    height), lengths in sphere diameters."""
    metrics = metrics or {}
    d = diameter
    extent = _extent(bed, metrics, d)
    width = (extent[1] - extent[0]) / d
    fig, (side, top) = plt.subplots(
        2,
        1,
        figsize=(min(4.0 + 0.25 * width, 16.0), 6.0),
        gridspec_kw={"height_ratios": [1.3, 1.0]},
        constrained_layout=True,
    )
    _side_view(side, bed, metrics, d, extent)
    if side.get_legend_handles_labels()[0]:
        side.legend(loc="upper right", fontsize=7)
    side.set_title(title, fontsize=9)
    x_edges, y_edges, heights = surface_heights(bed, d)
    mesh = top.pcolormesh(y_edges / d, x_edges / d, heights / d, cmap="viridis", shading="flat")
    top.set_xlim(extent[0] / d, extent[1] / d)
    top.set_aspect("equal")
    top.set_xlabel("y (D)")
    top.set_ylabel("x (D)")
    fig.colorbar(mesh, ax=top, label="surface height (D)", orientation="horizontal", shrink=0.5)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _rows(rows: list[tuple[Bed, dict, str]], d: float, path: Path | str) -> None:
    """Side views (`_side_view`), a row each (bed, metrics, title), on one scale."""
    extents = [_extent(bed, metrics, d) for bed, metrics, _ in rows]
    extent = (min(e[0] for e in extents), max(e[1] for e in extents), max(e[2] for e in extents))
    width = (extent[1] - extent[0]) / d
    fig, axes = plt.subplots(
        len(rows),
        1,
        figsize=(min(4.0 + 0.25 * width, 16.0), 0.6 + (0.12 * extent[2] / d + 0.5) * len(rows)),
        squeeze=False,
        constrained_layout=True,
    )
    for ax, (bed, metrics, title) in zip(axes[:, 0], rows):
        _side_view(ax, bed, metrics, d, extent)
        ax.set_title(title, fontsize=7)
    axes[0, 0].legend(loc="upper right", fontsize=6)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_gallery(runs: list[tuple[Path, dict]], path: Path | str, objective: str) -> None:
    """The side views of a sweep's runs on one bed, a row per spreader, on
    one scale, best first by the `objective` (analysis.objective), each
    titled with it, its spreader and bed quality."""
    runs = sorted(runs, key=lambda run: -run[1][objective])
    rows = [(read_dump(dump), metrics, run_title(metrics, objective)) for dump, metrics in runs]
    _rows(rows, runs[0][1]["material.sphere_diameter"], path)


def run_title(metrics: dict, objective: str | None = None) -> str:
    """A spreading run's spreader and bed quality, for its snapshot; led by
    the `objective` its sweep is ranked by, when given."""
    if metrics["spreader"] == "roller":
        spreader = f"roller R = {metrics['roller.radius']:g} D"
    else:
        spreader = f"blade n_s = {metrics['n_s']:g}, a_s = {metrics['a_s']:g} D, b_s = {metrics['b_s']:g} D"
    ranked = f"{OBJECTIVES[objective]} = {metrics[objective]:.3f}; " if objective else ""
    return (
        f"{metrics.get('mix', '')} seed {metrics.get('seed', '')}: {spreader} at {metrics['velocity']:g} m/s\n"
        f"{ranked}phi_s = {metrics['phi_s']:.3f} ({metrics['n_bodies']} bodies in the box), layer packing "
        f"{metrics['phi_layer_surface']:.3f}, epsilon = {metrics['epsilon']:.3f}; "
        f"{metrics['n_overflow']} pushed off, {metrics['n_airborne_layer']} in flight over the layer"
    )


def plot_run(dump: Path | str, metrics: dict, path: Path | str) -> None:
    d = metrics["material.sphere_diameter"]
    plot_snapshot(read_dump(dump), metrics, d, run_title(metrics), path)


def plot_bed(dump: Path | str, summary: dict, diameter: float, label: str, path) -> None:
    """A poured bed (`bed.json`'s `summary`) before any spreader."""
    title = (
        f"{label}: {summary['n_bodies']} bodies poured, settled after "
        f"{1e3 * summary['settle_time']:.1f} ms ({summary['steps']} steps)"
    )
    plot_snapshot(read_dump(dump), None, diameter, title, path)


def plot_frames(dumps: list[Path], metrics: dict, path: Path | str) -> None:
    """A run's frames (the last dump its final bed) as a strip of side views,
    a row each on one scale, the spreader where it was at each frame: it moves
    at V through the pass and then stands (the settle)."""
    beds = [read_dump(dump) for dump in dumps]
    dt = metrics["timestep"]
    first = beds[-1].step - metrics["steps"]
    rows = []
    for bed in beds:
        moved = spreader_travel(metrics, bed.step - first)
        at = {k: v for k, v in metrics.items() if k not in ("box", "mean_height")}
        rows.append(
            (bed, {**at, "spreader_travel": moved}, f"t = {1e3 * (bed.step - first) * dt:.2f} ms")
        )
    rows[-1] = (
        beds[-1],
        metrics,
        f"{run_title(metrics)}\nthe final bed, t = {1e3 * metrics['steps'] * dt:.2f} ms",
    )
    _rows(rows, metrics["material.sphere_diameter"], path)
