"""The deck's glide-peak stop (shear_stop peak: inputs/include/yield_stop.lmp, fix yield/peak) and
analysis.measures.yield_point.standing_peak, the glide peak's definition, are one rule.

As in test_yield_stop_rule.py, LAMMPS runs the include file on synthetic wall stresses (one atom, nothing
simulated) and numpy evaluates the same formulas at the same samples. The deck must halt on the first sample
at which both its rules have fired: the first drop seen, and the glide peak confirmed. There the series cut
at the halt gives the full series' glide peak, and the series cut one sample earlier gives none or the
first drop not yet: the stop is the earliest that loses nothing. The series: a precursor slip, then a higher
peak and glide below it; a peak at the first drop with a flat glide after it (ties: the earliest sample
stands); a peak exceeded late in its window; a maximum that stands before any drop; a rise with no peak.
A real shear (the main deck, 697 particles) stopped by the rule is a bitwise prefix of the same shear run on
past it, and gives its glide peak.
"""
import re

import numpy as np
import pytest

from lmp_helpers import INCLUDE, run_case, run_script
from analysis.io.series import read_series
from analysis.measures.glide import WINDOW_PERIODS, peierls_strain
from analysis.measures.yield_point import case_report, find_yield, standing_peak

pytestmark = pytest.mark.lammps

OUT_EVERY = 10
DG = 1.0e-6           # strain per step
PEIERLS = 1.262e-4    # Peierls period of strain at Nx = 150, Ny = 60
SPAN = WINDOW_PERIODS * PEIERLS
RULE = dict(drop_frac=0.002, abs_threshold=1.0e-7, after=0.5 * PEIERLS)

SERIES = {
    # elastic rise, a 1 % precursor slip at 5e-4 (the first drop), a slower rise to the glide peak at 1.5e-3,
    # then glide at a falling stress
    "precursor_then_peak": ("0.05*g*(g<5.05e-4) + (0.99*0.05*5.05e-4 + 0.01*(g-5.05e-4))*(g>=5.05e-4)*(g<1.505e-3)"
                            " + (0.99*0.05*5.05e-4 + 0.01*1e-3 - 0.002*(g-1.505e-3))*(g>=1.505e-3)", 4000),
    # the first drop is the peak, and the glide after it is flat below it
    "peak_at_the_drop": ("0.05*g*(g<4.05e-4) + 0.99*0.05*4.0e-4*(g>=4.05e-4)", 3000),
    # a flat top (ties from 6e-4 to 9e-4) after a drop at 3e-4: the first sample of the top is the peak
    "flat_top": ("0.05*g*(g<3.05e-4) + (0.98*0.05*3.05e-4 + 0.02*(g-3.05e-4))*(g>=3.05e-4)*(g<6.05e-4)"
                 " + (0.98*0.05*3.05e-4 + 0.02*3e-4)*(g>=6.05e-4)*(g<9.05e-4)"
                 " + (0.98*0.05*3.05e-4 + 0.02*3e-4 - 0.001*(g-9.05e-4))*(g>=9.05e-4)", 3500),
    # a first peak at 1e-3 (after a drop at 4e-4), exceeded 0.9 windows later by a bump, which then stands
    "exceeded_late": ("0.05*g*(g<4.05e-4) + (0.99*0.05*4.05e-4 + 0.01*(g-4.05e-4))*(g>=4.05e-4)*(g<1.005e-3)"
                      " + (0.99*0.05*4.05e-4 + 0.01*6e-4 - 0.0005*(g-1.005e-3))*(g>=1.005e-3)"
                      " + 1e-6*(g>=2.135e-3)*(g<2.155e-3)", 5000),
    # a maximum at 5e-4 that stands (the stress then eases by less than the rule's 0.2 %) before the first
    # drop at 2.5e-3: the deck waits for the drop
    "peak_before_the_drop": ("0.05*g*(g<5.05e-4) + (0.05*5.0e-4 - 1e-5*(g-5.0e-4))*(g>=5.05e-4)"
                             " - 0.01*0.05*5.0e-4*(g>=2.505e-3)", 4000),
    # a rise with no drop and no standing maximum
    "no_peak": ("0.02*g", 3000),
}


def samples(expr, nsteps):
    steps = np.arange(0, nsteps + 1, OUT_EVERY)
    g = steps * DG
    return steps, g, eval(expr, {"g": g, "exp": np.exp, "sin": np.sin, "PI": np.pi})   # noqa: S307 (test text)


def deck_stop(tmp_path, expr, nsteps):
    """Step at which yield_stop.lmp with shear_stop peak halts the run (None: it ran to the end)."""
    lmp_expr = re.sub(r"\bg\b", "v_g", expr.replace("**", "^"))
    script = f"""plugin load ${{plugin}}
units lj
dimension 2
atom_style atomic
region box block 0 1 0 1 -0.5 0.5
create_box 1 box
create_atoms 1 single 0.5 0.5 0.0
mass 1 1.0
fix integrate all nve
timestep 1.0
variable g equal step*{DG}
variable gamma equal v_g
variable sxy_top equal "{lmp_expr} + 1e-6"
variable sxy_bot equal "{lmp_expr} - 1e-6"
variable out_every index {OUT_EVERY}
variable shear_stop index peak
variable yield_drop index {RULE['drop_frac']}
variable yield_floor index {RULE['abs_threshold']}
variable peierls_strain equal {PEIERLS}
variable yield_after index {RULE['after'] / PEIERLS}
include {INCLUDE / 'yield_stop.lmp'}
# shear.lmp's shear_until_yield and shear_until_peak, with this run's length as the cap
variable shear_steps equal {nsteps}
if "$(f_yield_drop[1]) < 0.5" then "run ${{shear_steps}} upto"
unfix stop_after_yield
fix stop_at_peak all halt ${{out_every}} v_peak_stood > 0.5 error continue message yes
if "$(v_peak_stood) < 0.5 && $(step) < ${{shear_steps}}" then "run ${{shear_steps}} upto"
print "RUN_ENDED_AT $(step) PEAK_STEP $(f_yield_peak[2])"
"""
    out = run_script(script, tmp_path).stdout
    ended = re.search(r"RUN_ENDED_AT (\d+) PEAK_STEP (-?[\d.e+]+)", out)
    if int(ended[1]) < nsteps:
        assert re.search(rf"Fix halt condition for fix-id stop_\w+ met on step {ended[1]}", out)
        return int(ended[1]), int(float(ended[2]))
    return None, None


def analysis_answers(expr, nsteps, upto=None):
    """(glide peak, first drop) of the series up to sample index `upto` (inclusive; None: all)."""
    steps, g, s = samples(expr, nsteps)
    k = len(g) if upto is None else upto + 1
    return (standing_peak(g[:k], s[:k], span=SPAN, after=RULE["after"]),
            find_yield(g[:k], s[:k], None, **RULE))


@pytest.mark.parametrize("name", sorted(SERIES))
def test_the_deck_stops_on_the_first_sample_that_loses_nothing(tmp_path, name):
    expr, nsteps = SERIES[name]
    steps, _, _ = samples(expr, nsteps)
    peak, drop = analysis_answers(expr, nsteps)
    halt, peak_step = deck_stop(tmp_path, expr, nsteps)
    if peak is None or drop is None:
        assert halt is None
        return
    assert halt is not None
    k = int(np.searchsorted(steps, halt))
    cut_peak, cut_drop = analysis_answers(expr, nsteps, upto=k)
    assert cut_drop is not None and (cut_drop.index, cut_drop.sxy) == (drop.index, drop.sxy)
    assert cut_peak is not None and (cut_peak.index, cut_peak.sxy, cut_peak.gamma) == (peak.index, peak.sxy, peak.gamma)
    assert peak_step == steps[peak.index]
    earlier_peak, earlier_drop = analysis_answers(expr, nsteps, upto=k - 1)
    assert earlier_peak is None or earlier_drop is None


def test_known_answers():
    """Where the glide peak of each series is, independent of the deck."""
    def peak(name):
        return analysis_answers(*SERIES[name])[0]
    assert abs(peak("precursor_then_peak").gamma - 1.51e-3) < 0.1 * DG   # the first sample of the glide branch
    assert abs(peak("peak_at_the_drop").gamma - 4.0e-4) < 0.1 * DG
    assert abs(peak("flat_top").gamma - 6.1e-4) < 0.1 * DG          # the first sample of the top (6.05e-4 on)
    assert abs(peak("exceeded_late").gamma - 2.14e-3) < 0.1 * DG    # the bump's first sample, not the peak it exceeded
    assert abs(peak("peak_before_the_drop").gamma - 5.0e-4) < 0.1 * DG
    assert peak("no_peak") is None
    drop = analysis_answers(*SERIES["peak_before_the_drop"])[1]
    assert abs(drop.drop_gamma - 2.51e-3) < 0.1 * DG               # the drop comes a window after the peak


# a small glide case whose glide peak stands within the shear: Nx = 40, Ny = 16 (a window of 10 Peierls
# periods is 0.017 of strain); seen: first drop at 0.0333, glide peak at 0.0355, the peak stop at 0.0525
SMALL_GLIDE = dict(Nx=40, Ny=16, alpha=0.93, mu=0.1, relax_steps=20000, relax_stop="converged", relax_min=2000,
                   rate=0.2, shear_ramp=0.005, strain=0.1, out_every=25, snap_strain=0.05, restart_every=0)


def test_a_real_shear_stops_once_its_glide_peak_has_stood(tmp_path):
    run_case(tmp_path / "on", shear_stop="yield", post_yield=0.05, **SMALL_GLIDE)
    run_case(tmp_path / "peak", shear_stop="peak", **SMALL_GLIDE)
    on, peak = read_series(tmp_path / "on" / "shear.csv"), read_series(tmp_path / "peak" / "shear.csv")
    n = len(peak) - 1    # the last row is the halt step's, written after a `run 0` of its own (shear.lmp)
    assert 0 < n < len(on)
    for col in on.dtype.names:     # the same trajectory: the run breaks at the first drop in both
        assert np.array_equal(on[col][:n], peak[col][:n], equal_nan=True), col
    full, cut = case_report(tmp_path / "on"), case_report(tmp_path / "peak")
    assert full["glide_peak"] is not None and cut["glide_peak"] == full["glide_peak"]
    assert cut["yield"]["index"] == full["yield"]["index"]
    span = WINDOW_PERIODS * peierls_strain(SMALL_GLIDE["Nx"], SMALL_GLIDE["Ny"])
    g = peak["gamma"]
    assert g[-1] >= full["glide_peak"]["gamma"] + span > g[-2]      # the first row that resolves it
