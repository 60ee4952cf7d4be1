"""Command line: `powderbed analyse-bed DUMP`, `powderbed voxelize STL`,
`powderbed msa STL`, `powderbed checkpoints [RESULTS]` (each with --help)."""

import argparse
import json
import math
import sys

import numpy as np

from powderbed.analysis.bed import analyse_bed
from powderbed.dem.dump import read_dump
from powderbed.grains.msa import RADII


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="powderbed", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    ab = sub.add_parser(
        "analyse-bed",
        help="phi_s (radical Voronoi) and roughness (Eq. 11) of a LAMMPS text dump "
        "with columns id [mol] x y z radius",
    )
    ab.add_argument("dump")
    ab.add_argument(
        "--box",
        nargs=6,
        type=float,
        metavar=("XLO", "XHI", "YLO", "YHI", "ZLO", "ZHI"),
        help="measurement box in the dump's units (default: the full width, the middle "
        "70%% of the bed's length, from the bottom to --depth below the mean surface)",
    )
    ab.add_argument(
        "--depth",
        type=float,
        default=None,
        help="without --box, or to replace its ZHI: the box's top lies this far below "
        "the mean surface height (default: two sphere diameters)",
    )
    ab.add_argument("--samples", type=int, default=5000, help="surface height samples")
    ab.add_argument(
        "--floor",
        type=float,
        default=None,
        help="height of the floor the bed rests on, in the dump's units (default: the "
        "lowest sphere's bottom)",
    )
    ab.add_argument(
        "--all-bodies",
        action="store_true",
        help="measure every body, also those in flight (not resting on the floor through contacts)",
    )
    ab.add_argument(
        "--step", type=int, default=None, help="the snapshot of this timestep (default: the last)"
    )
    ab.add_argument(
        "--templates",
        nargs="+",
        metavar="FILE.mol",
        help="the bodies' molecule files, in atom-type order (type k is the k-th file), as "
        "the workflow gives them: each body gets its template's volume (mass over --density) "
        "instead of the union of its spheres",
    )
    ab.add_argument(
        "--density", type=float, default=1300.0, help="with --templates: kg/m3 (default 1300)"
    )
    ab.add_argument(
        "--gap",
        type=float,
        default=None,
        help="the spreader's gap above the floor, in the dump's units: the layer packing "
        "fraction by the gap (phi_layer_gap; without it only by the mean surface height)",
    )
    vx = sub.add_parser(
        "voxelize",
        help="stair-step discretisation of a closed STL: volume (Eq. 8, 10), inertia (Eq. 9)",
    )
    vx.add_argument("stl")
    vx.add_argument("--cells", type=int, default=50, help="cells per direction (default 50)")
    vx.add_argument("--density", type=float, default=1300.0, help="kg/m3 (default 1300)")
    ms = sub.add_parser("msa", help="multi-sphere approximation of a closed STL")
    ms.add_argument("stl")
    ms.add_argument("--cells", type=int, default=50, help="cells per direction (default 50)")
    ms.add_argument("--sf", type=float, default=5.0, help="smoothing factor S_F (default 5)")
    ms.add_argument("--density", type=float, default=1300.0, help="kg/m3 (default 1300)")
    ms.add_argument(
        "--radii",
        choices=RADII,
        default="fitted",
        help="fitted: the union keeps the grain's shape (default); covering: the paper's R_ca + S_F w/2",
    )
    ms.add_argument("-o", "--output", help="molecule file to write")
    ck = sub.add_parser(
        "checkpoints",
        help="list the checkpoint folders of killed runs under RESULTS, with their sizes and "
        "the step each run would resume from; remove them only when asked",
    )
    ck.add_argument("results", nargs="?", default="results", help="default: results")
    ck.add_argument(
        "--grace",
        type=float,
        default=60.0,
        help="minutes: a checkpoint its run wrote on another host more recently than this "
        "is in use (default 60)",
    )
    ck.add_argument(
        "--remove",
        nargs="*",
        metavar="RUN",
        help="remove the checkpoints no run can resume (no segment finished), and those of "
        "the RUN folders named (a run's folder or its checkpoint/ folder); any other is kept, "
        "and so is one whose run is running, and every one while a Snakemake holds the "
        "project's lock; only folders powderbed made are touched",
    )
    args = parser.parse_args(argv)
    if args.command in ("voxelize", "msa"):
        return _grain_command(args)
    if args.command == "checkpoints":
        return _checkpoints_command(args)
    try:
        _check_bed_options(args)
        bed = read_dump(args.dump, step=args.step)
        if bed.spheres.empty:
            raise ValueError(f"{args.dump}: the snapshot of step {bed.step} holds no atoms")
        lowest = float(bed.spheres["z"].min())
        if args.floor is not None and args.floor > lowest:
            raise ValueError(
                f"--floor {args.floor:g} lies above the lowest sphere's centre (z = "
                f"{lowest:g}): the floor is what the bed rests on"
            )
        options = {
            "floor": args.floor,
            "all_bodies": args.all_bodies,
            "n_samples": args.samples,
            "type_volumes": _template_volumes(args.templates, args.density),
            "gap": args.gap,
        }
        if args.box is None:
            result = analyse_bed(bed, depth=args.depth, **options)
        else:
            box = np.array(args.box).reshape(3, 2)
            if not np.all(box[:, 0] < box[:, 1]):
                raise ValueError(f"--box {args.box}: each lower bound must be below its upper")
            top = None if args.depth is not None else box[2, 1]
            result = analyse_bed(bed, box[:2], (box[2, 0], top), depth=args.depth, **options)
    except (OSError, ValueError) as err:
        print(f"powderbed analyse-bed: {err}", file=sys.stderr)
        return 2
    for warning in result["warnings"]:
        print(f"powderbed analyse-bed: warning: {warning}", file=sys.stderr)
    print(json.dumps({**result, "step": bed.step}, indent=2))
    return 0


def _check_bed_options(args) -> None:
    """analyse-bed's numbers that no bed can be measured with, refused before
    the dump is read."""
    if args.samples < 1:
        raise ValueError(f"--samples {args.samples}: at least 1 surface height sample is needed")
    for name in ("gap", "density"):
        value = getattr(args, name)
        if value is not None and not (math.isfinite(value) and value > 0):
            raise ValueError(f"--{name} {value:g}: must be a positive number")
    if args.depth is not None and not (math.isfinite(args.depth) and args.depth >= 0):
        raise ValueError(f"--depth {args.depth:g}: must be a number >= 0")
    if args.floor is not None and not math.isfinite(args.floor):
        raise ValueError(f"--floor {args.floor:g}: must be a finite number")


def _checkpoints_command(args) -> int:
    from pathlib import Path

    from powderbed.dem.checkpoint import held_checkpoints, remove_checkpoints, snakemake_running

    held = held_checkpoints(Path(args.results), grace=60.0 * args.grace)
    if args.remove is None:
        for h in held:
            state = (
                "stale: no segment finished" if h.stale else f"resumes from step {h.resumable_from}"
            )
            busy = f"; in use: {h.busy}" if h.busy else ""
            print(f"{h.folder}  {h.size / 1e6:.1f} MB  {state}{busy}")
        if not held:
            print(f"no checkpoint of powderbed's under {args.results}")
        return 0
    # the lock of the project the results folder lies in (a config's root may be results/NAME)
    locked = any(snakemake_running(p) for p in Path(args.results).resolve().parents)
    removed, kept = remove_checkpoints(held, [Path(r) for r in args.remove], locked)
    for h in removed:
        print(f"removed {h.folder} ({h.size / 1e6:.1f} MB)")
    for h, why in kept:
        print(f"kept {h.folder} ({h.size / 1e6:.1f} MB): {why}")
    return 0


def _template_volumes(paths: list[str] | None, density: float) -> dict[int, float] | None:
    """Volumes by atom type (type k + 1: the k-th file), as the workflow gives them."""
    if not paths:
        return None
    from powderbed.grains.molecule import read_molecule

    return {k + 1: read_molecule(p, density).props.volume for k, p in enumerate(paths)}


def _grain_command(args) -> int:
    from pathlib import Path

    from powderbed.grains.grain import load_mesh, msa_report, voxel_report
    from powderbed.grains.molecule import write_molecule

    try:
        if args.cells < 10:
            raise ValueError(f"--cells {args.cells}: at least 10 cells per direction are needed")
        mesh = load_mesh(args.stl)
        if args.command == "voxelize":
            _, result = voxel_report(mesh, args.cells, args.density)
        else:
            template, result = msa_report(
                mesh, args.cells, args.sf, args.density, Path(args.stl).stem, args.radii
            )
            if args.output:
                write_molecule(args.output, template)
                result["molecule_file"] = args.output
    except ValueError as err:
        print(f"powderbed {args.command}: {err}", file=sys.stderr)
        return 2
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
