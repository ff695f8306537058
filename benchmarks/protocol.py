#!/usr/bin/python3
"""Benchmark: the protocol levers of issue #15 on whole paper-size cases, cumulatively, with their error.

    /usr/bin/python3 benchmarks/protocol.py [--nprocs 2] [--cases glide breakage peierls] [--outdir DIR]
        [--configs ...] [--ladder DIR]

Each case (glide: alpha 0.93, mu 0.1; breakage: alpha 0.97, mu 0.5; peierls: alpha 0.93, mu 0 at the
paper's rate) runs with the `paper` preset's variables for its mu (analysis.run.presets), from the empty
box to the end of its shear, in each configuration:

  before      the preset as it was before issue #15: fix nve/sphere + enforce2d, 0.05 strain after the first
              drop at mu >= 0.03
  +inplane    fix nve/sphere/2d (exact)
  +window     0.03 strain after the first drop (mu >= 0.03; analysis.studies.window)
  +damped     relax_damp 250 1/s: a drag on the bulk during the relaxation (dropped: not in what follows)
  fast5       (not cumulative; the default at mu >= 0.03 with inplane and the window) the shear 5x faster,
              rate 5 x 0.52 m/s / (Nx H) (0.353 1/s at alpha 0.93), 5 series rows per Peierls period
  stepped     fast5, then a second pass (analysis.studies.rate stepping): fast5's relaxed crystal sheared at
              0.353-like rates up to 0.7 x fast5's first-drop strain and at 0.02 1/s from there until its
              own first drop (inputs/include/approach.lmp). sigma* from the second pass, the class from
              fast5; the time is both passes'
  relax_ke1e-6, relax_ke1e-5  (not cumulative: the preset with inplane and the window) the converged
              relaxation's kinetic-energy bound 10x and 100x looser (relax_tol_ke; the deck's is 1e-7)

Reported per case and configuration: wall time (LAMMPS loop time, all runs), relaxation and shear steps,
sigma*_xy/E, sigma*_yy/E, gamma* and the class, with sigma*_xy's and sigma*_yy's change against `before`, and
with --ladder DIR (an analysis.studies.rate output holding the case at 0.02 1/s) sigma*_xy's change against that
slow-rate reference. Results: OUT/protocol.md, OUT/protocol.json.
"""
import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis.io.lammps_log import deck_parameters, loop_time  # noqa: E402
from analysis.studies.rate import case_name, case_result  # noqa: E402
from analysis.studies.second_pass import stepped_pass  # noqa: E402
from analysis.run.lammps_run import ROOT, run_lammps  # noqa: E402
from analysis.run.presets import make_case  # noqa: E402
from analysis.results.sweep import summarize_case  # noqa: E402

CASES = {"glide": (0.93, 0.1), "breakage": (0.97, 0.5), "peierls": (0.93, 0.0)}
# cumulative: each configuration adds its variables to the previous one's
CONFIGS = (("before", dict(integrator="stock", post_yield_fast=0.05)),
           ("+inplane", dict(integrator="inplane")),
           ("+window", dict(post_yield_fast=0.03)),
           ("+damped", dict(relax_damp=250)))
FAST = 5                # fast5's factor on the fast deck's dislocation speed
SLOW_RATE = 0.02        # the stepped pass's rate [1/s] (rate ladder: within 0.1 % of 0.01 1/s at alpha 0.93, mu 0.1)
KAPPA = 0.7             # approach strain / fast5's first-drop strain (the ladder's slow first drops: >= 0.79)
# from scratch after `+window`, without the damped relaxation
PASSES = {"fast5": dict(integrator="inplane", post_yield_fast=0.03, v_core=0.52 * FAST, peierls_samples=5),
          "relax_ke1e-6": dict(integrator="inplane", post_yield_fast=0.03, relax_tol_ke=1e-6),
          "relax_ke1e-5": dict(integrator="inplane", post_yield_fast=0.03, relax_tol_ke=1e-5)}


def run(case, config, settings, args, out):
    alpha, mu = CASES[case]
    spec = make_case(out, alpha, mu, "paper")
    variables = dict(spec["variables"])
    if float(mu) >= 0.03:
        variables["post_yield"] = str(settings["post_yield_fast"])
    for k, v in settings.items():
        if k != "post_yield_fast":
            variables[k] = str(v)
    wd = out / f"{case}_{config.strip('+')}"
    variables["outdir"] = str(wd)
    t0 = time.time()
    run_lammps(spec["deck"], variables=variables, nprocs=args.nprocs, extra_args=("-log", "none"))
    wall = time.time() - t0
    s = summarize_case(wd)
    y = s["results"]["yield"] or {}
    return dict(case=case, config=config, wall_s=wall, loop_s=loop_time(wd / "log.lammps")[0],
                relax_steps=s["results"]["relaxation_end"]["step"], shear_steps=s["results"]["shear_end"]["step"],
                sxy=y.get("sxy"), syy=y.get("syy"), gamma=y.get("gamma"), cls=s["sweep"]["class"], dir=str(wd))


def run_stepped(case, first, args, out):
    """The stepped second pass on `first`'s (fast5's) relaxed crystal: a row with both passes' time."""
    alpha, mu = CASES[case]
    name = f"{case}_stepped"
    spec = make_case(out, alpha, mu, "paper")
    variables = dict(spec["variables"], outdir=str(out / name),
                     **stepped_pass(first["rate"], first["gamma"], SLOW_RATE, KAPPA,
                                    Path(first["dir"]) / "relaxed.restart"))
    t0 = time.time()
    run_lammps(spec["deck"], variables=variables, nprocs=args.nprocs, extra_args=("-log", "none"))
    wall = time.time() - t0
    s = summarize_case(out / name)
    y = s["results"]["yield"] or {}
    return dict(case=case, config="stepped", wall_s=first["wall_s"] + wall,
                loop_s=first["loop_s"] + loop_time(out / name / "log.lammps")[0], relax_steps=first["relax_steps"],
                shear_steps=first["shear_steps"] + s["results"]["shear_end"]["step"], sxy=y.get("sxy"),
                syy=y.get("syy"), gamma=y.get("gamma"), cls=first["cls"], dir=str(out / name))


def ladder_reference(ladder, case):
    """sigma*_xy/E of the case sheared at SLOW_RATE in an analysis.studies.rate output, or None."""
    alpha, mu = CASES[case]
    res = case_result(Path(ladder) / case_name(alpha, mu, SLOW_RATE)) if ladder else None
    return res["yield"].sxy if res and res["yield"] else None


def deck_rate(case_dir):
    """The shear rate a case's deck ran at (its log's parameters)."""
    return deck_parameters(Path(case_dir) / "log.lammps")["rate"]


def report(r):
    print(f"[protocol] {r['case']} {r['config']}: loop {r['loop_s']:.1f} s, {r['relax_steps']} + {r['shear_steps']} "
          f"steps, sigma*_xy/E {r['sxy']}, class {r['cls']}", flush=True)


def rel(a, b):
    return "–" if a is None or b is None else f"{100 * (a - b) / b:+.2f} %"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nprocs", type=int, default=2)
    ap.add_argument("--cases", nargs="+", choices=sorted(CASES), default=list(CASES))
    names = [c for c, _ in CONFIGS] + list(PASSES) + ["stepped"]
    ap.add_argument("--configs", nargs="+", choices=names, default=names,
                    help="configurations to run (each of CONFIGS still adds the earlier ones' settings)")
    ap.add_argument("--ladder", help="analysis.studies.rate output with the cases at 0.02 1/s (the reference)")
    ap.add_argument("--fast-relax-tol-ke", type=float, help="relax_tol_ke of fast5 (and so of stepped)")
    ap.add_argument("--outdir", default=str(ROOT / "runs" / "protocol"))
    args = ap.parse_args(argv)
    out = Path(args.outdir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for case in args.cases:
        settings, base = {}, None
        for config, extra in CONFIGS:
            settings.update(extra)
            if config not in args.configs or (config == "+window" and CASES[case][1] < 0.03):
                continue        # not asked for; the window lever applies at mu >= 0.03 only
            r = run(case, config, dict(settings), args, out)
            base = base or r
            rows.append(r)
            report(r)
        for name in (n for n in PASSES if n != "fast5" and n in args.configs):
            r = run(case, name, dict(PASSES[name]), args, out)
            rows.append(r)
            report(r)
        if CASES[case][1] >= 0.03 and ({"fast5", "stepped"} & set(args.configs)):
            fast = dict(PASSES["fast5"])
            if args.fast_relax_tol_ke is not None:
                fast["relax_tol_ke"] = args.fast_relax_tol_ke
            first = run(case, "fast5", fast, args, out)
            first["rate"] = deck_rate(first["dir"])
            more = [first] if "fast5" in args.configs else []
            if "stepped" in args.configs and first["gamma"] is not None:
                more.append(run_stepped(case, first, args, out))
            for r in more:
                rows.append(r)
                report(r)
    md = ["| case | configuration | loop time s | relaxation + shear steps | σ*_xy/E | vs first line | "
          f"vs {SLOW_RATE} 1/s | σ*_yy/E | vs first line | γ* | class |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for case in args.cases:
        mine = [r for r in rows if r["case"] == case]
        if not mine:
            continue
        b, ref = mine[0], ladder_reference(args.ladder, case)
        for r in mine:
            md.append(f"| {case} | {r['config']} | {r['loop_s']:.1f} | {r['relax_steps']} + {r['shear_steps']} | "
                      f"{r['sxy']:.5g} | {rel(r['sxy'], b['sxy'])} | {rel(r['sxy'], ref)} | {r['syy']:.5g} | "
                      f"{rel(r['syy'], b['syy'])} | {r['gamma']:.4g} | {r['cls']} |" if r["sxy"] is not None else
                      f"| {case} | {r['config']} | {r['loop_s']:.1f} | {r['relax_steps']} + {r['shear_steps']} | "
                      f"no first drop | | | | | | {r['cls']} |")
    text = "\n".join(md) + f"\n\n{args.nprocs} MPI ranks, {time.strftime('%Y-%m-%d %H:%M')}\n"
    (out / "protocol.md").write_text(text)
    (out / "protocol.json").write_text(json.dumps(dict(date=time.strftime("%Y-%m-%d %H:%M:%S"),
                                                       nprocs=args.nprocs, rows=rows), indent=1))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
