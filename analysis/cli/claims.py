"""The paper's claims measured on a sweep's results.csv (docs/reproduction.md).

The command line of analysis.results.claims (python3 -m analysis claims).
"""
import sys
import argparse

from ..results import claims
from ..results.claims import report
from ..results.sweep import read_results


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis claims", description=claims.__doc__.split("\n\n")[0])
    ap.add_argument("csv")
    ap.add_argument("--muc-dir")
    args = ap.parse_args(argv)
    print(report(read_results(args.csv), args.muc_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main())
