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
import csv
import io
from pathlib import Path

import numpy as np

from ..io.files import write_text_atomic
from ..io.series import read_series, wall_mean
from ..measures.glide import glide_measures, glide_onset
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


def write_csv(rows, path):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r[k]) for k in COLUMNS})
    write_text_atomic(buf.getvalue(), path)
