"""How long must the shear go on after the first drop for the glide/breakage class to be final?

Re-classifies finished cases (analysis.measures.classify) as if their shear had stopped `window` strain after the
first drop: the class of analysis.measures.classify from the defect counts of the shear.dump frames up to gamma* + window
(summary.json's defect_counts, analysis.measures.defect_trace) and the core's v_d/(N_x v_w) up to there, compared with
the reference class, the one at the paper's gamma ~ 0.13 (analysis.measures.classify.REFERENCE_STRAIN). A shorter post-yield window is a lever only for the
cases where it gives the reference class (docs/sweeps.md).

    python3 -m analysis window-study runs/ref013 --windows 0.01 0.02 0.03 --csv out.csv
"""
import argparse
import csv
import json
import sys
from pathlib import Path

from ..io.series import read_series
from ..measures.classify import core_kinematics, defect_class
from ..measures.defect_trace import truncated


def truncated_classes(case_dir, windows):
    """{window: defect_class block} of a finished case (summary.json with a first drop and defect counts) for
    the shear cut at gamma* + window; None if the case has no first drop."""
    summary = json.loads((Path(case_dir) / "summary.json").read_text())
    y = summary["results"].get("yield")
    if not y:
        return None
    counts = summary["sweep"]["defect_counts"]
    p = summary.get("parameters") or {}
    series = read_series(Path(case_dir) / "shear.csv")
    out = {}
    for w in windows:
        cut = float(y["gamma"]) + w
        kin = None
        if all(k in p for k in ("Nx", "Ny", "alpha", "d")):
            kin, _ = core_kinematics(series, y["index"], p["Nx"], p["Ny"], p["alpha"] * p["d"], until=cut)
        out[w] = defect_class(truncated(counts, cut), True, at=cut, ratio=kin["ratio"] if kin else None)
        out[w]["glide_ratio"] = kin["ratio"] if kin else None
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis window-study", description=__doc__,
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
