"""The rough base (config `domain.floor: rough`): a layer of fixed spheres of
D on the bottom wall, which the bed is poured onto and spread over.

On the smooth wall the heap pushes the whole bed along the floor (issue 28,
`benchmarks/bed_motion.py at 429d18c`); published spreading set-ups fix the floor
instead. LAMMPS's chute benchmark (`bench/in.chute`) builds its base from
spheres of the flow's size, about one close monolayer, frozen by `fix
freeze` with the pairs between them excluded; MercuryDPM's
SpreadingLayerOverRoughBase pours the powder itself, about 2.6 D50 thick, and
fixes it. This base is the chute's kind: one layer of spheres resting on the
wall at random positions, added one by one until no more fit (random
sequential addition), so no gap between them is wide enough for a sphere of
D to reach the wall. It is not poured: a monolayer needs no dynamics to
find, and its positions are then a pure function of the seed.

Every height the config gives above "the floor" (the gap, the dam) counts
from the base's top, BASE_HEIGHT above the wall.
"""

import numpy as np

# the base's top above the wall, in D: spheres of D resting on it
BASE_HEIGHT = 1.0
# the candidates of the random sequential addition: one in each square of
# this side (in D), at a random point of it, taken in random order; a hole
# that holds a sphere's centre holds a candidate unless it is narrower than
# this (tests/test_base.py measures what is left)
CANDIDATE_SPACING = 0.1
# the LAMMPS group of the base's spheres
BASE = "base"


def floor_height(domain: dict) -> float:
    """The floor's height above the wall (D): the rough base's top, or 0."""
    return BASE_HEIGHT if domain["floor"] == "rough" else 0.0


def rough_base(width: float, length: float, diameter: float, seed: int) -> np.ndarray:
    """Centres (n x 3, m) of the base's spheres of `diameter` resting on the
    wall over x in [0, `width`) (periodic) and y in [0, `length`], none
    overlapping another: candidate positions, one in each square of
    CANDIDATE_SPACING, taken in random order, each kept if it is at least
    `diameter` from every kept one."""
    rng = np.random.default_rng(seed)
    spacing = CANDIDATE_SPACING * diameter
    nx, ny = int(round(width / spacing)), int(np.ceil(length / spacing))
    corners = np.stack(np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij"), -1).reshape(-1, 2)
    candidates = (corners + rng.uniform(size=corners.shape)) * [width / nx, spacing]
    candidates = candidates[rng.permutation(len(candidates))]
    candidates = candidates[candidates[:, 1] <= length]
    # cells one diameter wide (or wider): a candidate's neighbours lie in the 3 x 3 around it
    cx = max(1, int(width // diameter))
    cell_x = width / cx
    cells: dict[tuple[int, int], list[int]] = {}
    kept: list[int] = []
    for k, (x, y) in enumerate(candidates):
        ix, iy = int(x // cell_x) % cx, int(y // diameter)
        if any(
            _closer_than(candidates[j], x, y, width, diameter)
            for dx in (-1, 0, 1)
            for dy in (-1, 0, 1)
            for j in cells.get(((ix + dx) % cx, iy + dy), ())
        ):
            continue
        kept.append(k)
        cells.setdefault((ix, iy), []).append(k)
    xy = candidates[kept]
    return np.column_stack([xy, np.full(len(xy), diameter / 2)])


def _closer_than(p: np.ndarray, x: float, y: float, width: float, distance: float) -> bool:
    dx = (p[0] - x + width / 2) % width - width / 2
    return dx * dx + (p[1] - y) ** 2 < distance * distance


def base_commands(group: str, base_type: int) -> list[str]:
    """The base in a deck: its spheres (atom type `base_type`) in `group`,
    never moved, and the pairs between them dropped. `fix freeze` (not just
    leaving them out of every integrator) makes the granular pair style treat
    them as infinitely heavy, as the chute benchmark does; LAMMPS allows one
    freeze fix, and the active window does not use it."""
    return [
        f"group {group} type {base_type}",
        f"fix {group} {group} freeze",
        f"neigh_modify exclude group {group} {group}",
    ]
