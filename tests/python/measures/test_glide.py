"""analysis.measures.glide on synthetic core tracks with known answers, its refusals, and the Peierls period it
shares with inputs/include/peierls.lmp."""

import numpy as np
import pytest

from analysis.io.files import ROOT  # noqa: E402

from analysis.measures.glide import glide_measures, peierls_strain  # noqa: E402
from analysis.measures.yield_point import glide_peak  # noqa: E402

NX, NY, B = 150, 60, 0.93e-3
GP = peierls_strain(NX, NY)


def track(sites_of_period, samples=25, start_x=0.07):
    """gamma and core_x for a core that moves sites_of_period(k) sites during Peierls period k, as one
    jump in the middle of the period (the core hops; it does not slide)."""
    n = len(sites_of_period)
    gamma = np.arange(n * samples + 1) * GP / samples
    x = np.full(gamma.size, start_x)
    for k, s in enumerate(sites_of_period):
        x[k * samples + samples // 2:] += s * B
    return gamma, x


def test_steady_glide_is_one_site_per_period():
    g, x = track([1] * 60)
    m, why = glide_measures(g, x, 0, NX, NY, B)
    assert why is None
    assert m["ratio"] == pytest.approx(1.0, abs=0.02) and m["direction"] == 1
    assert m["sites_per_period_mean"] == pytest.approx(1.0) and m["sites_per_period_std"] == pytest.approx(0.0)
    assert m["stick_fraction"] == 0.0 and m["multi_hop_fraction"] == 0.0
    assert m["periods"] == pytest.approx(60.0) and m["windows"] == 6
    # the opposite way: the same ratio, direction -1
    m2, _ = glide_measures(g, -x, 0, NX, NY, B)
    assert m2["ratio"] == pytest.approx(m["ratio"]) and m2["direction"] == -1


def test_stick_slip_and_speed():
    # two sites every second period (stick-slip at the Peierls scale), same mean speed
    g, x = track([0, 2] * 30)
    m, _ = glide_measures(g, x, 0, NX, NY, B)
    assert m["ratio"] == pytest.approx(1.0, abs=0.03)
    assert m["stick_fraction"] == pytest.approx(0.5) and m["multi_hop_fraction"] == pytest.approx(0.5)
    assert m["sites_per_period_std"] == pytest.approx(1.0)
    # a core at half the wall's pace (v_d = Nx v_w / 2); the windows see a slowdown in the second half
    g, x = track([1] * 30 + [0, 1] * 15)
    m, _ = glide_measures(g, x, 0, NX, NY, B)
    assert m["window_ratio_min"] == pytest.approx(0.5, abs=0.06)
    assert m["window_ratio_max"] == pytest.approx(1.0, abs=0.06)
    assert m["window_ratio_std"] > 0.2


def test_stress_swing_per_period():
    """A saw-tooth stress of the Peierls period (loading, then a drop when the core hops): its swing."""
    g, x = track([1] * 40)
    phase = (g / GP) % 1.0
    sxy = 1e-5 + 2e-7 * phase                     # rises by 2e-7 over each period, drops at its end
    m, _ = glide_measures(g, x, 0, NX, NY, B, sxy=sxy)
    assert m["sxy_mean"] == pytest.approx(1.01e-5, rel=1e-3)
    assert m["sxy_swing_mean"] == pytest.approx(2e-7, rel=0.05) and m["sxy_swing_max"] <= 2e-7
    m, _ = glide_measures(g, x, 0, NX, NY, B, sxy=np.full(g.size, 3e-6))      # steady stress: no swing
    assert m["sxy_swing_mean"] == 0.0 and m["sxy_mean"] == pytest.approx(3e-6)
    assert "sxy_mean" not in glide_measures(g, x, 0, NX, NY, B)[0]


def test_start_nan_and_refusals():
    g, x = track([5] * 10 + [1] * 40)
    m, _ = glide_measures(g, x, 10 * 25, NX, NY, B)      # from the first drop on: the fast start excluded
    assert m["ratio"] == pytest.approx(1.0, abs=0.03)
    x2 = x.copy()
    x2[::7] = np.nan
    m2, _ = glide_measures(g, x2, 10 * 25, NX, NY, B)
    assert m2["nan_fraction"] == pytest.approx(1 / 7, abs=0.01) and m2["ratio"] == pytest.approx(m["ratio"], abs=0.01)
    m, why = glide_measures(g, np.full(g.size, np.nan), 0, NX, NY, B)
    assert m is None and "no core" in why
    m, why = glide_measures(g[:40], x[:40], 0, NX, NY, B)
    assert m is None and "Peierls periods" in why
    with pytest.raises(ValueError, match="b > 0"):
        glide_measures(g, x, 0, NX, NY, 0.0)


@pytest.mark.lammps
def test_peierls_period_matches_the_deck(tmp_path):
    from analysis.run.lammps_run import run_script
    inc = ROOT / "inputs" / "include" / "peierls.lmp"
    run_script(f"variable Nx index {NX}\nvariable Ny index {NY}\ninclude {inc}\n"
               f"print \"GP $(v_peierls_strain:%.15g)\" file {tmp_path}/gp.txt\n", tmp_path)
    assert float((tmp_path / "gp.txt").read_text().split()[1]) == pytest.approx(GP, rel=1e-13)


def test_glide_study_table_from_case_dirs(tmp_path):
    """analysis.studies.glide measures only finished glide cases with a core track, and says why it left
    the others out."""
    import csv
    import json
    import os
    from analysis.results.case_summary import ANALYSIS_DIGEST
    from analysis.io.series import COLUMNS, OPTIONAL_COLUMNS
    from analysis.cli.glide_study import main

    def case(name, cls, sites, core=True):
        d = tmp_path / "sweep" / name
        d.mkdir(parents=True)
        g, x = track(sites)
        cols = COLUMNS + OPTIONAL_COLUMNS
        rows = [",".join(cols)]
        for i, (gi, xi) in enumerate(zip(g, x)):
            vals = dict.fromkeys(cols, 0.0)
            vals.update(step=i, gamma=gi, core_x=xi if core else float("nan"), core_n=10)
            rows.append(",".join(str(vals[c]) for c in cols))
        (d / "shear.csv").write_text("\n".join(rows) + "\n")
        (d / "case.json").write_text(json.dumps({"variables": {"mu": "0.1"}}))
        (d / "done.json").write_text(json.dumps({"status": "complete"}))
        summary = {"analysis_digest": ANALYSIS_DIGEST, "parameters": {"Nx": NX, "Ny": NY, "alpha": 0.93, "d": 1e-3, "mu": 0.1, "rate": 0.07},
                   "results": {"yield": {"index": 25, "gamma": float(g[25]), "sxy": 0.0}},
                   "sweep": {"class": cls, "zbar_trace": [], "defect_counts": {}}}
        (d / "summary.json").write_text(json.dumps(summary))
        os.utime(d / "summary.json", (2e9, 2e9))          # newer than done.json: current
    case("a0.93_mu0.1", "glide", [1] * 40)
    case("a0.93_mu0.5", "breakage", [1] * 40)
    case("a0.93_mu0.2", "glide", [1] * 40, core=False)
    out = tmp_path / "glide.csv"
    assert main([str(tmp_path / "sweep"), "--csv", str(out), "--plot", str(tmp_path / "tracks.png")]) == 0
    assert (tmp_path / "tracks.png").read_bytes()[:4] == b"\x89PNG"
    rows = list(csv.DictReader(out.open()))
    assert [r["case"] for r in rows] == ["a0.93_mu0.1"]
    assert float(rows[0]["ratio"]) == pytest.approx(0.93e-3 / B, abs=0.03)   # b = alpha d
    assert float(rows[0]["stick_fraction"]) == 0.0
    with pytest.raises(SystemExit):
        main([str(tmp_path / "nowhere")])


def test_glide_onset_is_where_the_core_starts_gliding_for_good():
    from analysis.measures.glide import glide_onset
    # stuck for 30 periods, a false start of 5 periods, stuck 10 more, then one site per period for 50
    g, x = track([0] * 30 + [1] * 5 + [0] * 10 + [1] * 50)
    onset = glide_onset(g, x, NX, NY, B)
    # the first 10-period window at >= 0.5 sites per period for good starts 5 periods before the glide
    assert onset == pytest.approx((45 - 5 + 0.5) * GP, abs=0.51 * GP)
    assert glide_onset(g, -x, NX, NY, B) == onset                      # either way along x
    assert glide_onset(*track([1] * 40 + [0] * 20), NX, NY, B) is None  # stuck at the end: no onset
    assert glide_onset(*track([1] * 5), NX, NY, B) is None              # shorter than a window


def loading(slips, peak_at, n_periods=80, samples=25, modulus=0.1, plateau=0.9):
    """sigma_xy(gamma) of a glide case: a linear rise at `modulus` with precursor slips (gamma, size, hold: the
    stress falls by size and stays there while the slip takes up `hold` of strain, then the loading climbs
    on), to a peak at peak_at, then a saw-tooth plateau at `plateau` times the peak, a tooth per Peierls period."""
    g = np.arange(n_periods * samples + 1) * GP / samples
    elastic = g.copy()
    for at, _, hold in slips:
        elastic -= np.clip(g - at, 0.0, hold)
    s = modulus * elastic
    for at, size, hold in slips:
        s[(g > at) & (g <= at + hold)] -= size
    after = g > peak_at
    top = s[~after].max()
    s[after] = top * (plateau + 0.05 * ((g[after] - peak_at) / GP % 1.0))
    return g, s


def test_glide_peak_passes_over_recovered_slips():
    """The glide peak is the first maximum that stands for 10 Peierls periods: slips recovered within them
    are passed over (the 0.2 % first drop stops at the first), a slip that takes longer to recover is the peak,
    and a series that ends within the window of every candidate resolves none."""
    from analysis.measures.yield_point import find_yield, standing_peak
    peak_at = 40 * GP
    slips = [(10 * GP, 0.005 * 0.1 * 10 * GP, 3 * GP), (25 * GP, 0.01 * 0.1 * 22 * GP, 6 * GP)]
    g, s = loading(slips, peak_at)
    first = find_yield(g, s, drop_frac=0.002, abs_threshold=0.0)
    assert first.gamma == pytest.approx(10 * GP, abs=GP / 25)          # the first slip: a 0.5 % drop
    peak = glide_peak(g, s, None, NX, NY)
    assert peak.gamma == pytest.approx(peak_at, abs=GP / 25)
    assert peak.sxy == pytest.approx(0.1 * (peak_at - 9 * GP), rel=1e-6)
    # a slip held over 12 periods stands for 10: it is the peak
    g2, s2 = loading([(25 * GP, 0.01 * 0.1 * 25 * GP, 12 * GP)], peak_at)
    assert glide_peak(g2, s2, None, NX, NY).gamma == pytest.approx(25 * GP, abs=GP / 25)
    # the series ends 5 periods after the peak: not resolved, and the same with `start` past every sample
    keep = g <= peak_at + 5 * GP
    assert glide_peak(g[keep], s[keep], None, NX, NY) is None
    assert glide_peak(g, s, None, NX, NY, start=g[-1] + GP) is None
    # only samples past `after` can be the peak: the held slip is passed over, the true peak found
    assert glide_peak(g2, s2, None, NX, NY, after=30 * GP).gamma == pytest.approx(peak_at, abs=GP / 25)
    assert standing_peak(g, s, span=1e-12).gamma == pytest.approx(GP / 25)  # a step up at once: the first row
    with pytest.raises(ValueError):
        standing_peak(g, s, span=0.0)


def test_headline_yield_is_the_glide_peak_of_glide_and_the_first_drop_else():
    from analysis.results.sweep import EVENT_FIRST_DROP, EVENT_GLIDE_PEAK, headline_yield
    drop, peak = dict(sxy=1.0, syy=10.0, gamma=0.01), dict(sxy=1.1, syy=10.0, gamma=0.012)
    assert headline_yield("glide", drop, peak) == (EVENT_GLIDE_PEAK, peak)
    assert headline_yield("glide", drop, None) == (EVENT_FIRST_DROP, drop)
    assert headline_yield("breakage", drop, peak) == (EVENT_FIRST_DROP, drop)
    assert headline_yield("breakage", None, peak) == (None, None)
