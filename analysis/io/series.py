"""Read the time series a case writes (relax.csv, shear.csv).

Columns (inputs/include/relax.lmp, shear.lmp): step,time,gamma,sxy_top,syy_top,sxy_bot,syy_bot,Zbar,ke,
core_x,core_n. Stresses are already divided by E (compute stress/wall ... modulus E). `time` is step*dt counted
from the start of each phase (0 at the first row of relax.csv and of shear.csv); `gamma` is 0 during
relaxation and rate*(t - t0) from the start of shear.
core_x (m, unwrapped across the periodic box) and core_n (defect particles in the interface band) come from
compute dislocation/core; core_x is NaN where core_n is 0 (no core). CSVs written before those two columns
existed are still read: the missing optional columns come back filled with NaN.

    s = read_series("runs/case/shear.csv")      # numpy structured array, one field per column
    s["gamma"], s["sxy_top"], ...
    d = read_series_dict("runs/case/shear.csv") # same data as {column: 1-d float array}
    sxy, syy = wall_mean(s)                     # mean of top and bottom wall
"""
from pathlib import Path

import numpy as np

COLUMNS = ("step", "time", "gamma", "sxy_top", "syy_top", "sxy_bot", "syy_bot", "Zbar", "ke")
OPTIONAL_COLUMNS = ("core_x", "core_n")   # NaN when a CSV predates them


class SeriesError(ValueError):
    """A CSV that is not a case time series (missing columns, unparsable values)."""


def read_series(path, required=COLUMNS, optional=OPTIONAL_COLUMNS):
    """Read a case CSV into a numpy structured array (float64 fields, `step` as int64).

    The header line names the columns (any order, extra columns kept); a column of `optional` that the
    header lacks is added after the file's columns, filled with NaN. Blank lines are skipped; a
    truncated last line (a run still writing, or killed) is dropped rather than failing. Raises
    SeriesError when a column of `required` is missing or a complete line does not parse.
    Returns an array of length 0 (with the header's fields) for a file holding only the header.
    """
    path = Path(path)
    lines = [ln.strip() for ln in path.read_text().splitlines()]
    lines = [ln for ln in lines if ln and not ln.startswith("#")]
    if not lines:
        raise SeriesError(f"{path}: empty file (no header)")
    names = [n.strip() for n in lines[0].split(",")]
    missing = [c for c in required if c not in names]
    if missing:
        raise SeriesError(f"{path}: missing column(s) {missing}; header is {names}")
    rows = []
    for lineno, ln in enumerate(lines[1:], start=2):
        if ln == lines[0]:
            continue  # header repeated by a resumed run appending to the file
        fields = ln.split(",")
        if len(fields) != len(names):
            if lineno == len(lines) and len(fields) < len(names):
                break  # truncated last line
            raise SeriesError(f"{path}:{lineno}: {len(fields)} fields, header has {len(names)}")
        try:
            rows.append(tuple(float(f) for f in fields))
        except ValueError as exc:
            if lineno == len(lines):
                break
            raise SeriesError(f"{path}:{lineno}: {exc}") from None
    if rows and "step" in names:
        # a resumed run rewrites the rows after its restart step: keep the last row of each step
        k = names.index("step")
        last = {row[k]: row for row in rows}
        rows = [last[step] for step in sorted(last)]
    absent = [c for c in optional if c not in names]
    dtype = [(n, np.int64 if n == "step" else np.float64) for n in names + absent]
    out = np.zeros(len(rows), dtype=dtype)
    for n in absent:
        out[n] = np.nan
    if rows:
        data = np.array(rows, dtype=np.float64)
        for k, n in enumerate(names):
            out[n] = np.rint(data[:, k]) if n == "step" else data[:, k]
    return out


def read_series_dict(path, required=COLUMNS, optional=OPTIONAL_COLUMNS):
    """Same as read_series, as {column name: 1-d numpy array}."""
    arr = read_series(path, required=required, optional=optional)
    return {n: np.array(arr[n]) for n in arr.dtype.names}


def wall_mean(series):
    """(sigma_xy/E, sigma_yy/E): the mean of the top and bottom wall values, as float arrays."""
    sxy = 0.5 * (np.asarray(series["sxy_top"], float) + np.asarray(series["sxy_bot"], float))
    syy = 0.5 * (np.asarray(series["syy_top"], float) + np.asarray(series["syy_bot"], float))
    return sxy, syy


def gamma_at_step(step, series):
    """Shear strain at a timestep (e.g. of a dump frame or a restart file) from a shear series: interpolated
    between its rows (the strain is not linear in the step during a smooth start or a rate step), extrapolated
    from the last two distinct rows beyond them; None if the series has fewer than two distinct steps."""
    if series is None or len(series) < 2:
        return None
    s, g = np.asarray(series["step"], float), np.asarray(series["gamma"], float)
    keep = np.r_[np.diff(s) > 0, True]      # a resumed series repeats its restart step: keep the last row
    s, g = s[keep], g[keep]
    if len(s) < 2:
        return None
    if step <= s[0]:
        k = 0
    elif step >= s[-1]:
        k = len(s) - 2
    else:
        return float(np.interp(step, s, g))
    return float(g[k] + (g[k + 1] - g[k]) / (s[k + 1] - s[k]) * (step - s[k]))
