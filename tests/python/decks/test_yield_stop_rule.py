"""The deck's stop rule (inputs/include/yield_stop.lmp, fix yield/drop) and analysis.measures.yield_point.find_yield are
one rule.

LAMMPS runs the include file itself on synthetic wall stresses sigma_xy(gamma) given as formulas (one atom,
nothing else simulated); the same formulas are evaluated with numpy at the same samples and fed to
find_yield with the same parameters. The step where the deck halts must be the step of find_yield's drop
row, and both must find nothing where there is nothing. The series are the hard cases of the paper-size
runs: a Peierls-scale first drop, a smooth rise into a plateau that carries a ripple at the Peierls period,
a start-up transient, frictional slips at the start, and a rise with no drop at all.
"""
import re

import numpy as np
import pytest

from lmp_helpers import INCLUDE, run_script
from analysis.measures.yield_point import find_yield

pytestmark = pytest.mark.lammps

OUT_EVERY = 10
DG = 1.0e-6           # strain per step
PEIERLS = 1.262e-4    # Peierls period of strain at Nx = 150, Ny = 60
RULE = dict(drop_frac=0.002, abs_threshold=1.0e-7, after=0.5 * PEIERLS)

# sigma_xy/E as a function of strain g, written once in a syntax both LAMMPS and numpy evaluate
# ('**' becomes '^' for LAMMPS); top and bottom walls differ by an offset that the wall mean removes
SERIES = {
    # elastic rise to a Peierls-stress peak at g = 5e-4 (drops sit between samples), a 30 % drop, then glide at lower stress
    "peierls_drop": ("0.05*g*(g<5.05e-4) + (0.7*0.05*5.05e-4 + 0.001*(g-5.05e-4))*(g>=5.05e-4)", 600),
    # rise into a plateau whose ripple (at the Peierls period) grows from g = 3e-3: the first ripple drop
    "plateau_ripple": ("4e-4*(1-exp(-g/1.5e-3)) + 2e-6*sin(2*PI*g/1.262e-4)*(g>3e-3)*(g-3e-3)/1e-3", 6000),
    # a wall-velocity-jump transient (decaying oscillation of 3e-7) on a rise with a real drop at 8e-4
    "startup_transient": ("0.04*g*(g<8.05e-4) + 0.8*0.04*g*(g>=8.05e-4) + 3e-7*exp(-g/2e-5)*sin(2*PI*g/3.7e-5)", 1200),
    # a frictional slip of 5e-7 at g = 2e-5 (before yield_after), then a rise and a 30 % drop at 6e-4
    "early_slip": ("0.03*g - 5e-7*(g>2.05e-5) - 0.3*0.03*6e-4*(g>6.05e-4)", 1000),
    # the stress first falls below its start (as the walls settle at mu ~ 1e-3), then rises to a real drop:
    # falling from the start is not a drop from a maximum
    "initial_dip": ("-0.02*g*(g<1.005e-4) + (-2e-6 + 0.03*(g-1e-4))*(g>=1.005e-4)*(g<6.05e-4) + 0.5*(-2e-6 + 0.03*(g-1e-4))*(g>=6.05e-4)", 1000),
    # a ripple below the threshold on a steady rise: no yield
    "subthreshold_ripple": ("0.01*g + 3e-8*sin(2*PI*g/1.262e-4)", 2000),
    # a rise with no drop at all
    "no_drop": ("0.02*g", 1500),
}


def deck_stop(tmp_path, expr, nsteps, offset=1.0e-6):
    """Step at which yield_stop.lmp halts the run on this series (None: it ran to the end)."""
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
variable sxy_top equal "{lmp_expr} + {offset}"
variable sxy_bot equal "{lmp_expr} - {offset}"
variable out_every index {OUT_EVERY}
variable shear_stop index yield
variable yield_drop index {RULE['drop_frac']}
variable yield_floor index {RULE['abs_threshold']}
variable peierls_strain equal {PEIERLS}
variable yield_after index {RULE['after'] / PEIERLS}
include {INCLUDE / 'yield_stop.lmp'}
run {nsteps}
print "RUN_ENDED_AT $(step)"
"""
    out = run_script(script, tmp_path).stdout
    halted = re.search(r"Fix halt condition for fix-id stop_after_yield met on step (\d+)", out)
    ended = int(re.search(r"RUN_ENDED_AT (\d+)", out)[1])
    if halted:
        assert int(halted[1]) == ended
        return ended
    assert ended == nsteps
    return None


def analysis_stop(expr, nsteps):
    steps = np.arange(0, nsteps + 1, OUT_EVERY)
    g = steps * DG
    s = eval(expr, {"g": g, "exp": np.exp, "sin": np.sin, "PI": np.pi})   # noqa: S307 (test-defined text)
    yp = find_yield(g, s, None, **RULE)
    return (None if yp is None else int(steps[yp.drop_index])), yp


@pytest.mark.parametrize("name", sorted(SERIES))
def test_deck_and_analysis_stop_on_the_same_sample(tmp_path, name):
    expr, nsteps = SERIES[name]
    deck = deck_stop(tmp_path, expr, nsteps)
    ana, _ = analysis_stop(expr, nsteps)
    assert deck == ana


def test_known_answers():
    """What the rule finds on each series, independent of the deck."""
    def found(name):
        return analysis_stop(*SERIES[name])[1]
    yp = found("peierls_drop")
    assert abs(yp.gamma - 5.0e-4) < 0.1 * DG and abs(yp.drop_gamma - 5.1e-4) < 0.1 * DG
    yp = found("plateau_ripple")
    assert 3.0e-3 < yp.gamma < 6.0e-3                              # a ripple drop, not the rise's knee
    assert yp.drop > RULE["abs_threshold"]
    yp = found("startup_transient")
    assert abs(yp.gamma - 8.0e-4) < 0.1 * DG                       # the transient is ignored
    yp = found("early_slip")
    assert abs(yp.gamma - 6.0e-4) < 0.1 * DG                       # the slip before yield_after is ignored
    yp = found("initial_dip")
    assert abs(yp.gamma - 6.0e-4) < 0.1 * DG                       # the dip below the start is no yield
    assert found("subthreshold_ripple") is None
    assert found("no_drop") is None


def test_without_after_the_early_slip_is_taken():
    """yield_after is what keeps the post-relaxation slip out: with it set to 0 the slip is the first drop."""
    expr, nsteps = SERIES["early_slip"]
    steps = np.arange(0, nsteps + 1, OUT_EVERY)
    g = steps * DG
    s = eval(expr, {"g": g, "exp": np.exp, "sin": np.sin, "PI": np.pi})   # noqa: S307
    yp = find_yield(g, s, None, **dict(RULE, after=0.0))
    assert yp is not None and yp.gamma < 3.0e-5


@pytest.mark.parametrize("name", sorted(set(SERIES) - {"subthreshold_ripple", "no_drop"}))
def test_a_series_ending_at_the_detection_gives_the_same_first_drop(name):
    # the rule is causal: the samples after the deck's halt change nothing, so a shear that only measures
    # the first drop (the second pass of paper-stepped, post_yield 5e-5) can stop right after it
    expr, nsteps = SERIES[name]
    _, full = analysis_stop(expr, nsteps)
    assert full is not None
    steps = np.arange(0, nsteps + 1, OUT_EVERY)
    g = steps * DG
    s = eval(expr, {"g": g, "exp": np.exp, "sin": np.sin, "PI": np.pi})   # noqa: S307 (test-defined text)
    cut = find_yield(g[:full.drop_index + 1], s[:full.drop_index + 1], None, **RULE)
    assert cut is not None
    assert (cut.index, cut.drop_index, cut.sxy, cut.gamma) == (full.index, full.drop_index, full.sxy, full.gamma)
    # one sample fewer and the drop is not yet seen
    assert find_yield(g[:full.drop_index], s[:full.drop_index], None, **RULE) is None
