"""Finite-size forms fitted to a size study (docs/reproduction.md, "Finite size").

The command line of analysis.studies.finite_size (python3 -m analysis size-fit).
"""
import argparse
import csv
import sys

from ..studies import finite_size
from ..studies.finite_size import fit_table


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis size-fit", description=finite_size.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", help="a size-study table (docs/images/reproduction/size/size_study_*.csv)")
    args = ap.parse_args(argv)
    with open(args.csv, newline="") as fh:
        rows = list(csv.DictReader(fh))
    missing = {"series", "alpha", "mu", "Nx", "Ny", "sigma_xy_star_over_E"} - set(rows[0] if rows else ())
    if missing:
        print(f"size-fit: {args.csv} lacks the column(s) {', '.join(sorted(missing))}", file=sys.stderr)
        return 2
    sys.stdout.write(fit_table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
