"""The dislocation's glide, from the core tracked during the shear (series column core_x, compute
dislocation/core: x unwrapped across the periodic box).

The paper's Fig. 1a states v_d = N_x v_w: each time the wall moves by b / N_x (b = alpha d, the lattice
spacing) the core glides one site b. In strain that wall displacement is one Peierls period
gamma_P = b / (N_x H) = 1 / (N_x (sqrt 3 / 2)(N_y + 1)) (inputs/include/peierls.lmp), so

    v_d / (N_x v_w) = (d core_x / d gamma) * gamma_P / b.

glide_measures fits that ratio over the glide (the samples after the first drop), and describes how steady
the glide is: the ratio over consecutive windows of a few Peierls periods (its spread), and the core's
displacement over each single Peierls period (stick: less than half a site; multi-site hops: more than one
and a half). Given the wall stress too, the stress side of the same periods: its mean, and its swing (max - min)
within each period, the saw-tooth of a core that sticks while the crystal loads and hops when it yields.

glide_onset is the strain from which the core glides for good; analysis.measures.yield_point.glide_peak, the headline
yield point of a glide case, is the first sigma_xy maximum that stands for WINDOW_PERIODS periods.
"""
import math

import numpy as np

WINDOW_PERIODS = 10        # window of the spread, in Peierls periods
MIN_PERIODS = 4            # fewer Peierls periods of glide than this: no measure


def peierls_strain(Nx, Ny):
    """The Peierls period of strain (inputs/include/peierls.lmp)."""
    return 1.0 / (Nx * math.sqrt(3.0) / 2.0 * (Ny + 1))


def glide_measures(gamma, core_x, start, Nx, Ny, b, window_periods=WINDOW_PERIODS, sxy=None):
    """v_d / (N_x v_w) and the steadiness of the glide from sample `start` (the first drop) to the end.

    gamma, core_x: the series (core_x in the same length unit as b; NaN where no core was found).
    Returns (dict, None) or (None, reason). The dict: ratio (least-squares slope, sign dropped: the core
    may glide either way), direction (+1/-1), periods (Peierls periods of glide), window_ratio_{mean,std,
    min,max} (over consecutive windows of window_periods periods), sites_per_period_{mean,std} and
    stick_fraction / multi_hop_fraction (single periods with |displacement| < 0.5 b / > 1.5 b),
    nan_fraction (samples without a core in the glide). With sxy (the wall stress series, any unit): sxy_mean over
    the glide, and sxy_swing_{mean,max}: the stress range within each Peierls period, over the periods."""
    g = np.asarray(gamma, float)[start:]
    x = np.asarray(core_x, float)[start:]
    ok = np.isfinite(x) & np.isfinite(g)
    sig = None if sxy is None else np.asarray(sxy, float)[start:]
    if b <= 0 or Nx <= 0 or Ny < 0:
        raise ValueError(f"need b > 0, Nx > 0, Ny >= 0 (got b = {b}, Nx = {Nx}, Ny = {Ny})")
    if not ok.any():
        return None, "no core position in the glide (core_x missing or NaN)"
    gp = peierls_strain(Nx, Ny)
    g_ok, x_ok = g[ok], x[ok]
    periods = (g_ok[-1] - g_ok[0]) / gp
    if periods < MIN_PERIODS:
        return None, f"glide spans {periods:.2g} Peierls periods (< {MIN_PERIODS})"
    to_ratio = gp / b
    slope = np.polyfit(g_ok, x_ok, 1)[0]
    direction = 1.0 if slope >= 0 else -1.0
    out = dict(ratio=abs(slope) * to_ratio, direction=int(direction), periods=float(periods),
               nan_fraction=float(1.0 - ok.mean()))
    # the ratio over consecutive windows
    edges = g_ok[0] + gp * window_periods * np.arange(int(periods // window_periods) + 1)
    ratios = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        w = (g_ok >= lo) & (g_ok <= hi)
        if w.sum() >= 3:
            ratios.append(direction * np.polyfit(g_ok[w], x_ok[w], 1)[0] * to_ratio)
    if ratios:
        r = np.array(ratios)
        out.update(window_ratio_mean=float(r.mean()), window_ratio_std=float(r.std()),
                   window_ratio_min=float(r.min()), window_ratio_max=float(r.max()), windows=len(r))
    # the core's displacement over each Peierls period (core_x interpolated at whole periods)
    grid = g_ok[0] + gp * np.arange(int(periods) + 1)
    sites = direction * np.diff(np.interp(grid, g_ok, x_ok)) / b
    out.update(sites_per_period_mean=float(sites.mean()), sites_per_period_std=float(sites.std()),
               stick_fraction=float(np.mean(np.abs(sites) < 0.5)),
               multi_hop_fraction=float(np.mean(np.abs(sites) > 1.5)))
    if sig is not None:
        g_s, s_s = g[np.isfinite(sig)], sig[np.isfinite(sig)]
        swings = [np.ptp(s_s[(g_s >= lo) & (g_s <= hi)]) for lo, hi in zip(grid[:-1], grid[1:])
                  if np.count_nonzero((g_s >= lo) & (g_s <= hi)) >= 2]
        out.update(sxy_mean=float(s_s[(g_s >= grid[0]) & (g_s <= grid[-1])].mean()),
                   sxy_swing_mean=float(np.mean(swings)) if swings else None,
                   sxy_swing_max=float(np.max(swings)) if swings else None)
    return out, None


def glide_onset(gamma, core_x, Nx, Ny, b, window_periods=WINDOW_PERIODS, min_ratio=0.5):
    """The strain from which the core glides for good: the start of the first window of window_periods
    Peierls periods from which every later window (one period apart) has |v_d| / (N_x v_w) >= min_ratio;
    None where the last window is slower than that (no sustained glide), or the track is shorter than a
    window. The direction is that of the whole track's mean slope."""
    g = np.asarray(gamma, float)
    x = np.asarray(core_x, float)
    ok = np.isfinite(g) & np.isfinite(x)
    g, x = g[ok], x[ok]
    gp = peierls_strain(Nx, Ny)
    span = window_periods * gp
    if len(g) < 2 or g[-1] - g[0] < span:
        return None
    starts = np.arange(g[0], g[-1] - span + 1e-15 * span, gp)
    speed = (np.interp(starts + span, g, x) - np.interp(starts, g, x)) / span * gp / b
    speed *= 1.0 if x[-1] >= x[0] else -1.0
    slow = np.nonzero(speed < min_ratio)[0]
    if len(slow) and slow[-1] == len(starts) - 1:
        return None
    return float(starts[slow[-1] + 1] if len(slow) else starts[0])
