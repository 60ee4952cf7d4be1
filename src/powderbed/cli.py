"""Command line: `powderbed analyse-bed DUMP [--box ...] [--depth ...]`."""

import argparse
import json
import sys

import numpy as np

from powderbed.analysis.bed import analyse_bed
from powderbed.analysis.dump import read_dump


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
    args = parser.parse_args(argv)
    try:
        bed = read_dump(args.dump)
        if args.box is None:
            result = analyse_bed(bed, depth=args.depth, n_samples=args.samples)
        else:
            box = np.array(args.box).reshape(3, 2)
            if not np.all(box[:, 0] < box[:, 1]):
                raise ValueError(f"--box {args.box}: each lower bound must be below its upper")
            top = None if args.depth is not None else box[2, 1]
            result = analyse_bed(
                bed, box[:2], (box[2, 0], top), depth=args.depth, n_samples=args.samples
            )
    except (OSError, ValueError) as err:
        print(f"powderbed analyse-bed: {err}", file=sys.stderr)
        return 2
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
