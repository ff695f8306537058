"""How long must the shear go on after the first drop for the glide/breakage class to be final?

The command line of analysis.studies.window (python3 -m analysis window-study).
"""
import sys
import argparse
import csv
import json
from pathlib import Path

from ..studies import window
from ..studies.window import truncated_classes


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis window-study", description=window.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="sweep output directories (case directories with summary.json)")
    ap.add_argument("--windows", nargs="+", type=float, default=[0.01, 0.02, 0.03, 0.05])
    ap.add_argument("--csv", help="write one row per case and window")
    args = ap.parse_args(argv)
    rows, changed = [], 0
    for run in args.runs:
        for cdir in sorted(p.parent for p in Path(run).glob("*/summary.json")):
            summary = json.loads((cdir / "summary.json").read_text())
            sweep = summary.get("sweep") or {}
            full = sweep.get("class")
            if full is None or "defect_counts" not in sweep:
                continue
            res = truncated_classes(cdir, args.windows)
            if res is None:
                continue
            classes = [res[w]["class"] for w in args.windows]
            flag = "" if all(c == full for c in classes) else "  <- differs"
            changed += bool(flag)
            print(f"{cdir.name:28s} reference {full:9s} at {sweep.get('class_strain') or 0:.4f} " + " ".join(
                f"{w:g}:{(res[w]['class'] or '-')[0]}({res[w]['excess_max']})" for w in args.windows) + flag)
            for w in args.windows:
                rows.append(dict(case=cdir.name, run=run, window=w, reference_class=full,
                                 **{k: res[w].get(k) for k in ("class", "class_strain", "excess_max",
                                                                "glide_ratio")}))
    print(f"{changed} case(s) whose class differs from the reference class at some window")
    if args.csv and rows:
        with open(args.csv, "w", newline="") as fh:
            wr = csv.DictWriter(fh, fieldnames=list(rows[0]))
            wr.writeheader()
            wr.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
