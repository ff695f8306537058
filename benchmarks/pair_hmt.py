#!/usr/bin/python3
"""Benchmark: stock pair granular vs the plugin's pair granular/hmt on the paper-size crystal.

    /usr/bin/python3 benchmarks/pair_hmt.py [--steps 2000] [--pre-steps 5000] [--repeats 3] [--nprocs 1 2]
        [--kernels auto avx512 avx2 generic] [--releases 2026 2021 2025]

The paper's system (Nx = 150, Ny = 60: 9030 particles, alpha = 0.93, mu = 0.1) is built and pre-relaxed by
the main deck (inputs/in.dislocation.lmp, `--pre-steps` relaxation steps) so that the contact network and
its history exist; its final.restart is the common start. Each measurement reads that restart, sets the
pair style (same material: E = 1e6, e = 0.6, nu = 0.45, mu = 0.1, as the deck) and continues the
relaxation protocol (bulk nve/sphere, top wall rigid in x and fixed in y, bottom wall fixed, enforce2d)
for `--steps` steps. Reported from LAMMPS' own timing breakdown: the Pair section (average over ranks)
and the loop time, as atom-steps/s = atoms * steps / time ("Pair: atom-steps/s" uses the Pair time). The
best (smallest Pair time) of `--repeats` interleaved runs is kept, and the Pair CPU time (wall time times
the %CPU of `timer full`) is shown too: on a shared machine the wall times include waiting for a core.
`--kernels` times granular/hmt with each of those contact kernels (`pair_style granular/hmt kernel K`; default
auto only). `--releases` measures each LAMMPS release of scripts/lammps-releases in the same run (its own
pre-relaxation, then the releases interleaved with the styles and rank counts, default: LAMMPS_RELEASE or the
default release only): the speed-ups of each release are then ratios within one run.
Results also go to OUTDIR/results.json (default runs/bench_pair_hmt).
Runs as root add --allow-run-as-root to mpirun.
"""
import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis.io.lammps_log import runs  # noqa: E402
from analysis.run.lammps_run import ROOT, default_release, run_case, run_script  # noqa: E402

MATERIAL = dict(E=1.0e6, e=0.6, nu=0.45, mu=0.1)
STOCK_LINES = ("pair_style granular\n"
               "pair_coeff * * hertz/material ${E} ${e} ${nu} tangential mindlin NULL 1.0 ${mu} damping tsuji")


def pair_lines(style):
    """The pair_style and pair_coeff lines of a configuration: 'granular' or 'granular/hmt[ kernel K]'."""
    if style == "granular":
        return STOCK_LINES
    return f"pair_style {style}\npair_coeff * * ${{E}} ${{e}} ${{nu}} ${{mu}}"
# continuation of inputs/include/relax.lmp from the restart
SCRIPT = """plugin load ${plugin}
read_restart ${restart}
comm_modify vel yes
%s
timestep 8.9e-6
neighbor 1.0e-4 bin
neigh_modify delay 0 every 1 check yes
velocity top set 0.0 0.0 0.0
fix move_bulk bulk nve/sphere
fix move_top top nve
fix top_rigid_x top aveforce 0.0 NULL NULL
fix top_fixed_y top setforce NULL 0.0 NULL
fix plane all enforce2d
thermo ${steps}
timer full
run ${steps}
"""

def parse_timing(log_text):
    """Loop time and the Pair line of the `timer full` breakdown of the last run in log_text."""
    last = runs(log_text)[-1]
    pair = last.sections["Pair"]
    return dict(loop_s=last.loop_s, nprocs=last.nprocs, steps=last.steps, atoms=last.atoms,
                pair_min_s=pair["min"], pair_avg_s=pair["avg"], pair_max_s=pair["max"],
                pair_cpu_percent=pair["cpu"], pair_cpu_s=pair["avg"] * pair["cpu"] / 100.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=2000, help="timed relaxation steps per run")
    ap.add_argument("--pre-steps", type=int, default=5000, help="pre-relaxation steps (deck, stock pair)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--nprocs", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--Nx", type=int, default=150)
    ap.add_argument("--Ny", type=int, default=60)
    ap.add_argument("--kernels", nargs="+", default=["auto"], choices=("auto", "avx512", "avx2", "generic"))
    ap.add_argument("--releases", nargs="+", default=[os.environ.get("LAMMPS_RELEASE") or default_release()])
    ap.add_argument("--outdir", default=str(ROOT / "runs" / "bench_pair_hmt"))
    args = ap.parse_args()
    styles = ["granular"] + ["granular/hmt" + ("" if k == "auto" else f" kernel {k}") for k in args.kernels]

    out = Path(args.outdir).resolve()
    restart = {}
    for release in args.releases:
        os.environ["LAMMPS_RELEASE"] = release      # analysis.run.lammps_run's lmp and plugin of that release
        pre = out / f"pre_{release}"
        restart[release] = pre / "final.restart"
        print(f"[bench] {release}: pre-relaxing Nx={args.Nx} Ny={args.Ny} for {args.pre_steps} steps (stock pair) "
              f"-> {pre}")
        # strain 1e-9: the deck's shear stage is a single step, then it writes final.restart
        run_case(pre, Nx=args.Nx, Ny=args.Ny, relax_steps=args.pre_steps, strain=1e-9, out_every=args.pre_steps,
                 snap_strain=1.0, pair="granular", **MATERIAL)

    load_before = os.getloadavg()
    best = {}
    for rep in range(args.repeats):    # interleaved, so every release and style samples the same machine load
        for release in args.releases:
            os.environ["LAMMPS_RELEASE"] = release
            for nprocs in args.nprocs:
                for pair in styles:
                    wd = out / f"{release}_{pair.replace('/', '_').replace(' ', '_')}_np{nprocs}_r{rep}"
                    run_script(SCRIPT % pair_lines(pair), wd, nprocs=nprocs,
                               variables=dict(restart=restart[release], steps=args.steps, **MATERIAL))
                    t = parse_timing((wd / "log.lammps").read_text())
                    print(f"[bench] run {rep} {release} np={nprocs} {pair:26s} Pair {t['pair_avg_s']:.3f} s wall "
                          f"({t['pair_cpu_percent']:.0f} % CPU), loop {t['loop_s']:.3f} s")
                    key = (release, nprocs, pair)
                    if key not in best or t["pair_avg_s"] < best[key]["pair_avg_s"]:
                        best[key] = t
    load_after = os.getloadavg()

    results = []
    for (release, nprocs, pair), r in sorted(best.items()):
        r.update(release=release, pair=pair, repeats=args.repeats,
                 pair_atom_steps_per_s=r["atoms"] * r["steps"] / r["pair_avg_s"],
                 loop_atom_steps_per_s=r["atoms"] * r["steps"] / r["loop_s"])
        results.append(r)

    print(f"\n{args.steps} relaxation steps, {results[0]['atoms']} atoms, best (smallest Pair time) of "
          f"{args.repeats}; load average {load_before[0]:.1f} before, {load_after[0]:.1f} after "
          f"({os.cpu_count()} CPUs)")
    print(f"{'release':>8} {'ranks':>5} {'pair style':>26} {'Pair [s]':>9} {'Pair CPU [s]':>12} {'Loop [s]':>9} "
          f"{'atom-steps/s':>13} {'Pair: atom-steps/s':>19} {'Pair speedup':>12} {'(CPU)':>6} {'Loop speedup':>12}")
    for r in results:
        base = best[(r["release"], r["nprocs"], "granular")]
        print(f"{r['release']:>8} {r['nprocs']:>5} {r['pair']:>26} {r['pair_avg_s']:>9.3f} {r['pair_cpu_s']:>12.3f} "
              f"{r['loop_s']:>9.3f} {r['loop_atom_steps_per_s']:>13.3e} {r['pair_atom_steps_per_s']:>19.3e} "
              f"{base['pair_avg_s'] / r['pair_avg_s']:>11.2f}x {base['pair_cpu_s'] / r['pair_cpu_s']:>5.2f}x "
              f"{base['loop_s'] / r['loop_s']:>11.2f}x")
    meta = dict(date=time.strftime("%Y-%m-%d %H:%M:%S"), steps=args.steps, pre_steps=args.pre_steps,
                releases=args.releases,
                Nx=args.Nx, Ny=args.Ny, repeats=args.repeats, loadavg_before=load_before,
                loadavg_after=load_after, cpus=os.cpu_count(), results=results)
    (out / "results.json").write_text(json.dumps(meta, indent=1))
    print(f"[bench] results in {out / 'results.json'}")


if __name__ == "__main__":
    main()
