"""v_d / (N_x v_w) for the glide cases of one or more sweep directories (issue #14, docs/reproduction.md).

    /usr/bin/python3 -m analysis glide-study runs/paper [more dirs] [--csv docs/images/reproduction/glide_speed.csv]
        [--plot FILE]

Every finished case classified glide (summary.json's sweep block) whose shear.csv has the core_x column is
measured by analysis.measures.glide.glide_measures from its first drop to the end of the shear (core and wall sigma_xy/E),
and analysis.measures.glide.glide_onset gives where the core starts gliding for good (onset_gamma, and sigma_xy/E
there, beside sigma*_xy and the largest sigma_xy/E of the shear). Prints a markdown
table (alpha down, mu across: the ratio and, in brackets, its spread over windows of a few Peierls periods)
and the cases left out with the reason; --csv writes one row per measured case; --plot draws, per measured
case, the core's displacement in sites and the wall sigma_xy/E against the Peierls periods since the first drop.
"""
import argparse
import csv
import io
import sys
from pathlib import Path

import numpy as np

from ..io.files import write_text_atomic
from ..io.series import read_series, wall_mean
from ..measures.glide import WINDOW_PERIODS, glide_measures, glide_onset
from ..run.cases import case_dirs, is_finished
from ..results.sweep import ensure_summary

COLUMNS = ("case", "alpha", "mu", "Nx", "Ny", "rate", "gamma_star", "sigma_xy_star", "onset_gamma", "onset_sxy",
           "sigma_xy_max", "periods", "ratio", "window_ratio_std",
           "window_ratio_min", "window_ratio_max", "sites_per_period_mean", "sites_per_period_std",
           "stick_fraction", "multi_hop_fraction", "nan_fraction", "sxy_mean", "sxy_swing_mean", "sxy_swing_max")


def measure_case(case_dir):
    """(row dict, None) for a measured glide case, (None, reason) otherwise. Cases without a core track
    are left out before their summary is read (it may need recomputing: seconds per case)."""
    series = read_series(Path(case_dir) / "shear.csv")
    if not np.isfinite(series["core_x"]).any():
        return None, "no core position in the series (core_x missing or NaN)"
    s = ensure_summary(case_dir)
    if s["sweep"]["class"] != "glide":
        return None, f"class {s['sweep']['class']}"
    p, y = s["parameters"], s["results"]["yield"]
    if y is None:
        return None, "no first drop"
    variables = (s["sweep"].get("case") or {}).get("variables", {})
    m, why = glide_measures(series["gamma"], series["core_x"], y["index"], p["Nx"], p["Ny"], p["alpha"] * p["d"],
                            sxy=wall_mean(series)[0])
    if m is None:
        return None, why
    row = dict(case=Path(case_dir).name, dir=str(case_dir), b=p["alpha"] * p["d"], alpha=p["alpha"], mu=float(p.get("mu", variables.get("mu"))),
               Nx=p["Nx"], Ny=p["Ny"], rate=p.get("rate"), gamma_star=y["gamma"], sigma_xy_star=y["sxy"])
    # where the core starts gliding for good, against the first drop: the stress there and the largest
    sxy = wall_mean(series)[0]
    onset = glide_onset(series["gamma"], series["core_x"], p["Nx"], p["Ny"], p["alpha"] * p["d"])
    row.update(onset_gamma=onset, sigma_xy_max=float(np.max(sxy)),
               onset_sxy=None if onset is None else float(np.interp(onset, series["gamma"], sxy)))
    row.update({k: m.get(k) for k in COLUMNS if k in m})
    return row, None


def study(dirs):
    rows, skipped = [], []
    for d in dirs:
        for cdir in case_dirs(d):
            if not is_finished(cdir):
                continue
            row, why = measure_case(cdir)
            if row is None:
                skipped.append((cdir.name, why))
            else:
                rows.append(row)
    rows.sort(key=lambda r: (r["alpha"], r["mu"], r["case"]))
    return rows, skipped


def markdown(rows):
    alphas = sorted({r["alpha"] for r in rows})
    mus = sorted({r["mu"] for r in rows})
    cell = {(r["alpha"], r["mu"]): r for r in rows}
    lines = ["| α \\ μ | " + " | ".join(f"{m:g}" for m in mus) + " |", "|---" * (len(mus) + 1) + "|"]
    for a in alphas:
        vals = []
        for m in mus:
            r = cell.get((a, m))
            vals.append("" if r is None else f"{r['ratio']:.3f} ({r.get('window_ratio_std') or 0:.2f})")
        lines.append(f"| {a:g} | " + " | ".join(vals) + " |")
    return "\n".join(lines)


def plot_tracks(rows, path):
    """The measured cases' core displacement (sites) and wall sigma_xy/E against Peierls periods since the drop."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from ..measures.glide import peierls_strain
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


def write_csv(rows, path):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r[k]) for k in COLUMNS})
    write_text_atomic(buf.getvalue(), path)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis glide-study", description=__doc__.split("\n\n")[0])
    ap.add_argument("dirs", nargs="+", type=Path, help="sweep directories")
    ap.add_argument("--csv", type=Path, help="write one row per measured case here")
    ap.add_argument("--plot", type=Path, help="draw the measured cases' core tracks and stress here (PNG)")
    args = ap.parse_args(argv)
    for d in args.dirs:
        if not d.is_dir():
            ap.error(f"{d} is not a directory")
    rows, skipped = study(args.dirs)
    if not rows:
        print("glide_study: no glide case with a tracked core (core_x) found", file=sys.stderr)
        return 1
    print(f"v_d / (N_x v_w) over the glide; in brackets its spread (std) over windows of {WINDOW_PERIODS} "
          "Peierls periods\n")
    print(markdown(rows))
    for name, why in skipped:
        print(f"glide_study: {name} left out: {why}", file=sys.stderr)
    if args.csv:
        write_csv(rows, args.csv)
    if args.plot:
        plot_tracks(rows, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
