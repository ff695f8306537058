"""Figures of the studies (analysis.studies): the glide study's core tracks and the rate study's convergence.

    plot_tracks(rows, path)          glide study: core displacement and wall stress against Peierls periods
    rate_figures(out, dest)          rate study: rate_convergence.png and start_mu0.png
"""
import io
from pathlib import Path

import numpy as np

from ..io.series import read_series, wall_mean
from ..measures.glide import peierls_strain
from ..run.cases import read_done
from ..studies.rate import ALPHAS, JUMP_STRAIN_CAP, MUS, PAPER_RATE, PEIERLS, RATES, case_name, table
from .style import plt


def plot_tracks(rows, path):
    """The measured cases' core displacement (sites) and wall sigma_xy/E against Peierls periods since the drop."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for r in rows:
        series = read_series(Path(r["dir"]) / "shear.csv")
        g, x = np.asarray(series["gamma"], float), np.asarray(series["core_x"], float)
        i0 = int(np.argmin(np.abs(g - r["gamma_star"])))
        periods = (g[i0:] - g[i0]) / peierls_strain(r["Nx"], r["Ny"])
        sites = (x[i0:] - x[i0]) / r["b"]
        label = f"α = {r['alpha']:g}, μ = {r['mu']:g}"
        top.plot(periods, sites, lw=1, label=label)
        bottom.plot(periods, wall_mean(series)[0][i0:], lw=1, label=label)
    top.set_ylabel("core displacement [sites]")
    bottom.set_ylabel("σ_xy / E (wall mean)")
    bottom.set_xlabel("Peierls periods since the first drop")
    top.legend(fontsize=8)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    Path(path).write_bytes(buf.getvalue())


def rate_figures(out, dest, alphas=ALPHAS, mus=MUS, rates=RATES):
    """rate_convergence.png (sigma*_xy/E against rate, per mu and alpha) and start_mu0.png (sigma_xy(gamma) at
    mu = 0, alpha = 0.93, ramped and jump starts at the fastest and the paper's rate). Returns the paths."""
    out, dest = Path(out), Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    rows = table(out, alphas=alphas, mus=mus, rates=rates)
    fig, axes = plt.subplots(1, len(mus), figsize=(4.2 * len(mus), 3.6), constrained_layout=True, squeeze=False)
    axes = axes[0]
    for ax, m in zip(axes, mus):
        for a in alphas:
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
