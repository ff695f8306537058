"""Rate convergence of the first yield at the paper's size: small mu (issue #11, docs/reproduction.md) and, with
--mus >= 0.03, the glide and breakage regime (issue #15, docs/accuracy-vs-cost.md).

For every alpha and mu of the study, one crystal is relaxed once (inputs/in.fast.lmp, relaxation until
converged) and sheared at the fastest rate; every slower rate, and the velocity-jump start, shears that same
relaxed crystal again (-var resume relaxed -var restart_file .../relaxed.restart), so the rates differ only in
the shear. Every series is sampled peierls_samples times per Peierls period of strain (inputs/in.fast.lmp).

    /usr/bin/python3 -m analysis rate-study run   --out runs/small_mu [--np 2 --partitions 2]
    /usr/bin/python3 -m analysis rate-study table --out runs/small_mu [--csv docs/.../small_mu.csv]
    /usr/bin/python3 -m analysis rate-study figures --out runs/small_mu [--dir docs/images/reproduction]
    /usr/bin/python3 -m analysis rate-study run --out runs/rate_ladder --alphas 0.93 0.97 --mus 0.1 0.5 \
        --rates 0.353 0.212 0.141 0.0706 0.02      (any command takes --alphas, --mus, --rates)
    /usr/bin/python3 -m analysis rate-study stepping --out runs/rate_ladder --alphas 0.93 0.97 --mus 0.1 0.5 \
        --fast 0.353 --slow 0.02 --kappa 0.7 [--run]

`stepping` measures rate stepping (inputs/include/approach.lmp) against the ladder: each case shears the relaxed
crystal of the fast case at --fast up to kappa times the fast case's first-drop strain, then at --slow until
its own first drop; its yield is compared with the plain --slow case's.

At mu < 0.03 (STRAIN_CAP) a case stops post_yield 5e-4 after the first drop, capped at its strain; at
mu >= 0.03 it shears to the classifier's reference strain (the presets' CLASS_SHEAR), so that its class is
measured too. Errors are against the paper's rate where the block has it, else against its slowest rate.

Case names: a<alpha>_mu<mu>_r<rate>[_jump]. Cases run through the sweep's partition runner, so an
interrupted study resumes where it stopped.
"""
import csv
from pathlib import Path

from ..io.series import read_series, wall_mean
from ..measures.classify import classify_case
from ..measures.glide import peierls_strain
from ..measures.yield_point import find_yield, yield_rule_of_case
from ..run.cases import read_done
from ..run.presets import CLASS_SHEAR, DECK_FAST, fmt_num
from .second_pass import stepped_pass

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
# yield_after in Peierls periods, the deck's unit (earlier versions passed 0.5*PEIERLS here, 8e-9 strain;
# case_result reads each case's own rule from its log)
RULE = dict(shear_stop="yield", yield_drop="0.002", yield_floor="1e-7", yield_after="0.5",
            snap_strain="1")


def shear_limits(mu):
    """Where a case's shear stops: small mu (STRAIN_CAP) soon after its first drop; mu >= 0.03 at the
    classifier's reference strain."""
    if mu in STRAIN_CAP:
        return dict(post_yield="5e-4", strain=fmt_num(STRAIN_CAP[mu]))
    return {k: fmt_num(v) if not isinstance(v, str) else v for k, v in CLASS_SHEAR.items()}


def case_name(alpha, mu, rate, jump=False):
    return f"a{fmt_num(alpha)}_mu{fmt_num(mu)}_r{fmt_num(rate)}" + ("_jump" if jump else "")


def study_cases(out, alphas=ALPHAS, mus=MUS, rates=RATES):
    """(relax cases, shear-only cases) as sweep case dicts (analysis.run.presets.make_case); the fastest rate relaxes."""
    out = Path(out).resolve()
    rates = sorted(rates, reverse=True)
    first, rest = [], []
    for a in alphas:
        for m in mus:
            base = dict(RULE, alpha=fmt_num(a), mu=fmt_num(m), **shear_limits(m))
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
                                            "after": float(RULE["yield_after"]) * PEIERLS}
    yp = find_yield(s["gamma"], sxy, syy, **rule)
    return {"steps": done.get("shear_steps"), "samples": len(s), "yield": yp, "rule": rule,
            "max_sxy": float(sxy.max()) if len(sxy) else float("nan"),
            "class": classify_case(case_dir, yp is not None, yp.index if yp else None)["class"]}


def table(out, csv_path=None, alphas=ALPHAS, mus=MUS, rates=RATES):
    """Rows (alpha, mu, rate, start, gamma*, sigma*_xy/E, sigma*_yy/E, drop/noise, class, reference rate, err
    vs the reference: the paper's rate where run, else the block's slowest rate)."""
    out = Path(out)
    rows = []
    for a in alphas:
        for m in mus:
            block = []
            for rate in sorted(rates, reverse=True):
                for jump in ((False, True) if (m == 0.0 and rate in JUMP_RATES) else (False,)):
                    res = case_result(out / case_name(a, m, rate, jump))
                    if res is None:
                        continue
                    yp = res["yield"]
                    row = {"alpha": a, "mu": m, "rate": rate, "start": "jump" if jump else "ramp",
                           "shear_steps": res["steps"], "gamma_star": yp.gamma if yp else None,
                           "sigma_xy_star_over_E": yp.sxy if yp else None,
                           "sigma_yy_star_over_E": yp.syy if yp else None,
                           "drop_over_noise": yp.drop_over_noise if yp else None, "class": res["class"]}
                    block.append(row)
            ramped = [row for row in block if row["start"] == "ramp"]
            ref = min(ramped, key=lambda row: row["rate"]) if ramped else {}
            for row in block:
                r, s = ref.get("sigma_xy_star_over_E"), row["sigma_xy_star_over_E"]
                row["ref_rate"] = ref.get("rate")
                row["err_vs_ref"] = (s - r) / abs(r) if (r and s is not None) else None
            rows += block
    if csv_path:
        cols = list(rows[0]) if rows else []
        with open(csv_path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=cols)
            w.writeheader()
            w.writerows(rows)
    return rows


def stepping_name(alpha, mu, slow, fast, kappa, settle=0.0):
    return f"{case_name(alpha, mu, slow)}_from{fmt_num(fast)}_k{fmt_num(kappa)}" + (f"_s{fmt_num(settle)}" if settle else "")


def stepping_cases(out, alphas, mus, fast, slow, kappa, settle=0.0):
    """Rate-stepped shears of the fast cases' relaxed crystals (their fast first drop sets the approach)."""
    out = Path(out).resolve()
    cases = []
    for a in alphas:
        for m in mus:
            res = case_result(out / case_name(a, m, fast))
            if res is None or res["yield"] is None:
                raise SystemExit(f"rate_study stepping: {case_name(a, m, fast)} has no finished first drop")
            name = stepping_name(a, m, slow, fast, kappa, settle)
            v = dict(RULE, alpha=fmt_num(a), mu=fmt_num(m),
                     **stepped_pass(fast, res["yield"].gamma, slow, kappa,
                                    out / case_name(a, m, fast) / "relaxed.restart", settle=settle))
            cases.append({"name": name, "dir": str(out / name), "deck": str(DECK_FAST), "preset": "rate_study",
                          "variables": v})
    return cases


def stepping_table(out, alphas, mus, fast, slow, kappa, settle=0.0):
    """Rows: the plain slow case's and the stepped case's sigma*_xy, gamma* and shear steps to the first drop."""
    out = Path(out)
    rows = []
    for a in alphas:
        for m in mus:
            plain = case_result(out / case_name(a, m, slow))
            stepped = case_result(out / stepping_name(a, m, slow, fast, kappa, settle))
            if plain is None or stepped is None or plain["yield"] is None or stepped["yield"] is None:
                continue
            p, q = plain["yield"], stepped["yield"]
            steps = {}
            for key, cdir in (("plain", case_name(a, m, slow)), ("stepped", stepping_name(a, m, slow, fast, kappa, settle))):
                srs = read_series(out / cdir / "shear.csv")
                steps[key] = int(srs["step"][srs["gamma"] <= (p if key == "plain" else q).gamma][-1])
            rows.append({"alpha": a, "mu": m, "fast": fast, "slow": slow, "kappa": kappa, "settle": settle,
                         "sigma_xy_star_slow": p.sxy, "sigma_xy_star_stepped": q.sxy, "err": (q.sxy - p.sxy) / p.sxy,
                         "gamma_star_slow": p.gamma, "gamma_star_stepped": q.gamma,
                         "steps_to_yield_slow": steps["plain"], "steps_to_yield_stepped": steps["stepped"]})
    return rows


