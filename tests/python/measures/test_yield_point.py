"""analysis.measures.yield_point: the first-drop yield rule on synthetic series with known answers, and on a real
small run of the deck.

Synthetic series: sigma_xy/E rises linearly to a peak at a known sample, drops, and goes on; Gaussian
noise of several amplitudes is added (fixed seeds). The rule must put the yield point within one sample
of the true peak while the noise is below the rise per sample, find nothing in noise alone or in a pure
rise, ignore dips below the relative threshold, and pick the first of several drops.
"""
import json
import subprocess
import sys

import numpy as np
import pytest

from analysis.io.files import ROOT  # noqa: E402

from analysis.run.lammps_run import run_case  # noqa: E402
from analysis.io.series import read_series, wall_mean  # noqa: E402
from analysis.measures.yield_point import DEFAULTS, estimate_noise, find_yield, yield_from_series, yield_report  # noqa: E402

N = 400            # samples
PEAK_INDEX = 200   # true yield sample
PEAK = 1.0e-3      # sigma*_xy/E
STEP = PEAK / PEAK_INDEX   # rise per sample (5e-6)


def rise_and_drop(noise=0.0, seed=0, drop=0.3, n=N, peak_index=PEAK_INDEX, after_slope=0.0):
    """gamma, sigma: linear rise by STEP per sample to its peak at peak_index (PEAK for the default), a drop by
    the fraction `drop` of it on the next sample, then a
    plateau (with after_slope per sample), plus N(0, noise) on every sample."""
    gamma = np.linspace(0.0, 0.2, n)
    i = np.arange(n)
    s = np.where(i <= peak_index, STEP * i, STEP * peak_index * (1.0 - drop) + after_slope * (i - peak_index - 1))
    rng = np.random.default_rng(seed)
    return gamma, s + noise * rng.standard_normal(n)


# ---- known answers ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("noise", [0.0, 1.0e-3 * STEP, 1.0e-2 * STEP, 0.1 * STEP, 0.25 * STEP])
@pytest.mark.parametrize("seed", range(5))
def test_rise_then_drop_found_within_one_sample(noise, seed):
    gamma, s = rise_and_drop(noise, seed)
    syy = np.full(N, 0.0175) + 0.001 * gamma
    yp = find_yield(gamma, s, syy)
    assert yp is not None
    assert abs(yp.index - PEAK_INDEX) <= 1
    assert yp.drop_index == PEAK_INDEX + 1           # the drop is seen on the first sample after the peak
    assert yp.gamma == gamma[yp.index] and yp.sxy == s[yp.index] and yp.syy == syy[yp.index]
    assert abs(yp.sxy - PEAK) <= 1.5 * STEP + 5 * noise


@pytest.mark.parametrize("noise_frac", [0.005, 0.01])
def test_large_noise_still_near_the_peak(noise_frac):
    """Noise above the rise per sample (1-2 % of the peak): the running maximum may sit a few samples
    early, but the stress there is within the noise of the true peak and the drop is the real one."""
    for seed in range(10):
        noise = noise_frac * PEAK
        gamma, s = rise_and_drop(noise, seed)
        yp = find_yield(gamma, s)
        assert yp is not None
        assert PEAK_INDEX - 6 * noise / STEP <= yp.index <= PEAK_INDEX
        assert yp.drop_index == PEAK_INDEX + 1
        assert abs(yp.sxy - PEAK) < 4 * noise


@pytest.mark.parametrize("seed", range(20))
@pytest.mark.parametrize("offset", [0.0, 1.0e-3])
def test_noise_alone_is_no_yield(seed, offset):
    rng = np.random.default_rng(100 + seed)
    gamma = np.linspace(0, 0.2, 1000)
    assert find_yield(gamma, offset + 1.0e-6 * rng.standard_normal(1000)) is None


@pytest.mark.parametrize("noise", [0.0, 0.1 * STEP, 2 * STEP])
def test_pure_linear_rise_is_no_yield(noise):
    for seed in range(5):
        gamma = np.linspace(0, 0.2, N)
        s = STEP * np.arange(N) + noise * np.random.default_rng(seed).standard_normal(N)
        assert find_yield(gamma, s) is None


def test_dips_below_threshold_do_not_trigger():
    """Single-sample dips of 3 % (< drop_frac = 5 %) along the rise are not a yield; 8 % dips are."""
    gamma = np.linspace(0, 0.2, N)
    base = STEP * (np.arange(N) + 1)
    spikes = np.arange(37, N, 37)
    small = base.copy()
    small[spikes] *= 0.97
    assert find_yield(gamma, small) is None
    big = base.copy()
    big[spikes] *= 0.92
    yp = find_yield(gamma, big)
    assert yp is not None and yp.drop_index == spikes[0] and yp.index == spikes[0] - 1


def test_earlier_drop_over_threshold_is_the_nearest_miss():
    """A noise-free rise with one 3 % dip before a 30 % drop (drop_frac 5 %): the yield point reports the dip
    as 0.6 of the threshold; without the dip it reports 0; a dip before the rise or `after` does not count."""
    gamma, s = rise_and_drop(peak_index=200, drop=0.3)
    yp = find_yield(gamma, s, abs_threshold=0.0)
    assert yp is not None and yp.earlier_drop_over_threshold == 0.0
    dipped = s.copy()
    dipped[120] = 0.97 * s[119]      # 3 % below the running maximum s[119]
    yp = find_yield(gamma, dipped, abs_threshold=0.0)
    assert yp.index == PEAK_INDEX and yp.earlier_drop_over_threshold == pytest.approx(0.6, rel=1e-9)
    assert find_yield(gamma, dipped, abs_threshold=0.0, after=gamma[121]).earlier_drop_over_threshold == 0.0
    assert find_yield(gamma, dipped, abs_threshold=0.0, drop_frac=0.02).index == 119     # now the dip is the drop
    # the drop's own fall toward the threshold, over several samples, is not an earlier slip
    gradual = s.copy()
    gradual[201:] = s[200] * (1 - 0.012 * np.minimum(np.arange(1, N - 200), 10))
    yp = find_yield(gamma, gradual, abs_threshold=0.0)
    assert yp.index == PEAK_INDEX and yp.drop_index == 205 and yp.earlier_drop_over_threshold == 0.0


def test_plateau_wander_is_no_yield():
    """A rise into a plateau that wanders by +-1.5 % (a gliding dislocation in a small box) has no drop."""
    gamma = np.linspace(0, 0.2, N)
    s = PEAK * (1 - np.exp(-gamma / 0.02)) * (1 + 0.015 * np.sin(2 * np.pi * gamma / 0.013))
    assert find_yield(gamma, s) is None


def test_first_of_several_drops():
    gamma, s = rise_and_drop(0.1 * STEP, seed=3, peak_index=100, drop=0.2, after_slope=1.5 * STEP)
    # a second, larger drop later
    s[300:] -= 0.6 * s[299]
    yp = find_yield(gamma, s)
    assert yp is not None and abs(yp.index - 100) <= 1 and yp.drop_index == 101


def test_initial_dip_is_not_a_yield():
    """A run that first dips below its starting value (as mu = 0 runs do) has nothing to yield from: the
    drop from sample 0 is ignored; the later peak is the yield point."""
    gamma = np.linspace(0, 0.2, N)
    i = np.arange(N)
    s = np.where(i < 20, -STEP * i, -20 * STEP + 2 * STEP * (i - 20))
    s = np.where(i > 150, 0.5 * s[150], s)
    yp = find_yield(gamma, s)
    assert yp is not None and yp.index == 150 and yp.drop_index == 151


def test_min_drop_samples_ignores_a_glitch():
    gamma, s = rise_and_drop(0.0, peak_index=200)
    s[80] *= 0.5   # one-sample glitch
    assert find_yield(gamma, s).drop_index == 80
    yp = find_yield(gamma, s, min_drop_samples=2)
    assert yp.index == PEAK_INDEX and yp.drop_index == PEAK_INDEX + 1


def test_absolute_threshold_and_drop_frac():
    gamma, s = rise_and_drop(0.0, drop=0.3)
    assert find_yield(gamma, s, abs_threshold=0.5 * PEAK) is None      # floor above the 30 % drop
    assert find_yield(gamma, s, abs_threshold=0.1 * PEAK).index == PEAK_INDEX
    assert find_yield(gamma, s, drop_frac=0.35) is None                # relative threshold above it
    assert find_yield(gamma, s, drop_frac=0.25).index == PEAK_INDEX


def test_short_and_nonfinite_series(tmp_path):
    assert find_yield([0.0, 0.1, 0.2], [0.0, 1.0, 0.0]) is None        # too short
    gamma, s = rise_and_drop(0.0)
    s[10] = np.nan                                                      # a bad row is skipped
    yp = find_yield(gamma, s)
    assert yp.index == PEAK_INDEX and yp.sxy == s[PEAK_INDEX]
    csv = tmp_path / "short.csv"
    csv.write_text("step,time,gamma,sxy_top,syy_top,sxy_bot,syy_bot,Zbar,ke\n"
                   "0,0,0,0,0.01,0,0.01,6,0\n1000,0.1,0.001,1e-4,0.01,1e-4,0.01,6,0\n")
    rep = yield_report(csv)
    assert rep["yield"] is None and "too short" in rep["reason"]


def test_noise_estimate():
    rng = np.random.default_rng(7)
    gamma = np.linspace(0, 0.2, 2000)
    s = 0.01 * gamma + 3e-6 * rng.standard_normal(2000)
    assert estimate_noise(s) == pytest.approx(3e-6, rel=0.15)
    assert estimate_noise(0.01 * gamma + 0.2 * gamma ** 2) < 1e-12      # smooth curve: no noise


# ---- a real run --------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def real_case(tmp_path_factory):
    """Nx = 20, Ny = 10, mu = 0.3, fast shear (rate 0.1/s): sigma_xy peaks near gamma = 0.10 and has
    fallen by 5 % by gamma = 0.12 (about 7 s)."""
    out = tmp_path_factory.mktemp("yield_case")
    run_case(out, Nx=20, Ny=10, mu=0.3, relax_steps=20000, rate=0.1, strain=0.14, out_every=500,
             snap_strain=0.07, timeout=300)
    return out


@pytest.mark.lammps
def test_real_run_yield(real_case):
    series = read_series(real_case / "shear.csv")
    sxy, syy = wall_mean(series)
    yp = yield_from_series(series)
    assert yp is not None
    assert yp.gamma > 0 and yp.sxy > 0
    assert yp.gamma == series["gamma"][yp.index]
    assert yp.sxy == sxy[yp.index] and yp.syy == syy[yp.index]       # sigma* is the series value there
    assert yp.sxy == np.max(sxy[:yp.drop_index + 1])                 # the running maximum before the drop
    assert sxy[yp.drop_index] < (1 - DEFAULTS["drop_frac"]) * yp.sxy
    # no earlier sample fell by more than the threshold below its running maximum (this run rises from 0)
    before = slice(0, yp.drop_index)
    drawdown = np.maximum.accumulate(sxy)[before] - sxy[before]
    assert np.all(drawdown <= np.maximum(DEFAULTS["drop_frac"] * np.maximum.accumulate(sxy)[before],
                                         DEFAULTS["noise_k"] * yp.noise))
    assert yp.index < yp.drop_index < len(series)

    # the CLI prints the same point as JSON (this deck ran without a yield rule: the defaults)
    proc = subprocess.run([sys.executable, "-m", "analysis", "yield", str(real_case / "shear.csv")],
                          cwd=str(ROOT), capture_output=True, text=True, timeout=60,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 0, proc.stderr
    rep = json.loads(proc.stdout)
    assert rep["yield"]["index"] == yp.index and rep["yield"]["sxy"] == yp.sxy
    assert rep["yield"]["step"] == int(series["step"][yp.index])


def test_start_ignores_the_dip_of_a_rate_step():
    """Rate stepping: the turn to the slow rate lowers the damping part of sigma_xy, a dip larger than the
    threshold. With start at the strain where the slow rate is reached, the samples before it (the dip's
    maximum included) do not count and the later first drop is found; without it the dip reads as the yield."""
    gamma = np.linspace(0, 0.03, N)
    i = np.arange(N)
    s = 1e-3 * gamma / 0.03 + 1e-4                          # elastic loading
    s = np.where((i >= 100) & (i < 104), s - 2e-5 * (i - 100) / 4, s)    # the turn: a 2e-5 dip over 4 samples
    s = np.where(i >= 104, s - 2e-5, s)
    s = np.where(i > 300, s[300] * 0.9, s)                  # the real first drop after sample 300
    dip = find_yield(gamma, s, drop_frac=0.002, abs_threshold=1e-7)
    assert dip is not None and dip.index < 110
    yp = find_yield(gamma, s, drop_frac=0.002, abs_threshold=1e-7, start=gamma[120])
    assert yp is not None and yp.index == 300 and yp.drop_index == 301


def test_rule_of_a_rate_stepped_case_has_its_start(tmp_path):
    from analysis.measures.yield_point import yield_rule_of_case
    (tmp_path / "log.lammps").write_text(
        'print "Yield search starts at strain ${approach_strain} (step ${approach_end}, rate stepping)"\n'
        "Yield search starts at strain 0.0190531 (step 8261, rate stepping)\n"
        "Yield rule: yield_drop 0.002 yield_floor 1e-7 yield_after 6.3e-05\n")
    assert yield_rule_of_case(tmp_path) == {"drop_frac": 0.002, "abs_threshold": 1e-7, "after": 6.3e-05,
                                            "start": 0.0190531}


def test_every_way_of_asking_gives_the_case_rule(tmp_path):
    """The CLI on a case directory or on its shear.csv, case_report and the case's summary.json give the same
    first drop and glide peak, by the rule the deck logged (a 0.2 % drop here, which catches a 0.5 % slip the
    5 % default passes over); an explicit option overrides the deck's rule."""
    from analysis.results.case_summary import summarize
    from analysis.measures.glide import peierls_strain
    from analysis.io.series import COLUMNS, OPTIONAL_COLUMNS
    from analysis.cli.yield_point import main
    from analysis.measures.yield_point import case_report
    nx, ny = 150, 60
    gp = peierls_strain(nx, ny)
    g = np.arange(2001) * gp / 25
    s = 0.1 * (g - np.clip(g - 10 * gp, 0.0, 3 * gp))               # a slip at 10 periods takes up 3 of strain
    s[(g > 10 * gp) & (g <= 13 * gp)] -= 0.005 * 0.1 * 10 * gp       # ... and drops the stress by 0.5 %
    s[g > 40 * gp] = s[g <= 40 * gp].max() * 0.9                     # the glide peak, then a plateau
    cols = COLUMNS + OPTIONAL_COLUMNS
    rows = [",".join(cols)]
    for i, (gi, si) in enumerate(zip(g, s)):
        v = dict.fromkeys(cols, 0.0)
        v.update(step=i, gamma=gi, sxy_top=si, sxy_bot=si, syy_top=-1e-2, syy_bot=-1e-2, Zbar=6.0)
        rows.append(",".join(str(v[c]) for c in cols))
    (tmp_path / "shear.csv").write_text("\n".join(rows) + "\n")
    (tmp_path / "log.lammps").write_text(f"fix lat all dislocation/lattice {nx} {ny} 0.93 0.001 2500\n"
                                         "Yield rule: yield_drop 0.002 yield_floor 1e-07 yield_after 1e-05\n")
    (tmp_path / "done.json").write_text(json.dumps({"status": "complete"}))
    from_dir, from_csv = case_report(tmp_path), case_report(tmp_path / "shear.csv")
    assert from_dir == from_csv and from_dir["rule_source"] == "deck"
    assert from_dir["yield"]["gamma"] == pytest.approx(10 * gp, abs=gp / 25)       # the 0.2 % rule's slip
    assert from_dir["glide_peak"]["gamma"] == pytest.approx(40 * gp, abs=gp / 25)
    assert find_yield(g, s) is None or find_yield(g, s).gamma > 11 * gp          # the 5 % default: not the slip
    summary = summarize(tmp_path)["results"]
    assert summary["yield"]["sxy"] == from_dir["yield"]["sxy"]
    assert summary["glide_peak"] == from_dir["glide_peak"]
    proc = subprocess.run([sys.executable, "-m", "analysis", "yield", str(tmp_path)], cwd=str(tmp_path),
                          capture_output=True, text=True, timeout=60, env={"PATH": "/usr/bin:/bin",
                                                                          "PYTHONPATH": str(ROOT)})
    assert proc.returncode == 0, proc.stderr
    cli = json.loads(proc.stdout)
    assert cli["yield"]["sxy"] == from_dir["yield"]["sxy"] and cli["glide_peak"] == from_dir["glide_peak"]
    assert case_report(tmp_path, drop_frac=0.05)["params"]["drop_frac"] == 0.05
    # --noise-k replaces the deck's absolute floor (which would otherwise override it)
    assert case_report(tmp_path)["params"]["abs_threshold"] == 1e-7
    assert case_report(tmp_path, noise_k=20.0)["params"]["abs_threshold"] is None
    assert main([str(tmp_path / "nowhere")]) == 2
