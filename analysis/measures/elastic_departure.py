"""Where a shear's sigma_xy(gamma) leaves its elastic line before the first drop.

At the fast rate of a two-pass preset a breakage case's early slip (its first drop at the slow rate) only
bends sigma_xy: on the 20 grid cases where pass 1 bent, the slow first drop came at or after the strain where
it began to (docs/notebook/2026-12-accuracy-vs-cost.md §5.19). The departure fraction is the first f >= start
at which the slope of sigma_xy over gamma in [f, f + window] gamma_f, fitted by least squares, is below
slope_frac times the slope over [ref[0], ref[1]] gamma_f (gamma_f: the first-drop strain), or above
1/slope_frac times it: then sigma_xy is not one elastic line (at alpha 0.99, mu 0.083 a staircase of slips,
whose first drop at the slow rate came at 0.36 gamma_f), and no later turn is safe. The windows end at stop
gamma_f: the last rows before a drop bend in every case. analysis.studies.second_pass turns a breakage pass 2 to
the slow rate before that fraction.
"""
import numpy as np

DEFAULTS = dict(ref=(0.1, 0.3), start=0.3, stop=0.95, window=0.05, slope_frac=0.8, min_points=8)


def _slope(gamma, sxy, lo, hi, min_points):
    k = (gamma >= lo) & (gamma <= hi)
    if np.count_nonzero(k) < min_points or np.ptp(gamma[k]) <= 0:
        return None
    return float(np.polyfit(gamma[k], sxy[k], 1)[0])


def departure_fraction(gamma, sxy, gamma_f, *, ref=DEFAULTS["ref"], start=DEFAULTS["start"],
                       stop=DEFAULTS["stop"], window=DEFAULTS["window"], slope_frac=DEFAULTS["slope_frac"],
                       min_points=DEFAULTS["min_points"]):
    """The departure fraction (start + i window) of a series whose first drop is at gamma_f, or None when
    the slope stays within [slope_frac, 1/slope_frac] of the reference slope in every window up to stop gamma_f.
    Where a slope cannot be measured (fewer than min_points rows in its window, or a reference slope that
    is not positive), the answer is the earliest fraction it could be, as if sigma_xy had bent there."""
    gamma, sxy = np.asarray(gamma, float), np.asarray(sxy, float)
    if not (np.isfinite(gamma_f) and gamma_f > 0):
        raise ValueError(f"gamma_f = {gamma_f} must be a number > 0")
    s0 = _slope(gamma, sxy, ref[0] * gamma_f, ref[1] * gamma_f, min_points)
    if s0 is None or not s0 > 0:
        return start
    for i in range(int(np.floor((stop - start) / window + 1e-9))):
        f = round(start + i * window, 10)
        s = _slope(gamma, sxy, f * gamma_f, (f + window) * gamma_f, min_points)
        if s is None or not slope_frac * s0 <= s <= s0 / slope_frac:
            return f
    return None
