"""Command line: `powderbed analyse-bed DUMP [--box ...]`."""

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
        help="measurement box in the dump's units (default: full width, the middle 70%% "
        "of the bed's length, bottom to four sphere radii below the mean surface)",
    )
    ab.add_argument("--samples", type=int, default=5000, help="surface height samples")
    args = parser.parse_args(argv)
    try:
        bed = read_dump(args.dump)
        box = None if args.box is None else np.array(args.box).reshape(3, 2)
        if box is not None and not np.all(box[:, 0] < box[:, 1]):
            raise ValueError(f"--box {args.box}: every lower bound must be below its upper bound")
        result = analyse_bed(bed, box, n_samples=args.samples)
    except (OSError, ValueError) as err:
        print(f"powderbed analyse-bed: {err}", file=sys.stderr)
        return 2
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
