"""From a grey-scale SEM crop of one grain to a closed STL (Fig. 7).

The grain is segmented (Otsu threshold, largest component, holes filled), a
depth map is built from the image (the distance to the silhouette sets the
dome, the brightness modulates it), and the depth is replicated symmetrically
about the image plane: the top surface z = +d and the bottom z = -d meet on the
silhouette, where d = 0, so the mesh is closed by construction.
"""

from pathlib import Path

import numpy as np
import trimesh
from scipy import ndimage


class ImageError(ValueError):
    """An image no grain can be reconstructed from; names the file."""


def synthetic_sem(seed: int, size: int = 160) -> np.ndarray:
    """A deterministic SEM-like image of one impact-milled grain: an irregular
    rounded silhouette, bright on a dark background, lit from one side, with
    charging halo and shot noise (uint8)."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:size, 0:size] - size / 2.0
    theta = np.arctan2(y, x)
    radius = 0.28 * size * (1.0 + 0.15 * rng.uniform(-1, 1))
    shape = np.ones_like(theta)
    for k in range(2, 7):
        shape += rng.uniform(0.02, 0.12) / k**0.5 * np.cos(k * theta + rng.uniform(0, 2 * np.pi))
    stretch = rng.uniform(1.0, 1.6)
    rho = np.hypot(x / stretch, y) / (radius * shape)
    grain = ndimage.gaussian_filter((rho < 1.0).astype(float), 2.0)
    dome = np.sqrt(np.clip(1.0 - rho**2, 0.0, 1.0))
    light = 0.55 + 0.35 * dome + 0.15 * np.clip(-(x + y) / size, -1, 1)
    texture = ndimage.gaussian_filter(rng.normal(0, 1, (size, size)), 1.5)
    image = 20 + grain * (170 * light + 12 * texture) + 25 * ndimage.gaussian_filter(grain, 6)
    image += rng.normal(0, 6, (size, size))
    return np.clip(image, 0, 255).astype(np.uint8)


def read_image(path: Path | str) -> np.ndarray:
    """A grey-scale image as floats in [0, 1] (PNG or TIFF)."""
    from PIL import Image

    path = Path(path)
    try:
        with Image.open(path) as im:
            a = np.asarray(im.convert("F"), dtype=float)
    except (OSError, ValueError) as err:
        raise ImageError(f"{path}: cannot read as an image ({err})") from err
    span = a.max() - a.min()
    if span <= 0:
        raise ImageError(f"{path}: the image is uniform (empty or all white): no grain to segment")
    return (a - a.min()) / span


def otsu_threshold(image: np.ndarray) -> float:
    hist, edges = np.histogram(image, bins=256, range=(0.0, 1.0))
    p = hist / hist.sum()
    omega = np.cumsum(p)
    mu = np.cumsum(p * (edges[:-1] + edges[1:]) / 2)
    between = (mu[-1] * omega - mu) ** 2 / np.maximum(omega * (1 - omega), 1e-12)
    return float(edges[np.argmax(between) + 1])


def segment(image: np.ndarray, path: Path | str = "image") -> np.ndarray:
    """The grain's mask: bright pixels above Otsu's threshold, the largest
    connected component, holes filled; refuses a grain touching the border."""
    return largest_grain(
        image > otsu_threshold(image), path, "no grain found above the threshold", "image"
    )


def largest_grain(pixels: np.ndarray, path: Path | str, none: str, source: str) -> np.ndarray:
    """The largest connected piece of `pixels`, holes filled; refused (the
    file named) when there is `none`, when it is under 50 pixels, or when it
    touches the border of the `source`, which cuts its outline off."""
    labels, n = ndimage.label(pixels)
    if n == 0:
        raise ImageError(f"{path}: {none}")
    largest = 1 + int(np.argmax(ndimage.sum(pixels, labels, range(1, n + 1))))
    mask = ndimage.binary_fill_holes(labels == largest)
    if mask.sum() < 50:
        raise ImageError(f"{path}: the grain covers only {int(mask.sum())} pixels")
    if mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any():
        raise ImageError(
            f"{path}: the grain touches the {source} border, so its outline is cut off"
        )
    return mask


def depth_map(image: np.ndarray, mask: np.ndarray, thickness: float = 0.6) -> np.ndarray:
    """Half-thickness (in pixels) at each pixel corner: a dome over the
    silhouette, `thickness` times the grain's half width at its deepest point,
    brighter regions (facing the detector) raised by up to 20 %, and exactly
    zero on the silhouette."""
    corner_mask = np.zeros((mask.shape[0] + 1, mask.shape[1] + 1), bool)
    # a corner is inside when all four pixels around it are
    corner_mask[1:-1, 1:-1] = mask[:-1, :-1] & mask[1:, :-1] & mask[:-1, 1:] & mask[1:, 1:]
    dist = ndimage.distance_transform_edt(corner_mask)
    dome = np.sqrt(dist / dist.max())
    brightness = np.pad(ndimage.gaussian_filter(image, 2.0), ((0, 1), (0, 1)), mode="edge")
    return thickness * dist.max() * dome * (0.9 + 0.2 * brightness) * corner_mask


def mesh_from_depth(
    mask: np.ndarray, depth: np.ndarray, flat_bottom: bool = False
) -> trimesh.Trimesh:
    """Two quads per grain pixel, z = +d above and z = -d below (z = 0 with
    `flat_bottom`: a grain lying on a plane, as a height map sees it), sharing
    the silhouette's vertices (d = 0): a closed, consistently oriented mesh in
    pixel units. `mask` must be a 2x upsampled one (`np.kron` with a 2x2
    block), in which every edge between two grain pixels has an end off the
    silhouette, so no edge is shared by more than two faces."""
    ny, nx = mask.shape
    corner = np.arange((ny + 1) * (nx + 1)).reshape(ny + 1, nx + 1)
    iy, ix = np.nonzero(mask)
    a, b = corner[iy, ix], corner[iy, ix + 1]
    c, d = corner[iy + 1, ix + 1], corner[iy + 1, ix]
    z = depth.ravel()
    # split each quad along a diagonal with an end off the silhouette, so the
    # diagonal is not an edge of the bottom surface as well
    flip = (z[a] == 0) & (z[c] == 0)
    top = np.concatenate(
        [
            np.column_stack([a, b, c])[~flip],
            np.column_stack([a, c, d])[~flip],
            np.column_stack([a, b, d])[flip],
            np.column_stack([b, c, d])[flip],
        ]
    )
    gy, gx = np.mgrid[0 : ny + 1, 0 : nx + 1]
    n_corner = corner.size
    vertices = np.concatenate(
        [
            np.column_stack([gx.ravel(), gy.ravel(), z]),
            np.column_stack([gx.ravel(), gy.ravel(), np.zeros_like(z) if flat_bottom else -z]),
        ]
    )
    # bottom vertices on the silhouette are the top ones
    on_edge = z == 0
    bottom_index = np.where(on_edge, np.arange(n_corner), np.arange(n_corner) + n_corner)
    bottom = bottom_index[top][:, ::-1]
    mesh = trimesh.Trimesh(vertices=vertices, faces=np.concatenate([top, bottom]), process=True)
    mesh.remove_unreferenced_vertices()
    if mesh.volume < 0:
        mesh.invert()
    return mesh


def check_closed(mesh: trimesh.Trimesh, path: Path | str) -> None:
    if not mesh.is_watertight:
        raise ImageError(f"{path}: the mesh is not watertight")
    if not mesh.is_winding_consistent:
        raise ImageError(f"{path}: the mesh is not consistently oriented")
    if not mesh.volume > 0:
        raise ImageError(f"{path}: the mesh encloses no volume")


def reconstruct(image_path: Path | str, size: float) -> trimesh.Trimesh:
    """The grain of an SEM image as a closed mesh whose largest extent is
    `size` (m); built in pixel units and scaled last (trimesh's tolerances
    are absolute)."""
    image = read_image(image_path)
    mask = segment(image, image_path)
    fine_image = np.kron(image, np.ones((2, 2)))
    fine_mask = np.kron(mask, np.ones((2, 2), bool))
    mesh = mesh_from_depth(fine_mask, depth_map(fine_image, fine_mask))
    check_closed(mesh, image_path)
    mesh.apply_translation(-mesh.bounds.mean(axis=0))
    mesh.apply_scale(size / float(np.max(mesh.extents)))
    return mesh
