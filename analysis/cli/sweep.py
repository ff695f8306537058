"""Command line of the sweep (python3 -m analysis sweep run|study|aggregate|figures|muc|table|status; the
package docstring lists the commands). Entry points only: nothing in analysis imports this module."""
import argparse
import contextlib
import math
import sys
import time
from pathlib import Path

from ..io.files import write_json_atomic
from ..io.files import ROOT
from ..measures.classify import CLASS_BREAK, CLASS_GLIDE
from ..run.cases import SweepLocked, case_dirs, is_finished, sweep_lock
from ..run.presets import DECK_RATE, PRESETS, grid_cases, preset_variables
from ..run.runner import DiskFull, SweepInterrupted
from ..results.sweep import aggregate, markdown_table, muc_from_grid, read_results
from ..studies.muc import muc_for_alpha
from ..studies.second_pass import SecondPassError, run_two_pass
from ..figures.sweep import make_all, plot_muc


def parse_set(items):
    out = {}
    for it in items or []:
        if "=" not in it:
            raise SystemExit(f"--set expects VAR=VALUE, got {it!r}")
        k, v = it.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def parse_second_pass(items, preset):
    """--second-pass CLASS=RATE:KAPPA (or CLASS=none) items as the preset's second-pass 'classes' with those
    changed; None when there are none."""
    if not items:
        return None
    spec = PRESETS[preset].get("second_pass")
    if spec is None:
        raise SystemExit(f"--second-pass: preset {preset} has no second pass")
    classes = dict(spec["classes"])
    for it in items:
        cls, _, val = it.partition("=")
        if cls not in (CLASS_GLIDE, CLASS_BREAK):
            raise SystemExit(f"--second-pass expects {CLASS_GLIDE}|{CLASS_BREAK}=RATE:KAPPA or =none, got {it!r}")
        if val == "none":
            classes.pop(cls, None)
            continue
        try:
            rate, kappa = val.split(":")
            rate = rate if rate == DECK_RATE else float(rate)
            kappa = float(kappa)
        except ValueError:
            raise SystemExit(f"--second-pass {it!r}: RATE:KAPPA must be two numbers (RATE may be "
                             f"'{DECK_RATE}')") from None
        if not ((rate == DECK_RATE or (math.isfinite(rate) and rate > 0)) and 0 <= kappa < 1):
            raise SystemExit(f"--second-pass {it!r}: needs RATE > 0 and 0 <= KAPPA < 1")
        # the class's own pass-2 length stays (a glide pass 2 runs on to resolve the glide peak)
        kept = {k: v for k, v in classes.get(cls, {}).items() if k in ("post_yield", "shear_stop")}
        classes[cls] = dict(rate=rate, kappa=kappa, **kept)
    return dict(spec, classes=classes)


def cmd_run(args):
    overrides = parse_set(args.set)
    second = parse_second_pass(args.second_pass, args.preset)
    cases = grid_cases(args.out, args.preset, args.alphas, args.mus, overrides,
                       dislocation="no" if args.control else "yes")
    if second is not None:
        cases = [dict(c, second_pass=second) if c.get("second_pass") else c for c in cases]
    args.hold_lock()
    deck, _ = preset_variables(args.preset)
    extra = f", overridden: {' '.join(f'{k}={v}' for k, v in overrides.items())}" if overrides else ""
    if second is not None:
        extra += ", second pass: " + ("; ".join(
            f"{k} at {'the deck rate' if v['rate'] == DECK_RATE else format(v['rate'], 'g') + '/s'} from "
            f"{v['kappa']:g}{'-' + format(v['kappa_max'], 'g') if 'kappa_max' in v else ''} gamma_f"
            for k, v in second["classes"].items()) or "none")
    print(f"sweep: {len(cases)} cases, preset {args.preset} ({PRESETS[args.preset]['about']}{extra}), deck "
          f"{Path(deck).relative_to(ROOT)}, {args.np} ranks in {args.partitions} partition(s), out {args.out}",
          file=sys.stderr)
    t0 = time.time()
    try:
        res = run_two_pass(cases, nprocs=args.np, partitions=args.partitions, progress=not args.no_progress,
                           max_launches=args.max_launches, prune_restarts=not args.keep_restarts,
                           launcher=args.launcher)
    except SweepInterrupted as exc:
        print(f"sweep: interrupted ({exc}); rerun the same command to resume", file=sys.stderr)
        return 143
    except SecondPassError as exc:
        print(f"sweep: ERROR: {exc}", file=sys.stderr)
        return 1
    elapsed = time.time() - t0
    second = f", {len(res['second'])} second pass(es)" if "second" in res else ""
    print(f"sweep: {len(res['finished'])}/{len(cases)} cases finished{second}, {len(res['failed'])} failed, "
          f"{len(res['unfinished'])} unfinished, {len(res['unsummarized'])} without a summary, "
          f"{res['launches']} launch(es), {elapsed:.1f} s", file=sys.stderr)
    if not args.no_aggregate:
        path, rows = aggregate(args.out)
        print(path)
    return 0 if len(res["finished"]) == len(cases) and not res["unsummarized"] else 1


def cmd_study(args):
    """A preset's whole study (its 'study' entry): the grid, the control crystals, then mu_c bisected at
    every alpha from the bracket the grid gives, each stage timed; results.csv, figures and OUT/study.json."""
    spec = PRESETS[args.preset].get("study")
    if spec is None:
        raise SystemExit(f"preset {args.preset} defines no study (presets with one: "
                         f"{', '.join(sorted(k for k, v in PRESETS.items() if 'study' in v))})")
    out = Path(args.out)
    args.hold_lock()
    overrides = parse_set(args.set)
    report = {"preset": args.preset, "overrides": overrides, "stages": {}, "muc": {}}

    def stage(name, cases):
        print(f"study: {name}: {len(cases)} cases", file=sys.stderr)
        t0 = time.time()
        res = run_two_pass(cases, nprocs=args.np, partitions=args.partitions, progress=not args.no_progress,
                           launcher=args.launcher)
        report["stages"][name] = dict(cases=len(cases), finished=len(res["finished"]), failed=sorted(res["failed"]),
                                      wall_s=round(time.time() - t0, 1))
        write_json_atomic(report, out / "study.json")
        return not (res["failed"] or res["unfinished"] or res["unsummarized"])

    try:
        ok = stage("grid", grid_cases(out, args.preset, overrides=overrides))
        ok &= stage("controls", grid_cases(out, args.preset, spec["control_alphas"], spec["control_mus"], overrides,
                                           dislocation="no"))
        path, _ = aggregate(out)
        t0 = time.time()
        for alpha, (lo, hi) in sorted(muc_from_grid(read_results(path)).items()):
            if lo is None or hi is None:
                report["muc"][str(alpha)] = dict(status="no bracket in the grid", lo=lo, hi=hi)
                continue
            res = muc_for_alpha(alpha, lo, hi, spec["muc_tol"], args.preset, out, nprocs=args.np,
                                partitions=args.partitions, overrides=overrides, progress=not args.no_progress,
                                launcher=args.launcher)
            report["muc"][str(alpha)] = {k: res.get(k) for k in ("status", "mu_c", "lo", "hi", "uncertainty")}
            print(f"study: alpha = {alpha}: {res['status']}, mu_c = {res.get('mu_c')} "
                  f"[{res.get('lo')}, {res.get('hi')}]", file=sys.stderr)
        report["stages"]["muc"] = dict(wall_s=round(time.time() - t0, 1))
    except SweepInterrupted as exc:
        print(f"study: interrupted ({exc}); rerun the same command to resume", file=sys.stderr)
        return 143
    except RuntimeError as exc:        # a bisection case that did not finish
        print(f"study: {exc}", file=sys.stderr)
        ok = False
    write_json_atomic(report, out / "study.json")
    aggregate(out)
    for p in make_all(out):
        print(p)
    print(out / "study.json")
    return 0 if ok else 1


def cmd_aggregate(args):
    path, rows = aggregate(args.out, args.csv)
    print(path)
    return 0


def cmd_figures(args):
    written = make_all(Path(args.out), Path(args.csv) if args.csv else None,
                       warn=lambda m: print(m, file=sys.stderr))
    for p in written:
        print(p)
    return 0


def cmd_muc(args):
    overrides = parse_set(args.set)
    args.hold_lock()
    results = []
    for alpha in args.alpha:
        res = muc_for_alpha(alpha, args.lo, args.hi, args.tol, args.preset, args.out, nprocs=args.np,
                            partitions=args.partitions, overrides=overrides, progress=not args.no_progress,
                            launcher=args.launcher)
        results.append(res)
        if res["status"] == "bracketed":
            print(f"alpha = {alpha}: mu_c = {res['mu_c']:.4g} in [{res['lo']:.4g}, {res['hi']:.4g}] "
                  f"(bracket width {res['uncertainty']:.3g}); evaluations {res['evaluations']}")
        else:
            print(f"alpha = {alpha}: {res['status']}; evaluations {res['evaluations']}")
    aggregate(args.out)
    try:
        plot_muc(Path(args.out))
    except Exception as exc:   # noqa: BLE001
        print(f"muc: plot failed: {exc}", file=sys.stderr)
    return 0


def cmd_table(args):
    path = Path(args.out) / "results.csv"
    if not path.exists():
        aggregate(args.out)
    rows = read_results(path)
    cols = tuple(args.columns) if args.columns else None
    print(markdown_table(rows, cols) if cols else markdown_table(rows))
    return 0


def cmd_status(args):
    total = done = 0
    for cdir in case_dirs(args.out):
        total += 1
        state = "finished" if is_finished(cdir) else ("failed" if (cdir / "failed.json").exists() else "unfinished")
        done += state == "finished"
        print(f"{cdir.name:32s} {state}")
    print(f"{done}/{total} finished")
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis sweep", description="Parameter sweeps over (alpha, mu) through LAMMPS partitions (docs/sweeps.md)")
    sub = ap.add_subparsers(dest="cmd", required=True)

    def common(p, with_run=True):
        p.add_argument("--out", default="runs/sweep", help="sweep directory (default %(default)s)")
        if with_run:
            p.add_argument("--preset", choices=sorted(PRESETS), default="reduced")
            p.add_argument("--np", type=int, default=2, help="MPI ranks in all (default %(default)s)")
            p.add_argument("--partitions", type=int, default=2,
                           help="LAMMPS partitions = cases run at once (default %(default)s)")
            p.add_argument("--set", action="append", metavar="VAR=VALUE",
                           help="override a deck variable for every case (repeatable)")
            p.add_argument("--no-progress", action="store_true")
            p.add_argument("--launcher", choices=("mpirun", "srun"), default=None,
                           help="MPI launcher (default $SWEEP_LAUNCHER or mpirun; srun inside SLURM jobs)")

    p = sub.add_parser("run", help="run (or resume) a grid of cases")
    common(p)
    p.add_argument("--alphas", type=float, nargs="+", default=None)
    p.add_argument("--mus", type=float, nargs="+", default=None)
    p.add_argument("--control", action="store_true", help="the control crystal (-var dislocation no)")
    p.add_argument("--max-launches", type=int, default=None)
    p.add_argument("--no-aggregate", action="store_true")
    p.add_argument("--second-pass", action="append", metavar="CLASS=RATE:KAPPA",
                   help="a two-pass preset's pass 2 for that class (glide or breakage) at RATE [1/s] (or 'deck': "
                        "the fast deck's own rate for the case) from KAPPA times pass 1's first-drop strain on (a fixed "
                        "KAPPA, also for breakage, whose preset kappa follows pass 1's bend), or CLASS=none for no "
                        "pass 2 (repeatable)")
    p.add_argument("--keep-restarts", action="store_true",
                   help="keep the shear.<step>.restart files of finished cases (default: deleted, final.restart kept)")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("study", help="a preset's whole study: grid, control crystals, mu_c bisection")
    common(p)
    p.set_defaults(func=cmd_study)

    p = sub.add_parser("aggregate", help="write results.csv from the finished cases")
    common(p, with_run=False)
    p.add_argument("--csv", default=None, help="output file (default OUT/results.csv)")
    p.set_defaults(func=cmd_aggregate)

    p = sub.add_parser("figures", help="Figs. 2b, 3a-b, 4a-c, mu_c(alpha) as PNG")
    common(p, with_run=False)
    p.add_argument("--csv", default=None, help="results file (default OUT/results.csv); Fig. 4 and mu_c need it "
                   "alone, the others also the cases' directories in OUT")
    p.set_defaults(func=cmd_figures)

    p = sub.add_parser("muc", help="bracket mu_c(alpha) by bisection (one case per evaluation)")
    common(p)
    p.add_argument("--alpha", type=float, nargs="+", required=True)
    p.add_argument("--lo", type=float, default=0.0)
    p.add_argument("--hi", type=float, default=1.0)
    p.add_argument("--tol", type=float, default=0.05)
    p.set_defaults(func=cmd_muc)

    p = sub.add_parser("table", help="print results.csv as a markdown table")
    common(p, with_run=False)
    p.add_argument("--columns", nargs="+", default=None)
    p.set_defaults(func=cmd_table)

    p = sub.add_parser("status", help="list the cases of a sweep directory")
    common(p, with_run=False)
    p.set_defaults(func=cmd_status)

    args = ap.parse_args(argv)
    with contextlib.ExitStack() as stack:
        # run, study and muc take OUT's lock once their arguments have passed, before they write anything
        args.hold_lock = lambda: stack.enter_context(sweep_lock(args.out))
        try:
            return args.func(args)
        except (SweepLocked, DiskFull) as exc:
            print(f"sweep: ERROR: {exc.strerror if isinstance(exc, DiskFull) else exc}", file=sys.stderr)
            return 1


if __name__ == "__main__":
    sys.exit(main())
