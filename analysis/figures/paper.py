"""Figures in the paper's style from case directories: Fig. 1b, Fig. 2a and Fig. S1.

    fig1b   the relaxed core for each alpha: relaxed.dump of one case per alpha (the one with mu nearest
            --mu), discs to scale coloured by contacts (6 yellow, fewer red, walls grey), ⊥ at the core
    fig2a   alpha x mu grid of shear.dump snapshots at gamma ~ --gamma (0.13, the paper's): the frame
            nearest that strain; a run that stopped earlier gives its last frame, and the panel says which
            gamma it shows
    figS1   sigma_yy/E (mean of the two walls) during relaxation against time, one line per alpha
            (relax.csv, mu nearest --mu)

CLI:  /usr/bin/python3 -m analysis figures {fig1b,fig2a,figS1,all} PATH... [--out DIR] [--gamma G]
          [--mu M] [--window W] [--dpi D]
PATH: a sweep output directory (case directories named like a0.93_mu0.1, analysis.run.presets.case_name) or
case directories themselves. Writes fig1b.png, fig2a.png, figS1.png into --out (default: the first PATH if it
is a sweep directory, else the parent of the first case) and prints {figure: path} as JSON.
"""
import json
import re
from pathlib import Path

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..io.dump import frame_steps, iter_dump_steps, last_frame
from ..io.params import case_parameters
from ..io.series import gamma_at_step, read_series, wall_mean
from ..measures.core import find_core
from ..measures.defects import find_defects
from .discs import COLOURS, MM, DiscArtist, draw_defects
from .style import plt

NAME_RE = re.compile(r"^a(?P<alpha>[0-9.eE+-]+)_mu(?P<mu>[0-9.eE+-]+)$")


class FigureError(RuntimeError):
    """No usable case for a figure."""


# ---- cases ---------------------------------------------------------------------------------------------

def case_params(case_dir):
    """(alpha, mu) of a case directory from case.json (sweeps), its name (a<alpha>_mu<mu>) or its parameters
    (analysis.io.params.case_parameters); None if none gives them, or for a control crystal (_nodisl)."""
    case_dir = Path(case_dir)
    cj = case_dir / "case.json"
    if cj.exists():
        try:
            v = json.loads(cj.read_text()).get("variables", {})
            if v.get("dislocation", "yes") != "yes":
                return None
            return float(v["alpha"]), float(v["mu"])
        except (ValueError, KeyError, TypeError):
            pass
    m = NAME_RE.match(case_dir.name)
    if m:
        try:
            return float(m["alpha"]), float(m["mu"])
        except ValueError:
            return None
    p = case_parameters(case_dir)
    if p.get("dislocation", "yes") != "yes" or "alpha" not in p or "mu" not in p:
        return None
    return float(p["alpha"]), float(p["mu"])


def _is_case(path):
    return any((path / f).exists() for f in ("relaxed.dump", "shear.dump", "relax.csv", "shear.csv"))


def find_cases(paths):
    """[{'alpha', 'mu', 'dir'}] from sweep directories and/or case directories, sorted by (alpha, mu)."""
    found = {}
    for p in map(Path, paths):
        if not p.is_dir():
            raise FigureError(f"{p} is not a directory")
        candidates = [p] if _is_case(p) else sorted(q for q in p.iterdir() if q.is_dir() and _is_case(q))
        for q in candidates:
            params = case_params(q)
            if params is not None:
                found[params] = q
    return [{"alpha": a, "mu": m, "dir": d} for (a, m), d in sorted(found.items())]


def one_per_alpha(cases, mu):
    """For each alpha the case whose mu is nearest `mu` (ties: the smaller mu)."""
    best = {}
    for c in cases:
        key = (abs(c["mu"] - mu), c["mu"])
        if c["alpha"] not in best or key < best[c["alpha"]][0]:
            best[c["alpha"]] = (key, c)
    return [best[a][1] for a in sorted(best)]


# ---- frames --------------------------------------------------------------------------------------------

def frame_near_strain(case_dir, gamma):
    """(frame, gamma of that frame, reached) for the shear.dump frame nearest `gamma` (strain from the
    step -> gamma map of shear.csv); reached is False when the run ended before gamma (then: the last
    frame). Only the chosen frame is parsed."""
    case_dir = Path(case_dir)
    series = read_series(case_dir / "shear.csv")
    steps = frame_steps(case_dir / "shear.dump")
    if not steps:
        raise FigureError(f"{case_dir}/shear.dump has no complete frame")
    gammas = np.array([gamma_at_step(s, series) for s in steps], dtype=float)
    if np.all(np.isnan(gammas)):
        raise FigureError(f"{case_dir}/shear.csv has too few rows to map steps to strain")
    k = int(np.nanargmin(np.abs(gammas - gamma)))
    frame = next(iter_dump_steps(case_dir / "shear.dump", [steps[k]]))    # a step written twice: its last
    spacing = np.nanmax(np.diff(gammas)) if len(gammas) > 1 else 0.0
    reached = bool(np.nanmax(gammas) >= gamma - 0.5 * max(spacing, 1e-12))
    return frame, float(gammas[k]), reached


def _window(ax, core, frame, window):
    """Zoom to `window` lattice spacings of x centred on the core (whole box without a core)."""
    if not window or core is None:
        return
    half = 0.5 * window * core.spacing * MM
    ax.set_xlim(core.x * MM - half, core.x * MM + half)


def _legend_handles(core_label=True):
    h = [Patch(fc=COLOURS["six"], ec="k", lw=0.4, label="6 contacts"),
         Patch(fc=COLOURS["fewer"], ec="k", lw=0.4, label="< 6 contacts"),
         Patch(fc=COLOURS["wall"], ec="k", lw=0.4, label="wall particles")]
    if core_label:
        h.append(Line2D([], [], ls="none", marker=r"$\perp$", ms=12, color="k", label="dislocation (Delaunay)"))
        h.append(Line2D([], [], ls="none", marker="o", mfc="none", mec="k", ms=8, label="point defect"))
        h.append(Patch(fc="none", ec="k", ls="--", lw=0.8, label="disordered cluster"))
    return h


def _panel(ax, frame, title, window=None, edge_width=0.2, fontsize=12):
    """Discs coloured by contacts, and the defects of analysis.measures.defects drawn on them (⊥ per dislocation);
    returns the contact-based core (analysis.measures.core) that the zoom centres on."""
    DiscArtist(ax, frame, edge_width=edge_width)
    core = find_core(frame) if "c_coord" in frame["columns"] else None
    draw_defects(ax, find_defects(frame), fontsize=fontsize)
    _window(ax, core, frame, window)
    ax.set_title(title, fontsize=8)
    ax.tick_params(labelsize=7)
    return core


# ---- figures -------------------------------------------------------------------------------------------

def plot_fig1b(cases, png, mu=0.1, window=None, dpi=150, width_in=7.0):
    """One panel per alpha: the relaxed crystal (relaxed.dump) of the case with mu nearest `mu`.
    Returns [{'alpha', 'mu', 'dir', 'core_x', 'core_width', 'core_n'}] of the panels drawn."""
    chosen = [c for c in one_per_alpha(cases, mu) if (c["dir"] / "relaxed.dump").exists()]
    if not chosen:
        raise FigureError("fig1b: no case with relaxed.dump")
    frames = [last_frame(c["dir"] / "relaxed.dump") for c in chosen]
    box = frames[0]["box"]
    length, height = box[0, 1] - box[0, 0], box[1, 1] - box[1, 0]
    shown = length
    if window:
        nbottom = max(1, int(np.sum(frames[0]["columns"]["type"] == 2)))
        shown = min(length, window * length / nbottom)
    ratio = height / shown                  # panel height / width of the crystal drawn
    panel_h = width_in * 0.86 * ratio + 0.35
    fig, axes = plt.subplots(len(chosen), 1, figsize=(width_in, panel_h * len(chosen) + 0.5), squeeze=False)
    info = []
    for ax, c, frame in zip(axes[:, 0], chosen, frames):
        core = _panel(ax, frame, rf"$\alpha$ = {c['alpha']:g}   ($\mu$ = {c['mu']:g}, after relaxation)",
                      window=window)
        if core is not None:
            ax.set_title(ax.get_title() + f"   core width {core.width * MM:.1f} mm, {core.n_defects} red",
                         fontsize=8)
        ax.set_ylabel("y (mm)", fontsize=7)
        info.append({"alpha": c["alpha"], "mu": c["mu"], "dir": str(c["dir"]),
                     "core_x": None if core is None else core.x,
                     "core_width": None if core is None else core.width,
                     "core_n": 0 if core is None else core.n_defects})
    axes[-1, 0].set_xlabel("x (mm)", fontsize=7)
    height = fig.get_size_inches()[1]
    fig.legend(handles=_legend_handles(), loc="lower center", ncol=4, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.3 / height, 1, 1 - 0.1 / height))
    fig.savefig(png, dpi=dpi)
    plt.close(fig)
    return info


def plot_fig2a(cases, png, gamma=0.13, window=None, dpi=150, panel_w=3.2):
    """Rows: alpha (increasing downwards); columns: mu (increasing to the right); each panel the shear.dump
    frame nearest `gamma`. Returns [{'alpha', 'mu', 'gamma', 'reached', 'step'}] of the panels drawn."""
    cases = [c for c in cases if (c["dir"] / "shear.dump").exists() and (c["dir"] / "shear.csv").exists()]
    if not cases:
        raise FigureError("fig2a: no case with shear.dump and shear.csv")
    alphas = sorted({c["alpha"] for c in cases})
    mus = sorted({c["mu"] for c in cases})
    picked = {(c["alpha"], c["mu"]): frame_near_strain(c["dir"], gamma) for c in cases}
    box = next(iter(picked.values()))[0]["box"]
    ratio = (box[1, 1] - box[1, 0]) / (box[0, 1] - box[0, 0])
    fig, axes = plt.subplots(len(alphas), len(mus), squeeze=False,
                             figsize=(panel_w * len(mus), (panel_w * ratio + 0.45) * len(alphas) + 0.6))
    info = []
    for i, a in enumerate(alphas):
        for j, m in enumerate(mus):
            ax = axes[i, j]
            if (a, m) not in picked:
                ax.axis("off")
                continue
            frame, g, reached = picked[(a, m)]
            note = "" if reached else " (run ended)"
            _panel(ax, frame, rf"$\alpha$ = {a:g}, $\mu$ = {m:g}, $\gamma$ = {g:.3f}{note}", window=window,
                   edge_width=0.1, fontsize=9)
            ax.set_xticks([])
            ax.set_yticks([])
            info.append({"alpha": a, "mu": m, "gamma": g, "reached": reached, "step": frame["timestep"]})
    fig.suptitle(rf"structures at $\gamma \simeq$ {gamma:g}", fontsize=9)
    height = fig.get_size_inches()[1]
    ncol = 4 if len(mus) > 1 else 2
    fig.legend(handles=_legend_handles(), loc="lower center", ncol=ncol, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, (0.3 if ncol == 4 else 0.5) / height, 1, 1 - 0.25 / height))
    fig.savefig(png, dpi=dpi)
    plt.close(fig)
    return info


def plot_figS1(cases, png, mu=0.1, dpi=150):
    """sigma_yy/E (wall mean) against time during relaxation, one line per alpha (relax.csv of the case
    with mu nearest `mu`). Returns [{'alpha', 'mu', 'final_syy'}]."""
    chosen = [c for c in one_per_alpha(cases, mu) if (c["dir"] / "relax.csv").exists()]
    if not chosen:
        raise FigureError("figS1: no case with relax.csv")
    fig, ax = plt.subplots(figsize=(5.0, 3.6))
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(chosen)))
    info = []
    for c, col in zip(chosen, colours):
        s = read_series(c["dir"] / "relax.csv")
        _, syy = wall_mean(s)
        ax.plot(s["time"], syy, color=col, lw=1.4, label=rf"$\alpha$ = {c['alpha']:g}")
        info.append({"alpha": c["alpha"], "mu": c["mu"], "final_syy": float(syy[-1]) if len(syy) else None})
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(r"normal stress $\sigma_{yy}/E$ (–)")
    ax.set_title(rf"relaxation ($\mu$ = {chosen[0]['mu']:g})", fontsize=9)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=dpi)
    plt.close(fig)
    return info


def make(which, paths, out=None, gamma=0.13, mu=0.1, window=None, dpi=150):
    """Make the figures in `which` ('fig1b', 'fig2a', 'figS1'); returns {name: {'png', 'panels'}}."""
    cases = find_cases(paths)
    if not cases:
        raise FigureError(f"no case directories (a<alpha>_mu<mu> or with case.json) in {list(map(str, paths))}")
    if out is None:
        first = Path(paths[0])
        out = first.parent if _is_case(first) else first
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    done = {}
    for name in which:
        png = out / f"{name}.png"
        if name == "fig1b":
            panels = plot_fig1b(cases, png, mu=mu, window=window, dpi=dpi)
        elif name == "fig2a":
            panels = plot_fig2a(cases, png, gamma=gamma, window=window, dpi=dpi)
        elif name == "figS1":
            panels = plot_figS1(cases, png, mu=mu, dpi=dpi)
        else:
            raise ValueError(f"unknown figure {name}")
        done[name] = {"png": str(png), "panels": panels}
    return done
