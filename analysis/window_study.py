"""How long must the shear go on after the first drop for the glide/breakage class to be final?

Re-classifies finished cases (analysis.classify) as if their shear had stopped `window` strain after the
first drop: the Zbar trace is cut at gamma* + window and D_psi is taken from the last shear.dump frame at or
before that strain. A case whose class does not change for any window >= w needs no longer post-yield
shear than w; the deck's post_yield is that window (issue #15, docs/accuracy-vs-cost.md).

    python3 -m analysis.window_study runs/paper --windows 0.005 0.01 0.02 0.03 --csv out.csv
"""
import argparse
import csv
import json
import sys
from pathlib import Path

import numpy as np

from .atom_types import BOTTOM as BOTTOM_TYPE
from .atom_types import BULK_TYPES
from .classify import classify_series
from .coordination import zbar_trace
from .dump import frame_steps, iter_dump_steps
from .hexatic import psi6_summary
from .series import gamma_at_step, read_series


def _frames_by_strain(cdir, series):
    """[(gamma, step)] of the complete shear.dump frames, sorted by strain."""
    path = cdir / "shear.dump"
    if not path.exists():
        return []
    out = []
    for step in sorted(set(frame_steps(path))):
        g = gamma_at_step(step, series)
        if g is not None:
            out.append((g, step))
    return sorted(out)


def truncated_classes(case_dir, windows):
    """{window: class block} of a finished case (summary.json with a first drop), each as classify_series
    gives it for the shear cut at gamma* + window; None if the case has no first drop or no relaxed frame."""
    cdir = Path(case_dir)
    summary = json.loads((cdir / "summary.json").read_text())
    y = summary["results"].get("yield")
    if not y:
        return None
    g_star = float(y["gamma"])
    series = read_series(cdir / "shear.csv")
    zg, zz, _ = zbar_trace(cdir)
    relaxed = next(iter_dump_steps(cdir / "relaxed.dump", frame_steps(cdir / "relaxed.dump")[-1:]), None)
    if relaxed is None:
        return None
    types = relaxed["columns"]["type"]
    per_column = np.sum(np.isin(types, BULK_TYPES)) / np.sum(types == BOTTOM_TYPE)
    psi_relaxed = psi6_summary(relaxed)["local"]
    frames = _frames_by_strain(cdir, series)
    psi_cache = {}
    out = {}
    for w in windows:
        cut = g_star + w
        keep = zg <= cut
        before = [s for g, s in frames if g <= cut]
        psi_drop = None
        if before:
            step = before[-1]
            if step not in psi_cache:
                frame = next(iter_dump_steps(cdir / "shear.dump", [step]))
                psi_cache[step] = psi6_summary(frame)["local"]
            psi_drop = psi_relaxed - psi_cache[step]
        block = classify_series(zg[keep], zz[keep], True, per_column, psi_drop)
        block["gamma_end"] = float(zg[keep][-1]) if keep.any() else None
        out[w] = block
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis.window_study", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="sweep output directories (case directories with summary.json)")
    ap.add_argument("--windows", nargs="+", type=float, default=[0.005, 0.01, 0.02, 0.03, 0.05])
    ap.add_argument("--csv", help="write one row per case and window")
    args = ap.parse_args(argv)
    rows, changed = [], 0
    for run in args.runs:
        for cdir in sorted(p.parent for p in Path(run).glob("*/summary.json")):
            summary = json.loads((cdir / "summary.json").read_text())
            full = (summary.get("sweep") or {}).get("class")
            res = truncated_classes(cdir, args.windows)
            if res is None or full is None:
                continue
            classes = [res[w]["class"] for w in args.windows]
            flag = "" if all(c == full for c in classes) else "  <- differs"
            changed += bool(flag)
            print(f"{cdir.name:28s} full {full:9s} " + " ".join(
                f"{w:g}:{res[w]['class'][0]}({res[w]['dz_per_column']:.2f},"
                f"{(res[w]['psi6_drop_per_column'] or 0):.2f})" for w in args.windows) + flag)
            for w in args.windows:
                rows.append(dict(case=cdir.name, run=run, window=w, full_class=full, **{
                    k: res[w][k] for k in ("class", "dz_per_column", "psi6_drop_per_column", "gamma_end")}))
    print(f"{changed} case(s) whose class differs from the full shear's at some window")
    if args.csv:
        with open(args.csv, "w", newline="") as fh:
            wr = csv.DictWriter(fh, fieldnames=list(rows[0]))
            wr.writeheader()
            wr.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
