"""Mean coordination Z-bar of a case's shear: recounted from dump frames, merged with the time series, and
the per-particle change measures the glide/breakage classifier (analysis.measures.classify) uses.

    geometric_zbar(frame) -> (Zbar, n_bulk)    contacts |r_ij| <= r_i + r_j recounted from positions and radii
    zbar_trace(case_dir) -> (gamma, Zbar, source)   shear.csv rows (source 0) + every shear.dump frame (source 1)
    zbar_deviation(gamma, Zbar)                max |Zbar(gamma) - Zbar(start)|
    value_at_strain(gamma, values, target)     interpolated value at a strain (None if not reached)

Zbar is the number of contacts per bulk particle (dimensionless); gamma the shear strain.
"""
from pathlib import Path

import numpy as np

from ..io.atom_types import BULK_TYPES
from ..io.dump import iter_dump
from ..io.series import gamma_at_step, read_series
from .hexatic import neighbour_pairs


def zbar_deviation(gamma, zbar):
    """max over the shear of |Zbar(gamma) - Zbar(start)| (0 for fewer than 2 samples)."""
    z = np.asarray(zbar, float)
    z = z[np.isfinite(z)]
    if len(z) < 2:
        return 0.0
    return float(np.max(np.abs(z - z[0])))


def geometric_zbar(frame, bulk_types=BULK_TYPES):
    """Mean contact number of the bulk particles of a dump frame recounted from positions and radii
    (|r_ij| <= r_i + r_j, x periodic): the definition of compute coord/mean, independent of its state.
    Returns (Zbar, number of bulk particles)."""
    c = frame["columns"]
    length = float(frame["box"][0, 1] - frame["box"][0, 0])
    r = np.asarray(c["radius"], float)
    i, j, dx, dy = neighbour_pairs(np.asarray(c["x"], float), np.asarray(c["y"], float), length,
                                   2.0 * float(r.max()) * (1 + 1e-9))
    touch = dx * dx + dy * dy <= (r[i] + r[j]) ** 2
    z = np.bincount(i[touch], minlength=len(r))
    bulk = np.isin(c["type"], bulk_types)
    return float(z[bulk].mean()), int(bulk.sum())


def zbar_trace(case_dir):
    """(gamma, Zbar, source) of a case's shear: the shear.csv rows (source 0) merged with Zbar recounted from
    every shear.dump frame (geometric_zbar; source 1, an independent check of the compute), sorted by strain."""
    cdir = Path(case_dir)
    series = read_series(cdir / "shear.csv")
    gs, zs, src = list(series["gamma"]), list(series["Zbar"]), [0] * len(series)
    if (cdir / "shear.dump").exists():
        frames = {}
        for f in iter_dump(cdir / "shear.dump"):
            frames[f["timestep"]] = f
        for ts, f in sorted(frames.items()):
            gam = gamma_at_step(ts, series)
            if gam is None:
                continue
            gs.append(gam)
            zs.append(geometric_zbar(f)[0])
            src.append(1)
    order = np.argsort(np.asarray(gs, float), kind="stable")
    return np.asarray(gs, float)[order], np.asarray(zs, float)[order], np.asarray(src, int)[order]


def value_at_strain(gamma, values, target, tol=0.005):
    """values interpolated at gamma = target, or None if the series does not reach target - tol."""
    g = np.asarray(gamma, float)
    v = np.asarray(values, float)
    if len(g) < 2 or g.max() < target - tol:
        return None
    return float(np.interp(min(target, g.max()), g, v))
