"""Pictures of a case (PNG, matplotlib Agg backend).

The command line of analysis.figures.case (python3 -m analysis plots).
"""
import argparse
import json
import sys
from pathlib import Path

from ..figures.case import case_plots


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis plots", description="PNG plots of a case directory.")
    ap.add_argument("case", help="case directory (shear.csv, relaxed.dump, shear.dump)")
    ap.add_argument("--all-frames", action="store_true", help="also one PNG per frame of shear.dump")
    args = ap.parse_args(argv)
    if not Path(args.case).is_dir():
        print(f"plots: {args.case} is not a directory", file=sys.stderr)
        return 2
    written = case_plots(args.case, all_frames=args.all_frames)
    if not written:
        print(f"plots: nothing to plot in {args.case} (no shear.csv, relaxed.dump or shear.dump)", file=sys.stderr)
        return 1
    print(json.dumps({k: str(v) for k, v in written.items()}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
