"""Summarise one finished case directory into summary.json.

The command line of analysis.results.case_summary (python3 -m analysis summary).
"""
import argparse
import sys
from pathlib import Path

from ..io.files import write_json_atomic
from ..results.case_summary import IncompleteCase, summarize


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis summary",
                                 description="Write summary.json for a complete case directory.")
    ap.add_argument("case", help="case directory (with done.json)")
    ap.add_argument("-o", "--output", help="output file (default CASE/summary.json)")
    # the yield rule defaults to the deck's own (its 'Yield rule:' log line, else analysis.measures.yield_point.DEFAULTS)
    ap.add_argument("--drop-frac", type=float, default=None)
    ap.add_argument("--noise-k", type=float, default=None)
    ap.add_argument("--abs-threshold", type=float, default=None)
    ap.add_argument("--min-drop-samples", type=int, default=None)
    args = ap.parse_args(argv)
    case = Path(args.case)
    if not case.is_dir():
        print(f"case_summary: {case} is not a directory", file=sys.stderr)
        return 2
    try:
        summary = summarize(case, drop_frac=args.drop_frac, noise_k=args.noise_k, abs_threshold=args.abs_threshold,
                            min_drop_samples=args.min_drop_samples)
    except IncompleteCase as exc:
        print(f"case_summary: refusing: {exc}", file=sys.stderr)
        return 3
    except (OSError, ValueError) as exc:
        print(f"case_summary: {case}: {exc}", file=sys.stderr)
        return 2
    out = Path(args.output) if args.output else case / "summary.json"
    write_json_atomic(summary, out)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
