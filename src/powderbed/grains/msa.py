"""Multi-sphere approximation by greedy covering (Section 4.1, after Li et
al. 2015, with Haeri's stair-step cells and smoothing factor), and radii
fitted so that the union keeps the grain's shape.

Candidates sit on the internal cells, each with the radius R_ca of its
distance to the nearest boundary cell, inflated by S_F w_cell / 2. Repeatedly
the candidate covering the most still-uncovered cells is accepted, until every
cell is covered. The paper's N x N_int 0/1 matrix is never built: a
candidate's uncovered cells are counted when needed, from running sums along
the rows of the cell grid, and the selection is lazy: gains only fall as cells
get covered, and only for balls that reach the accepted one, so a counted
gain that tops every other's bound is the best one.
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from powderbed.grains.voxels import Cells


@dataclass(frozen=True)
class SphereSet:
    centres: np.ndarray  # n x 3
    radii: np.ndarray  # n: the covering radii R_ca + S_F w / 2, or fitted ones (`fit_spheres`)
    core_radii: np.ndarray  # n, R_ca


# the molecule's spheres: fitted so that the union keeps the grain's shape
# (`fit_spheres`, the default), or the greedy cover's with the paper's
# covering radii R_ca + S_F w / 2
RADII = ("fitted", "covering")

# the fit's sweeps over the spheres, and the radii it tries for each, evenly
# from R_ca + w / 2 to the covering radius (on an ellipsoid at S_F 5, 8
# sweeps leave 6.3 % of its volume wrong against 3 sweeps' 6.5 %)
FIT_PASSES = 3
FIT_STEPS = 12


def candidates(cells: Cells, smoothing: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centres, core radii R_ca and covering radii of the candidate spheres."""
    internal = cells.centres(cells.inside & ~cells.boundary)
    if len(internal) == 0:
        raise ValueError("the grain has no internal cell: use more cells")
    core, _ = cKDTree(cells.centres(cells.boundary)).query(internal)
    return internal, core, core + smoothing * float(cells.width.max()) / 2.0


class _Balls:
    """The candidates' balls on the cell grid, padded by the largest radius so
    that no ball leaves it. A ball is a stack of rows along the last axis,
    one per cell of a disc across it; a row's uncovered cells are two
    lookups in the rows' running sums (`prefix`), so counting a ball costs
    its cross-section, not its volume."""

    def __init__(self, cells: Cells, uncovered: np.ndarray, centres: np.ndarray, radii: np.ndarray):
        self.width = np.asarray(cells.width, float)
        self.radii = radii + 1e-9 * float(self.width.max())
        self.pad = np.ceil(self.radii.max() / self.width).astype(int)
        self.shape = uncovered.shape
        self.cell = np.rint((centres - cells.origin) / self.width - 0.5).astype(int) + self.pad
        self.left = np.pad(uncovered, [(p, p) for p in self.pad])
        # the padded grid's cell centres, from the first cell's
        self.axes = [np.arange(n) * w for n, w in zip(self.left.shape, self.width)]
        self.prefix = np.zeros(self.left.shape[:2] + (self.left.shape[2] + 1,), np.int32)
        np.cumsum(self.left, axis=2, out=self.prefix[:, :, 1:])
        # the rows of the largest ball: their offsets across and squared distance
        across = np.stack(
            np.meshgrid(*(np.arange(-n, n + 1) for n in self.pad[:2]), indexing="ij"), axis=-1
        ).reshape(-1, 2)
        rho2 = ((across * self.width[:2]) ** 2).sum(axis=1)
        order = np.argsort(rho2, kind="stable")  # a ball of radius r: the rows with rho2 <= r^2
        self.across, self.rho2 = across[order], rho2[order]

    def uncovered(self) -> np.ndarray:
        return self.left[tuple(slice(p, p + n) for n, p in zip(self.shape, self.pad))]

    def gains(self, js: np.ndarray) -> np.ndarray:
        """How many uncovered cells each ball `js` holds."""
        r2 = self.radii[js] ** 2
        n_rows = np.searchsorted(self.rho2, r2.max(), side="right")
        half2 = r2[:, None] - self.rho2[None, :n_rows]
        half = np.floor(np.sqrt(np.clip(half2, 0, None)) / self.width[2]).astype(int)
        x = self.cell[js, 0, None] + self.across[None, :n_rows, 0]
        y = self.cell[js, 1, None] + self.across[None, :n_rows, 1]
        z = self.cell[js, 2, None]
        rows = self.prefix[x, y, z + half + 1] - self.prefix[x, y, z - half]
        return np.where(half2 >= 0, rows, 0).sum(axis=1).astype(float)

    def cover(self, j: int) -> None:
        """Mark ball `j`'s cells covered."""
        r = self.radii[j]
        reach = np.floor(r / self.width).astype(int)
        block = tuple(slice(c - n, c + n + 1) for c, n in zip(self.cell[j], reach))
        self.left[block] &= _squared_distances(self.axes, self.cell[j] * self.width, block) > r * r
        rows = block[:2]
        np.cumsum(self.left[rows], axis=2, out=self.prefix[rows + (slice(1, None),)])


def _squared_distances(axes: list, centre: np.ndarray, block: tuple[slice, ...]) -> np.ndarray:
    """Squared distances from `centre` of the cell centres of `block` (of the grid on `axes`)."""
    d2 = [(axes[k][block[k]] - centre[k]) ** 2 for k in range(3)]
    return d2[0][:, None, None] + d2[1][None, :, None] + d2[2][None, None, :]


def greedy_cover(cells: Cells, smoothing: float) -> SphereSet:
    """Lazy greedy set cover of the grain's cells (internal and boundary).

    Where the grain is thinner than a few cells, boundary cells can lie out of
    reach of every internal candidate; once no candidate covers anything more,
    those cells become candidates themselves (R_ca = 0), so the cover is
    always complete."""
    if smoothing < 1.0:
        raise ValueError(f"smoothing factor {smoothing} < 1 leaves cells uncovered")
    centres, core, radii = candidates(cells, smoothing)
    uncovered = cells.inside.copy()
    chosen = _lazy_cover(cells, uncovered, centres, radii)
    parts = [(centres[chosen], radii[chosen], core[chosen])]
    if uncovered.any():
        rim = cells.centres(uncovered)
        rim_radii = np.full(len(rim), smoothing * float(cells.width.max()) / 2.0)
        chosen = _lazy_cover(cells, uncovered, rim, rim_radii)
        parts.append((rim[chosen], rim_radii[chosen], np.zeros(len(chosen))))
    return SphereSet(*(np.concatenate(p) for p in zip(*parts)))


# stale candidates re-counted at once, the highest bounds first
RECOUNT_BATCH = 32


def _beats(gain: np.ndarray, a: int, b: int) -> bool:
    return gain[a] > gain[b] or (gain[a] == gain[b] and a < b)


def _lazy_cover(
    cells: Cells, uncovered: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> list[int]:
    """Accept candidates by largest gain until none covers an uncovered cell;
    `uncovered` is updated in place."""
    balls = _Balls(cells, uncovered, centres, radii)
    # Gains start as upper bounds: every cell whose centre lies in a ball of
    # radius R lies wholly in the ball of radius R + half a cell diagonal, so
    # its volume over the cell volume bounds the gain. A counted gain stays
    # exact (`fresh`) until a ball that reaches this one is accepted; after
    # that it is only a bound, since gains only fall.
    half_diagonal = float(np.linalg.norm(cells.width)) / 2.0
    gain = 4.0 / 3.0 * np.pi * (radii + half_diagonal) ** 3 / cells.cell_volume
    fresh = np.zeros(len(radii), bool)
    n_left = int(uncovered.sum())
    chosen = []
    while n_left > 0:
        # count the stale candidates whose bounds beat the best counted gain,
        # highest first, until none does: the best is then the largest gain
        # (ties going to the lower index, as an argmax over the paper's
        # matrix would)
        best = int(np.argmax(np.where(fresh, gain, -1.0)))
        stale = np.flatnonzero(~fresh & (gain >= (gain[best] if fresh[best] else 0.0)))
        stale = stale[np.lexsort((stale, -gain[stale]))]
        for start in range(0, len(stale), RECOUNT_BATCH):
            batch = stale[start : start + RECOUNT_BATCH]
            if fresh[best] and not _beats(gain, batch[0], best):
                break
            gain[batch] = balls.gains(batch)
            fresh[batch] = True
            top = batch[np.lexsort((batch, -gain[batch]))[0]]
            if not fresh[best] or _beats(gain, top, best):
                best = int(top)
        j = best
        if gain[j] == 0:
            break
        balls.cover(j)
        n_left -= int(gain[j])
        chosen.append(j)
        reach = balls.radii + balls.radii[j]
        fresh &= ((centres - centres[j]) ** 2).sum(axis=1) > reach**2
    uncovered[...] = balls.uncovered()
    return chosen


def dense_greedy_cover(cells: Cells, smoothing: float) -> SphereSet:
    """The paper's description, literally: the N x N_int 0/1 matrix of cells
    in candidates, the column with the most ones accepted and its rows
    removed until no row is left (then the same for the rim cells, as in
    `greedy_cover`). Kept as the reference the lazy version is tested and
    benchmarked against; memory grows as N x N_int."""
    centres, core, radii = candidates(cells, smoothing)
    points = cells.centres(cells.inside)
    tol = 1e-9 * float(cells.width.max())
    left = np.ones(len(points), bool)
    chosen = _dense_cover(points, left, centres, radii + tol)
    parts = [(centres[chosen], radii[chosen], core[chosen])]
    if left.any():
        rim = points[left]
        rim_radii = np.full(len(rim), smoothing * float(cells.width.max()) / 2.0)
        picked = _dense_cover(rim, np.ones(len(rim), bool), rim, rim_radii + tol)
        parts.append((rim[picked], rim_radii[picked], np.zeros(len(picked))))
    return SphereSet(*(np.concatenate(p) for p in zip(*parts)))


def _dense_cover(points, left, centres, radii) -> list[int]:
    """Greedy over the full membership matrix; `left` is updated in place.
    The matrix is built a block of rows at a time: the squared distances of
    all rows at once took 12.5 GB for a 30-cell capsule."""
    blocks = np.array_split(points, max(1, len(points) // 1024))
    m = np.concatenate([cdist(b, centres, "sqeuclidean") <= radii**2 for b in blocks])
    chosen = []
    while left.any():
        gains = m[left].sum(axis=0)
        j = int(np.argmax(gains))
        if gains[j] == 0:
            break
        chosen.append(j)
        left &= ~m[:, j]
    return chosen


class _Grid:
    """The cells' grid padded by `reach` on every side, so that cells a
    sphere covers outside the grain's bounding box count too."""

    def __init__(self, cells: Cells, reach: float):
        pad = int(np.ceil(reach / float(cells.width.min()))) + 1
        self.target = np.pad(cells.inside, pad)
        origin = cells.origin - pad * cells.width
        self.axes = [
            origin[k] + (np.arange(self.target.shape[k]) + 0.5) * cells.width[k] for k in range(3)
        ]

    def block(self, centre: np.ndarray, radius: float) -> tuple[slice, ...]:
        lo = [np.searchsorted(self.axes[k], centre[k] - radius) for k in range(3)]
        hi = [np.searchsorted(self.axes[k], centre[k] + radius, side="right") for k in range(3)]
        return tuple(slice(a, b) for a, b in zip(lo, hi))

    def add(self, count: np.ndarray, centre: np.ndarray, radius: float, sign: int = 1) -> None:
        """Add (sign -1: remove) one sphere to the cells' cover counts."""
        block = self.block(centre, radius)
        count[block] += sign * (_squared_distances(self.axes, centre, block) <= radius**2)

    def counts(self, spheres: SphereSet) -> np.ndarray:
        """How many spheres hold each cell."""
        count = np.zeros(self.target.shape, np.int32)
        for c, r in zip(spheres.centres, spheres.radii):
            self.add(count, c, r)
        return count


def union_errors(cells: Cells, spheres: SphereSet) -> dict:
    """How the spheres' union differs from the grain, counted on its cells:
    `excess` (cells outside the grain that a sphere holds) and `deficit`
    (cells of the grain none holds), both as fractions of the grain's cells,
    and the union's volume (m3, its cells')."""
    grid = _Grid(cells, float(spheres.radii.max()))
    covered = grid.counts(spheres) > 0
    n = int(grid.target.sum())
    return {
        "union_volume": float(np.count_nonzero(covered)) * cells.cell_volume,
        "excess": np.count_nonzero(covered & ~grid.target) / n,
        "deficit": np.count_nonzero(~covered & grid.target) / n,
    }


def fit_spheres(cells: Cells, spheres: SphereSet) -> SphereSet:
    """The greedy cover's spheres refitted so that their union matches the
    grain: the covering radii R_ca + S_F w / 2 hold every cell but reach
    S_F w / 2 beyond the surface, which makes a body at S_F = 5 about a third
    larger than its cells. Each sphere in turn, largest first, FIT_PASSES
    times, takes the centre (where it is, or one cell away along an axis) and
    the radius (FIT_STEPS from R_ca + w / 2, which just reaches the boundary
    cells, to its covering radius) that leave the fewest cells wrong (excess
    + deficit) given the others. At S_F = 1 the two radii coincide and the
    cover is kept."""
    w = float(cells.width.max())
    low = spheres.core_radii + w / 2.0
    if (low >= spheres.radii).all():
        return spheres
    grid = _Grid(cells, float(spheres.radii.max()) + FIT_PASSES * w)
    count = grid.counts(spheres)
    centres, radii = spheres.centres.copy(), spheres.radii.copy()
    shifts = [np.zeros(3), *(s * d * cells.width for d in np.eye(3) for s in (-1.0, 1.0))]
    for _ in range(FIT_PASSES):
        for j in np.argsort(-spheres.radii, kind="stable"):
            if low[j] >= spheres.radii[j]:
                continue
            grid.add(count, centres[j], radii[j], sign=-1)
            trials = np.linspace(low[j], spheres.radii[j], FIT_STEPS)
            best = (np.inf, centres[j], radii[j])
            for shift in shifts:
                c = centres[j] + shift
                block = grid.block(c, trials[-1])  # holds every trial ball
                others, target = count[block] > 0, grid.target[block]
                d2 = _squared_distances(grid.axes, c, block)
                # cells outside the block are the same for every trial
                wrong_without = np.count_nonzero(others != target)
                for r in trials:
                    wrong = np.count_nonzero((others | (d2 <= r**2)) != target) - wrong_without
                    if wrong < best[0]:
                        best = (wrong, c, r)
            _, centres[j], radii[j] = best
            grid.add(count, centres[j], radii[j])
    return SphereSet(centres, radii, spheres.core_radii)
