#!/usr/bin/python3
"""Benchmark: the protocol levers of issue #15 on whole paper-size cases, cumulatively, with their error.

    /usr/bin/python3 benchmarks/protocol.py [--nprocs 2] [--cases glide breakage peierls] [--outdir DIR]

Each case (glide: alpha 0.93, mu 0.1; breakage: alpha 0.97, mu 0.5; peierls: alpha 0.93, mu 0 at the
paper's rate) runs with the `paper` preset's variables for its mu (analysis.sweep.presets), from the empty
box to the end of its shear, in each configuration:

  before      the preset as it was before issue #15: fix nve/sphere + enforce2d, 0.05 strain after the first
              drop at mu >= 0.03
  +inplane    fix nve/sphere/2d (exact)
  +window     0.03 strain after the first drop (mu >= 0.03; analysis.window_study)
  +damped     relax_damp 250 1/s: a drag on the bulk during the relaxation

Reported per case and configuration: wall time (LAMMPS loop time, all runs), relaxation and shear steps,
sigma*_xy/E, sigma*_yy/E, gamma* and the class, with sigma*_xy's and sigma*_yy's change against `before`.
Results: OUT/protocol.md, OUT/protocol.json.
"""
import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis.lammps_log import loop_time  # noqa: E402
from analysis.lammps_run import ROOT, run_lammps  # noqa: E402
from analysis.sweep.presets import make_case  # noqa: E402
from analysis.sweep.results import summarize_case  # noqa: E402

CASES = {"glide": (0.93, 0.1), "breakage": (0.97, 0.5), "peierls": (0.93, 0.0)}
# cumulative: each configuration adds its variables to the previous one's
CONFIGS = (("before", dict(integrator="stock", post_yield_fast=0.05)),
           ("+inplane", dict(integrator="inplane")),
           ("+window", dict(post_yield_fast=0.03)),
           ("+damped", dict(relax_damp=250)))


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
    relax = s["results"]["relaxation_end"]["step"]
    return dict(case=case, config=config, wall_s=wall, loop_s=loop_time(wd / "log.lammps")[0],
                relax_steps=relax, shear_steps=s["results"]["shear_end"]["step"] - relax,
                sxy=y.get("sxy"), syy=y.get("syy"), gamma=y.get("gamma"), cls=s["sweep"]["class"])


def rel(a, b):
    return "–" if a is None or b is None else f"{100 * (a - b) / b:+.2f} %"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nprocs", type=int, default=2)
    ap.add_argument("--cases", nargs="+", choices=sorted(CASES), default=list(CASES))
    ap.add_argument("--configs", nargs="+", choices=[c for c, _ in CONFIGS], default=[c for c, _ in CONFIGS],
                    help="configurations to run (each still adds the earlier ones' settings)")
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
            print(f"[protocol] {case} {config}: loop {r['loop_s']:.1f} s, {r['relax_steps']} + {r['shear_steps']} "
                  f"steps, sigma*_xy/E {r['sxy']}, class {r['cls']}", flush=True)
    md = ["| case | configuration (cumulative) | loop time s | relaxation + shear steps | σ*_xy/E | vs before | "
          "σ*_yy/E | vs before | γ* | class |", "|---|---|---|---|---|---|---|---|---|---|"]
    for case in args.cases:
        mine = [r for r in rows if r["case"] == case]
        b = mine[0]
        for r in mine:
            md.append(f"| {case} | {r['config']} | {r['loop_s']:.1f} | {r['relax_steps']} + {r['shear_steps']} | "
                      f"{r['sxy']:.5g} | {rel(r['sxy'], b['sxy'])} | {r['syy']:.5g} | {rel(r['syy'], b['syy'])} | "
                      f"{r['gamma']:.4g} | {r['cls']} |" if r["sxy"] is not None else
                      f"| {case} | {r['config']} | {r['loop_s']:.1f} | {r['relax_steps']} + {r['shear_steps']} | "
                      f"no first drop | | | | | {r['cls']} |")
    text = "\n".join(md) + f"\n\n{args.nprocs} MPI ranks, {time.strftime('%Y-%m-%d %H:%M')}\n"
    (out / "protocol.md").write_text(text)
    (out / "protocol.json").write_text(json.dumps(dict(date=time.strftime("%Y-%m-%d %H:%M:%S"),
                                                       nprocs=args.nprocs, rows=rows), indent=1))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
