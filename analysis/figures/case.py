"""Pictures of a case (PNG, matplotlib Agg backend).

    plot_series(shear_csv_series, out_png, yield_point=..., peak=...)   sigma_xy/E, sigma_yy/E, Zbar against
                                                              gamma, the first drop and the glide peak marked
    plot_snapshot(frame, out_png, title=...)                  particles as true-radius circles (Fig. 1b/2a
                                                              style): 6 contacts yellow, fewer red, more
                                                              blue, walls grey, the core marked with ⊥

CLI:  /usr/bin/python3 -m analysis plots runs/case [--all-frames]
writes runs/case/series.png, relaxed.png (relaxed.dump) and shear_last.png (last frame of shear.dump);
with --all-frames also shear_step<step>.png for every frame of shear.dump.
"""
from pathlib import Path

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..io.dump import read_dump
from ..io.series import gamma_at_step, read_series, wall_mean
from ..measures.core import find_core
from ..measures.yield_point import case_report, yield_from_series
from .discs import COLOURS, MM, DiscArtist, contact_counts
from .style import plt

def plot_series(series, out_png, yield_point="auto", title=None, peak=None):
    """Three panels against gamma: sigma_xy/E and sigma_yy/E (top wall, bottom wall, mean) and Zbar,
    with the first drop (find_yield on the wall mean) marked. yield_point: 'auto', None or a YieldPoint.
    peak: the glide peak ({'gamma', 'sxy', ...}, yield_point.glide_peak), marked too where given: the headline
    sigma* of a case that glides (docs/analysis.md). Returns the YieldPoint used (or None)."""
    if isinstance(yield_point, str) and yield_point == "auto":
        yield_point = yield_from_series(series) if len(series) else None
    g = np.asarray(series["gamma"], float)
    sxy, syy = wall_mean(series)
    fig, axes = plt.subplots(3, 1, figsize=(7.0, 8.0), sharex=True, constrained_layout=True)
    panels = [(axes[0], "sxy", sxy, r"shear stress $\sigma_{xy}/E$ (–)"),
              (axes[1], "syy", syy, r"normal stress $\sigma_{yy}/E$ (–)")]
    for ax, key, mean, label in panels:
        ax.plot(g, series[f"{key}_top"], lw=0.8, color="tab:blue", alpha=0.6, label="top wall")
        ax.plot(g, series[f"{key}_bot"], lw=0.8, color="tab:orange", alpha=0.6, label="bottom wall")
        ax.plot(g, mean, lw=1.6, color="k", label="mean of walls")
        ax.set_ylabel(label)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
        ax.grid(alpha=0.3)
    axes[2].plot(g, series["Zbar"], lw=1.4, color="tab:green", label=r"bulk mean $\bar Z$")
    axes[2].axhline(6.0, color="0.5", lw=0.8, ls=":", label="perfect lattice, Z = 6")
    axes[2].set_ylabel(r"mean coordination $\bar Z$ (contacts)")
    axes[2].set_xlabel(r"shear strain $\gamma$ (–)")
    axes[2].grid(alpha=0.3)
    if yield_point is not None:
        for ax in axes:
            ax.axvline(yield_point.gamma, color="tab:red", lw=1.0, ls="--")
        axes[0].plot([yield_point.gamma], [yield_point.sxy], "o", ms=8, mfc="none", mec="tab:red", mew=2,
                     label=(rf"first drop: $\gamma$ = {yield_point.gamma:.4g}, "
                            rf"$\sigma_{{xy}}/E$ = {yield_point.sxy:.3g}"))
        if np.isfinite(yield_point.syy):
            axes[1].plot([yield_point.gamma], [yield_point.syy], "o", ms=8, mfc="none", mec="tab:red", mew=2,
                         label=rf"at the first drop: $\sigma_{{yy}}/E$ = {yield_point.syy:.3g}")
    else:
        axes[0].plot([], [], " ", label="no yield (no first drop found)")
    if peak is not None:
        axes[0].plot([peak["gamma"]], [peak["sxy"]], "^", ms=9, mfc="none", mec="tab:purple", mew=2,
                     label=(rf"glide peak: $\gamma$ = {peak['gamma']:.4g}, "
                            rf"$\sigma_{{xy}}/E$ = {peak['sxy']:.3g}"))
    for ax in axes:
        ax.legend(fontsize=8, loc="best")
    axes[0].set_title(title or "shear: wall stresses and coordination")
    fig.savefig(out_png, dpi=130)
    plt.close(fig)
    return yield_point


def plot_snapshot(frame, out_png, title=None, core="auto", width_in=None):
    """Particles of one dump frame as circles of their true radius (mm), periodic images at the x edges,
    coloured by contact number; the core (find_core, or a Core passed in, or None) marked with ⊥.
    Returns the Core drawn (or None)."""
    c = frame["columns"]
    (xlo, xhi), (ylo, yhi) = frame["box"][0], frame["box"][1]
    length = xhi - xlo
    aspect = (yhi - ylo) / length
    width_in = width_in or (12.0 if length > 0.05 else 8.0)
    height_in = width_in * aspect + 1.3
    fig = plt.figure(figsize=(width_in, height_in))
    # the box fills the width; a strip below holds the legend
    legend_h = 0.45 / height_in
    ax = fig.add_axes([0.07, legend_h + 0.55 / height_in, 0.91, 1.0 - legend_h - 0.85 / height_in])
    leg_ax = fig.add_axes([0.0, 0.0, 1.0, legend_h])
    leg_ax.axis("off")
    DiscArtist(ax, frame, edge_width=0.3)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    if isinstance(core, str) and core == "auto":
        core = find_core(frame) if "c_coord" in c else None
    handles = [Patch(fc=COLOURS["six"], ec="k", label="6 contacts"),
               Patch(fc=COLOURS["fewer"], ec="k", label="< 6 contacts"),
               Patch(fc=COLOURS["more"], ec="k", label="> 6 contacts"),
               Patch(fc=COLOURS["wall"], ec="k", label="wall particles")]
    if core is not None:
        import matplotlib.patheffects as pe
        ax.text(core.x * MM, core.y * MM, r"$\perp$", fontsize=30, color="k", ha="center", va="center",
                zorder=5, path_effects=[pe.withStroke(linewidth=4, foreground="w")])
        handles.append(Line2D([], [], ls="none", marker=r"$\perp$", ms=14, color="k",
                              label=f"dislocation core, x = {core.x * MM:.2f} mm"))
    else:
        handles.append(Line2D([], [], ls="none", label="no core found"))
    leg_ax.legend(handles=handles, loc="center", ncol=len(handles), fontsize=9, frameon=False)
    nz = contact_counts(frame)
    ax.set_title((title or f"timestep {frame['timestep']}")
                 + f"   (bulk: {nz['six']} with 6, {nz['fewer']} fewer, {nz['more']} more contacts)", fontsize=9)
    fig.savefig(out_png, dpi=120)
    plt.close(fig)
    return core


def case_plots(case_dir, all_frames=False):
    """Make the case's PNGs; returns {name: path} of those written."""
    case = Path(case_dir)
    written = {}
    series = None
    if (case / "shear.csv").exists():
        series = read_series(case / "shear.csv")
        if len(series):
            # the first drop under the case's own rule and the glide peak, as in its summary.json
            report = case_report(case)
            yp = yield_from_series(series, **report["params"])
            plot_series(series, case / "series.png", yield_point=yp, title=f"{case.name}: shear",
                        peak=report["glide_peak"])
            written["series"] = case / "series.png"
    if (case / "relaxed.dump").exists():
        frames = read_dump(case / "relaxed.dump")
        if frames:
            plot_snapshot(frames[-1], case / "relaxed.png",
                          title=f"{case.name}: after relaxation, timestep {frames[-1]['timestep']}")
            written["relaxed"] = case / "relaxed.png"
    if (case / "shear.dump").exists():
        frames = read_dump(case / "shear.dump")
        todo = [(frames[-1], case / "shear_last.png")] if frames else []
        if all_frames:
            todo += [(f, case / f"shear_step{f['timestep']}.png") for f in frames]
        for f, out in todo:
            g = gamma_at_step(f["timestep"], series)
            gtxt = f", gamma = {g:.4f}" if g is not None else ""
            plot_snapshot(f, out, title=f"{case.name}: shear, timestep {f['timestep']}{gtxt}")
            written[out.stem] = out
    return written
