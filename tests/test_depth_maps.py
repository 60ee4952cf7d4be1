"""Measured height maps to closed grains: known shapes give their volumes in
every file format, and bad maps are refused naming the file or the key."""

import numpy as np
import pytest
from PIL import Image

from powderbed.config import ConfigError, depth_map_settings
from powderbed.grains.depth import height_map_mesh
from powderbed.grains.sem import ImageError

N = 121  # pixels a side; the shapes centred, clear of the border


def _grid():
    y, x = np.mgrid[0:N, 0:N] - (N - 1) / 2
    return x, y


def _hemisphere(radius: float = 50.0) -> np.ndarray:
    x, y = _grid()
    return np.sqrt(np.clip(radius**2 - x**2 - y**2, 0.0, None))


def _pyramid(base: float = 80.0, height: float = 40.0) -> np.ndarray:
    x, y = _grid()
    return np.clip(height * (1 - np.maximum(np.abs(x), np.abs(y)) / (base / 2)), 0.0, None)


def _write(path, heights: np.ndarray):
    if path.suffix == ".npy":
        np.save(path, heights)
    elif path.suffix == ".csv":
        np.savetxt(path, heights, delimiter=",")
    else:  # 16-bit grey levels, as microscopes export them
        Image.fromarray(np.rint(heights).astype(np.uint16)).save(path)
    return path


@pytest.mark.parametrize("suffix", [".npy", ".csv", ".png", ".tif"])
def test_a_hemisphere_on_a_plane_has_its_volume(tmp_path, suffix):
    # heights in units of 0.1 um (a 16-bit file holds integers: 500 = 50 um)
    heights = 10 * _hemisphere(50.0)
    mesh = height_map_mesh(_write(tmp_path / f"h{suffix}", heights), 1e-6, 1e-7)
    assert mesh.is_watertight and mesh.is_winding_consistent
    # measured: 0.3 % below (the silhouette's pixel steps); integer heights add < 0.1 %
    assert mesh.volume == pytest.approx(2 / 3 * np.pi * (50e-6) ** 3, rel=0.01)
    assert mesh.extents == pytest.approx([100e-6, 100e-6, 50e-6], rel=0.02)
    # the bottom is the substrate: flat
    assert mesh.vertices[:, 2].min() == pytest.approx(0.0, abs=1e-12)


def test_a_pyramid_has_its_volume_and_its_anisotropic_scale(tmp_path):
    path = _write(tmp_path / "p.npy", _pyramid(80.0, 40.0))
    mesh = height_map_mesh(path, 2e-6, 1e-6)
    # measured: 0.1 % below
    assert mesh.volume == pytest.approx((80 * 2e-6) ** 2 * 40e-6 / 3, rel=0.005)
    assert mesh.extents[2] == pytest.approx(40e-6, rel=0.01)


@pytest.mark.parametrize(
    "heights, message",
    [
        (lambda: _hemisphere() - 1.0, "heights below zero"),
        (lambda: np.where(_grid()[0] > 40, np.nan, _hemisphere()), "NaN or infinite"),
        (lambda: np.zeros((N, N)), "no grain"),
        (lambda: _hemisphere()[:, 40:], "touches the map's border"),
    ],
)
def test_bad_maps_are_refused_naming_the_file(tmp_path, heights, message):
    path = _write(tmp_path / "bad.npy", heights())
    with pytest.raises(ImageError, match=message) as err:
        height_map_mesh(path, 1e-6, 1e-6)
    assert str(path) in str(err.value)


def test_a_size_that_is_not_the_maps_own_is_refused(tmp_path):
    path = _write(tmp_path / "h.npy", _hemisphere(50.0))
    height_map_mesh(path, 1e-6, 1e-6, size=100e-6)
    with pytest.raises(ImageError, match="grains.sizes gives 0.0002 m"):
        height_map_mesh(path, 1e-6, 1e-6, size=2e-4)


def test_a_map_without_its_scale_is_refused_naming_the_key():
    config = {"grains": {"sizes": {"g7": 1e-4}, "depth_maps": {}}}
    with pytest.raises(ConfigError, match=r"grains\.depth_maps\.g7 \(pixel_size and height_scale"):
        depth_map_settings(config, "g7", "resources/depth/g7.npy")
    config["grains"]["depth_maps"]["g7"] = {"pixel_size": 1e-6, "height_scale": 1e-7}
    assert depth_map_settings(config, "g7", "x.npy") == {"pixel_size": 1e-6, "height_scale": 1e-7}
