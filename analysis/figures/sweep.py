"""Figures of a sweep (PNG), the paper's Figs. 2b, 3a-b and 4a-c from OUT/results.csv and the cases' series.

    fig2b_zbar.png       Zbar vs gamma, one panel per alpha, one curve per mu (paper Fig. 2b)
    fig3_alpha0.93.png   sigma_xy/E (a) and sigma_yy/E (b) vs gamma for the mu of alpha = 0.93 (or the alpha
                         closest to it), the first drops (yield points) marked by vertical lines (Fig. 3)
    fig4_yield.png       sigma*_xy/E (a), sigma*_yy/E (b) and sigma*_xy/sigma*_yy (c) vs mu, one curve per
                         alpha, open symbols for breakage cases, the line ratio = mu in (c) (Fig. 4)
    muc_vs_alpha.png     mu_c(alpha): the bracket of every muc_a*.json (bisection) as error bars, and the
                         bracket the grid itself gives
Used by `python3 -m analysis sweep figures --out OUT`.
"""
import json
from pathlib import Path

import numpy as np

from ..io.series import read_series, wall_mean
from ..measures.coordination import zbar_trace
from ..results.sweep import aggregate, muc_from_grid, read_results
from .style import plt


def _rows(out, csv_path=None):
    path = Path(csv_path) if csv_path else Path(out) / "results.csv"
    if not path.exists():
        path, _ = aggregate(out, path)
    return [r for r in read_results(path)]


def _series(out, row):
    p = Path(out) / row["case"] / "shear.csv"
    return read_series(p) if p.exists() else None


def _trace(out, row):
    cdir = Path(out) / row["case"]
    try:
        t = json.loads((cdir / "summary.json").read_text())["sweep"]["zbar_trace"]
        return np.asarray(t["gamma"], float), np.asarray(t["Zbar"], float), np.asarray(t["source"], int)
    except (OSError, ValueError, KeyError, TypeError):
        return zbar_trace(cdir)


def _mu_colours(mus):
    cmap = plt.get_cmap("viridis")
    mus = sorted(set(mus))
    return {m: cmap(i / max(1, len(mus) - 1)) for i, m in enumerate(mus)}


def _alpha_colours(alphas):
    cmap = plt.get_cmap("plasma")
    alphas = sorted(set(alphas))
    return {a: cmap(0.85 * i / max(1, len(alphas) - 1)) for i, a in enumerate(alphas)}


def plot_fig2b(out, rows, png):
    rows = [r for r in rows if r.get("dislocation", "yes") == "yes"]
    alphas = sorted({r["alpha"] for r in rows})
    if not alphas:
        return None
    colours = _mu_colours([r["mu"] for r in rows])
    n = len(alphas)
    fig, axes = plt.subplots(1, n, figsize=(3.2 * n, 3.6), sharey=True, squeeze=False, constrained_layout=True)
    for ax, a in zip(axes[0], alphas):
        for r in sorted((r for r in rows if r["alpha"] == a), key=lambda r: r["mu"]):
            # the classifier's trace: trusted series rows + Z recounted from the dumps (cached in summary.json)
            g, z, src = _trace(out, r)
            if not len(g):
                continue
            ls = "-" if r["class"] == "glide" else ("--" if r["class"] == "breakage" else ":")
            ax.plot(g, z, ls, lw=1.2, color=colours[r["mu"]], label=f"μ={r['mu']:g}")
            ax.plot(g[src == 1], z[src == 1], ".", ms=3, color=colours[r["mu"]])
        ax.axhline(6.0, color="0.5", lw=0.7, ls=":")
        ax.axvline(0.13, color="0.7", lw=0.7)
        ax.set_title(f"α = {a:g}")
        ax.set_xlabel(r"shear strain $\gamma$")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(r"bulk mean coordination $\bar Z$")
    axes[0][-1].legend(fontsize=6, loc="lower left", ncol=2, title="solid glide, dashed breakage", title_fontsize=6)
    fig.suptitle(r"Fig. 2b equivalent: $\bar Z(\gamma)$ (dots: recounted from snapshots; grey line: $\gamma$ = 0.13)")
    fig.savefig(png, dpi=130)
    plt.close(fig)
    return png


def plot_fig3(out, rows, png, alpha=0.93):
    rows = [r for r in rows if r.get("dislocation", "yes") == "yes"]
    alphas = sorted({r["alpha"] for r in rows})
    if not alphas:
        return None
    a = min(alphas, key=lambda x: abs(x - alpha))
    sel = sorted((r for r in rows if r["alpha"] == a), key=lambda r: r["mu"])
    colours = _mu_colours([r["mu"] for r in sel])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for r in sel:
        s = _series(out, r)
        if s is None or not len(s):
            continue
        sxy, syy = wall_mean(s)
        c = colours[r["mu"]]
        axes[0].plot(s["gamma"], sxy, lw=1.2, color=c, label=f"μ={r['mu']:g} ({r['class']})")
        axes[1].plot(s["gamma"], syy, lw=1.2, color=c, label=f"μ={r['mu']:g}")
        if r.get("gamma_star") is not None:
            for ax in axes:
                ax.axvline(r["gamma_star"], color=c, lw=0.8, ls="--")
            axes[0].plot([r["gamma_star"]], [r["sigma_xy_star_over_E"]], "o", mfc="none", mec=c)
            axes[1].plot([r["gamma_star"]], [r["sigma_yy_star_over_E"]], "o", mfc="none", mec=c)
    axes[0].set_ylabel(r"$\sigma_{xy}/E$")
    axes[1].set_ylabel(r"$\sigma_{yy}/E$")
    for ax, lab in zip(axes, "ab"):
        ax.set_xlabel(r"shear strain $\gamma$")
        ax.grid(alpha=0.3)
        ax.set_title(f"({lab}) α = {a:g}; dashed lines: first drops (yield)")
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    axes[0].legend(fontsize=7)
    fig.savefig(png, dpi=130)
    plt.close(fig)
    return png


def plot_fig4(out, rows, png):
    noyield = [r for r in rows if r.get("dislocation", "yes") == "yes" and r.get("sigma_xy_star_over_E") is None
               and r.get("sigma_xy_max_over_E") is not None]
    rows = [r for r in rows if r.get("dislocation", "yes") == "yes" and r.get("sigma_xy_star_over_E") is not None]
    alphas = sorted({r["alpha"] for r in rows})
    if not alphas:
        return None
    colours = _alpha_colours(alphas)
    mus_pos = [r["mu"] for r in rows if r["mu"] > 0]
    mu_floor = (min(mus_pos) / 3.0) if mus_pos else 1e-4
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4), constrained_layout=True)
    keys = [("sigma_xy_star_over_E", r"$\sigma^*_{xy}/E$"), ("sigma_yy_star_over_E", r"$\sigma^*_{yy}/E$"),
            ("ratio", r"$\sigma^*_{xy}/\sigma^*_{yy}$")]
    for ax, (key, label) in zip(axes, keys):
        for a in alphas:
            sel = sorted((r for r in rows if r["alpha"] == a), key=lambda r: r["mu"])
            x = np.array([r["mu"] if r["mu"] > 0 else mu_floor for r in sel])
            y = np.array([r[key] if r[key] is not None else np.nan for r in sel], float)
            ax.plot(x, y, "-", color=colours[a], lw=1.0, label=f"α={a:g}")
            glide = np.array([r["class"] == "glide" for r in sel])
            ax.plot(x[glide], y[glide], "o", color=colours[a], ms=5)
            ax.plot(x[~glide], y[~glide], "s", mfc="none", mec=colours[a], ms=6)
            if key == "sigma_xy_star_over_E":
                ny = [r for r in noyield if r["alpha"] == a]
                ax.plot([r["mu"] if r["mu"] > 0 else mu_floor for r in ny], [r["sigma_xy_max_over_E"] for r in ny],
                        "x", color=colours[a], ms=7)
        ax.set_xscale("log")
        ax.set_yscale("log" if key != "sigma_yy_star_over_E" else "linear")
        ax.set_xlabel(rf"friction $\mu$ ($\mu$ = 0 plotted at {mu_floor:.2g})")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, which="both")
    xs = np.logspace(np.log10(mu_floor), 0, 50)
    axes[2].plot(xs, xs, "k:", lw=1.0, label=r"$\sigma^*_{xy}/\sigma^*_{yy} = \mu$")
    axes[0].set_title("(a) yield stress (x: no first drop, largest $\\sigma_{xy}/E$ shown)")
    axes[1].set_title("(b) normal stress at yield")
    axes[2].set_title("(c) ratio; filled: glide, open: breakage / no-yield")
    axes[2].legend(fontsize=7)
    fig.savefig(png, dpi=130)
    plt.close(fig)
    return png


def plot_muc(out, rows=None, png=None):
    """mu_c(alpha) from the muc_a*.json files of out (bisection) and from the grid (results.csv)."""
    out = Path(out)
    png = Path(png) if png else out / "figures" / "muc_vs_alpha.png"
    png.parent.mkdir(parents=True, exist_ok=True)
    if rows is None:
        rows = _rows(out) if (out / "results.csv").exists() else []
    fig, ax = plt.subplots(figsize=(5.5, 4.2), constrained_layout=True)
    have = False
    bis = []
    for f in sorted(out.glob("muc_a*.json")):
        r = json.loads(f.read_text())
        if r.get("status") == "bracketed":
            bis.append((r["alpha"], r["lo"], r["hi"]))
    if bis:
        a, lo, hi = map(np.array, zip(*bis))
        ax.errorbar(a, 0.5 * (lo + hi), yerr=0.5 * (hi - lo), fmt="o", color="tab:red", capsize=4,
                    label="bisection: bracket midpoint ± half width")
        have = True
    grid = muc_from_grid(rows)
    ga, glo, ghi = [], [], []
    for a, (lo, hi) in grid.items():
        if lo is not None and hi is not None:
            ga.append(a); glo.append(lo); ghi.append(hi)
    if ga:
        ga, glo, ghi = map(np.array, (ga, glo, ghi))
        ax.vlines(ga + 0.001, glo, ghi, color="tab:blue", lw=4, alpha=0.5, label="grid bracket (last intact, first breakage)")
        have = True
    ax.set_xlabel(r"lattice parameter $\alpha$")
    ax.set_ylabel(r"critical friction $\mu_c$")
    ax.grid(alpha=0.3)
    if have:
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, "no bracketed mu_c yet", transform=ax.transAxes, ha="center")
    ax.set_title(r"$\mu_c(\alpha)$: glide below, breakage above")
    fig.savefig(png, dpi=130)
    plt.close(fig)
    return png


def plot_no_yield(out, rows, png):
    """sigma_xy/E against gamma for every dislocated case without a first drop (None when there is none), so that
    each 'no yield' can be judged from its curve."""
    rows = [r for r in rows if r.get("dislocation", "yes") == "yes" and r.get("sigma_xy_star_over_E") is None]
    if not rows:
        return None
    n = len(rows)
    fig, axes = plt.subplots(n, 1, figsize=(7, 1.9 * n), squeeze=False, constrained_layout=True)
    for ax, r in zip(axes[:, 0], rows):
        s = _series(out, r)
        if s is not None:
            ax.plot(s["gamma"], wall_mean(s)[0], lw=0.8)
        ax.set_title(f"{r['case']}: no drop above the threshold", fontsize=8)
        ax.set_ylabel(r"$\sigma_{xy}/E$", fontsize=8)
    axes[-1, 0].set_xlabel(r"$\gamma$")
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def missing_cases(out, rows):
    """The cases of rows without a directory under out: the figures drawn from the series need every one."""
    return [r["case"] for r in rows if not (Path(out) / r["case"]).is_dir()]


def make_all(out, csv_path=None, warn=print):
    """Every figure of the sweep in out/figures; the ones drawn from the cases' series (Figs. 2b, 3, no_yield)
    only where every case of the CSV has its directory in out (Fig. 4 and mu_c need the CSV alone)."""
    out = Path(out)
    rows = _rows(out, csv_path)
    fdir = out / "figures"
    fdir.mkdir(parents=True, exist_ok=True)
    missing = missing_cases(out, rows)
    written = [plot_fig4(out, rows, fdir / "fig4_yield.png"), plot_muc(out, rows, fdir / "muc_vs_alpha.png")]
    if missing:
        warn(f"figures: {len(missing)} of the CSV's {len(rows)} cases have no directory in {out} (the first: "
             f"{missing[0]}); fig2b_zbar.png, fig3_alpha0.93.png and no_yield.png are drawn from the cases' "
             "series and were not drawn")
    else:
        written += [plot_fig2b(out, rows, fdir / "fig2b_zbar.png"),
                    plot_fig3(out, rows, fdir / "fig3_alpha0.93.png"),
                    plot_no_yield(out, rows, fdir / "no_yield.png")]
    return [p for p in written if p is not None]
