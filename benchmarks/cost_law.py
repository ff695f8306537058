#!/usr/bin/python3
"""Benchmark: the cost law of a case at fixed accuracy (issue #30): per-step cost against the particle count N on
1 and 2 ranks, peak memory per rank, and the cost of a whole case from its measured step counts.

    /usr/bin/python3 benchmarks/cost_law.py [--sizes 75x60 150x60 ...] [--ranks 1 2] [--steps 1500]
                                            [--cases runs/size_nx75 runs/size_nx300 ...] [--outdir DIR]

Each size runs the fast deck (inputs/in.fast.lmp: granular/hmt, fix nve/sphere/2d, fix move/ramp, the rate of
its rule v_d = 0.52 m/s = N_x v_w, so the rate falls as 1/(N_x (N_y+1))) with a 500-step relaxation and a shear
of --steps steps past its start ramp, at alpha 0.93, mu 0.1. Reported per size and rank count: the shear run's
loop time per step (LAMMPS's own "Loop time"), atom-steps per second, the Pair / Neigh / Comm / Modify shares,
the peak resident memory of each rank (GNU time's %M around each lmp), and the parallel efficiency of 2 ranks
(t1 / (2 t2)).

What a case costs at fixed accuracy is the per-step cost times its steps: --cases reads finished case
directories (done.json: relax_steps, shear_steps; params.json or log.lammps: Nx, Ny) run with the fast deck at
its rule's rate, whose glide peak was shown converged in the dislocation speed (docs/reproduction.md, "Finite
size"), and fits steps and cost against N on a log-log scale.
Results: OUT/cost_law.md, OUT/cost_law.json, OUT/cost_law.png (default OUT: runs/bench_cost_law).
"""
import argparse
import math
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis.io.deck_reference import FAST, deck_variables  # noqa: E402
from analysis.io.files import ROOT, read_json, write_json_atomic, write_text_atomic  # noqa: E402
from analysis.io.lammps_log import runs  # noqa: E402
from analysis.io.params import case_parameters  # noqa: E402
from analysis.run.lammps_run import lmp_binary, lmp_env, mpi_prefix, plugin_path  # noqa: E402

# the fast deck's own defaults, read from inputs/in.fast.lmp
_FAST = {name: float(default) for name, (default, _) in deck_variables(FAST).items()
         if name in ("v_core", "alpha", "d", "dt")}
V_CORE, ALPHA, D, DT = _FAST["v_core"], _FAST["alpha"], _FAST["d"], _FAST["dt"]
RSS_RE = re.compile(r"^cost_law_rss_kb (\d+)$", re.M)


def fast_rate(nx, ny):
    """The fast deck's rate rule: v_core / (Nx sqrt(3) (Ny+1) alpha d / 2) [1/s]."""
    return V_CORE / (nx * math.sqrt(3.0) * (ny + 1) * ALPHA * D / 2.0)


def measure(nx, ny, nprocs, steps, work):
    """One run: {'loop_s', 'steps', 'atoms', 'sections', 'rss_kb' (per rank), 'wall_s'}."""
    out = work / f"nx{nx}_ny{ny}_np{nprocs}"
    rate = fast_rate(nx, ny)
    variables = dict(Nx=nx, Ny=ny, alpha=ALPHA, mu=0.1, relax_stop="steps", relax_steps=500, shear_stop="strain",
                     strain=f"{steps * rate * DT:.10g}", snap_strain=1.0, restart_every=0, outdir=str(out),
                     plugin=plugin_path())
    rss = work / f"{out.name}.rss"            # GNU time appends one line per rank (stderr lines would interleave)
    rss.unlink(missing_ok=True)
    cmd = [*mpi_prefix(nprocs), "/usr/bin/time", "-a", "-o", str(rss), "-f", "cost_law_rss_kb %M", lmp_binary(),
           "-in", str(ROOT / "inputs" / "in.fast.lmp"), "-log", "none"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    t0 = time.monotonic()
    proc = subprocess.run(cmd, cwd=str(ROOT), capture_output=True, text=True, env=lmp_env())
    wall = time.monotonic() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"{out.name}: lmp failed (exit {proc.returncode}):\n{proc.stdout[-2000:]}{proc.stderr[-2000:]}")
    shear = [r for r in runs((out / "log.lammps").read_text()) if r.steps > 0][-1]     # (a run 0 may follow)
    return {"Nx": nx, "Ny": ny, "nprocs": nprocs, "loop_s": shear.loop_s, "steps": shear.steps,
            "atoms": shear.atoms, "sections": shear.sections, "wall_s": wall,
            "rss_kb": [int(v) for v in RSS_RE.findall(rss.read_text())]}


def fit_power(x, y):
    """(exponent, prefactor, max relative residual) of y = a x^p, least squares in log-log."""
    p, log_a = np.polyfit(np.log(x), np.log(y), 1)
    resid = np.exp(np.log(y) - (log_a + p * np.log(x))) - 1.0
    return float(p), float(np.exp(log_a)), float(np.max(np.abs(resid)))


def case_steps(dirs):
    """[{case, Nx, Ny, natoms, relax_steps, shear_steps}] of the finished cases under the given directories."""
    rows = []
    for d in dirs:
        for c in sorted(Path(d).glob("a*_mu*")):
            done = read_json(c / "done.json")
            if not done or done.get("status") != "complete":
                continue
            p = case_parameters(c)
            rows.append({"case": f"{Path(d).name}/{c.name}", "Nx": p["Nx"], "Ny": p["Ny"],
                         "natoms": p.get("natoms") or (2 * p["Nx"] + 1) * p["Ny"] // 2,
                         "relax_steps": int(done["relax_steps"]), "shear_steps": int(done["shear_steps"])})
    return rows


def plot(rows, cases, fits, path):
    """cost_law.png: time per step (1 and 2 ranks) and a case's 1-rank cost against N, log-log, with the fits."""
    from analysis.figures.style import plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for n, mark in ((1, "o"), (2, "s")):
        pts = sorted((r["atoms"], 1e3 * r["loop_s"] / r["steps"]) for r in rows if r["nprocs"] == n)
        left.loglog(*zip(*pts), mark, label=f"{n} rank{'s' if n > 1 else ''}")
        if f"per_step_np{n}" in fits:
            p, a, _ = fits[f"per_step_np{n}"]
            x = np.array([pts[0][0], pts[-1][0]], float)
            left.loglog(x, 1e3 * a * x ** p, "-", lw=0.8, color=left.lines[-1].get_color(), label=f"∝ N^{p:.2f}")
    left.set_xlabel("particles N")
    left.set_ylabel("time per shear step [ms]")
    left.legend(fontsize=8)
    costed = [c for c in cases if c.get("cost_s_np1")]
    if costed:
        right.loglog([c["natoms"] for c in costed], [c["cost_s_np1"] / 60 for c in costed], "o", label="size-study cases")
        if "case_cost_vs_N_at_Ny60_np1" in fits:
            p, a, _ = fits["case_cost_vs_N_at_Ny60_np1"]
            x = np.array([min(c["natoms"] for c in costed), max(c["natoms"] for c in costed)], float)
            right.loglog(x, a * x ** p / 60, "-", lw=0.8, label=f"∝ N^{p:.2f} (N_y = 60)")
        right.legend(fontsize=8)
    right.set_xlabel("particles N")
    right.set_ylabel("one case on 1 rank [min]")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", nargs="+", default=["75x60", "150x60", "300x60", "600x60", "1200x60", "300x30",
                                                    "300x120"])
    ap.add_argument("--ranks", nargs="+", type=int, default=[1, 2])
    ap.add_argument("--steps", type=int, default=1500, help="shear steps measured past the start ramp")
    ap.add_argument("--cases", nargs="*", default=[], help="size-study sweep directories (their step counts)")
    ap.add_argument("--outdir", type=Path, default=ROOT / "runs" / "bench_cost_law")
    args = ap.parse_args(argv)
    args.outdir.mkdir(parents=True, exist_ok=True)
    started = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())
    rows = []
    for size in args.sizes:
        nx, ny = (int(v) for v in size.split("x"))
        for n in args.ranks:
            r = measure(nx, ny, n, args.steps, args.outdir)
            r["us_per_step"] = 1e6 * r["loop_s"] / r["steps"]
            r["atom_steps_per_s"] = r["atoms"] * r["steps"] / r["loop_s"]
            rows.append(r)
            print(f"{nx}x{ny} np{n}: {r['atoms']} atoms, {r['us_per_step']:.0f} us/step, "
                  f"{r['atom_steps_per_s']:.3g} atom-steps/s, rss {r['rss_kb']} kB", file=sys.stderr, flush=True)
    by = {(r["Nx"], r["Ny"], r["nprocs"]): r for r in rows}
    md = [f"Measured {started} (`benchmarks/cost_law.py {' '.join(argv if argv is not None else sys.argv[1:])}`).",
          "", "| Nx x Ny | atoms | ranks | us/step | atom-steps/s | Pair % | Neigh % | Comm % | Modify % | "
          "peak RSS per rank (MB) | 2-rank efficiency |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        share = {k: (r["sections"].get(k) or {}).get("total") or 0.0 for k in ("Pair", "Neigh", "Comm", "Modify")}
        one = by.get((r["Nx"], r["Ny"], 1))
        eff = (f"{one['loop_s'] / one['steps'] / (2 * r['loop_s'] / r['steps']):.2f}"
               if r["nprocs"] == 2 and one else "")
        md.append(f"| {r['Nx']} x {r['Ny']} | {r['atoms']} | {r['nprocs']} | {r['us_per_step']:.0f} | "
                  f"{r['atom_steps_per_s']:.3g} | {share['Pair']:.0f} | {share['Neigh']:.0f} | {share['Comm']:.0f} | "
                  f"{share['Modify']:.0f} | {', '.join(f'{k / 1024:.0f}' for k in r['rss_kb'])} | {eff} |")
    fits = {}
    for n in args.ranks:
        pts = sorted((r["atoms"], r["loop_s"] / r["steps"]) for r in rows if r["nprocs"] == n and r["Ny"] == 60)
        if len(pts) >= 3:
            fits[f"per_step_np{n}"] = fit_power(*zip(*pts))
    cases = case_steps(args.cases)
    if cases:
        md += ["", "| case | Nx x Ny | atoms | relax steps | shear steps | 1-rank cost at the measured us/step |",
               "|---|---|---|---|---|---|"]
        per_step = {r["atoms"]: r["loop_s"] / r["steps"] for r in rows if r["nprocs"] == 1}
        for c in cases:
            t = per_step.get(c["natoms"])
            c["cost_s_np1"] = None if t is None else t * (c["relax_steps"] + c["shear_steps"])
            cost = "" if t is None else f"{c['cost_s_np1'] / 60:.1f} min"
            md.append(f"| {c['case']} | {c['Nx']} x {c['Ny']} | {c['natoms']} | {c['relax_steps']} | "
                      f"{c['shear_steps']} | {cost} |")
        ny60 = [c for c in cases if c["Ny"] == 60]
        if len({c["natoms"] for c in ny60}) >= 2:
            fits["shear_steps_vs_N_at_Ny60"] = fit_power([c["natoms"] for c in ny60],
                                                         [c["shear_steps"] for c in ny60])
            costed = [c for c in ny60 if c["cost_s_np1"]]
            if len({c["natoms"] for c in costed}) >= 2:
                fits["case_cost_vs_N_at_Ny60_np1"] = fit_power([c["natoms"] for c in costed],
                                                               [c["cost_s_np1"] for c in costed])
    if fits:
        md += ["", "| fit (y = a N^p) | p | a | max relative residual |", "|---|---|---|---|"]
        md += [f"| {k} | {p:.3f} | {a:.3g} | {res:.3f} |" for k, (p, a, res) in fits.items()]
    write_text_atomic("\n".join(md) + "\n", args.outdir / "cost_law.md")
    write_json_atomic({"started": started, "rows": rows, "cases": cases, "fits": fits}, args.outdir / "cost_law.json")
    plot(rows, cases, fits, args.outdir / "cost_law.png")
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
