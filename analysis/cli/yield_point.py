"""Yield point of a shear run.

The command line of analysis.measures.yield_point (python3 -m analysis yield).
"""
import argparse
import json
import sys

from ..measures.yield_point import DEFAULTS, case_report


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis yield",
                                 description="First drop and glide peak of a case (JSON on stdout), by the rule "
                                             "the case's deck ran with unless overridden.")
    ap.add_argument("case", help="a case directory, or its shear.csv")
    ap.add_argument("--drop-frac", type=float, default=None,
                    help=f"relative drop below the running maximum (default: the deck's, else {DEFAULTS['drop_frac']})")
    ap.add_argument("--noise-k", type=float, default=None,
                    help=f"noise floor in units of the early-run noise estimate, instead of the deck's yield_floor "
                         f"(default {DEFAULTS['noise_k']} where the deck has no floor)")
    ap.add_argument("--abs-threshold", type=float, default=None,
                    help="absolute floor in sigma/E, replacing noise_k*noise (default: the deck's yield_floor)")
    ap.add_argument("--min-drop-samples", type=int, default=None,
                    help=f"consecutive samples the drop must last (default {DEFAULTS['min_drop_samples']})")
    args = ap.parse_args(argv)
    try:
        report = case_report(args.case, drop_frac=args.drop_frac, noise_k=args.noise_k,
                             abs_threshold=args.abs_threshold, min_drop_samples=args.min_drop_samples)
    except (OSError, ValueError, KeyError) as exc:
        print(f"yield_point: {args.case}: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
