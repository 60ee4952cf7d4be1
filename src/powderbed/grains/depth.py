"""A measured height map of one grain (stereo SEM, confocal, focus variation)
straight to a closed STL, beside the single-image heuristic of `sem`.

The map holds the height of the grain's top above the substrate at each
pixel (0: no grain); the grain is the solid between the substrate and that
surface, so its bottom is flat (what a microscope cannot see). Heights are
read as numbers, not normalised: a 16-bit TIFF or PNG, a .npy or a .csv, in
units of `height_scale` (m per unit), pixels `pixel_size` (m) apart.
"""

from pathlib import Path

import numpy as np
import trimesh

from powderbed.grains.sem import (
    ImageError,
    check_closed,
    inside_corners,
    largest_grain,
    mesh_from_depth,
)

# the height-map files a grain may come from, by extension
DEPTH_SUFFIXES = (".npy", ".csv", ".tif", ".tiff", ".png")
# a map's own scale sets its grain's size: the config's size must agree this well
SIZE_TOLERANCE = 0.02


def read_height_map(path: Path | str) -> np.ndarray:
    """The map's numbers as floats (refused: unreadable, not 2-D, NaN)."""
    path = Path(path)
    try:
        if path.suffix == ".npy":
            heights = np.load(path)
        elif path.suffix == ".csv":
            heights = np.loadtxt(path, delimiter=",", ndmin=2)
        else:
            from PIL import Image

            with Image.open(path) as im:
                heights = np.asarray(im)
    except (OSError, ValueError) as err:
        raise ImageError(f"{path}: cannot read as a height map ({err})") from err
    heights = np.asarray(heights, dtype=float)
    if heights.ndim != 2:
        raise ImageError(f"{path}: a height map has 2 dimensions, this one {heights.ndim}")
    bad = int((~np.isfinite(heights)).sum())
    if bad:
        raise ImageError(f"{path}: {bad} heights are NaN or infinite")
    return heights


def grain_mask(heights: np.ndarray, path: Path | str) -> np.ndarray:
    """The grain's pixels: heights above zero, the largest connected piece,
    holes filled; refused: negative heights, no grain, a grain cut by the border."""
    if (heights < 0).any():
        raise ImageError(
            f"{path}: heights below zero (lowest {heights.min():g}): the map's zero is the "
            "substrate the grain lies on"
        )
    return largest_grain(heights > 0, path, "every height is zero: no grain", "map's")


def height_map_mesh(
    path: Path | str, pixel_size: float, height_scale: float, size: float | None = None
) -> trimesh.Trimesh:
    """The closed grain of the height map in `path`, in metres; with `size`
    (the config's largest extent, m) refused unless it is the map's own."""
    if not (pixel_size > 0 and height_scale > 0):
        raise ValueError(
            f"{path}: pixel_size {pixel_size} and height_scale {height_scale} must be positive (m)"
        )
    heights = read_height_map(path)
    mask = grain_mask(heights, path)
    # built in half-pixel units (the 2x upsampled mask mesh_from_depth needs)
    fine_mask = np.kron(mask, np.ones((2, 2), bool))
    fine = np.kron(np.where(mask, heights, 0.0), np.ones((2, 2))) * height_scale / (pixel_size / 2)
    # a corner's height: the mean of its four pixels, when all four are the grain's
    corner = np.zeros((fine.shape[0] + 1, fine.shape[1] + 1))
    corner[1:-1, 1:-1] = (fine[:-1, :-1] + fine[1:, :-1] + fine[:-1, 1:] + fine[1:, 1:]) / 4
    corner *= inside_corners(fine_mask)
    mesh = mesh_from_depth(fine_mask, corner, flat_bottom=True)
    check_closed(mesh, path)
    mesh.apply_scale(pixel_size / 2)
    extent = float(np.max(mesh.extents))
    if size is not None and abs(extent / size - 1) > SIZE_TOLERANCE:
        raise ImageError(
            f"{path}: at its pixel_size and height_scale the grain's largest extent is "
            f"{extent:.4g} m, but grains.sizes gives {size:.4g} m: set one to match"
        )
    return mesh
