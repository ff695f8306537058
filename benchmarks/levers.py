#!/usr/bin/python3
"""Benchmark: the per-step levers of issue #15, one at a time and cumulatively, on the paper-size crystal.

    /usr/bin/python3 benchmarks/levers.py [--steps 3000] [--nprocs 1 2] [--repeat 2] [--mu 0.1] [--outdir DIR]

One paper-size case (Nx = 150, Ny = 60, alpha 0.93, mu 0.1 or --mu) is relaxed by the fast deck (--pre-steps) and
its final.restart sheared by the fast deck's own shear phase settings (rate 0.0706 1/s, a series row and
the deck's guards every 8 steps: 25 rows per Peierls period) for --steps steps in each configuration:

  stock       pair granular, fix nve/sphere + fix enforce2d, LAMMPS's default thermo computes present
  +hmt        pair granular/hmt (bitwise stock's forces, docs/pair_granular_hmt.md)
  +no-pe      uncompute thermo_pe and thermo_press (otherwise every fix print / fix halt step schedules
              them and the pair tallies energy and virial there)
  +inplane    fix nve/sphere/2d instead of nve/sphere + enforce2d (bitwise the same motion)
  +guards100  the three blow-up guards (fix halt) every 100 steps instead of every 8 (the fast deck's
              guard_every): the series rows stay every 8 steps

At --mu 0 granular/hmt takes its frictionless variant (normal force only, docs/pair_granular_hmt.md): the
+hmt line then holds that lever too; DISLOCATION_PLUGIN=<an older build> measures it on its own.
Every configuration's series (fix print, 10 digits) must equal stock's: the levers are exact, and the
benchmark stops if one is not. Reported: the loop time per step (best of --repeat), its Pair and Modify
parts, and the speed-up over stock and over the previous line.

--scaling adds strong scaling (the paper-size crystal on 1, 2 and 4 ranks) and weak scaling (Nx = 75, 150,
300 at Ny = 60 on 1, 2, 4 ranks) with all levers on, the same shear segment, and the LAMMPS timer sections
per step. This machine has 2 cores: 4 ranks are oversubscribed and labelled so.
Results: OUT/levers.md, OUT/levers.json.
"""
import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis.io.lammps_log import runs  # noqa: E402
from analysis.run.lammps_run import ROOT, run_case, run_script  # noqa: E402

OUT_EVERY = 8          # the fast deck's sampling at the paper's size (25 rows per Peierls period)
RATE = 0.0706          # the fast deck's rate at the paper's size [1/s]
MATERIAL = dict(E=1.0e6, e=0.6, nu=0.45, mu=0.1, d=1.0e-3)

PAIRS = {
    "granular": "pair_style granular\n"
                "pair_coeff * * hertz/material ${E} ${e} ${nu} tangential mindlin NULL 1.0 ${mu} damping tsuji\n",
    "granular/hmt": "pair_style granular/hmt\npair_coeff * * ${E} ${e} ${nu} ${mu}\n",
}
INTEGRATORS = {
    "stock": "fix move_bulk bulk nve/sphere\nfix plane all enforce2d\n",
    "inplane": "fix move_bulk bulk nve/sphere/2d\n",
}
HEAD = """plugin load ${plugin}
read_restart ${restart}
comm_modify vel yes
timestep 8.9e-6
neighbor 1.0e-4 bin
neigh_modify delay 0 every 1 check yes
"""
OBSERVABLES = """compute walls all stress/wall bottom top thickness ${d} modulus ${E}
compute coord bulk coord/mean
compute ke_t all ke
compute ke_r all erotate/sphere
variable ke equal c_ke_t+c_ke_r
variable natoms_now equal atoms
variable natoms_start equal $(atoms)
fix halt_on_lost_atoms all halt ${guard} v_natoms_now < ${natoms_start} error hard message yes
variable not_finite equal "(v_ke != v_ke) || (c_walls[1] != c_walls[1])"
fix halt_on_nan all halt ${guard} v_not_finite > 0.5 error hard message yes
fix halt_on_ke all halt ${guard} v_ke > 1.0e3 error hard message yes
thermo 5000
thermo_style custom step c_walls[1] c_walls[2] c_coord v_ke
fix series all print ${out} "$(step),$(c_walls[1]:%.10g),$(c_walls[2]:%.10g),$(c_walls[3]:%.10g),$(c_walls[4]:%.10g),$(c_coord:%.10g),$(v_ke:%.10g)" file series.csv screen no
"""
NO_PE = "uncompute thermo_pe\nuncompute thermo_press\n"
TAIL = """variable vw equal $(v_rate*ly)
velocity top set ${vw} 0.0 0.0
fix shear_top top move linear ${vw} 0.0 0.0
run ${steps}
"""
GUARD_EVERY = 100      # the fast deck's guard_every
# (name, pair, integrator, keep thermo pe/press, guard interval), cumulative
CONFIGS = (("stock", "granular", "stock", True, OUT_EVERY), ("+hmt", "granular/hmt", "stock", True, OUT_EVERY),
           ("+no-pe", "granular/hmt", "stock", False, OUT_EVERY), ("+inplane", "granular/hmt", "inplane", False, OUT_EVERY),
           ("+guards100", "granular/hmt", "inplane", False, GUARD_EVERY))


SECTIONS = ("Pair", "Neigh", "Comm", "Modify", "Output", "Other")


def measure(name, pair, integrator, keep_pe, guard, nprocs, args, restart, rep):
    wd = Path(args.outdir) / f"np{nprocs}_{name.strip('+')}_{rep}"
    text = HEAD + PAIRS[pair] + OBSERVABLES + ("" if keep_pe else NO_PE) + INTEGRATORS[integrator] + TAIL
    run_script(text, wd, nprocs=nprocs, variables=dict(restart=restart, steps=args.steps, out=OUT_EVERY,
                                                        guard=guard, rate=RATE, **dict(MATERIAL, mu=args.mu)))
    last = runs((wd / "log.lammps").read_text())[-1]
    return dict(name=name, nprocs=nprocs, loop_s=last.loop_s, steps=last.steps, atoms=last.atoms,
                pair_s=last.sections["Pair"]["avg"], modify_s=last.sections["Modify"]["avg"],
                sections={k: last.sections[k]["avg"] for k in SECTIONS if k in last.sections},
                series=(wd / "series.csv").read_text())


def relaxed_restart(out, nx, steps, pair, mu):
    """final.restart of a deck run of nx x 60 particles relaxed for `steps` steps."""
    pre = out / (f"pre_nx{nx}_{pair.replace('/', '_')}" + ("" if mu == MATERIAL["mu"] else f"_mu{mu:g}"))
    if not (pre / "final.restart").exists():
        run_case(pre, Nx=nx, Ny=60, relax_steps=steps, strain=1e-9, out_every=1000, snap_strain=1.0,
                 alpha=0.93, mu=mu, pair=pair)
    return str(pre / "final.restart")


def scaling(args, out):
    """Strong (Nx = 150 on 1, 2, 4 ranks) and weak (Nx = 75 x ranks) scaling, all levers on: markdown lines."""
    rows = []
    for kind, nx, n in (("strong", 150, 1), ("strong", 150, 2), ("strong", 150, 4),
                        ("weak", 75, 1), ("weak", 150, 2), ("weak", 300, 4)):
        restart = relaxed_restart(out, nx, args.pre_steps, "granular/hmt", args.mu)
        best = min((measure(f"{kind}_nx{nx}", "granular/hmt", "inplane", False, GUARD_EVERY, n, args, restart, r)
                    for r in range(args.repeat)), key=lambda r: r["loop_s"])
        best.update(kind=kind, nx=nx)
        best.pop("series")
        rows.append(best)
    md = ["", "| scaling | Nx x Ny | atoms | ranks | ms/step | atom-steps/s | efficiency | " +
          " | ".join(f"{k} ms/step" for k in SECTIONS) + " |", "|---|---|---|---|---|---|---|" + "---|" * len(SECTIONS)]
    for kind in ("strong", "weak"):
        mine = [r for r in rows if r["kind"] == kind]
        t1 = mine[0]["loop_s"] / mine[0]["steps"]
        for r in mine:
            per = r["loop_s"] / r["steps"]
            eff = t1 / (per * r["nprocs"]) if kind == "strong" else t1 / per
            ranks = f"{r['nprocs']}" + (" (oversubscribed: 2 cores)" if r["nprocs"] > 2 else "")
            md.append(f"| {kind} | {r['nx']} x 60 | {r['atoms']} | {ranks} | {1e3 * per:.3f} | "
                      f"{r['atoms'] / per:.3e} | {eff:.2f} | " +
                      " | ".join(f"{1e3 * r['sections'].get(k, 0.0) / r['steps']:.3f}" for k in SECTIONS) + " |")
    return rows, md


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pre-steps", type=int, default=20000)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--nprocs", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=2, help="runs per configuration; the fastest is reported")
    ap.add_argument("--scaling", action="store_true", help="add the strong- and weak-scaling table")
    ap.add_argument("--mu", type=float, default=MATERIAL["mu"], help="friction coefficient (default %(default)s)")
    ap.add_argument("--outdir", default=str(ROOT / "runs" / "levers"))
    args = ap.parse_args(argv)
    out = Path(args.outdir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    args.outdir = str(out)
    # stock's restart: stock pair granular continues only a history its own instance wrote (2023+ releases)
    restart = relaxed_restart(out, 150, args.pre_steps, "granular", args.mu)
    rows = []
    for n in args.nprocs:
        stock_series = None
        for name, pair, integ, keep, guard in CONFIGS:
            best = min((measure(name, pair, integ, keep, guard, n, args, restart, r) for r in range(args.repeat)),
                       key=lambda r: r["loop_s"])
            if stock_series is None:
                stock_series = best["series"]
            elif best["series"] != stock_series:
                raise SystemExit(f"np{n} {name}: its series differs from stock's (the lever is not exact)")
            best.pop("series")
            rows.append(best)
            print(f"[levers] np{n} {name}: {1e3 * best['loop_s'] / best['steps']:.3f} ms/step "
                  f"(Pair {1e3 * best['pair_s'] / best['steps']:.3f}, Modify {1e3 * best['modify_s'] / best['steps']:.3f})",
                  flush=True)
    md = ["| ranks | configuration (cumulative) | ms/step | Pair ms/step | Modify ms/step | speed-up vs stock | "
          "vs previous line | series equal to stock's |", "|---|---|---|---|---|---|---|---|"]
    for n in args.nprocs:
        mine = [r for r in rows if r["nprocs"] == n]
        for k, r in enumerate(mine):
            per = r["loop_s"] / r["steps"]
            prev = mine[k - 1]["loop_s"] / mine[k - 1]["steps"] if k else per
            base = mine[0]["loop_s"] / mine[0]["steps"]
            md.append(f"| {n} | {r['name']} | {1e3 * per:.3f} | {1e3 * r['pair_s'] / r['steps']:.3f} | "
                      f"{1e3 * r['modify_s'] / r['steps']:.3f} | {base / per:.2f}x | {prev / per:.2f}x | yes |")
    scaling_rows = []
    if args.scaling:
        scaling_rows, lines = scaling(args, out)
        md += lines
    text = "\n".join(md) + "\n"
    (out / "levers.md").write_text(text)
    (out / "levers.json").write_text(json.dumps(dict(date=time.strftime("%Y-%m-%d %H:%M:%S"), steps=args.steps,
                                                     rows=rows, scaling=scaling_rows), indent=1))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
