"""fix yield/drop on a prescribed signal: it flags the first sample where s has risen from its first sample and
fallen from its running maximum by more than max(drop*M, floor) past `after`, on multiples of N; the state
survives write_restart/read_restart; a resumed fix must be given the same rule; bad input names the argument.
The decks' use of it (a resumed shear stops where the uninterrupted one does) is in test_restart_resume.py."""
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
    seen, step, s0, smax, now = re.search(r"^RESULT (\S+) (\S+) (\S+) (\S+) (\S+)$", out, re.M).groups()
    return float(seen), int(float(step)), float(s0), float(smax), int(now)


def halting(rule):
    return (BOX + SIGNAL + f"fix rule all yield/drop 10 v_s v_g {rule}\n"
            "variable seen equal f_rule[1]\nfix stop all halt 10 v_seen > 0.5 error continue\nrun 1000\n" + RESULT)


def test_the_first_drop_beyond_the_threshold_stops_the_run(tmp_path):
    # M = 1.0 at step 500; M - s = 0.0018 (step - 500) > 0.05 first at step 528, the first sample after is 530
    out = run_script(halting("drop 0.05 floor 0.0"), tmp_path).stdout
    assert result(out) == (1.0, 530, 0.1, pytest.approx(1.0, rel=1e-15, abs=0), 530)


def test_the_floor_and_after_keywords(tmp_path):
    # floor 0.085 > 0.05 M: M - s > 0.085 first at step 548, the sample after is 550
    assert result(run_script(halting("drop 0.05 floor 0.085"), tmp_path / "floor").stdout)[1] == 550
    # after 0.0605: the strain passes it at step 606, the sample after is 610
    assert result(run_script(halting("drop 0.05 floor 0.0 after 0.0605"), tmp_path / "after").stdout)[1] == 610


def test_no_drop_no_flag(tmp_path):
    out = run_script(BOX + SIGNAL + "fix rule all yield/drop 10 v_s v_g drop 0.05 floor 0.0\nrun 400\n" + RESULT,
                     tmp_path).stdout
    seen, step, s0, smax, _ = result(out)
    assert (seen, step, s0) == (0.0, -1, 0.1) and smax == pytest.approx(0.1 + 0.0018 * 400)


def test_the_state_survives_a_restart_file(tmp_path):
    run_script(BOX + SIGNAL + "fix rule all yield/drop 10 v_s v_g drop 0.05 floor 0.0\nrun 600\n"
               "write_restart state.restart\n", tmp_path)
    resumed = ("plugin load ${plugin}\nread_restart state.restart\n" + SIGNAL
               + "fix rule all yield/drop 10 v_s v_g drop 0.05 floor 0.0\n" + RESULT)
    assert result(run_script(resumed, tmp_path).stdout) == (1.0, 530, 0.1, pytest.approx(1.0, abs=1e-15), 600)
    expect_error(resumed.replace("drop 0.05", "drop 0.1"), tmp_path,
                 ["Fix yield/drop rule: drop = 0.1 differs from 0.05 in the restart file"])


@pytest.mark.parametrize("rule, message", [
    ("0 v_s v_g drop 0.05 floor 0", "N = 0 must be > 0"),
    ("10 s v_g drop 0.05 floor 0", "the value s must be an equal-style variable v_name, not s"),
    ("10 v_s v_g floor 0", "the keywords drop and floor are required"),
    ("10 v_s v_g drop 1.5 floor 0", "drop = 1.5 must be in (0, 1)"),
    ("10 v_s v_g drop 0.05 floor -1", "floor = -1 must be >= 0"),
    ("10 v_s v_g drop 0.05 floor 0 until 3", "unknown keyword until"),
    ("10 v_nothing v_g drop 0.05 floor 0", "variable nothing does not exist"),
])
def test_bad_input_names_the_argument(tmp_path, rule, message):
    expect_error(BOX + SIGNAL + f"fix rule all yield/drop {rule}\nrun 10\n", tmp_path, [message])
