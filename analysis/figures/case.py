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
import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from ..io.dump import read_dump  # noqa: E402
from ..io.series import gamma_at_step, read_series, wall_mean  # noqa: E402
from ..measures.core import BULK_TYPES, find_core  # noqa: E402
from ..measures.yield_point import case_report, yield_from_series  # noqa: E402

COLOURS = {"six": "#f5d000", "fewer": "#d62728", "more": "#1f5fd6", "wall": "#9a9a9a"}
MM = 1.0e3  # plots are in mm (the dumps are SI)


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


def _colours(frame):
    c = frame["columns"]
    bulk = np.isin(c["type"], BULK_TYPES)
    z = np.rint(c["c_coord"]) if "c_coord" in c else np.full(len(c["type"]), 6.0)
    colours = np.empty(len(z), dtype=object)
    colours[:] = COLOURS["wall"]
    colours[bulk & (z == 6)] = COLOURS["six"]
    colours[bulk & (z < 6)] = COLOURS["fewer"]
    colours[bulk & (z > 6)] = COLOURS["more"]
    return colours, bulk, z


def plot_snapshot(frame, out_png, title=None, core="auto", width_in=None):
    """Particles of one dump frame as circles of their true radius (mm), periodic images at the x edges,
    coloured by contact number; the core (find_core, or a Core passed in, or None) marked with ⊥.
    Returns the Core drawn (or None)."""
    c = frame["columns"]
    (xlo, xhi), (ylo, yhi) = frame["box"][0], frame["box"][1]
    length = xhi - xlo
    x, y, r = c["x"], c["y"], c["radius"]
    colours, bulk, z = _colours(frame)
    # periodic images of particles that stick out of the box in x
    xs, ys, rs, cs = [x], [y], [r], [colours]
    for shift, sel in ((length, x - r < xlo), (-length, x + r > xhi)):
        xs.append(x[sel] + shift); ys.append(y[sel]); rs.append(r[sel]); cs.append(colours[sel])
    x_all, y_all, r_all = np.concatenate(xs) * MM, np.concatenate(ys) * MM, np.concatenate(rs) * MM
    c_all = np.concatenate(cs)

    aspect = (yhi - ylo) / length
    width_in = width_in or (12.0 if length > 0.05 else 8.0)
    height_in = width_in * aspect + 1.3
    fig = plt.figure(figsize=(width_in, height_in))
    # the box fills the width; a strip below holds the legend
    legend_h = 0.45 / height_in
    ax = fig.add_axes([0.07, legend_h + 0.55 / height_in, 0.91, 1.0 - legend_h - 0.85 / height_in])
    leg_ax = fig.add_axes([0.0, 0.0, 1.0, legend_h])
    leg_ax.axis("off")
    coll = EllipseCollection(2 * r_all, 2 * r_all, np.zeros_like(r_all), units="xy", offsets=np.c_[x_all, y_all],
                             offset_transform=ax.transData, facecolors=list(c_all), edgecolors="k",
                             linewidths=0.3)
    ax.add_collection(coll)
    ax.set_xlim(xlo * MM, xhi * MM)
    ax.set_ylim(ylo * MM, yhi * MM)
    ax.set_aspect("equal")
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
    nz = {k: int(np.sum(bulk & sel)) for k, sel in (("six", z == 6), ("fewer", z < 6), ("more", z > 6))}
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


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis plots", description="PNG plots of a case directory.")
    ap.add_argument("case", help="case directory (shear.csv, relaxed.dump, shear.dump)")
    ap.add_argument("--all-frames", action="store_true", help="also one PNG per frame of shear.dump")
    args = ap.parse_args(argv)
    if not Path(args.case).is_dir():
        print(f"plots: {args.case} is not a directory", file=sys.stderr)
        return 2
    written = case_plots(args.case, all_frames=args.all_frames)
    if not written:
        print(f"plots: nothing to plot in {args.case} (no shear.csv, relaxed.dump or shear.dump)", file=sys.stderr)
        return 1
    print(json.dumps({k: str(v) for k, v in written.items()}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
