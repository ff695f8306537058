"""The paper's claims measured on a sweep's results.csv (docs/reproduction.md).

    /usr/bin/python3 -m analysis claims runs/paper/results.csv [--muc-dir runs/paper]

Prints, per claim, the numbers a verdict rests on (markdown):
  1  mu_c(alpha) from the bisections (muc_a*.json) or the grid's brackets
  3  the constant regime's level per alpha (mean sigma*_xy/E over mu <= 1e-3) and whether it is monotonic in
     alpha; the linear regime's slope d sigma*_xy / d mu per alpha (glide cases, 0.03 <= mu < mu_c)
  4  sigma*_yy/E at mu = 0 per alpha, and its relative change from mu = 0 to the largest glide mu
  5  sigma*_xy/sigma*_yy = slope*mu + offset fitted over the same glide cases
  6  control crystal against the dislocated one at the same (alpha, mu)
"""
import json
from pathlib import Path

import numpy as np

from ..measures.classify import CLASS_BREAK
from .sweep import muc_from_grid

CONSTANT_MU_MAX = 1e-3       # the constant (Peierls) regime: mu <= this
LINEAR_MU_MIN = 0.03         # the linear regime starts here (and ends at mu_c)


def _by_alpha(rows):
    out = {}
    for r in rows:
        if r.get("dislocation", "yes") == "yes" and r.get("sigma_xy_star_over_E") is not None:
            out.setdefault(float(r["alpha"]), []).append(r)
    for v in out.values():
        v.sort(key=lambda r: float(r["mu"]))
    return out


def monotonic(values):
    d = np.diff(np.asarray(values, float))
    return "decreasing" if np.all(d < 0) else "increasing" if np.all(d > 0) else "nonmonotonic"


def muc_table(rows, muc_dir=None):
    grid = muc_from_grid(rows)
    out = {}
    for a, (lo, hi) in grid.items():
        entry = {"grid_lo": lo, "grid_hi": hi}
        path = Path(muc_dir) / f"muc_a{a:g}.json" if muc_dir else None
        if path and path.exists():
            res = json.loads(path.read_text())
            entry.update(lo=res.get("lo"), hi=res.get("hi"), mu_c=res.get("mu_c"), status=res.get("status"))
        out[a] = entry
    return out


def linear_fits(rows, mucs):
    """Per alpha: slope/offset of sigma*_xy/E and of the ratio against mu over glide cases in the linear regime."""
    fits = {}
    for a, rs in _by_alpha(rows).items():
        hi = mucs.get(a, {}).get("lo") or mucs.get(a, {}).get("grid_lo") or 1.0
        sel = [r for r in rs if LINEAR_MU_MIN <= float(r["mu"]) <= hi and r.get("class") != CLASS_BREAK]
        if len(sel) < 2:
            continue
        mu = np.array([float(r["mu"]) for r in sel])
        sxy = np.array([float(r["sigma_xy_star_over_E"]) for r in sel])
        ratio = np.array([float(r["ratio"]) for r in sel])
        s1, s0 = np.polyfit(mu, sxy, 1)
        r1, r0 = np.polyfit(mu, ratio, 1)
        fits[a] = {"n": len(sel), "mu_range": (float(mu.min()), float(mu.max())), "dsxy_dmu": float(s1),
                   "sxy_offset": float(s0), "ratio_slope": float(r1), "ratio_offset": float(r0)}
    return fits


def report(rows, muc_dir=None):
    lines = []
    mucs = muc_table(rows, muc_dir)
    lines.append("claim 1, mu_c(alpha): " + "; ".join(
        f"{a:g}: " + (f"{m['mu_c']:.3f} [{m['lo']:.3f}, {m['hi']:.3f}]" if m.get("mu_c") is not None
                      else f"grid ({m['grid_lo']}, {m['grid_hi']}]") for a, m in sorted(mucs.items())))
    by = _by_alpha(rows)
    const = {a: float(np.mean([float(r["sigma_xy_star_over_E"]) for r in rs if float(r["mu"]) <= CONSTANT_MU_MAX]))
             for a, rs in sorted(by.items()) if any(float(r["mu"]) <= CONSTANT_MU_MAX for r in rs)}
    lines.append("claim 3, constant regime (mean sigma*_xy/E, mu <= 1e-3): " +
                 ", ".join(f"{a:g}: {v:.3g}" for a, v in const.items()) + f" -> {monotonic(list(const.values()))} in alpha")
    fits = linear_fits(rows, mucs)
    lines.append("claim 3, linear regime d sigma*_xy/E / d mu: " +
                 ", ".join(f"{a:g}: {f['dsxy_dmu']:.3g}" for a, f in sorted(fits.items())) +
                 f" -> {monotonic([f['dsxy_dmu'] for _, f in sorted(fits.items())])} in alpha")
    syy0 = {a: float(rs[0]["sigma_yy_star_over_E"]) for a, rs in sorted(by.items()) if float(rs[0]["mu"]) == 0.0}
    lines.append("claim 4, sigma*_yy/E at mu = 0: " + ", ".join(f"{a:g}: {v:.3g}" for a, v in syy0.items()) +
                 f" -> {monotonic(list(syy0.values()))} in alpha")
    for a, rs in sorted(by.items()):
        glide = [r for r in rs if r.get("class") != CLASS_BREAK]
        if len(glide) >= 2:
            lines.append(f"claim 4, alpha {a:g}: sigma*_yy from mu = {float(glide[0]['mu']):g} to "
                         f"{float(glide[-1]['mu']):g} (glide): {float(glide[-1]['sigma_yy_star_over_E']) / float(glide[0]['sigma_yy_star_over_E']) - 1:+.2%}")
    lines.append("claim 5, ratio = slope*mu + offset (glide, 0.03 <= mu <= mu_c): " + "; ".join(
        f"{a:g}: {f['ratio_slope']:.3g} mu + {f['ratio_offset']:.3g} (n = {f['n']})" for a, f in sorted(fits.items())))
    ctrl = [r for r in rows if r.get("dislocation") == "no" and r.get("sigma_xy_star_over_E") is not None]
    for c in ctrl:
        twin = [r for r in rows if r.get("dislocation", "yes") == "yes" and r["alpha"] == c["alpha"] and r["mu"] == c["mu"]]
        if twin and twin[0].get("sigma_xy_star_over_E"):
            lines.append(f"claim 6, alpha {c['alpha']:g} mu {c['mu']:g}: control {float(c['sigma_xy_star_over_E']):.3g} vs "
                         f"dislocated {float(twin[0]['sigma_xy_star_over_E']):.3g} "
                         f"({float(c['sigma_xy_star_over_E']) / float(twin[0]['sigma_xy_star_over_E']):.0f}x)")
    return "\n".join(lines)
