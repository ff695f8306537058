"""fix yield/peak on a prescribed signal: it flags the first sample at which the earliest running maximum of s
not exceeded since (at gamma > after) has stood for `span` of strain, on multiples of N; the state survives
write_restart/read_restart; a resumed fix must be given the same rule; bad input names the argument. Its
equivalence with the analysis' glide peak, through the deck, is in tests/python/decks/test_peak_stop_rule.py."""
import re

import pytest

from lmp_helpers import expect_error, run_script

pytestmark = pytest.mark.lammps

BOX = """plugin load ${plugin}
units si
dimension 2
atom_style sphere
boundary p p p
region box block 0 1 0 1 -0.5 0.5
create_box 1 box
create_atoms 1 single 0.5 0.5 0.0
"""
# s rises from 0.1 by 0.0018 per step to 1.0 at step 500, then falls at the same slope; gamma = step * 1e-4
SIGNAL = """variable s equal "0.1+0.0018*(step-2*(step>500)*(step-500))"
variable g equal step*1.0e-4
"""
RESULT = 'print "RESULT $(f_rule[1]) $(f_rule[2]) $(f_rule[3]:%.17g) $(f_rule[4]:%.17g) $(step)"\n'


def result(out):
    stood, step, s, g, now = re.search(r"^RESULT (\S+) (\S+) (\S+) (\S+) (\S+)$", out, re.M).groups()
    return float(stood), int(float(step)), float(s), float(g), int(now)


def halting(rule, signal=SIGNAL):
    return (BOX + signal + f"fix rule all yield/peak 10 v_s v_g {rule}\n"
            "variable stood equal f_rule[1]\nfix stop all halt 10 v_stood > 0.5 error continue\nrun 1000\n" + RESULT)


def test_the_peak_stands_its_span_and_stops_the_run(tmp_path):
    # the maximum at step 500 (gamma 0.05) stands 0.0095 of strain at step 595: the sample of gamma >= 0.0595 is 600
    out = run_script(halting("span 0.0095"), tmp_path).stdout
    assert result(out) == (1.0, 500, pytest.approx(1.0, rel=1e-15), pytest.approx(0.05, rel=1e-15), 600)
    # a span ending on a sample: that sample confirms it (it is in the window and does not exceed)
    assert result(run_script(halting("span 0.01"), tmp_path / "exact").stdout)[4] == 600


def test_a_peak_exceeded_within_its_span_is_passed_over(tmp_path):
    # a second rise from step 700 to 1.2 at step 800: the peak at 500 stands 0.02 but not 0.04; 800 then stands
    bump = SIGNAL.replace('"0.1+0.0018*(step-2*(step>500)*(step-500))"',
                          '"0.1+0.0018*(step-2*(step>500)*(step-500)) + 0.0078*(step>700)*(step-700)*(step<=800)'
                          ' - 0.0078*(step>800)*(step-800)"')
    assert result(run_script(halting("span 0.02", bump), tmp_path / "short").stdout)[:2] == (1.0, 500)
    out = run_script(halting("span 0.04", bump), tmp_path / "long").stdout
    stood, step, s, _, now = result(out)
    assert (stood, step, now) == (0.0, 800, 1000) and s == pytest.approx(1.0 - 0.54 + 0.78, rel=1e-12)


def test_after_keeps_earlier_maxima_out(tmp_path):
    # after 0.06: the maximum at 500 (gamma 0.05) is no candidate, and nothing after 0.06 is a running maximum
    out = run_script(halting("span 0.01 after 0.06"), tmp_path).stdout
    assert result(out)[:2] == (0.0, -1)


def test_the_state_survives_a_restart_file(tmp_path):
    run_script(BOX + SIGNAL + "fix rule all yield/peak 10 v_s v_g span 0.0095\nrun 550\n"
               "write_restart state.restart\n", tmp_path)
    # (one atom: the thermo temperature of the restored box would count -1 degrees of freedom)
    resumed = ("plugin load ${plugin}\nread_restart state.restart\ncompute_modify thermo_temp extra/dof 0\n" + SIGNAL
               + "fix rule all yield/peak 10 v_s v_g span 0.0095\n"
               "variable stood equal f_rule[1]\nfix stop all halt 10 v_stood > 0.5 error continue\nrun 450\n" + RESULT)
    assert result(run_script(resumed, tmp_path).stdout) == (1.0, 500, pytest.approx(1.0, rel=1e-15),
                                                          pytest.approx(0.05, rel=1e-15), 600)
    expect_error(resumed.replace("span 0.0095", "span 0.02"), tmp_path,
                 ["Fix yield/peak rule: span = 0.02 differs from 0.0095 in the restart file"])


@pytest.mark.parametrize("rule, message", [
    ("0 v_s v_g span 0.01", "N = 0 must be > 0"),
    ("10 s v_g span 0.01", "the value s must be an equal-style variable v_name, not s"),
    ("10 v_s v_g after 0.01 after 0.02", "the keyword span is required"),
    ("10 v_s v_g span 0", "span = 0 must be > 0"),
    ("10 v_s v_g span 0.01 until 3", "unknown keyword until"),
    ("10 v_s v_g span nan", "Expected floating point parameter instead of 'nan'"),
    ("10 v_nothing v_g span 0.01", "variable nothing does not exist"),
])
def test_bad_input_names_the_argument(tmp_path, rule, message):
    expect_error(BOX + SIGNAL + f"fix rule all yield/peak {rule}\nrun 10\n", tmp_path, [message])
