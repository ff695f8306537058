"""Glide/breakage classifier of a sheared case (docs/sweeps.md).

Dislocation glide moves the core through an otherwise intact crystal: only the O(1) contacts at the core
change. Breakage destroys the crystal along the slip plane over a band of rows: the number of changed
contacts grows with the interface length. Both measures are therefore taken per lattice column
(per_column = N_bulk / Nx):

  D_Z   = max over the shear of |Zbar(gamma) - Zbar(0)| * N_bulk / Nx   (contact ends changed per column;
          Zbar from analysis.coordination.zbar_trace: series rows + Zbar recounted from the snapshots)
  D_psi = (mean|psi6_i| relaxed - mean|psi6_i| last frame) * N_bulk / Nx   (analysis.hexatic)

  breakage   if D_Z > dz_threshold (0.5) or D_psi > psi6_threshold (0.2);
  glide      otherwise, if the shear stress had a first drop (analysis.yield_point);
  no-yield   otherwise (intact crystal, no drop within the sheared strain).
"""
from pathlib import Path

import numpy as np

from .atom_types import BOTTOM as BOTTOM_TYPE
from .atom_types import BULK_TYPES
from .coordination import value_at_strain, zbar_deviation, zbar_trace
from .dump import last_frame
from .hexatic import psi6_summary
from .series import read_series, wall_mean

CLASS_GLIDE, CLASS_BREAK, CLASS_NOYIELD = "glide", "breakage", "no-yield"
# thresholds per lattice column (module docstring): contact ends changed per column, hexatic disorder per column
CLASSIFIER_DEFAULTS = dict(dz_threshold=0.5, psi6_threshold=0.2)
ZBAR_STRAIN = 0.13      # Fig. 2: structures and Zbar compared at gamma ~ 0.13


def classify(dz_col, has_yield, psi6_col=None, dz_threshold=CLASSIFIER_DEFAULTS["dz_threshold"],
             psi6_threshold=CLASSIFIER_DEFAULTS["psi6_threshold"]):
    """glide / breakage / no-yield from the per-column structural measures (module docstring)."""
    broken = dz_col > dz_threshold or (psi6_col is not None and psi6_col > psi6_threshold)
    if broken:
        return CLASS_BREAK
    return CLASS_GLIDE if has_yield else CLASS_NOYIELD


def classify_series(gamma, zbar, has_yield, per_column=1.0, psi6_drop=None, **thresholds):
    """Classify from a Zbar(gamma) trace: per_column = N_bulk / Nx turns the per-particle change of Zbar into
    contact ends changed per lattice column, and the drop of mean|psi6| into disorder per column."""
    dz = zbar_deviation(gamma, zbar)
    dz_col = dz * per_column
    psi6_col = None if psi6_drop is None else psi6_drop * per_column
    return {"class": classify(dz_col, has_yield, psi6_col, **thresholds), "dz_max": dz, "dz_per_column": dz_col,
            "psi6_drop_per_column": psi6_col, "per_column": per_column}


def classify_case(case_dir, has_yield, **thresholds):
    """Classification block of a finished case: class, the per-column measures, psi6 of the relaxed and last
    frames, Zbar at gamma ~ 0.13 and at the end (from zbar_trace). has_yield: whether the yield rule found
    a first drop (analysis.yield_point)."""
    cdir = Path(case_dir)
    frames = {k: (last_frame(cdir / n) if (cdir / n).exists() else None)
              for k, n in (("relaxed", "relaxed.dump"), ("end", "shear.dump"))}
    psi = {k: (psi6_summary(f) if f is not None else None) for k, f in frames.items()}
    psi6_drop = None
    if psi["relaxed"] and psi["end"] and psi["relaxed"]["local"] is not None and psi["end"]["local"] is not None:
        psi6_drop = psi["relaxed"]["local"] - psi["end"]["local"]
    per_column, natoms = 1.0, None
    f0 = frames["relaxed"]
    if f0 is not None:
        types = f0["columns"]["type"]
        nbulk, nx = int(np.sum(np.isin(types, BULK_TYPES))), int(np.sum(types == BOTTOM_TYPE))
        per_column = nbulk / nx if nx else 1.0
        natoms = int(f0["natoms"])
    th = dict(CLASSIFIER_DEFAULTS, **thresholds)
    zg, zz, src = zbar_trace(cdir)
    out = classify_series(zg, zz, has_yield, per_column, psi6_drop, **th)
    shear = read_series(cdir / "shear.csv")
    sxy_max = float(np.max(wall_mean(shear)[0])) if len(shear) else None
    out.update(sxy_max=sxy_max, natoms=natoms, thresholds=th, psi6_relaxed=psi["relaxed"], psi6_end=psi["end"],
               psi6_drop=psi6_drop,
               Zbar_start=float(zz[0]) if len(zz) else None,
               Zbar_at_0p13=value_at_strain(zg, zz, ZBAR_STRAIN),
               Zbar_end=float(zz[-1]) if len(zz) else None,
               gamma_end=float(zg[-1]) if len(zg) else None,
               zbar_trace={"gamma": zg.tolist(), "Zbar": zz.tolist(), "source": src.tolist()})
    return out
