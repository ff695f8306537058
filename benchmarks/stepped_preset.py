#!/usr/bin/python3
"""Benchmark: the `paper-stepped` sweep preset (two passes, docs/notebook/2026-12-accuracy-vs-cost.md §5.12) case
by case, its loop time and its sigma*_xy against plain shears of the same cases at the slow rate.

    /usr/bin/python3 benchmarks/stepped_preset.py --out runs/stepped --cases 0.93:0.1 0.97:0.5 ... \
        --reference runs/rate_ladder runs/rate_val [--np 2] [--set VAR=VALUE ...] [--no-run]

Runs the cases (python3 -m analysis sweep run --preset paper-stepped, one case at a time on one partition of
--np ranks), then prints a markdown table: class, the rate sigma* was measured at, relaxation and shear steps
(both passes), the LAMMPS loop time of each pass and of the case (the sweep's summaries, run after each
launch, are not in it), sigma*_xy/E and its error against the reference: the case sheared at the slow rate
(a<alpha>_mu<mu>_r0.02) in the first of the --reference directories (analysis.studies.rate outputs) that has it,
and against the paper's rate where such a directory has that case's shear stepped from 0.353 to 1e-3 1/s
(`analysis.studies.rate stepping --fast 0.353 --slow 0.001 --kappa 0.7 --settle 0.02`). --set passes deck
variables to the sweep (both passes).
"""
import argparse
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis.io.lammps_log import loop_time  # noqa: E402
from analysis.run.lammps_run import ROOT  # noqa: E402
from analysis.studies.rate import PAPER_RATE, case_name as ladder_name, case_result, stepping_name  # noqa: E402
from analysis.run.cases import PASS2_DIR  # noqa: E402
from analysis.run.presets import (STEPPED_FAST_RATE, STEPPED_KAPPA, STEPPED_SETTLE, STEPPED_SLOW_RATE,  # noqa: E402
                                    case_name)
from analysis.results.sweep import read_results  # noqa: E402

# the paper-rate reference: a shear stepped as the preset's pass 2, but to the paper's rate (rate study names)
PAPER_STEPPING = dict(fast=STEPPED_FAST_RATE, kappa=STEPPED_KAPPA, settle=STEPPED_SETTLE)


def reference(dirs, name):
    for d in dirs:
        res = case_result(Path(d) / name)
        if res is not None and res["yield"] is not None:
            return res["yield"].sxy
    return None


def error(s, ref):
    return f"{100 * (s - ref) / ref:+.2f} %" if (ref and s) else "–"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(ROOT / "runs" / "stepped"))
    ap.add_argument("--cases", nargs="+", required=True, metavar="ALPHA:MU")
    ap.add_argument("--reference", nargs="*", default=[], help="analysis.studies.rate outputs with the slow cases")
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--set", action="append", default=[], metavar="VAR=VALUE", help="deck variable for both passes")
    ap.add_argument("--no-run", action="store_true", help="tabulate finished cases only")
    args = ap.parse_args(argv)
    cases = [tuple(float(x) for x in c.split(":")) for c in args.cases]
    if not args.no_run:
        for alpha, mu in cases:
            subprocess.run([sys.executable, "-m", "analysis", "sweep", "run", "--preset", "paper-stepped", "--out",
                            args.out, "--np", str(args.np), "--partitions", "1", "--no-progress", "--alphas",
                            str(alpha), "--mus", str(mu)] + [f"--set={kv}" for kv in args.set],
                           cwd=str(ROOT), check=True)
    rows = {r["case"]: r for r in read_results(Path(args.out) / "results.csv")}
    print("| α, μ | class | σ* at [1/s] | relaxation + shear steps | loop s: pass 1 + pass 2 = case | σ*_xy/E | "
          f"vs {STEPPED_SLOW_RATE} 1/s | vs {PAPER_RATE:g} 1/s |")
    print("|---|---|---|---|---|---|---|---|")
    for alpha, mu in cases:
        name = case_name(alpha, mu)
        r = rows.get(name)
        if r is None:
            print(f"| {alpha:g}, {mu:g} | not finished | | | | | | |")
            continue
        t1 = loop_time(Path(args.out) / name / "log.lammps")[0]
        p2 = loop_time(Path(args.out) / name / PASS2_DIR / "log.lammps")
        t2 = p2[0] if p2 else 0.0
        ref = reference(args.reference, ladder_name(alpha, mu, STEPPED_SLOW_RATE))
        paper = reference(args.reference, stepping_name(alpha, mu, PAPER_RATE, **PAPER_STEPPING))
        s = r["sigma_xy_star_over_E"]
        print(f"| {alpha:g}, {mu:g} | {r['class']} | {r['yield_rate']:g} | {int(r['relax_steps'])} + "
              f"{int(r['shear_steps'])} | {t1:.1f} + {t2:.1f} = {t1 + t2:.1f} | "
              f"{format(s, '.5e') if s else 'no first drop'} | {error(s, ref)} | {error(s, paper)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
