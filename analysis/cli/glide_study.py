"""v_d / (N_x v_w) for the glide cases of one or more sweep directories (issue #14, docs/reproduction.md).

The command line of analysis.studies.glide (python3 -m analysis glide-study).
"""
import argparse
import sys
from pathlib import Path

from ..measures.glide import WINDOW_PERIODS
from ..studies import glide
from ..studies.glide import markdown, study, write_csv
from ..figures.studies import plot_tracks


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis glide-study", description=glide.__doc__.split("\n\n")[0])
    ap.add_argument("dirs", nargs="+", type=Path, help="sweep directories")
    ap.add_argument("--csv", type=Path, help="write one row per measured case here")
    ap.add_argument("--plot", type=Path, help="draw the measured cases' core tracks and stress here (PNG)")
    args = ap.parse_args(argv)
    for d in args.dirs:
        if not d.is_dir():
            ap.error(f"{d} is not a directory")
    rows, skipped = study(args.dirs)
    if not rows:
        print("glide_study: no glide case with a tracked core (core_x) found", file=sys.stderr)
        return 1
    print(f"v_d / (N_x v_w) over the glide; in brackets its spread (std) over windows of {WINDOW_PERIODS} "
          "Peierls periods\n")
    print(markdown(rows))
    for name, why in skipped:
        print(f"glide_study: {name} left out: {why}", file=sys.stderr)
    if args.csv:
        write_csv(rows, args.csv)
    if args.plot:
        plot_tracks(rows, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
