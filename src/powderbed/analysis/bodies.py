"""True volumes of multi-sphere bodies (the union of their spheres), and
which bodies rest on the bed."""

import numpy as np
import pandas as pd
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree


def lens_volume(r1: float, r2: float, d: float) -> float:
    """Volume of the intersection of two spheres of radii r1, r2 at distance d."""
    if d >= r1 + r2:
        return 0.0
    if d <= abs(r1 - r2):
        return 4.0 / 3.0 * np.pi * min(r1, r2) ** 3
    return (
        np.pi
        * (r1 + r2 - d) ** 2
        * (d**2 + 2 * d * r2 - 3 * r2**2 + 2 * d * r1 + 6 * r1 * r2 - 3 * r1**2)
        / (12.0 * d)
    )


def union_volume(centres: np.ndarray, radii: np.ndarray) -> float:
    """Volume of a union of spheres.

    Exact by inclusion-exclusion when no three spheres overlap pairwise (rods,
    single spheres); otherwise integrated over sections (`section_nodes`),
    each section's area exact: relative error below 1e-4 (tests: chains of
    spheres on a line, whose union is exact by power cells; grains against a
    refinement).
    """
    centres = np.asarray(centres, float).reshape(-1, 3)
    radii = np.asarray(radii, float).ravel()
    n = len(radii)
    d = np.linalg.norm(centres[:, None, :] - centres[None, :, :], axis=2)
    # spheres that only touch (a rod's ends with overlap D/2, to the digits of
    # a text dump: 6 by LAMMPS's default) share no volume: not an overlap (one
    # of depth 1e-6 (r1 + r2) would share ~1e-12 of a sphere)
    overlaps = (d < (radii[:, None] + radii[None, :]) * (1.0 - 1e-6)) & ~np.eye(n, dtype=bool)
    triple = n >= 3 and bool(np.any((overlaps.astype(int) @ overlaps.astype(int)) * overlaps))
    if not triple:
        volume = float(np.sum(4.0 / 3.0 * np.pi * radii**3))
        for i, j in zip(*np.nonzero(np.triu(overlaps))):
            volume -= lens_volume(radii[i], radii[j], d[i, j])
        return volume
    # in units of the largest radius about the centroid, so no length is tiny
    scale = radii.max()
    c, r = (centres - centres.mean(axis=0)) / scale, radii / scale
    # a sphere inside another adds nothing (of two equal ones, keep the first)
    index = np.arange(n)
    bigger = (r[None, :] > r[:, None]) | (index[None, :] < index[:, None])
    keep = ~np.any((d / scale + r[:, None] <= r[None, :]) & bigger, axis=1)
    z, weights = section_nodes(c[keep, 2], r[keep])
    return float(weights @ section_areas(c[keep], r[keep], z)) * scale**3


# Gauss-Legendre points per panel, and the longest panel (in largest radii):
# 4 and 0.25 keep the error below 1e-4 (6e-5 worst over 200 chains, 1e-5 on
# the paper's grains) at ~8 ms for a grain of 30 spheres
SECTION_POINTS = 4
SECTION_PANEL = 0.25


def section_nodes(z: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Heights and weights of the sections that integrate a union of spheres
    (centre heights `z`, radii `r`): Gauss-Legendre points on panels between
    the spheres' poles, where a section's area is smooth, none longer than
    SECTION_PANEL."""
    poles = np.unique(np.concatenate([z - r, z + r]))
    pieces = np.ceil(np.diff(poles) / SECTION_PANEL).astype(int)
    edges = np.concatenate(
        [np.linspace(a, b, m, endpoint=False) for a, b, m in zip(poles[:-1], poles[1:], pieces)]
        + [poles[-1:]]
    )
    x, w = np.polynomial.legendre.leggauss(SECTION_POINTS)
    half = np.diff(edges)[:, None] / 2.0
    return (edges[:-1, None] + half * (x + 1.0)).ravel(), (half * w).ravel()


def section_areas(c: np.ndarray, r: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Area of the union of the discs in which the spheres (centres `c`, radii
    `r`, none inside another) cut each plane at height `z`.

    By Green's theorem the area is half the integral of x dy - y dx over the
    discs' boundary arcs that no other disc covers. Each disc is either
    covered whole by a disc of a sphere it overlaps, or loses to each such
    disc that crosses it an arc; the arcs' union is found by sorting them.
    """
    rho = np.sqrt(np.maximum(r**2 - (z[:, None] - c[:, 2]) ** 2, 0.0))  # section x sphere
    n = len(r)
    d = np.linalg.norm(c[:, None, :] - c[None, :, :], axis=2)
    i, j = np.nonzero((d < r[:, None] + r[None, :]) & ~np.eye(n, dtype=bool))
    gap = np.linalg.norm(c[i, :2] - c[j, :2], axis=1)
    ri, rj = rho[:, i], rho[:, j]  # section x pair
    both = (ri > 0) & (rj > 0)
    covered = np.zeros(rho.shape, dtype=bool)
    k, p = np.nonzero(both & (gap <= rj - ri))
    covered[k, i[p]] = True
    k, p = np.nonzero(both & (gap < ri + rj) & (gap > np.abs(ri - rj)))
    a, b, g = ri[k, p], rj[k, p], gap[p]
    half = np.arccos(np.clip((a**2 + g**2 - b**2) / (2.0 * a * g), -1.0, 1.0))
    toward = np.arctan2(c[j[p], 1] - c[i[p], 1], c[j[p], 0] - c[i[p], 0])
    start = np.mod(toward - half, 2 * np.pi)
    end = start + 2.0 * half
    # an arc past 2 pi goes on from 0
    start = np.concatenate([start, np.zeros_like(start)])
    end = np.concatenate([np.minimum(end, 2 * np.pi), np.maximum(end - 2 * np.pi, 0.0)])
    disc = np.tile(k * n + i[p], 2)
    # sorted by disc, then start, each arc adds what lies beyond the furthest
    # end before it; discs are set 8 (> 2 pi) apart so one pass serves all
    order = np.lexsort((start, disc))
    disc, offset = disc[order], 8.0 * disc[order]
    reach = np.maximum.accumulate(end[order] + offset)
    before = np.maximum(np.concatenate([[0.0], reach[:-1]]), offset)
    lo = np.maximum(start[order] + offset, before) - offset
    hi = np.maximum(end[order] + offset, before) - offset
    lost = np.bincount(disc, hi - lo, rho.size).reshape(rho.shape)
    lost_cos = np.bincount(disc, np.sin(hi) - np.sin(lo), rho.size).reshape(rho.shape)
    lost_sin = np.bincount(disc, np.cos(lo) - np.cos(hi), rho.size).reshape(rho.shape)
    # the free arcs' integrals are the full circle's (2 pi, 0, 0) less the lost
    area = 0.5 * (rho**2 * (2 * np.pi - lost) - rho * (c[:, 0] * lost_cos + c[:, 1] * lost_sin))
    return np.where((rho > 0) & ~covered, area, 0.0).sum(axis=1)


def unwrapped(centres: np.ndarray, period_x: float | None) -> np.ndarray:
    """A body's sphere centres in one piece: each x the minimum image of the
    first sphere's (a body straddling the periodic boundary is written in
    two pieces, which would make two unions)."""
    if not period_x:
        return centres
    out = np.array(centres, float)
    dx = out[:, 0] - out[0, 0]
    out[:, 0] = out[0, 0] + dx - period_x * np.round(dx / period_x)
    return out


def resting_bodies(
    spheres: pd.DataFrame, period_x: float | None, tolerance: float, floor: float = 0.0
) -> np.ndarray:
    """Bodies held up by the floor (at z = `floor`) through a chain of
    contacts: those touching it (z - r < floor + tolerance) and every body
    touching one of them (surface gap < tolerance), repeatedly. The rest are
    in flight (thrown by the spreader) and not part of the bed. Returns their
    body ids."""
    xyz = spheres[["x", "y", "z"]].to_numpy()
    r = spheres["radius"].to_numpy()
    body_codes, bodies = pd.factorize(spheres["body"])
    # cKDTree wraps every axis given a box size: make y and z too wide to wrap
    span = np.ptp(xyz, axis=0) + 4.0 * r.max() + 1.0
    shifted = xyz - xyz.min(axis=0) + 2.0 * r.max()
    if period_x:
        shifted[:, 0] = np.mod(xyz[:, 0], period_x)
        box = [period_x, 2 * span[1], 2 * span[2]]
    else:
        box = None
    pairs = cKDTree(shifted, boxsize=box).query_pairs(
        2.0 * r.max() + tolerance, output_type="ndarray"
    )
    i, j = pairs[:, 0], pairs[:, 1]
    delta = shifted[i] - shifted[j]
    if period_x:
        delta[:, 0] -= period_x * np.round(delta[:, 0] / period_x)
    touching = np.linalg.norm(delta, axis=1) < r[i] + r[j] + tolerance
    a, b = body_codes[i[touching]], body_codes[j[touching]]
    n = len(bodies)
    graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n))
    _, component = connected_components(graph, directed=False)
    on_wall = np.unique(component[body_codes[xyz[:, 2] - r < floor + tolerance]])
    return np.asarray(bodies[np.isin(component, on_wall)])
