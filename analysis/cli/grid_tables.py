"""The (alpha, mu) grid of a sweep's results.csv as markdown tables, one per quantity.

The command line of analysis.results.grid_tables (python3 -m analysis grid-tables).
"""
import argparse
import sys

from ..run.presets import DEFAULT_ALPHAS, DEFAULT_MUS
from ..results import grid_tables as tables
from ..results.grid_tables import grid_tables
from ..results.sweep import read_results


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis grid-tables", description=tables.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--alphas", nargs="+", type=float, default=list(DEFAULT_ALPHAS))
    ap.add_argument("--mus", nargs="+", type=float, default=list(DEFAULT_MUS))
    args = ap.parse_args(argv)
    sys.stdout.write(grid_tables(read_results(args.csv), tuple(args.alphas), tuple(args.mus)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
