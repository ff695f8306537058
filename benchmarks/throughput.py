#!/usr/bin/python3
"""Benchmark: throughput of the paper-size system and the cost of the plugin computes / neighbour settings.

    /usr/bin/python3 benchmarks/throughput.py [--restart FILE] [--steps 2000] [--nprocs 1 2] [--quick]

The 9030-particle paper system (Nx = 150, Ny = 60, alpha 0.93, mu 0.1) is taken from --restart (e.g. a
case's final.restart) or built and relaxed by the main deck (--pre-steps). Every measurement reads that
restart and SHEARS it at --rate (default 1 1/s, the top wall moving as in inputs/include/shear.lmp, so that
the neighbour list is rebuilt as in a fast shear) for --steps steps with:

  observables  deck: the deck's observables (compute stress/wall + coord/mean + ke) in thermo, a fix print
               and the three fix halt guards every OUT steps, for OUT = 10000 (the deck's default out_every)
               and 100; stock: thermo with the stock ke computes only, every 100; none: no computes at all
               (thermo only at the run's ends)
  neighbour    skin 0.5e-4, 1e-4, 2e-4 m with 'neigh_modify delay 0 every 1 check yes' and every 5/10/20
               (delay 0 check yes), observables 'deck' at 10000

Reported from the LAMMPS log: loop time, timing breakdown (Pair/Neigh/Comm/Output/Modify/Other, average
over ranks), number of neighbour-list builds, atom-steps/s (wall), and from the OS the CPU time (user+sys
of the lmp processes; with 2 ranks Open MPI's busy polling counts too). The machine may be shared: compare
CPU and the Pair line rather than the wall-clock loop time alone. Results: OUT/results.json, OUT/tables.md.
"""
import argparse
import json
import resource
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis.io.lammps_log import runs  # noqa: E402
from analysis.run.lammps_run import ROOT, run_case, run_script  # noqa: E402

MATERIAL = dict(E=1.0e6, e=0.6, nu=0.45, mu=0.1, d=1.0e-3)
HEAD = """plugin load ${plugin}
read_restart ${restart}
comm_modify vel yes
pair_style granular
pair_coeff * * hertz/material ${E} ${e} ${nu} tangential mindlin NULL 1.0 ${mu} damping tsuji
timestep 8.9e-6
neighbor ${skin} bin
neigh_modify delay 0 every ${every} check yes
"""
OBS_DECK = """compute walls all stress/wall bottom top thickness ${d} modulus ${E}
compute coord bulk coord/mean
compute ke_t all ke
compute ke_r all erotate/sphere
variable sxy_top equal c_walls[1]
variable syy_top equal c_walls[2]
variable sxy_bot equal c_walls[3]
variable syy_bot equal c_walls[4]
variable Zbar equal c_coord
variable ke equal c_ke_t+c_ke_r
variable natoms_now equal atoms
variable natoms_start equal $(atoms)
fix halt_on_lost_atoms all halt ${out} v_natoms_now < ${natoms_start} error hard message yes
variable not_finite equal "(v_ke != v_ke) || (v_sxy_top != v_sxy_top) || (v_syy_top != v_syy_top)"
fix halt_on_nan all halt ${out} v_not_finite > 0.5 error hard message yes
fix halt_on_ke all halt ${out} v_ke > 1.0e3 error hard message yes
thermo ${out}
thermo_style custom step v_sxy_top v_syy_top v_sxy_bot v_syy_bot v_Zbar v_ke
fix series all print ${out} "$(step),$(v_sxy_top:%.10g),$(v_syy_top:%.10g),$(v_sxy_bot:%.10g),$(v_syy_bot:%.10g),$(v_Zbar:%.10g),$(v_ke:%.10g)" file series.csv screen no
"""
OBS_STOCK = """compute ke_t all ke
compute ke_r all erotate/sphere
variable ke equal c_ke_t+c_ke_r
thermo ${out}
thermo_style custom step v_ke
"""
OBS_NONE = """thermo ${steps}
thermo_style custom step
"""
TAIL = """variable vw equal $(v_rate*ly)
fix move_bulk bulk nve/sphere
fix plane all enforce2d
velocity top set ${vw} 0.0 0.0
fix shear_top top move linear ${vw} 0.0 0.0
run ${steps}
"""
SECTIONS = ("Pair", "Neigh", "Comm", "Output", "Modify", "Other")


def parse(log):
    last = runs(log)[-1]
    out = dict(loop_s=last.loop_s, nprocs=last.nprocs, steps=last.steps, atoms=last.atoms)
    for s in SECTIONS:
        if s in last.sections:
            out[s] = last.sections[s]["avg"]     # avg over ranks
            out[s + "_pct"] = last.sections[s]["total"]
    out["neigh_builds"] = last.neigh_builds
    out["cpu_use_pct"] = last.cpu_use_pct
    return out


def measure(name, obs, out_every, skin, every, nprocs, args, restart):
    wd = Path(args.outdir) / name
    text = HEAD + {"deck": OBS_DECK, "stock": OBS_STOCK, "none": OBS_NONE}[obs] + TAIL
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    run_script(text, wd, nprocs=nprocs, variables=dict(restart=restart, steps=args.steps, out=out_every, skin=skin,
                                                        every=every, rate=args.rate, **MATERIAL))
    wall = time.time() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    res = parse((wd / "log.lammps").read_text())
    res.update(name=name, obs=obs, out_every=out_every, skin=skin, every=every, wall_s=wall,
               cpu_s=(r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime))
    res["atom_steps_per_s_loop"] = res["atoms"] * res["steps"] / res["loop_s"]
    res["atom_steps_per_cpu_s"] = res["atoms"] * res["steps"] / res["cpu_s"]
    print(f"[throughput] {name}: loop {res['loop_s']:.2f} s, cpu {res['cpu_s']:.2f} s, "
          f"{res['atom_steps_per_s_loop']:.3e} atom-steps/s, Pair {res.get('Pair', 0):.2f} s, "
          f"Modify {res.get('Modify', 0):.2f} s, Output {res.get('Output', 0):.3f} s, builds {res['neigh_builds']}",
          flush=True)
    return res


def report(rows, args):
    """The markdown table and the observables' share lines."""
    md = ["| run | ranks | observables | out | skin [m] | every | loop s | CPU s | atom-steps/s (loop) | "
          "atom-steps/CPU-s | Pair % | Neigh % | Comm % | Output % | Modify % | Other % | builds | CPU use % |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['name']} | {r['nprocs']} | {r['obs']} | {r['out_every']} | {r['skin']:g} | {r['every']} | "
                  f"{r['loop_s']:.2f} | {r['cpu_s']:.2f} | {r['atom_steps_per_s_loop']:.3e} | "
                  f"{r['atom_steps_per_cpu_s']:.3e} | " + " | ".join(f"{r.get(s + '_pct', float('nan')):.2f}"
                                                                        for s in SECTIONS) +
                  f" | {r['neigh_builds']} | {r['cpu_use_pct']} |")
    # cost of the observables: on a shared machine wall-clock differences between runs are noise, so the
    # share is read inside each run from LAMMPS' Output section (thermo computes; fix print / halt are in
    # Modify), and CPU times of the variants are listed side by side
    for n in args.nprocs:
        by = {r["obs"] + str(r["out_every"]): r for r in rows
              if r["nprocs"] == n and r["skin"] == 1e-4 and r["every"] == 1 and "skin" not in r["name"]}
        if "deck100" in by and "deck10000" in by:
            d100, d1e4 = by["deck100"], by["deck10000"]
            md.append(f"\nnp={n}: Output section {d100['Output_pct']:.2f}% of the loop at out_every 100, "
                      f"{d1e4['Output_pct']:.2f}% at 10000; CPU s deck@10000 {d1e4['cpu_s']:.2f}, deck@100 "
                      f"{d100['cpu_s']:.2f}" + "".join(f", {k} {by[k]['cpu_s']:.2f}" for k in ("stock100", "none10000")
                                                       if k in by) + " (differences below ~10% are noise here)")
    return "\n".join(md) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--restart", default=None, help="paper-size restart to start from (default: build one)")
    ap.add_argument("--pre-steps", type=int, default=5000)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--rate", type=float, default=1.0)
    ap.add_argument("--nprocs", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--skins", type=float, nargs="+", default=[0.5e-4, 1e-4, 2e-4])
    ap.add_argument("--everys", type=int, nargs="+", default=[5, 10, 20])
    ap.add_argument("--quick", action="store_true", help="500 steps, 1 rank, fewer variants")
    ap.add_argument("--outdir", default=str(ROOT / "runs" / "throughput"))
    args = ap.parse_args(argv)
    if args.quick:
        args.steps, args.nprocs, args.skins, args.everys = 500, [1], [1e-4], [10]
    out = Path(args.outdir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    args.outdir = str(out)
    restart = args.restart
    if restart is None:
        pre = out / "pre"
        run_case(pre, Nx=150, Ny=60, relax_steps=args.pre_steps, strain=1e-9, out_every=args.pre_steps,
                 snap_strain=1.0, alpha=0.93, mu=0.1)
        restart = str(pre / "final.restart")
    restart = str(Path(restart).resolve())
    rows = []
    for n in args.nprocs:
        for obs, oe in (("deck", 10000), ("deck", 100), ("stock", 100), ("none", 10000)):
            rows.append(measure(f"np{n}_{obs}_out{oe}", obs, oe, 1e-4, 1, n, args, restart))
    for skin in args.skins:
        for every in [1] + args.everys:
            if skin == 1e-4 and every == 1:
                continue   # = np1_deck_out10000
            rows.append(measure(f"np1_skin{skin:g}_every{every}", "deck", 10000, skin, every, 1, args, restart))
    text = report(rows, args)
    (out / "tables.md").write_text(text)
    (out / "results.json").write_text(json.dumps(dict(date=time.strftime("%Y-%m-%d %H:%M:%S"), steps=args.steps,
                                                      rate=args.rate, restart=restart, rows=rows), indent=1))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
