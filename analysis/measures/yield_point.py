"""Yield point of a shear run: the first drop of the shear stress (paper, Introduction para. 3: "the term
'yielding' refers mechanically to the event marked by the first drop in shear stress"; Fig. 3a marks it
with vertical lines, and sigma*_xy, sigma*_yy of Fig. 4 are the stresses there).

The rule (docs/analysis.md), the same as the deck's stop rule (inputs/include/yield_stop.lmp)
----------------------------------------------------------------------------------------------
s = sigma_xy/E is the mean of the top- and bottom-wall values (they differ only by the inertia of the bulk).
With M_j = max(s_0..s_j) the running maximum and p_j its (first) index, the threshold at sample j is

    thr_j = max(drop_frac * |M_j|, floor),   floor = abs_threshold  if given,  else  noise_k * noise

and the first drop is the first j with

    M_j - s_j > thr_j      (the stress fell from its running maximum by more than the threshold)
    M_j - s_0 > thr_j      (after rising from its first value by more than the threshold)
    gamma_j > after        (past the start: the slip of frictional stress left by the relaxation)

holding for `min_drop_samples` consecutive samples. With `start` (rate stepping, inputs/include/approach.lmp)
only the samples at gamma >= start count, s_0 and the running maximum included. The yield point is p_j, the
running maximum before that drop: gamma* = gamma[p], sigma*_xy/E = s[p], sigma*_yy/E = mean wall sigma_yy/E at p.

A deck records its rule in the case's params.json (yield_drop, yield_floor, yield_after as a strain, and with
rate stepping the strain the search starts at); yield_rule_of_case reads it back (analysis.io.params), so a
case is analysed with the rule it ran with. The defaults below serve
series without a deck rule: a 5 % drop above a floor of 10 times the noise of the early series, estimated
as the robust scale of second differences, 1.4826*MAD(diff2)/sqrt(6) (a straight or gently curved rise has
second differences ~0, white noise of std sigma has std sqrt(6)*sigma; the largest drawdown of N white-noise
samples is ~6.5 sigma for N = 1e3, ~7.7 sigma for N = 1e4, so k = 10 keeps pure noise from reading as a
yield). Every yield point reports its drop and drop/noise, and the largest earlier drawdown over the
threshold: near 1, an earlier slip only just stayed under it, and the yield point is fragile.

No drop found -> None ("no yield"); fewer than min_points (default 8) usable samples -> None as well.
CLI:  /usr/bin/python3 -m analysis yield runs/case [--drop-frac 0.05 ...]  (prints JSON: the first drop and
the glide peak by the case's own rule, as its summary.json has them; a CSV outside a case directory, with no
params.json beside it, gets the defaults below)
"""
import math
from pathlib import Path
from dataclasses import asdict, dataclass

import numpy as np

from ..io.params import case_parameters, yield_rule
from .glide import WINDOW_PERIODS, peierls_strain

DEFAULTS = dict(drop_frac=0.05, noise_k=10.0, abs_threshold=None, noise_window=0.2, noise_min_points=8,
                min_points=8, min_drop_samples=1, after=0.0, start=None)


@dataclass
class YieldPoint:
    index: int            # row of the yield point in the input arrays
    gamma: float          # gamma*
    sxy: float            # sigma*_xy/E (mean of both walls)
    syy: float            # sigma*_yy/E (mean of both walls), nan when not given
    drop_index: int       # first row where the drop criterion holds
    drop_gamma: float
    threshold: float      # thr at the drop row
    noise: float          # noise estimate of the early series (estimate_noise)
    drop: float           # M - s at the drop row
    drop_over_noise: float  # drop / noise (inf for a noise-free series)
    # the largest drawdown over threshold among the earlier samples that could have been the drop (past
    # `after`, risen, below an earlier running maximum than the drop's): near 1, a slip just under the
    # threshold came first, and the yield point hangs on it
    earlier_drop_over_threshold: float = 0.0

    def as_dict(self):
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in asdict(self).items()}


def estimate_noise(s, window=DEFAULTS["noise_window"], min_points=DEFAULTS["noise_min_points"]):
    """Robust white-noise std of the early part of s: 1.4826*MAD(second differences)/sqrt(6) over the
    first max(min_points, window*len(s)) samples. 0.0 for a smooth series; nan if fewer than 3 samples."""
    s = np.asarray(s, float)
    n = min(len(s), max(int(min_points), int(math.ceil(window * len(s)))))
    if n < 3:
        return float("nan")
    d2 = np.diff(s[:n], 2)
    return float(1.4826 * np.median(np.abs(d2 - np.median(d2))) / math.sqrt(6.0))


def find_yield(gamma, sxy, syy=None, *, drop_frac=DEFAULTS["drop_frac"], noise_k=DEFAULTS["noise_k"],
               abs_threshold=DEFAULTS["abs_threshold"], noise_window=DEFAULTS["noise_window"],
               noise_min_points=DEFAULTS["noise_min_points"], min_points=DEFAULTS["min_points"],
               min_drop_samples=DEFAULTS["min_drop_samples"], after=DEFAULTS["after"], start=DEFAULTS["start"]):
    """First-drop yield point of sigma_xy(gamma) (rule in the module docstring), or None.

    gamma, sxy, syy: 1-d arrays of equal length in strain order; rows with a non-finite gamma or sxy are
    skipped (indices still refer to the input arrays). Returns a YieldPoint or None (no drop, or fewer
    than min_points usable rows).
    """
    gamma = np.asarray(gamma, float)
    sxy = np.asarray(sxy, float)
    if gamma.shape != sxy.shape or gamma.ndim != 1:
        raise ValueError(f"gamma and sxy must be 1-d of equal length, got {gamma.shape} and {sxy.shape}")
    syy_arr = np.full_like(sxy, np.nan) if syy is None else np.asarray(syy, float)
    if syy_arr.shape != sxy.shape:
        raise ValueError(f"syy has shape {syy_arr.shape}, sxy {sxy.shape}")
    if not 0.0 <= drop_frac < 1.0:
        raise ValueError(f"drop_frac = {drop_frac} must be in [0, 1)")
    if abs_threshold is not None and not abs_threshold >= 0.0:
        raise ValueError(f"abs_threshold = {abs_threshold} must be >= 0")
    if min_drop_samples < 1:
        raise ValueError("min_drop_samples must be >= 1")

    usable = np.isfinite(gamma) & np.isfinite(sxy)
    if start is not None:
        usable &= gamma >= start
    rows = np.nonzero(usable)[0]
    if len(rows) < max(int(min_points), 3):
        return None
    s = sxy[rows]

    noise = estimate_noise(s, noise_window, noise_min_points)
    floor = noise_k * noise if abs_threshold is None else float(abs_threshold)

    running_max = np.maximum.accumulate(s)
    # first index of the running maximum, and the minimum up to it
    is_new_max = np.empty(len(s), bool)
    is_new_max[0] = True
    is_new_max[1:] = s[1:] > running_max[:-1]
    peak = np.maximum.accumulate(np.where(is_new_max, np.arange(len(s)), 0))
    thr = np.maximum(drop_frac * np.abs(running_max), floor)
    drawdown = running_max - s
    rise = running_max - s[0]
    hit = (drawdown > thr) & (rise > thr) & (gamma[rows] > after)
    if min_drop_samples > 1:
        # the drop must persist: min_drop_samples consecutive hits below the same running maximum
        run = np.zeros(len(s), int)
        for j in range(len(s)):
            run[j] = (run[j - 1] + 1 if j and hit[j - 1] and peak[j - 1] == peak[j] else 1) if hit[j] else 0
        starts = np.nonzero(run >= min_drop_samples)[0]
        first = starts[0] - min_drop_samples + 1 if len(starts) else None
    else:
        idx = np.nonzero(hit)[0]
        first = idx[0] if len(idx) else None
    if first is None:
        return None
    p = int(peak[first])
    i, j = int(rows[p]), int(rows[first])
    drop = float(drawdown[first])
    # samples falling from an earlier maximum than the drop's own (the drop's own fall toward the threshold is
    # not an earlier slip)
    could = ((rise > thr) & (gamma[rows] > after) & (peak < p))[:first]
    ratio = np.divide(drawdown[:first], thr[:first], out=np.zeros(first), where=thr[:first] > 0)
    earlier = float(ratio[could].max()) if could.any() else 0.0
    return YieldPoint(index=i, gamma=float(gamma[i]), sxy=float(sxy[i]), syy=float(syy_arr[i]),
                      drop_index=j, drop_gamma=float(gamma[j]), threshold=float(thr[first]), noise=noise,
                      drop=drop, drop_over_noise=drop / noise if noise > 0 else float("inf"),
                      earlier_drop_over_threshold=earlier)


@dataclass
class Peak:
    index: int            # row of the peak in the input arrays
    gamma: float
    sxy: float            # sigma_xy/E there (mean of both walls)
    syy: float            # sigma_yy/E there, nan when not given

    def as_dict(self):
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in asdict(self).items()}


def standing_peak(gamma, sxy, syy=None, *, span, start=None, after=0.0):
    """The first maximum of sigma_xy that stands for `span` of strain: the first sample that is the running
    maximum (of the usable samples, from `start` on) and that no sample in (gamma_i, gamma_i + span] exceeds.
    A slip that the loading recovers within `span` is passed over. Only samples past `after` can be the peak.
    None when the series ends less than `span` after every candidate (it cannot tell), or has no usable row."""
    gamma = np.asarray(gamma, float)
    sxy = np.asarray(sxy, float)
    if gamma.shape != sxy.shape or gamma.ndim != 1:
        raise ValueError(f"gamma and sxy must be 1-d of equal length, got {gamma.shape} and {sxy.shape}")
    if not span > 0.0:
        raise ValueError(f"span = {span} must be > 0")
    syy_arr = np.full_like(sxy, np.nan) if syy is None else np.asarray(syy, float)
    usable = np.isfinite(gamma) & np.isfinite(sxy)
    if start is not None:
        usable &= gamma >= start
    rows = np.nonzero(usable)[0]
    if not len(rows):
        return None
    g, s = gamma[rows], sxy[rows]
    running_max = np.maximum.accumulate(s)
    for i in np.nonzero((s >= running_max) & (g > after))[0]:
        hi = np.searchsorted(g, g[i] + span, side="right")
        if hi == len(g) and g[-1] < g[i] + span:
            return None
        if s[i + 1:hi].max(initial=-np.inf) <= s[i]:
            j = int(rows[i])
            return Peak(index=j, gamma=float(gamma[j]), sxy=float(sxy[j]), syy=float(syy_arr[j]))
    return None


def glide_peak(gamma, sxy, syy, Nx, Ny, start=None, after=0.0):
    """The yield point of glide: the first maximum of sigma_xy that it does not exceed over the next
    WINDOW_PERIODS Peierls periods (standing_peak). The precursor slips on the way up are hops of the core that
    the loading recovers within a few periods; the stress stops rising for good where the core first carries
    the imposed strain (v_d = N_x v_w), about a window after analysis.measures.glide.glide_onset (docs/analysis.md).
    None where the series ends too soon after every candidate."""
    return standing_peak(gamma, sxy, syy, span=WINDOW_PERIODS * peierls_strain(Nx, Ny), start=start, after=after)


def yield_rule_of_case(case_dir):
    """The deck's own stop rule of a case as find_yield parameters: {'drop_frac', 'abs_threshold', 'after'}
    (and 'start' for a rate-stepped shear), from its params.json (analysis.io.params.yield_rule); {} for a case
    that records none."""
    return yield_rule(case_dir)


def yield_from_series(series, **params):
    """find_yield on a case series (read_series / read_series_dict output): mean of the two walls."""
    from ..io.series import wall_mean
    sxy, syy = wall_mean(series)
    return find_yield(series["gamma"], sxy, syy, **params)


def yield_report(csv_path, Nx=None, Ny=None, **params):
    """JSON-ready dict for a shear.csv: {'file', 'samples', 'params', 'yield': {...} or None, 'reason',
    'glide_peak': {...} or None}; the glide peak needs the crystal's Nx, Ny (its Peierls period), and is
    searched from the rule's start and past its after."""
    from ..io.series import read_series, wall_mean
    series = read_series(csv_path)
    used = dict(DEFAULTS, **params)
    yp = yield_from_series(series, **used)
    out = {"file": str(csv_path), "samples": int(len(series)), "params": used}
    if yp is not None:
        out["yield"] = yp.as_dict()
        out["yield"]["step"] = int(series["step"][yp.index])
        out["reason"] = "first drop of sigma_xy found"
    else:
        out["yield"] = None
        n_ok = int(np.sum(np.isfinite(series["gamma"])))
        out["reason"] = (f"series too short ({n_ok} samples < min_points = {used['min_points']})"
                         if n_ok < max(used["min_points"], 3) else "no drop of sigma_xy beyond the threshold")
    peak = None
    if Nx is not None and Ny is not None and len(series):
        sxy, syy = wall_mean(series)
        peak = glide_peak(series["gamma"], sxy, syy, int(Nx), int(Ny), start=used["start"], after=used["after"])
    out["glide_peak"] = peak.as_dict() if peak else None
    return out


def case_report(path, **overrides):
    """yield_report of a case (its directory, or a shear.csv, whose directory is taken as its case) with the
    case's own rule (yield_rule_of_case; DEFAULTS where that directory records none), the given non-None
    overrides on top, and its Nx, Ny (analysis.io.params.case_parameters): the same first drop and glide peak as
    the case's summary.json. A noise_k override drops the deck's absolute floor, which would replace it."""
    path = Path(path)
    case = path if path.is_dir() else path.parent
    csv_path = case / "shear.csv" if path.is_dir() else path
    deck_rule = yield_rule_of_case(case)
    rule = dict(deck_rule)
    if overrides.get("noise_k") is not None and overrides.get("abs_threshold") is None:
        rule.pop("abs_threshold", None)
    rule.update({k: v for k, v in overrides.items() if v is not None})
    p = case_parameters(case)
    out = yield_report(csv_path, Nx=p.get("Nx"), Ny=p.get("Ny"), **rule)
    out["rule_source"] = "deck" if deck_rule else "defaults"
    return out
