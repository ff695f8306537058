"""Rate convergence of the first yield at the paper's size.

The command line of analysis.studies.rate (python3 -m analysis rate-study).
"""
import argparse
import csv
import sys

from ..run.runner import run_cases
from ..results.sweep import ensure_summary
from ..studies import rate
from ..studies.rate import ALPHAS, MUS, RATES, stepping_cases, stepping_table, study_cases, table
from ..figures.studies import rate_figures


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis rate-study", description=rate.__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run the study (resumable)")
    r.add_argument("--np", type=int, default=2)
    r.add_argument("--partitions", type=int, default=2)
    r.add_argument("--no-jump", action="store_true", help="leave out the velocity-jump starts")
    t = sub.add_parser("table", help="print (and optionally write) the rate table")
    t.add_argument("--csv")
    f = sub.add_parser("figures", help="rate_convergence.png and start_mu0.png")
    f.add_argument("--dir", default="docs/images/reproduction")
    st = sub.add_parser("stepping", help="rate stepping against the plain slow rate (--run to run its cases)")
    st.add_argument("--fast", type=float, required=True)
    st.add_argument("--slow", type=float, required=True)
    st.add_argument("--kappa", type=float, default=0.7, help="approach strain / the fast case's first-drop strain")
    st.add_argument("--settle", type=float, default=0.0, help="approach_settle [s]: the search starts this long after the turn")
    st.add_argument("--run", action="store_true")
    st.add_argument("--np", type=int, default=2)
    st.add_argument("--partitions", type=int, default=2)
    st.add_argument("--csv")
    for p in (r, t, f, st):
        p.add_argument("--out", default="runs/small_mu")
        p.add_argument("--alphas", type=float, nargs="+", default=ALPHAS)
        p.add_argument("--mus", type=float, nargs="+", default=MUS)
        p.add_argument("--rates", type=float, nargs="+", default=RATES, help="shear rates [1/s]; the fastest relaxes")
    args = ap.parse_args(argv)
    grid = dict(alphas=args.alphas, mus=args.mus, rates=args.rates)
    if args.cmd == "stepping":
        step = dict(alphas=args.alphas, mus=args.mus, fast=args.fast, slow=args.slow, kappa=args.kappa, settle=args.settle)
        if args.run:
            res = run_cases(stepping_cases(args.out, **step), nprocs=args.np, partitions=args.partitions,
                            summarize=ensure_summary)
            if res["failed"] or res["unfinished"] or res["unsummarized"]:
                print(f"rate_study: failed cases: {res['failed']}, unfinished: {res['unfinished']}, without a "
                      f"summary: {res['unsummarized']}", file=sys.stderr)
                return 1
        rows = stepping_table(args.out, **step)
        if args.csv and rows:
            with open(args.csv, "w", newline="") as fh:
                w = csv.DictWriter(fh, fieldnames=list(rows[0]))
                w.writeheader()
                w.writerows(rows)
        for row in rows:
            print(",".join(f"{v:.6g}" if isinstance(v, float) else str(v) for v in row.values()))
        return 0
    if args.cmd == "figures":
        for path in rate_figures(args.out, args.dir, **grid):
            print(path)
        return 0
    if args.cmd == "run":
        first, rest = study_cases(args.out, **grid)
        if args.no_jump:
            rest = [c for c in rest if not c["name"].endswith("_jump")]
        for batch in (first, rest):
            res = run_cases(batch, nprocs=args.np, partitions=args.partitions,
                            summarize=ensure_summary)
            if res["failed"] or res["unfinished"] or res["unsummarized"]:
                print(f"rate_study: failed cases: {res['failed']}, unfinished: {res['unfinished']}, without a "
                      f"summary: {res['unsummarized']}", file=sys.stderr)
                return 1
        return 0
    for row in table(args.out, args.csv, **grid):
        print(",".join("" if v is None else (f"{v:.6g}" if isinstance(v, float) else str(v)) for v in row.values()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
