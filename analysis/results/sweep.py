"""Results of a sweep: summary.json of a finished case (analysis.results.case_summary plus a 'sweep' block with the
classification, analysis.measures.classify, and the LAMMPS wall time), the results.csv of all finished cases,
reading it back, mu_c brackets of a grid, and a markdown table."""
import csv
import io
import json
import math
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from ..io.files import json_safe, read_json, write_json_atomic, write_text_atomic
from ..io.lammps_log import loop_time
from ..io.series import read_series, wall_mean
from ..measures.classify import CLASS_BREAK, CLASS_GLIDE, classify_case
from ..measures.yield_point import DEFAULTS as YIELD_DEFAULTS, find_yield
from ..run.cases import PASS2_DIR, case_dirs, is_finished, restart_step
from .case_summary import ANALYSIS_DIGEST, summarize


def summarize_case(case_dir, **thresholds):
    """Write CASE/summary.json (analysis.results.case_summary + a 'sweep' block) atomically; returns the dict."""
    cdir = Path(case_dir)
    summary = summarize(cdir)
    lt = loop_time(cdir / "log.lammps")
    y = summary["results"]["yield"]
    block = classify_case(cdir, y is not None, y["index"] if y else None, **thresholds)
    block["wall_time_s"] = lt[0] if lt else None
    block["ranks"] = lt[1] if lt else None
    block["case"] = read_json(cdir / "case.json")
    summary["sweep"] = block
    summary = json_safe(summary)
    write_json_atomic(summary, cdir / "summary.json")
    return summary


def summary_is_current(case_dir):
    s, d = Path(case_dir) / "summary.json", Path(case_dir) / "done.json"
    if not (s.exists() and d.exists()) or s.stat().st_mtime < d.stat().st_mtime:
        return False
    try:
        summary = json.loads(s.read_text())
        return summary.get("analysis_digest") == ANALYSIS_DIGEST and "defect_counts" in summary.get("sweep", {})
    except (OSError, ValueError, AttributeError):
        return False


def ensure_summary(case_dir, **thresholds):
    """summary.json of a finished case: read back if current (and no thresholds given), else (re)written."""
    if summary_is_current(case_dir) and not thresholds:
        return json.loads((Path(case_dir) / "summary.json").read_text())
    return summarize_case(case_dir, **thresholds)


CSV_COLUMNS = ("case", "alpha", "mu", "dislocation", "Nx", "Ny", "natoms", "rate", "yield_rate", "yield_event",
               "sigma_xy_star_over_E", "sigma_yy_star_over_E", "ratio", "gamma_star", "sigma_xy_first_drop_over_E",
               "gamma_first_drop", "sigma_xy_peak_over_E", "gamma_peak", "sigma_xy_max_over_E", "Zbar_start", "Zbar_at_0.13", "Zbar_end",
               "gamma_end", "class", "class_strain", "n_dislocations", "excess", "excess_max", "first_excess_strain",
               "n_point", "n_disordered", "disordered_sites", "max_rows_from_glide_plane", "glide_ratio",
               "window_ratio_std", "stick_fraction", "multi_hop_fraction", "class_dz_psi6", "dZbar_max", "dZ_per_column",
               "psi6_drop_per_column", "psi6_relaxed", "psi6_end", "wall_time_s", "ranks",
               "relax_steps", "shear_steps", "drop_over_E", "drop_over_noise", "earlier_drop_over_threshold",
               "sigma_xy_star_drop1pct",
               "sigma_xy_star_drop5pct")
ALT_DROP_FRACS = (0.01, 0.05)   # the rule's drop fraction changed, other parameters kept: the choice's effect


EVENT_FIRST_DROP = "first drop"
EVENT_GLIDE_PEAK = "glide peak"


def _yield_columns(case_dir, s):
    """The yield columns of a case (its summary s): the first drop (sigma, gamma, the drop, the rule's variants),
    the glide peak (the summary's, yield_point.glide_peak) and the stresses there."""
    y = s["results"]["yield"]
    rule = {k: v for k, v in (s.get("yield_rule") or {}).items() if k in YIELD_DEFAULTS}
    shear = read_series(Path(case_dir) / "shear.csv")
    sxy = wall_mean(shear)[0]
    alt = {}
    for frac in ALT_DROP_FRACS:
        yp = find_yield(shear["gamma"], sxy, None, **dict(rule, drop_frac=frac))
        alt[frac] = yp.sxy if yp else None
    peak = s["results"]["glide_peak"]
    return {"first_drop": y, "peak": peak,
            "sigma_xy_first_drop_over_E": y["sxy"] if y else None, "gamma_first_drop": y["gamma"] if y else None,
            "sigma_xy_peak_over_E": peak["sxy"] if peak else None, "gamma_peak": peak["gamma"] if peak else None,
            "drop_over_E": y.get("drop") if y else None, "drop_over_noise": y.get("drop_over_noise") if y else None,
            "earlier_drop_over_threshold": y.get("earlier_drop_over_threshold") if y else None,
            "sigma_xy_star_drop1pct": alt[0.01], "sigma_xy_star_drop5pct": alt[0.05]}


def headline_yield(cls, first_drop, peak):
    """The event the headline sigma* reports (docs/analysis.md, "Yield point"), and its {sxy, syy, gamma}: a
    glide case's glide peak where its series resolves one, else the first drop (breakage, and glide whose
    shear ends within a window of its first drop); (None, None) without either."""
    if cls == CLASS_GLIDE and peak is not None:
        return EVENT_GLIDE_PEAK, peak
    if first_drop is not None:
        return EVENT_FIRST_DROP, first_drop
    return None, None


def _headline_columns(row):
    """Pop the yield events out of a row and fill the headline columns from the one headline_yield picks."""
    event, y = headline_yield(row["class"], row.pop("first_drop"), row.pop("peak"))
    sxy, syy = (y["sxy"], y["syy"]) if y else (None, None)
    row.update(yield_event=event, sigma_xy_star_over_E=sxy, sigma_yy_star_over_E=syy,
               ratio=(sxy / syy) if (sxy is not None and syy) else None, gamma_star=y["gamma"] if y else None)
    return row


def case_row(case_dir, **thresholds):
    """One CSV row (dict) of a finished case. With a finished second pass (OUT/<case>/pass2,
    analysis.studies.second_pass) the first-drop columns are the second pass's and yield_rate is its rate
    (unless it found no first drop within its cap: then they stay the first pass's, at its rate); the class
    and the structure are the first pass's; wall time and shear steps are those of both passes."""
    s = ensure_summary(case_dir, **thresholds)
    p, sw = s["parameters"], s["sweep"]
    variables = (sw.get("case") or {}).get("variables", {})

    def par(key, cast=float):
        v = p.get(key, variables.get(key))
        if v is None:
            return None
        try:
            return cast(v)
        except (TypeError, ValueError):
            return v

    done = s.get("done") or {}
    row = {
        "case": Path(case_dir).name, "alpha": par("alpha"), "mu": par("mu"),
        "dislocation": p.get("dislocation", variables.get("dislocation", "yes")),
        "Nx": par("Nx", int), "Ny": par("Ny", int), "natoms": par("natoms", int) or sw.get("natoms"), "rate": par("rate"),
        "yield_rate": par("rate"),
        **_yield_columns(case_dir, s),
        "sigma_xy_max_over_E": sw.get("sxy_max"),
        "Zbar_start": sw.get("Zbar_start"), "Zbar_at_0.13": sw.get("Zbar_at_0p13"), "Zbar_end": sw.get("Zbar_end"),
        "gamma_end": sw.get("gamma_end"), "dZbar_max": sw.get("dz_max"),
        "dZ_per_column": sw.get("dz_per_column"), "psi6_drop_per_column": sw.get("psi6_drop_per_column"),
        "psi6_relaxed": (sw.get("psi6_relaxed") or {}).get("local"), "psi6_end": (sw.get("psi6_end") or {}).get("local"),
        "class": sw.get("class"), "wall_time_s": sw.get("wall_time_s"), "ranks": sw.get("ranks"),
        **{k: sw.get(k) for k in ("class_strain", "n_dislocations", "excess", "excess_max", "first_excess_strain",
                                  "n_point", "n_disordered", "disordered_sites", "max_rows_from_glide_plane",
                                  "class_dz_psi6")},
        **{col: (sw.get("kinematics") or {}).get(key) for col, key in
           (("glide_ratio", "ratio"), ("window_ratio_std", "window_ratio_std"), ("stick_fraction", "stick_fraction"),
            ("multi_hop_fraction", "multi_hop_fraction"))},
        "relax_steps": done.get("relax_steps"), "shear_steps": done.get("shear_steps"),
    }
    second = Path(case_dir) / PASS2_DIR
    if is_finished(second):
        s2 = ensure_summary(second)
        v2 = (s2["sweep"].get("case") or {}).get("variables", {})
        if s2["results"]["yield"] is not None:   # else no slow first drop within its cap: pass 1's stays
            row.update(_yield_columns(second, s2), yield_rate=float(v2["rate"]))
        # pass 2's step counter continues from its checkpoint's step (0 from the relaxed crystal)
        steps2 = (s2.get("done") or {}).get("shear_steps")
        if row["shear_steps"] is not None and steps2 is not None:
            row["shear_steps"] += steps2 - (restart_step(v2["restart_file"]) if v2.get("resume") == "yes" else 0)
        if row["wall_time_s"] is not None and s2["sweep"].get("wall_time_s") is not None:
            row["wall_time_s"] += s2["sweep"]["wall_time_s"]
    return _headline_columns(row)


def _try_summary(cdir):
    try:
        summarize_case(cdir)
    except Exception:   # noqa: BLE001 - raised again, in order, by the caller's own call
        pass


def _fmt_cell(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return "" if not math.isfinite(v) else format(v, ".8g")
    return str(v)


def aggregate(out, csv_path=None, **thresholds):
    """results.csv of every finished case under out (one row each, none for unfinished ones), written
    atomically. Returns (path, rows)."""
    out = Path(out)
    finished = [cdir for cdir in case_dirs(out) if is_finished(cdir)]
    stale = [c for c in finished + [c / PASS2_DIR for c in finished if is_finished(c / PASS2_DIR)]
             if not summary_is_current(c)]
    if len(stale) > 1 and not thresholds:
        # the summaries (seconds each: the defect counts of every frame) in one process per core; one that
        # fails here fails again, with its message, in case_row below
        with ProcessPoolExecutor(max_workers=min(len(stale), os.cpu_count() or 1)) as pool:
            list(pool.map(_try_summary, stale))
    rows = [case_row(cdir, **thresholds) for cdir in finished]
    rows.sort(key=lambda r: (r["dislocation"] != "yes", r["alpha"] or 0, r["mu"] or 0, r["case"]))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for r in rows:
        w.writerow([_fmt_cell(r[c]) for c in CSV_COLUMNS])
    path = Path(csv_path) if csv_path else out / "results.csv"
    write_text_atomic(buf.getvalue(), path)
    return path, rows


def read_results(path):
    """results.csv back as a list of dicts (numbers as floats, empty cells as None)."""
    rows = []
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            row = {}
            for k, v in r.items():
                if v == "":
                    row[k] = None
                else:
                    try:
                        row[k] = float(v)
                    except ValueError:
                        row[k] = v
            rows.append(row)
    return rows



def muc_from_grid(rows):
    """Per alpha, the bracket of mu_c a grid gives: (largest intact mu below the smallest breakage mu,
    that smallest breakage mu). {alpha: (lo or None, hi or None)}."""
    by_alpha = {}
    for r in rows:
        if r.get("dislocation", "yes") != "yes" or r.get("class") is None:
            continue
        by_alpha.setdefault(float(r["alpha"]), []).append((float(r["mu"]), r["class"]))
    out = {}
    for a, pts in sorted(by_alpha.items()):
        pts.sort()
        hi = min((m for m, c in pts if c == CLASS_BREAK), default=None)
        lo = max((m for m, c in pts if c != CLASS_BREAK and (hi is None or m < hi)), default=None)
        out[a] = (lo, hi)
    return out



def markdown_table(rows, columns=("alpha", "mu", "class", "sigma_xy_star_over_E", "sigma_yy_star_over_E", "ratio",
                                   "gamma_star", "Zbar_start", "Zbar_end", "gamma_end", "dZ_per_column",
                                   "psi6_drop_per_column", "wall_time_s")):
    """results.csv rows as a markdown table (numbers to 4 significant digits)."""
    def cell(v):
        if v is None:
            return ""
        if isinstance(v, float):
            return format(v, ".4g")
        return str(v)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(r.get(c)) for c in columns) + " |" for r in rows]
    return "\n".join(lines)
