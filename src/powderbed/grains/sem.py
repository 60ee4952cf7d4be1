"""From a grey-scale SEM crop of one grain to a closed STL (Fig. 7).

The grain is segmented (Otsu threshold, largest component, holes filled), a
depth map is built from the image (the distance to the silhouette sets the
profile, a flat top with a rounded rim or a dome; the brightness modulates
it), and the depth is replicated symmetrically about the image plane: the top surface z = +d and the bottom z = -d meet on the
silhouette, where d = 0, so the mesh is closed by construction.
"""

from pathlib import Path

import numpy as np
import trimesh
from scipy import ndimage
from scipy.spatial import ConvexHull


class ImageError(ValueError):
    """An image no grain can be reconstructed from; names the file."""


def synthetic_sem(seed: int, aspect_ratio: float = 1.5, size: int = 160) -> np.ndarray:
    """A deterministic SEM-like image of one impact-milled grain (uint8): an
    angular outline `aspect_ratio` times as long as it is wide, flat facets
    shaded by their tilt towards a light from one side, a charging halo and
    shot noise."""
    rng = np.random.default_rng(seed)
    corners = _angular_outline(rng, aspect_ratio, 0.62 * size)
    y, x = np.mgrid[0:size, 0:size] - size / 2.0 + 0.5
    top = _faceted_top(rng, corners, x, y)
    grain = ndimage.gaussian_filter((top > 0).astype(float), 1.0)
    gy, gx = np.gradient(top)
    light = np.array([-0.5, -0.5, 0.7]) / np.linalg.norm([-0.5, -0.5, 0.7])
    facing = np.clip((light[2] - gx * light[0] - gy * light[1]) / np.sqrt(1 + gx**2 + gy**2), 0, 1)
    texture = ndimage.gaussian_filter(rng.normal(0, 1, (size, size)), 1.5)
    image = 20 + grain * (100 + 110 * ndimage.gaussian_filter(facing, 0.7) + 10 * texture)
    image += 25 * ndimage.gaussian_filter(grain, 6) + rng.normal(0, 6, (size, size))
    return np.clip(image, 0, 255).astype(np.uint8)


def _angular_outline(rng: np.random.Generator, aspect_ratio: float, length: float) -> np.ndarray:
    """Corners of a convex polygon (a fracture fragment's outline), centred,
    `length` long and `aspect_ratio` times as long as wide along its principal
    axes, turned by a random angle."""
    angle = np.sort(rng.uniform(0, 2 * np.pi, int(rng.integers(7, 11))))
    r = rng.uniform(0.75, 1.0, angle.size)
    points = np.column_stack([r * np.cos(angle), r * np.sin(angle)])
    points = points[ConvexHull(points).vertices]
    points -= points.mean(axis=0)
    _, axes = np.linalg.eigh(np.cov(points.T))
    along = points @ axes  # minor, major
    width, long = np.ptp(along, axis=0)
    along[:, 1] *= aspect_ratio * width / long
    along *= length / np.ptp(along[:, 1])
    turn = rng.uniform(0, np.pi)
    rotation = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
    return along @ rotation.T


def _faceted_top(
    rng: np.random.Generator, corners: np.ndarray, x: np.ndarray, y: np.ndarray
) -> np.ndarray:
    """Height of a faceted top over the polygon `corners` (0 outside): one
    plane of its own slope rising from each edge, cut flat at a table."""
    centre = corners.mean(axis=0)
    heights = []
    for a, b in zip(corners, np.roll(corners, -1, axis=0)):
        inward = np.array([b[1] - a[1], a[0] - b[0]]) / np.hypot(*(b - a))
        if np.dot(centre - a, inward) < 0:
            inward = -inward
        heights.append(rng.uniform(0.8, 1.6) * ((x - a[0]) * inward[0] + (y - a[1]) * inward[1]))
    roof = np.clip(np.min(heights, axis=0), 0, None)
    return np.minimum(roof, rng.uniform(0.35, 0.5) * roof.max())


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


# the depth profiles across a grain from its silhouette: `flat_top`, a table
# whose rounded rim rises over the outer RIM_WIDTH of the distance to the
# deepest point (an impact-milled fragment lying on a facet), or `dome`, rising
# all the way (a rounded, atomised grain)
PROFILES = ("flat_top", "dome")
RIM_WIDTH = 0.5


def depth_map(
    image: np.ndarray, mask: np.ndarray, profile: str = "flat_top", thickness: float = 0.6
) -> np.ndarray:
    """Half-thickness (in pixels) at each pixel corner: the `profile` over
    the silhouette, `thickness` times the grain's half width at its deepest
    point, brighter regions (facing the detector) raised by up to 20 %, so a
    facet's brightness shows in its height, and exactly zero on the
    silhouette."""
    if profile not in PROFILES:
        raise ValueError(f"profile {profile!r}: expected one of {PROFILES}")
    corner_mask = inside_corners(mask)
    dist = ndimage.distance_transform_edt(corner_mask)
    rise = dist.max() * (RIM_WIDTH if profile == "flat_top" else 1.0)
    shape = np.sqrt(np.minimum(dist / rise, 1.0))
    brightness = np.pad(ndimage.gaussian_filter(image, 2.0), ((0, 1), (0, 1)), mode="edge")
    return thickness * dist.max() * shape * (0.9 + 0.2 * brightness) * corner_mask


def inside_corners(mask: np.ndarray) -> np.ndarray:
    """The pixel corners inside the grain: those whose four pixels all are
    (the silhouette's corners, where the depth is zero, are not)."""
    corners = np.zeros((mask.shape[0] + 1, mask.shape[1] + 1), bool)
    corners[1:-1, 1:-1] = mask[:-1, :-1] & mask[1:, :-1] & mask[:-1, 1:] & mask[1:, 1:]
    return corners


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


def reconstruct(image_path: Path | str, size: float, profile: str = "flat_top") -> trimesh.Trimesh:
    """The grain of an SEM image as a closed mesh whose largest extent is
    `size` (m), its depth the `profile` (PROFILES); built in pixel units and
    scaled last (trimesh's tolerances are absolute)."""
    image = read_image(image_path)
    mask = segment(image, image_path)
    fine_image = np.kron(image, np.ones((2, 2)))
    fine_mask = np.kron(mask, np.ones((2, 2), bool))
    mesh = mesh_from_depth(fine_mask, depth_map(fine_image, fine_mask, profile))
    check_closed(mesh, image_path)
    mesh.apply_translation(-mesh.bounds.mean(axis=0))
    mesh.apply_scale(size / float(np.max(mesh.extents)))
    return mesh
