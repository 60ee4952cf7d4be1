"""SEM image -> closed STL, bad inputs, and grain molecule files on LAMMPS."""

import json
from dataclasses import replace

import numpy as np
import pytest
import trimesh
from PIL import Image
from scipy.spatial import ConvexHull

from powderbed.cli import main
from powderbed.dem.engine import LammpsError, check_molecule_file
from powderbed.dem.rainfall import pour_bed
from powderbed.grains.grain import MeshError, check_molecule_against_stl, load_mesh, msa_report
from powderbed.grains.molecule import read_molecule, write_molecule
from powderbed.grains.sem import ImageError, depth_map, reconstruct, segment, synthetic_sem
from powderbed.prepare import load_config
from tests.conftest import RHO, ROOT


@pytest.fixture(scope="module")
def grain_png(tmp_path_factory):
    path = tmp_path_factory.mktemp("sem") / "grain.png"
    Image.fromarray(synthetic_sem(seed=3)).save(path)
    return path


def test_reconstruction_is_closed_and_sized(grain_png):
    mesh = reconstruct(grain_png, 8e-5)
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume > 0
    assert max(mesh.extents) == pytest.approx(8e-5, rel=1e-9)
    # mirrored about the image plane
    assert mesh.bounds[0][2] == pytest.approx(-mesh.bounds[1][2], rel=1e-6)


def test_generator_is_deterministic():
    assert np.array_equal(synthetic_sem(seed=5), synthetic_sem(seed=5))
    assert not np.array_equal(synthetic_sem(seed=5), synthetic_sem(seed=6))


@pytest.mark.parametrize("aspect_ratio", [1.5, 2.0, 2.5])
def test_a_synthetic_grain_has_its_aspect_ratio_and_a_convex_outline(aspect_ratio):
    mask = segment(synthetic_sem(seed=4, aspect_ratio=aspect_ratio) / 255.0)
    pixels = np.argwhere(mask).astype(float)
    _, axes = np.linalg.eigh(np.cov((pixels - pixels.mean(axis=0)).T))
    width, length = np.ptp(pixels @ axes, axis=0)
    assert length / width == pytest.approx(aspect_ratio, rel=0.1)
    # a fracture fragment: it fills its convex hull (pixel centres' hull,
    # so the outline's half pixel is left out)
    assert mask.sum() > 0.98 * ConvexHull(pixels).volume


def test_a_flat_top_is_flat_where_a_dome_is_round():
    """On a disc, the flat top is at full depth over the inner half of the
    radius (a quarter of the area), the dome only at its centre; both are
    zero on the silhouette and equally deep."""
    y, x = np.mgrid[0:120, 0:120] - 59.5
    mask = np.hypot(x, y) < 40
    image = np.full(mask.shape, 0.5)
    flat, dome = (depth_map(image, mask, profile) for profile in ("flat_top", "dome"))
    assert flat.max() == pytest.approx(dome.max(), rel=1e-9)
    at_full_depth = [(d > 0.99 * d.max()).sum() / mask.sum() for d in (flat, dome)]
    assert at_full_depth[0] == pytest.approx(0.25, abs=0.03) and at_full_depth[1] < 0.01
    with pytest.raises(ValueError, match="profile 'cone'"):
        depth_map(image, mask, "cone")


@pytest.mark.parametrize(
    "image, reason",
    [
        (np.zeros((64, 64), np.uint8), "uniform"),
        (np.full((64, 64), 255, np.uint8), "uniform"),
        (np.pad(np.full((40, 64), 200, np.uint8), ((12, 12), (0, 0))), "border"),
    ],
)
def test_bad_images_are_refused_naming_the_file(tmp_path, image, reason):
    path = tmp_path / "bad.png"
    Image.fromarray(image).save(path)
    with pytest.raises(ImageError, match=reason) as err:
        reconstruct(path, 8e-5)
    assert "bad.png" in str(err.value)


def test_open_and_misoriented_meshes_are_refused(tmp_path):
    box = trimesh.creation.box(extents=(1, 1, 1))
    open_box = trimesh.Trimesh(box.vertices, box.faces[:-1], process=False)
    open_box.export(tmp_path / "open.stl")
    with pytest.raises(MeshError, match="open.stl.*watertight"):
        load_mesh(tmp_path / "open.stl")
    faces = box.faces.copy()
    faces[0] = faces[0][::-1]
    trimesh.Trimesh(box.vertices, faces, process=False).export(tmp_path / "flipped.stl")
    with pytest.raises(MeshError, match="flipped.stl.*oriented"):
        load_mesh(tmp_path / "flipped.stl")


def test_commands_refuse_bad_input_and_write_nothing(tmp_path, capsys):
    box = trimesh.creation.box(extents=(1, 1, 1))
    trimesh.Trimesh(box.vertices, box.faces[:-1], process=False).export(tmp_path / "open.stl")
    out = tmp_path / "open.mol"
    assert main(["msa", str(tmp_path / "open.stl"), "-o", str(out)]) == 2
    assert "watertight" in capsys.readouterr().err
    assert not out.exists()
    box.export(tmp_path / "box.stl")
    assert main(["voxelize", str(tmp_path / "box.stl"), "--cells", "8"]) == 2
    assert "10" in capsys.readouterr().err


def test_voxelize_and_msa_commands(tmp_path, capsys):
    sphere = trimesh.creation.icosphere(subdivisions=4, radius=1.0)
    sphere.apply_scale(4e-5)
    sphere.export(tmp_path / "s.stl")
    assert main(["voxelize", str(tmp_path / "s.stl"), "--cells", "30"]) == 0
    vox = json.loads(capsys.readouterr().out)
    assert vox["volume"] == pytest.approx(vox["volume_stl"], rel=0.02)
    assert {"com", "inertia", "n_internal", "n_boundary"} <= vox.keys()
    assert np.array(vox["inertia"]).shape == (3, 3)
    mol = tmp_path / "s.mol"
    assert main(["msa", str(tmp_path / "s.stl"), "--cells", "30", "--sf", "5", "-o", str(mol)]) == 0
    msa = json.loads(capsys.readouterr().out)
    assert msa["n_spheres"] >= 1 and msa["r_min"] <= msa["r_max"]
    assert mol.exists()
    # fitted by default: the union closer to the cells than the covering one
    fitted = msa["union_excess"] + msa["union_deficit"]
    assert msa["radii"] == "fitted" and fitted < msa["covering_union_excess"]
    assert msa["union_volume"] == pytest.approx(msa["volume"], rel=0.05)
    assert (
        main(["msa", str(tmp_path / "s.stl"), "--cells", "30", "--sf", "5", "--radii", "covering"])
        == 0
    )
    covering = json.loads(capsys.readouterr().out)
    assert covering["union_excess"] == covering["covering_union_excess"] > fitted


@pytest.mark.slow
def test_grain_molecule_round_trips_through_lammps(tmp_path, grain_png, lmp):
    mesh = reconstruct(grain_png, 8e-5)
    template, summary = msa_report(mesh, 30, 5.0, RHO, "grain")
    path = tmp_path / "grain.mol"
    write_molecule(path, template)
    lmp.commands_list(
        [
            "units si",
            "atom_style sphere",
            "atom_modify map array",
            "region b block -1e-3 1e-3 -1e-3 1e-3 -1e-3 1e-3",
            "create_box 1 b",
            "fix mol all property/atom mol ghost yes",
            "comm_modify cutoff 2e-4",
            f"molecule grain {path}",
            "create_atoms 0 single 0 0 0 mol grain 1 units box",
            "fix body all rigid/small molecule mol grain",
            "compute pm all property/atom mass",
            "compute m all reduce sum c_pm",
            "variable mass equal c_m",
            "thermo_style custom step v_mass",
            "run 0",
        ]
    )
    assert lmp.get_natoms() == summary["n_spheres"]
    # LAMMPS reports the header mass (the stair-step one), not the spheres' own
    assert lmp.extract_variable("mass") == pytest.approx(template.props.mass, rel=1e-9)


@pytest.fixture(scope="module")
def grain_files(tmp_path_factory, grain_png):
    """A grain's STL and its molecule file, as the pipeline writes them."""
    folder = tmp_path_factory.mktemp("grain")
    mesh = reconstruct(grain_png, 2e-4)
    mesh.export(folder / "grain.stl")
    template, _ = msa_report(mesh, 30, 5.0, RHO, "grain")
    write_molecule(folder / "grain.mol", template)
    return folder / "grain.stl", folder / "grain.mol", template


@pytest.mark.slow
def test_a_grain_molecule_agrees_with_its_stl(grain_files):
    stl, mol, _ = grain_files
    check_molecule_file(mol)
    errors = check_molecule_against_stl(read_molecule(mol, RHO), stl, RHO)
    assert errors["mass"] < 0.01 and errors["inertia"] < 0.02


@pytest.mark.slow
def test_a_molecule_file_lammps_refuses_is_named_with_lammps_reason(tmp_path, grain_files):
    _, mol, _ = grain_files
    broken = tmp_path / "broken.mol"
    # the header promises one sphere more than the sections hold
    text = mol.read_text()
    n = int(text.split(" atoms")[0].split()[-1])
    broken.write_text(text.replace(f"{n} atoms", f"{n + 1} atoms", 1))
    with pytest.raises(LammpsError, match="broken.mol.*LAMMPS rejects.*ERROR"):
        check_molecule_file(broken)


def test_mass_properties_that_disagree_with_the_stl_are_refused(tmp_path, grain_files):
    stl, _, template = grain_files
    p = template.props
    # 10 % heavier than the STL's own mass (the cells' differs from it by ~1 %)
    heavy = 1.1 * RHO * load_mesh(stl).volume / p.mass
    heavier = replace(template, props=replace(p, mass=heavy * p.mass, inertia=1.1 * p.inertia))
    with pytest.raises(ValueError, match="disagree with .*grain.stl.*mass off by 10 %"):
        check_molecule_against_stl(heavier, stl, RHO)


@pytest.mark.slow
def test_the_bed_rule_checks_grains_before_pouring(tmp_path, grain_files):
    stl, _, template = grain_files
    p = template.props
    wrong = tmp_path / "wrong.mol"
    write_molecule(wrong, replace(template, props=replace(p, inertia=2.0 * p.inertia)))
    config = load_config(ROOT / "config/config.yaml")
    sections = {**config, "bed": {**config["bed"], "seed": config["bed"]["seeds"][0]}}
    with pytest.raises(ValueError, match="inertia off"):
        pour_bed(sections, [wrong], [1.0], tmp_path, reference_stls=[stl])
    assert sorted(f.name for f in tmp_path.iterdir()) == ["wrong.mol"]
