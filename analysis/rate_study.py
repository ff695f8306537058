"""Rate convergence of the first yield at small mu, at the paper's size (issue #11, docs/reproduction.md).

For every alpha and mu of the study, one crystal is relaxed once (inputs/in.fast.lmp, relaxation until
converged) and sheared at the fastest rate; every slower rate, and the velocity-jump start, shears that same
relaxed crystal again (-var resume relaxed -var restart_file .../relaxed.restart), so the rates differ only in
the shear. Every series is sampled peierls_samples times per Peierls period of strain (inputs/in.fast.lmp).

    /usr/bin/python3 -m analysis.rate_study run   --out runs/small_mu [--np 2 --partitions 2]
    /usr/bin/python3 -m analysis.rate_study table --out runs/small_mu [--csv docs/.../small_mu.csv]
    /usr/bin/python3 -m analysis.rate_study figures --out runs/small_mu [--dir docs/images/reproduction]

Case names: a<alpha>_mu<mu>_r<rate>[_jump]. Cases run through analysis.sweep's partition runner, so an
interrupted study resumes where it stopped.
"""
import argparse
import csv
import sys
from pathlib import Path

from .glide import peierls_strain
from .series import read_series, wall_mean
from .sweep.cases import read_done
from .sweep.presets import DECK_FAST, fmt_num
from .sweep.runner import run_cases
from .yield_point import find_yield, yield_rule_of_case

ALPHAS = (0.91, 0.93, 0.95, 0.97, 0.99)
MUS = (0.0, 1e-3, 0.01)
RATES = (0.0706, 0.01, 3e-3, 1e-3)            # the first one relaxes; 1e-3 is the paper's rate
JUMP_RATES = (0.0706, 1e-3)                   # mu = 0 also sheared with the paper's velocity jump
PAPER_RATE = 1e-3
# strain cap per mu: a few Peierls periods past the first drop seen in exploratory runs (alpha = 0.93:
# gamma* ~ 5e-4, 1.2e-3, 4.6e-3 at mu = 0, 1e-3, 0.01)
STRAIN_CAP = {0.0: 3e-3, 1e-3: 6e-3, 0.01: 0.02}
JUMP_STRAIN_CAP = 1.5e-3                      # the jump-start cases shear to a fixed strain (no stop rule)
PEIERLS = peierls_strain(150, 60)             # the study is at the paper size
RULE = dict(shear_stop="yield", yield_drop="0.002", yield_floor="1e-7", yield_after=f"{0.5 * PEIERLS:.6g}",
            post_yield="5e-4", snap_strain="1")


def case_name(alpha, mu, rate, jump=False):
    return f"a{fmt_num(alpha)}_mu{fmt_num(mu)}_r{fmt_num(rate)}" + ("_jump" if jump else "")


def study_cases(out, alphas=ALPHAS, mus=MUS, rates=RATES):
    """(relax cases, shear-only cases) as analysis.sweep case dicts."""
    out = Path(out).resolve()
    first, rest = [], []
    for a in alphas:
        for m in mus:
            base = dict(RULE, alpha=fmt_num(a), mu=fmt_num(m), strain=fmt_num(STRAIN_CAP[m]))
            relax_name = case_name(a, m, rates[0])
            restart = out / relax_name / "relaxed.restart"
            variants = [(r, False) for r in rates] + [(r, True) for r in JUMP_RATES if m == 0.0]
            for rate, jump in variants:
                v = dict(base, rate=fmt_num(rate))
                if jump:   # the paper's start; its transient would trip the stop rule: shear to the cap
                    v.update(shear_ramp="0", shear_stop="strain", strain=fmt_num(JUMP_STRAIN_CAP))
                name = case_name(a, m, rate, jump)
                if name != relax_name:
                    v.update(resume="relaxed", restart_file=str(restart))
                case = {"name": name, "dir": str(out / name), "deck": str(DECK_FAST), "preset": "rate_study",
                        "variables": v}
                (first if name == relax_name else rest).append(case)
    # slowest (most steps) first, so the partitions finish together
    rest.sort(key=lambda c: float(c["variables"]["rate"]))
    return first, rest


def case_result(case_dir):
    """Yield point of one finished study case under the deck's own rule: dict or None."""
    case_dir = Path(case_dir)
    done = read_done(case_dir)
    if done is None:
        return None
    s = read_series(case_dir / "shear.csv")
    sxy, syy = wall_mean(s)
    # the deck's rule; a jump-start case sheared to a fixed strain is judged by the same rule
    rule = yield_rule_of_case(case_dir) or {"drop_frac": float(RULE["yield_drop"]),
                                            "abs_threshold": float(RULE["yield_floor"]),
                                            "after": float(RULE["yield_after"])}
    yp = find_yield(s["gamma"], sxy, syy, **rule)
    return {"steps": done.get("shear_steps"), "samples": len(s), "yield": yp, "rule": rule,
            "max_sxy": float(sxy.max()) if len(sxy) else float("nan")}


def table(out, csv_path=None):
    """Rows (alpha, mu, rate, start, gamma*, sigma*_xy/E, sigma*_yy/E, drop/noise, err vs paper rate)."""
    out = Path(out)
    rows = []
    for a in ALPHAS:
        for m in MUS:
            ref = None
            block = []
            for rate in RATES:
                for jump in ((False, True) if (m == 0.0 and rate in JUMP_RATES) else (False,)):
                    res = case_result(out / case_name(a, m, rate, jump))
                    if res is None:
                        continue
                    yp = res["yield"]
                    row = {"alpha": a, "mu": m, "rate": rate, "start": "jump" if jump else "ramp",
                           "shear_steps": res["steps"], "gamma_star": yp.gamma if yp else None,
                           "sigma_xy_star_over_E": yp.sxy if yp else None,
                           "sigma_yy_star_over_E": yp.syy if yp else None,
                           "drop_over_noise": yp.drop_over_noise if yp else None}
                    block.append(row)
                    if rate == PAPER_RATE and not jump:
                        ref = row
            for row in block:
                r, s = (ref or {}).get("sigma_xy_star_over_E"), row["sigma_xy_star_over_E"]
                row["err_vs_paper_rate"] = (s - r) / abs(r) if (r and s is not None) else None
            rows += block
    if csv_path:
        cols = list(rows[0]) if rows else []
        with open(csv_path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=cols)
            w.writeheader()
            w.writerows(rows)
    return rows


def figures(out, dest):
    """rate_convergence.png (sigma*_xy/E against rate, per mu and alpha) and start_mu0.png (sigma_xy(gamma) at
    mu = 0, alpha = 0.93, ramped and jump starts at the fastest and the paper's rate). Returns the paths."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out, dest = Path(out), Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    rows = table(out)
    fig, axes = plt.subplots(1, len(MUS), figsize=(4.2 * len(MUS), 3.6), constrained_layout=True)
    for ax, m in zip(axes, MUS):
        for a in ALPHAS:
            for start, style in (("ramp", "o-"), ("jump", "x--")):
                pts = sorted((r["rate"], r["sigma_xy_star_over_E"]) for r in rows if r["alpha"] == a and
                             r["mu"] == m and r["start"] == start and r["sigma_xy_star_over_E"] is not None)
                if pts:
                    ax.plot(*zip(*pts), style, ms=4, label=f"α = {a}" + (" (jump)" if start == "jump" else ""))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("shear rate [1/s]")
        ax.set_title(f"μ = {m:g}")
    axes[0].set_ylabel("σ*_xy / E (first drop)")
    axes[0].legend(fontsize=6)
    paths = [dest / "rate_convergence.png"]
    fig.savefig(paths[0], dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6.5, 3.6), constrained_layout=True)
    for rate in (RATES[0], PAPER_RATE):
        for jump in (False, True):
            cdir = out / case_name(0.93, 0.0, rate, jump)
            if read_done(cdir) is None:
                continue
            srs = read_series(cdir / "shear.csv")
            ax.plot(srs["gamma"], wall_mean(srs)[0], lw=0.8,
                    label=f"rate {rate:g}/s, " + ("velocity jump" if jump else "smooth ramp"))
    for k in range(1, int(JUMP_STRAIN_CAP / PEIERLS) + 1):
        ax.axvline(k * PEIERLS, color="0.85", lw=0.5, zorder=0)
    ax.set_xlim(0, JUMP_STRAIN_CAP)
    ax.set_xlabel("γ (grey: Peierls periods)")
    ax.set_ylabel("σ_xy / E")
    ax.set_title("α = 0.93, μ = 0: how the shear starts")
    ax.legend(fontsize=7)
    paths.append(dest / "start_mu0.png")
    fig.savefig(paths[1], dpi=110)
    plt.close(fig)
    return paths


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis.rate_study", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run the study (resumable)")
    r.add_argument("--out", default="runs/small_mu")
    r.add_argument("--np", type=int, default=2)
    r.add_argument("--partitions", type=int, default=2)
    r.add_argument("--rates", type=float, nargs="+", help="shear only at these of the study's rates "
                   "(the relaxing first rate always runs)")
    r.add_argument("--no-jump", action="store_true", help="leave out the velocity-jump starts")
    t = sub.add_parser("table", help="print (and optionally write) the rate table")
    t.add_argument("--out", default="runs/small_mu")
    t.add_argument("--csv")
    f = sub.add_parser("figures", help="rate_convergence.png and start_mu0.png")
    f.add_argument("--out", default="runs/small_mu")
    f.add_argument("--dir", default="docs/images/reproduction")
    args = ap.parse_args(argv)
    if args.cmd == "figures":
        for p in figures(args.out, args.dir):
            print(p)
        return 0
    if args.cmd == "run":
        first, rest = study_cases(args.out)
        if args.rates:
            rest = [c for c in rest if float(c["variables"]["rate"]) in args.rates]
        if args.no_jump:
            rest = [c for c in rest if not c["name"].endswith("_jump")]
        for batch in (first, rest):
            res = run_cases(batch, nprocs=args.np, partitions=args.partitions)
            if res["failed"]:
                print(f"rate_study: failed cases: {res['failed']}", file=sys.stderr)
                return 1
        return 0
    for row in table(args.out, args.csv):
        print(",".join("" if v is None else (f"{v:.6g}" if isinstance(v, float) else str(v)) for v in row.values()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
