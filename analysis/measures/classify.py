"""Glide/breakage classifier of a sheared case (docs/sweeps.md): decided by the dislocation itself.

Glide is the relaxed crystal's one dislocation carrying the plastic strain through an otherwise intact
crystal; breakage is the shear making defects of its own. Two measures, both read on the shear up to the
reference strain, the paper's gamma ~ 0.13 (Fig. 2a; up to the end where the shear ended earlier,
class_strain says where):

  excess_max  the most defects the shear has made, over the shear.dump frames: per frame
              |n_dislocations - n_dislocations(relaxed)| + point defects + disordered clusters
              (analysis.measures.defects, analysis.measures.defect_trace), an integer with no noise: elastic strain does not
              change it
  ratio       v_d / (N_x v_w) of the core from the first drop on (analysis.measures.glide): 1 where the one
              dislocation carries the whole plastic strain, ~0 where the core sticks; without a first drop,
              over the shear's last WINDOW_PERIODS Peierls periods

  breakage   if excess_max > EXCESS_THRESHOLD, or after a first drop the ratio is off 1 by more than
             GLIDE_RATIO_TOL;
  glide      otherwise, if the shear stress had a first drop (analysis.measures.yield_point), or if without one
             the core glides at the ratio 1 (within GLIDE_RATIO_TOL): a Peierls stress below the rule's floor,
             the dislocation gliding from the first periods on (alpha 0.99 at mu <= 3e-3, docs/analysis.md);
  no-yield   otherwise (intact crystal, no drop within the sheared strain, the core pinned or absent).

Both thresholds come from the 25 clear glide cases of the paper-size grid (mu <= 0.01, every alpha;
docs/reproduction.md): their largest excess in any frame is 0, and their ratio is 1.005-1.007 with a spread
over windows of 10 Peierls periods (the measure's noise) of at most 0.123, so GLIDE_RATIO_TOL = 0.13
(tests/python/measures/test_classify_grid.py recomputes both from the committed grid). The ratio catches a core that
is pinned while no lasting defect shows in the frames (two bisection cases near mu_c: ratios 0.41, 0.85).

The former distortion measures stay as columns, with the verdict of their rule (class_dz_psi6):

  D_Z   = max over the shear of |Zbar(gamma) - Zbar(0)| * N_bulk / Nx   (contact ends changed per column;
          Zbar from analysis.measures.coordination.zbar_trace: series rows + Zbar recounted from the snapshots)
  D_psi = (mean|psi6_i| relaxed - mean|psi6_i| last frame) * N_bulk / Nx   (analysis.measures.hexatic)
  breakage if D_Z > dz_threshold (0.5) or D_psi > psi6_threshold (0.2)

D_psi reads elastic shear as disorder (1 - |psi6| = 2.25 gamma^2 in a perfect crystal) and D_Z the wide core
of alpha 0.99 as broken contacts.
"""
from pathlib import Path

import numpy as np

from ..io.atom_types import BOTTOM as BOTTOM_TYPE
from ..io.atom_types import BULK_TYPES
from ..io.dump import last_frame
from ..io.series import read_series, wall_mean
from .coordination import value_at_strain, zbar_deviation, zbar_trace
from .defect_trace import COUNTS, counts_of, defect_trace
from .glide import WINDOW_PERIODS, glide_measures, peierls_strain
from .hexatic import psi6_summary

CLASS_GLIDE, CLASS_BREAK, CLASS_NOYIELD = "glide", "breakage", "no-yield"
# the former rule's thresholds per lattice column (module docstring): contact ends changed, hexatic disorder
CLASSIFIER_DEFAULTS = dict(dz_threshold=0.5, psi6_threshold=0.2)
REFERENCE_STRAIN = 0.13   # Fig. 2: the paper reads the structures and Zbar at gamma ~ 0.13
EXCESS_THRESHOLD = 0      # defects made by the shear: the clear glide cases' largest (module docstring)
GLIDE_RATIO_TOL = 0.13    # |v_d/(N_x v_w) - 1| of glide: the clear glide cases' largest spread (module docstring)


def classify_excess(excess, has_yield, ratio=None, threshold=EXCESS_THRESHOLD, ratio_tol=GLIDE_RATIO_TOL):
    """glide / breakage / no-yield from the defects the shear made and the core's v_d/(N_x v_w): after the
    first drop where there is one, else over the shear's last window (None: not measured; module docstring)."""
    gliding = ratio is not None and abs(ratio - 1.0) <= ratio_tol
    if excess > threshold or (has_yield and ratio is not None and not gliding):
        return CLASS_BREAK
    return CLASS_GLIDE if (has_yield or gliding) else CLASS_NOYIELD


def defect_class(counts, has_yield, at=REFERENCE_STRAIN, ratio=None):
    """{'class', 'class_strain', 'excess_max', 'n_dislocations', ...} of the shear up to the frame of a defect
    trace's counts (analysis.measures.defect_trace.counts_of) nearest to strain `at` (the last one where the shear
    ended before it), with the core's ratio v_d/(N_x v_w) up to there (None: not measured); the counts are
    those of that frame; class None without a frame. first_excess_strain: the first frame with an excess,
    where the shear first changed the structure."""
    g = np.asarray(counts["gamma"], float)
    if not len(g):
        return {"class": None, "class_strain": None}
    k = int(np.argmin(np.abs(g - at)))
    excess = counts["excess"][:k + 1]
    changed = [gk for gk, e in zip(counts["gamma"], excess) if e > 0]
    out = {"class": classify_excess(max(excess), has_yield, ratio), "class_strain": float(g[k]),
           "excess": int(excess[-1]), "excess_max": int(max(excess)),
           "first_excess_strain": float(changed[0]) if changed else None}
    out.update({key: counts[key][k] for key in COUNTS})
    return out


def core_kinematics(series, yield_index, Nx, Ny, b, until=REFERENCE_STRAIN):
    """analysis.measures.glide.glide_measures of the core track from the first drop (yield_index; None: from
    WINDOW_PERIODS Peierls periods before the end) to strain `until` (None with the reason where it cannot be
    measured)."""
    g = np.asarray(series["gamma"], float)
    keep = g <= until
    if "core_x" not in series.dtype.names:
        return None, "no core_x column"
    if not keep.any():
        return None, "no shear sample"
    if yield_index is None:
        last = g[keep][-1]
        yield_index = int(np.searchsorted(g[keep], last - WINDOW_PERIODS * peierls_strain(Nx, Ny)))
    return glide_measures(g[keep], np.asarray(series["core_x"], float)[keep], yield_index, Nx, Ny, b)


def classify(dz_col, has_yield, psi6_col=None, dz_threshold=CLASSIFIER_DEFAULTS["dz_threshold"],
             psi6_threshold=CLASSIFIER_DEFAULTS["psi6_threshold"]):
    """The former rule's glide / breakage / no-yield from the per-column distortion measures (module docstring)."""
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


def classify_case(case_dir, has_yield, yield_index=None, **thresholds):
    """Classification block of a finished case: the class from the defects (defect_class) with the frame it
    was read at, the core's kinematics from the first drop (yield_index, a shear.csv row; None: over the last
    window, core_kinematics) to the reference strain, the defect counts per frame, and the former rule's measures and verdict (class_dz_psi6): D_Z, D_psi,
    psi6 of the relaxed and last frames, Zbar at gamma ~ 0.13 and at the end (from zbar_trace). has_yield:
    whether the yield rule found a first drop (analysis.measures.yield_point)."""
    cdir = Path(case_dir)
    frames = {k: (last_frame(cdir / n) if (cdir / n).exists() else None)
              for k, n in (("relaxed", "relaxed.dump"), ("end", "shear.dump"))}
    psi = {k: (psi6_summary(f) if f is not None else None) for k, f in frames.items()}
    psi6_drop = None
    if psi["relaxed"] and psi["end"] and psi["relaxed"]["local"] is not None and psi["end"]["local"] is not None:
        psi6_drop = psi["relaxed"]["local"] - psi["end"]["local"]
    per_column, natoms, nx, ny, spacing = 1.0, None, None, None, None
    f0 = frames["relaxed"]
    if f0 is not None:
        types = f0["columns"]["type"]
        nbulk, nx = int(np.sum(np.isin(types, BULK_TYPES))), int(np.sum(types == BOTTOM_TYPE))
        per_column = nbulk / nx if nx else 1.0
        natoms = int(f0["natoms"])
        spacing = float(f0["box"][0, 1] - f0["box"][0, 0]) / nx if nx else None
        # the box height is (Ny + 1) row pitches (inputs/include/geometry.lmp)
        ny = int(round(float(f0["box"][1, 1] - f0["box"][1, 0]) / (np.sqrt(3.0) / 2.0 * spacing))) - 1 if nx else None
    th = dict(CLASSIFIER_DEFAULTS, **thresholds)
    zg, zz, src = zbar_trace(cdir)
    old = classify_series(zg, zz, has_yield, per_column, psi6_drop, **th)
    counts = counts_of(defect_trace(cdir))
    shear = read_series(cdir / "shear.csv")
    kin, why = (None, "no relaxed frame") if nx is None else core_kinematics(shear, yield_index, nx, ny, spacing)
    out = defect_class(counts, has_yield, ratio=kin["ratio"] if kin else None)
    sxy_max = float(np.max(wall_mean(shear)[0])) if len(shear) else None
    out.update({k: v for k, v in old.items() if k != "class"})
    out.update(class_dz_psi6=old["class"], kinematics=kin, kinematics_reason=why,
               defect_counts=counts,
               sxy_max=sxy_max, natoms=natoms, thresholds=th, psi6_relaxed=psi["relaxed"], psi6_end=psi["end"],
               psi6_drop=psi6_drop,
               Zbar_start=float(zz[0]) if len(zz) else None,
               Zbar_at_0p13=value_at_strain(zg, zz, REFERENCE_STRAIN),
               Zbar_end=float(zz[-1]) if len(zz) else None,
               gamma_end=float(zg[-1]) if len(zg) else None,
               zbar_trace={"gamma": zg.tolist(), "Zbar": zz.tolist(), "source": src.tolist()})
    return out
