#!/usr/bin/python3
"""Benchmark: what accuracy costs in time (issue #6). NOT a test.

    /usr/bin/python3 benchmarks/accuracy_cost.py [--quick] [--jobs 2] [--regimes glide breakage]
                                                [--knobs rate dt size relax stop] [--out runs/accuracy_cost]

One base case per regime (glide: alpha 0.93, mu 0.1; breakage: alpha 0.97, mu 0.5) at a reduced size
(default Nx = 40, Ny = 16, 648 particles) is run through the main deck (inputs/in.dislocation.lmp), and ONE
knob at a time is varied around the base:

  rate    shear rate gamma_dot (default 1 .. 1e-2 1/s)
  dt      timestep, as a factor of the paper's 8.9e-6 s (0.25 .. 2); relaxation length kept fixed in time
  size    Nx x Ny (at the base rate, relaxation by the converged rule: cost-vs-N scaling)
  relax   relaxation length: fixed relax_steps vs relax_stop converged
  stop    shear_stop strain (to 'strain') vs shear_stop yield with several post_yield

Base: rate 1 1/s, dt 8.9e-6 s, relax_stop steps with relax_steps 20000, shear_stop yield with post_yield
0.005, and the series sampled every `--dgamma` strain (out_every = dgamma/(rate*dt), at least 10 steps) so that
the sampling of the yield peak is the same for every rate and dt.

Recorded per case: sigma*_xy/E, sigma*_yy/E, gamma* (analysis.measures.yield_point: first drop of the wall-mean
sigma_xy), Zbar at the end of the shear, relaxation and shear steps, the wall time and the CPU time
(user+sys of the lmp processes, from os.wait4 / RUSAGE_CHILDREN of a worker process that runs one case at a
time). The machine may be shared: CPU time is the cost measure, wall time is reported as seen.

Errors: |sigma*_xy - ref| / ref against the most accurate setting of that knob actually run (slowest rate,
smallest dt, largest system, longest relaxation, full strain), for each regime separately. For the rate,
sigma*(r) = s0 + A r^p is fitted and the error of the slowest rate run and of the fast rates w.r.t. the
fitted quasi-static limit s0 is reported as an extrapolation (model stated in the tables).

Outputs in --out: cases/<name>/ (the deck's case directories), results.csv, results.json, tables.md and
accuracy_vs_cost.png (relative error of sigma*_xy against CPU time). Finished cases (done.json + meta.json)
are reused unless --rerun. --quick: a ~1 minute smoke version (Nx 20, Ny 8, two values per knob, glide only).
"""
import argparse
import csv
import json
import math
import resource
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis.io.lammps_log import read_runs  # noqa: E402
from analysis.run.lammps_run import ROOT, run_case  # noqa: E402

DT_PAPER = 8.9e-6
REGIMES = {"glide": dict(alpha=0.93, mu=0.1), "breakage": dict(alpha=0.97, mu=0.5)}
SECTIONS = ("Pair", "Neigh", "Comm", "Output", "Modify", "Other")


def grids(quick):
    if quick:
        return dict(Nx=20, Ny=8, relax_steps=10000, dgamma=4e-4,
                    rate=[1.0, 0.5], dt=[0.5, 1.0], size=[(20, 8), (30, 12)], relax=["5000", "converged"],
                    stop=["yield:0.005", "strain"], regimes=["glide"])
    return dict(Nx=40, Ny=16, relax_steps=20000, dgamma=2e-4,
                rate=[1.0, 0.3, 0.1, 0.03, 0.01], dt=[0.25, 0.5, 1.0, 2.0],
                size=[(20, 8), (40, 16), (60, 24), (100, 40)],
                relax=["2000", "5000", "10000", "20000", "50000", "converged", "converged_tight"],
                stop=["yield:0.002", "yield:0.005", "yield:0.02", "strain"], regimes=["glide", "breakage"])


def deck_vars(regime, Nx, Ny, rate, dtf, relax, stop, dgamma, relax_steps_base, strain=0.15):
    dt = DT_PAPER * dtf
    v = dict(REGIMES[regime], Nx=Nx, Ny=Ny, rate=rate, dt=f"{dt:.6g}", strain=strain, snap_strain=0.05)
    v["out_every"] = max(10, int(round(dgamma / (rate * dt))))
    if relax == "converged":
        v.update(relax_stop="converged", relax_steps=2000000, relax_min=10000)
    elif relax == "converged_tight":
        v.update(relax_stop="converged", relax_steps=2000000, relax_min=10000, relax_tol_ke=1e-9, relax_tol_sxy=1e-5)
    else:   # fixed number of steps at the paper's dt, scaled so that the relaxation time is the same
        v.update(relax_stop="steps", relax_steps=int(round(int(relax) / dtf)))
    if stop == "strain":
        v["shear_stop"] = "strain"
    else:
        v.update(shear_stop="yield", post_yield=float(stop.split(":")[1]))
    # 2x the paper's dt is 0.2 Rayleigh times: inside the deck's safety limit (it warns)
    return v


def case_list(args, g):
    """[(name, regime, knob, value, vars)]; a setting shared by several knobs is one case (one name)."""
    base = dict(Nx=g["Nx"], Ny=g["Ny"], rate=args.base_rate, dtf=1.0, relax=str(g["relax_steps"]),
                stop=f"yield:{args.post_yield}")
    cases = []
    for regime in args.regimes:
        for knob in args.knobs:
            values = g[knob]
            if knob == "rate" and regime == "breakage" and not args.quick:
                values = [r for r in values if r >= args.breakage_min_rate]
            for val in values:
                p = dict(base)
                if knob == "rate":
                    p["rate"] = val
                elif knob == "dt":
                    p["dtf"] = val
                elif knob == "size":
                    p["Nx"], p["Ny"] = val
                    p["relax"] = "converged"
                elif knob == "relax":
                    p["relax"] = val
                elif knob == "stop":
                    p["stop"] = val
                name = (f"{regime}_N{p['Nx']}x{p['Ny']}_r{p['rate']:g}_dt{p['dtf']:g}_relax{p['relax']}_"
                        f"{p['stop'].replace(':', '')}")
                v = deck_vars(regime, p["Nx"], p["Ny"], p["rate"], p["dtf"], p["relax"], p["stop"], g["dgamma"],
                              g["relax_steps"])
                label = f"{val[0]}x{val[1]}" if knob == "size" else str(val)
                cases.append(dict(name=name, regime=regime, knob=knob, value=label, vars=v, p=p))
    return cases


def parse_log(path):
    """Loop times and summed timing breakdown of all runs in a case's log.lammps."""
    stats = read_runs(path)
    sec = {s: sum(r.sections[s]["avg"] for r in stats if s in r.sections) for s in SECTIONS}
    cpu_use = [r.cpu_use_pct for r in stats if r.cpu_use_pct is not None]
    return dict(loop_s=sum(r.loop_s for r in stats), atom_steps=sum(r.steps * r.atoms for r in stats),
                natoms=stats[0].atoms if stats else 0, sections=sec,
                cpu_use_pct=(sum(cpu_use) / len(cpu_use)) if cpu_use else None)


def run_one(case, outroot, nprocs, rerun):
    """Run one case in this (worker) process and measure it; returns the result row (dict)."""
    from analysis.io.series import read_series
    from analysis.measures.yield_point import yield_from_series
    outdir = Path(outroot) / "cases" / case["name"]
    meta_path = outdir / "meta.json"
    if not rerun and meta_path.exists() and (outdir / "done.json").exists():
        meta = json.loads(meta_path.read_text())
    else:
        if outdir.exists():
            for f in outdir.iterdir():
                if f.is_file():
                    f.unlink()
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.time()
        run_case(outdir, nprocs=nprocs, **case["vars"])
        t1 = time.time()
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        meta = dict(wall_s=t1 - t0, cpu_s=(r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime),
                    nprocs=nprocs, date=time.strftime("%Y-%m-%d %H:%M:%S"), vars=case["vars"])
        meta_path.write_text(json.dumps(meta, indent=1))
    done = json.loads((outdir / "done.json").read_text())
    shear = read_series(outdir / "shear.csv")
    y = yield_from_series(shear)
    log = parse_log(outdir / "log.lammps")
    row = dict(name=case["name"], regime=case["regime"], knob=case["knob"], value=case["value"],
               Nx=case["p"]["Nx"], Ny=case["p"]["Ny"], natoms=log["natoms"], rate=case["p"]["rate"],
               dt=float(case["vars"]["dt"]), relax=case["p"]["relax"], stop=case["p"]["stop"],
               out_every=case["vars"]["out_every"], relax_steps=done["relax_steps"], shear_steps=done["shear_steps"],
               final_strain=done["final_strain"], inertial_number=done["inertial_number"],
               sxy=y.sxy if y else float("nan"), syy=y.syy if y else float("nan"),
               gamma=y.gamma if y else float("nan"), Zbar_end=float(shear["Zbar"][-1]),
               Zbar_start=float(shear["Zbar"][0]), wall_s=meta["wall_s"], cpu_s=meta["cpu_s"],
               nprocs=meta["nprocs"], loop_s=log["loop_s"], atom_steps=log["atom_steps"],
               cpu_use_pct=log["cpu_use_pct"], date=meta["date"],
               **{f"t_{k.lower()}": v for k, v in log["sections"].items()})
    return row


def fit_rate(rows):
    """sigma*(r) = s0 + A r^p by least squares over p (grid) with s0, A linear; None with < 3 points."""
    import numpy as np
    pts = sorted((r["rate"], r["sxy"]) for r in rows if math.isfinite(r["sxy"]))
    if len(pts) < 3:
        return None
    x = np.array([p[0] for p in pts])
    y = np.array([p[1] for p in pts])
    best = None
    for p in np.linspace(0.1, 2.0, 191):
        M = np.vstack([np.ones_like(x), x ** p]).T
        coef, res, *_ = np.linalg.lstsq(M, y, rcond=None)
        rss = float(np.sum((M @ coef - y) ** 2))
        if best is None or rss < best[0]:
            best = (rss, p, coef)
    rss, p, (s0, A) = best
    return dict(s0=float(s0), A=float(A), p=float(p), rms=math.sqrt(rss / len(x)), n=len(x))


REFERENCE = {   # the most accurate value of each knob
    "rate": lambda rows: min(rows, key=lambda r: r["rate"]),
    "dt": lambda rows: min(rows, key=lambda r: r["dt"]),
    "size": lambda rows: max(rows, key=lambda r: r["natoms"]),
    "relax": lambda rows: max(rows, key=lambda r: (r["relax"].isdigit(), int(r["relax"]) if r["relax"].isdigit() else 0)),
    "stop": lambda rows: [r for r in rows if r["stop"] == "strain"][0] if any(r["stop"] == "strain" for r in rows)
    else rows[0],
}
REF_TEXT = {"rate": "slowest rate run", "dt": "smallest dt run", "size": "largest system run",
            "relax": "longest fixed relaxation", "stop": "shear_stop strain (full 0.15 strain)"}


def add_errors(rows):
    by = {}
    for r in rows:
        by.setdefault((r["regime"], r["knob"]), []).append(r)
    fits = {}
    for (regime, knob), rs in by.items():
        ref = REFERENCE[knob](rs)
        for r in rs:
            r["ref"] = ref["name"]
            r["err_sxy"] = abs(r["sxy"] - ref["sxy"]) / abs(ref["sxy"]) if math.isfinite(r["sxy"]) else float("nan")
            r["err_syy"] = abs(r["syy"] - ref["syy"]) / abs(ref["syy"]) if math.isfinite(r["syy"]) else float("nan")
            r["err_gamma"] = abs(r["gamma"] - ref["gamma"]) / abs(ref["gamma"]) if math.isfinite(r["gamma"]) else float("nan")
            r["cost_ratio"] = r["cpu_s"] / ref["cpu_s"]
        if knob == "rate":
            f = fit_rate(rs)
            if f:
                fits[regime] = f
                for r in rs:
                    r["err_sxy_vs_fit_s0"] = abs(r["sxy"] - f["s0"]) / abs(f["s0"])
                f["err_at_paper_rate"] = abs(f["A"] * 1e-3 ** f["p"]) / abs(f["s0"])
    return fits


def fmt(x, spec=".4g"):
    if isinstance(x, float):
        return "n/a" if not math.isfinite(x) else format(x, spec)
    return str(x)


def tables(rows, fits):
    out = []
    for knob in ("rate", "dt", "size", "relax", "stop"):
        rs = [r for r in rows if r["knob"] == knob]
        if not rs:
            continue
        out.append(f"\n### Knob: {knob} (reference: {REF_TEXT[knob]})\n")
        out.append("| regime | value | N | relax steps | shear steps | out_every | I | sigma*_xy/E | err | "
                   "sigma*_yy/E | err | gamma* | Zbar end | CPU s | wall s | CPU/ref |")
        out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in rs:
            out.append(f"| {r['regime']} | {r['value']} | {r['natoms']} | {r['relax_steps']} | {r['shear_steps']} | "
                       f"{r['out_every']} | {fmt(r['inertial_number'], '.2g')} | {fmt(r['sxy'], '.5g')} | "
                       f"{fmt(100 * r['err_sxy'], '.2f')}% | {fmt(r['syy'], '.5g')} | {fmt(100 * r['err_syy'], '.2f')}% | "
                       f"{fmt(r['gamma'], '.4g')} | {fmt(r['Zbar_end'], '.4f')} | {fmt(r['cpu_s'], '.1f')} | "
                       f"{fmt(r['wall_s'], '.1f')} | {fmt(r['cost_ratio'], '.3f')} |")
        if knob == "rate":
            for regime, f in fits.items():
                out.append(f"\nRate model ({regime}): sigma*_xy/E = s0 + A rate^p fitted to {f['n']} rates: "
                           f"s0 = {f['s0']:.5g}, A = {f['A']:.3g}, p = {f['p']:.2f} (rms residual {f['rms']:.2g}); "
                           f"extrapolated error of the paper's rate 1e-3 vs s0: {100 * f['err_at_paper_rate']:.2f}%; "
                           "errors vs s0: " + ", ".join(
                               f"rate {r['rate']:g}: {100 * r['err_sxy_vs_fit_s0']:.2f}%" for r in rows
                               if r["knob"] == "rate" and r["regime"] == regime))
        if knob == "size":
            out.append("\nCost per case vs N (relax_stop converged, base rate):  " + "; ".join(
                f"{r['regime']} N={r['natoms']}: {r['cpu_s']:.1f} CPU s, "
                f"{r['cpu_s'] / max(r['atom_steps'], 1) * 1e6:.3f} CPU us/atom-step"
                for r in rs))
    return "\n".join(out) + "\n"


def sampling_table(rows, out, ks=(1, 2, 5, 10, 25, 50)):
    """Series sampling (out_every) as a post-hoc knob: sigma* from every k-th row of the reference-rate-1
    cases' shear.csv (what a k times larger out_every would have recorded; the stop rule aside)."""
    from analysis.io.series import read_series
    from analysis.measures.yield_point import yield_from_series
    lines = ["\n### Series sampling (post hoc: every k-th row of the base case's shear.csv)\n",
             "| regime | k | sampling d(gamma) | out_every at rate 1, dt 8.9e-6 | sigma*_xy/E | err vs k=1 | gamma* |",
             "|---|---|---|---|---|---|---|"]
    done = set()
    for r in rows:
        if r["knob"] != "stop" or r["stop"] != "strain" or r["regime"] in done:
            continue
        done.add(r["regime"])
        s = read_series(Path(out) / "cases" / r["name"] / "shear.csv")
        ref = None
        for k in ks:
            y = yield_from_series(s[::k])
            if y is None:
                lines.append(f"| {r['regime']} | {k} | | | no yield | | |")
                continue
            ref = ref if ref is not None else y.sxy
            dg = float(s["gamma"][k] - s["gamma"][0]) if len(s) > k else float("nan")
            lines.append(f"| {r['regime']} | {k} | {dg:.2g} | {r['out_every'] * k} | {y.sxy:.5g} | "
                         f"{100 * abs(y.sxy - ref) / ref:.2f}% | {y.gamma:.4g} |")
    return "\n".join(lines) + "\n"


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    markers = {"rate": "o", "dt": "s", "size": "^", "relax": "D", "stop": "v"}
    colors = {"glide": "tab:blue", "breakage": "tab:red"}
    floor = 1e-5
    for (regime, knob) in sorted({(r["regime"], r["knob"]) for r in rows}):
        rs = sorted((r for r in rows if r["regime"] == regime and r["knob"] == knob), key=lambda r: r["cpu_s"])
        xs = [r["cpu_s"] for r in rs]
        ys = [max(r["err_sxy"], floor) if math.isfinite(r["err_sxy"]) else float("nan") for r in rs]
        ax.plot(xs, ys, marker=markers[knob], color=colors.get(regime, "k"), ls="-" if regime == "glide" else "--",
                label=f"{regime}: {knob}", alpha=0.85)
        for r, x, y in zip(rs, xs, ys):
            ax.annotate(r["value"], (x, y), fontsize=6, xytext=(2, 2), textcoords="offset points")
    ax.axhline(0.02, color="gray", lw=0.8, ls=":")
    ax.text(ax.get_xlim()[0] if False else min(r["cpu_s"] for r in rows), 0.021, "2%", fontsize=7, color="gray")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("CPU time per case [s] (user+sys of lmp)")
    ax.set_ylabel(r"relative error of $\sigma^*_{xy}$ vs the knob's reference")
    ax.set_title(f"Accuracy vs cost (reference runs plotted at {floor:g})", fontsize=9)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="~1 minute smoke version")
    ap.add_argument("--out", default=None, help="output folder (default runs/accuracy_cost[_quick])")
    ap.add_argument("--jobs", type=int, default=2, help="cases run at once (each serial lmp)")
    ap.add_argument("--nprocs", type=int, default=1, help="MPI ranks per case")
    ap.add_argument("--regimes", nargs="+", default=None, choices=sorted(REGIMES))
    ap.add_argument("--knobs", nargs="+", default=["rate", "dt", "size", "relax", "stop"],
                    choices=["rate", "dt", "size", "relax", "stop"])
    ap.add_argument("--rates", type=float, nargs="+", default=None, help="override the rate grid")
    ap.add_argument("--sizes", nargs="+", default=None, help="override the size grid, e.g. 20x8 40x16")
    ap.add_argument("--base-rate", type=float, default=1.0, help="rate of every knob but 'rate' (default 1)")
    ap.add_argument("--post-yield", type=float, default=0.005, help="base post_yield (default 0.005)")
    ap.add_argument("--breakage-min-rate", type=float, default=0.03, help="slowest rate for the breakage case")
    ap.add_argument("--rerun", action="store_true", help="rerun cases that are already finished")
    ap.add_argument("--plot", default=None, help="also write the plot here (e.g. docs/accuracy_vs_cost.png)")
    args = ap.parse_args(argv)

    g = grids(args.quick)
    if args.rates:
        g["rate"] = args.rates
    if args.sizes:
        g["size"] = [tuple(int(t) for t in s.split("x")) for s in args.sizes]
    args.regimes = args.regimes or g["regimes"]
    out = Path(args.out or ROOT / "runs" / ("accuracy_cost_quick" if args.quick else "accuracy_cost")).resolve()
    (out / "cases").mkdir(parents=True, exist_ok=True)
    cases = case_list(args, g)
    unique = {}
    for c in cases:
        unique.setdefault(c["name"], c)
    # most expensive first (estimate: atoms x steps) so that the pool stays busy
    def est(c):
        v = c["vars"]
        n = (2 * v["Nx"] + 1) * v["Ny"] / 2
        steps = (v["relax_steps"] if v["relax_stop"] == "steps" else 20000) + 0.1 / (v["rate"] * float(v["dt"]))
        return n * steps
    order = sorted(unique.values(), key=est, reverse=True)
    print(f"[accuracy_cost] {len(order)} cases ({len(cases)} knob settings), {args.jobs} at once -> {out}", flush=True)
    t0 = time.time()
    results = {}
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        futs = {pool.submit(run_one, c, str(out), args.nprocs, args.rerun): c["name"] for c in order}
        for fut in futs:
            name = futs[fut]
            try:
                results[name] = fut.result()
            except Exception as exc:   # noqa: BLE001 - report and go on
                print(f"[accuracy_cost] {name} FAILED: {str(exc)[:400]}", flush=True)
                continue
            r = results[name]
            print(f"[accuracy_cost] {name}: sxy*={r['sxy']:.5g} gamma*={r['gamma']:.4g} cpu={r['cpu_s']:.1f}s "
                  f"wall={r['wall_s']:.1f}s", flush=True)
    rows = []
    for c in cases:
        if c["name"] in results:
            r = dict(results[c["name"]], knob=c["knob"], value=c["value"], regime=c["regime"])
            rows.append(r)
    fits = add_errors(rows)
    keys = list(rows[0].keys()) if rows else []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    with open(out / "results.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    (out / "results.json").write_text(json.dumps(dict(date=time.strftime("%Y-%m-%d %H:%M:%S"), rows=rows, fits=fits,
                                                      wall_total_s=time.time() - t0), indent=1))
    md = tables(rows, fits) + sampling_table(rows, out)
    (out / "tables.md").write_text(md)
    plot(rows, out / "accuracy_vs_cost.png")
    if args.plot:
        plot(rows, Path(args.plot))
    print(md)
    print(f"[accuracy_cost] {len(rows)} rows, {time.time() - t0:.0f} s wall; {out}/results.csv tables.md "
          "accuracy_vs_cost.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
