"""Figures in the paper's style from case directories.

The command line of analysis.figures.paper (python3 -m analysis figures).
"""
import argparse
import json
import sys

from ..figures.paper import FigureError, make


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis figures",
                                 description="Figs. 1b, 2a and S1 of the paper from case directories.")
    ap.add_argument("figure", choices=["fig1b", "fig2a", "figS1", "all"])
    ap.add_argument("paths", nargs="+", help="sweep output directory or case directories")
    ap.add_argument("--out", help="output directory (default: the sweep directory / the cases' parent)")
    ap.add_argument("--gamma", type=float, default=0.13, help="fig2a: target strain (default 0.13)")
    ap.add_argument("--mu", type=float, default=0.1, help="fig1b, figS1: the mu of the case per alpha")
    ap.add_argument("--window", type=float, default=None,
                    help="fig1b, fig2a: show this many lattice spacings of x around the core (default: all)")
    ap.add_argument("--dpi", type=int, default=150)
    args = ap.parse_args(argv)
    which = ["fig1b", "fig2a", "figS1"] if args.figure == "all" else [args.figure]
    try:
        done = make(which, args.paths, out=args.out, gamma=args.gamma, mu=args.mu, window=args.window,
                    dpi=args.dpi)
    except FigureError as exc:
        print(f"figures_paper: {exc}", file=sys.stderr)
        return 1
    print(json.dumps(done, indent=2, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
