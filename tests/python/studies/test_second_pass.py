"""The two-pass protocol (analysis.studies.second_pass) on the 'tiny-stepped' preset: pass 2 continues pass 1's
shear from a checkpoint before the rate-stepping turn, so both series agree up to the turn and pass 2 shears
at the slow rate after it; the results row takes the slow first drop and the fast class; a rerun changes
nothing; the paper-stepped preset gives a second pass to the mu >= 0.03 cases only."""
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from analysis.run.lammps_run import ROOT
from lmp_helpers import deck_defaults, run_lammps
from analysis.io.series import read_series, wall_mean
from analysis.run.cases import PASS2_DIR, restart_step
from analysis.run.presets import (CROSSOVER_RATE, DECK_RELAX_TOL_KE, FAST_DECK_SAMPLES, PRESETS, SMALL_MU_RATE,
                                    STEPPED_BREAKAGE_KAPPA,
                                    STEPPED_BREAKAGE_KAPPA_MAX, STEPPED_BREAKAGE_KAPPA_PER_DEPARTURE,
                                    SMALL_MU_POST_YIELD, STEPPED_NO_YIELD_CAPS, STEPPED_POST_YIELD,
                                    STEPPED_BREAKAGE_RATE, STEPPED_FAST_RATE, STEPPED_GLIDE_STOP, STEPPED_KAPPA,
                                    STEPPED_RELAX_DAMP, STEPPED_RELAX_DAMP_FROM, STEPPED_RELAX_TOL_KE,
                                    STEPPED_SLOW_RATE, grid_cases, make_case)
from analysis.results.sweep import read_results
from analysis.cli.sweep import parse_second_pass
from analysis.studies.second_pass import rate_rule_of_case, second_pass_case, shear_ramp_of_case, turn_start_strain
from analysis.measures.yield_point import find_yield, yield_rule_of_case


PRESET = "tiny-stepped"
STRESSES = ("sxy_top", "syy_top", "sxy_bot", "syy_bot")


def sweep(out, *extra):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "analysis", "sweep", "run", "--preset", PRESET, "--out", str(out),
                           "--np", "2", "--partitions", "2", "--no-progress", *extra], cwd=str(ROOT), env=env,
                          capture_output=True, text=True, timeout=900)


@pytest.fixture(scope="module")
def two_pass(tmp_path_factory):
    out = tmp_path_factory.mktemp("two_pass") / "sweep"
    proc = sweep(out)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out, proc


def case_dirs():
    p = PRESETS[PRESET]
    return [make_case("x", a, m, PRESET)["name"] for a in p["alphas"] for m in p["mus"]]


@pytest.mark.lammps
def test_second_pass_continues_the_first_from_a_checkpoint_before_the_turn(two_pass):
    out, _ = two_pass
    spec = PRESETS[PRESET]["second_pass"]
    compared = 0
    for name in case_dirs():
        first, second = out / name, out / name / PASS2_DIR
        summary = json.loads((first / "summary.json").read_text())
        assert summary["sweep"]["class"] == "glide", name       # both tiny cases glide: both get pass 2
        v = json.loads((second / "case.json").read_text())["variables"]
        gamma_fast = summary["results"]["yield"]["gamma"]
        assert float(v["approach_strain"]) == pytest.approx(spec["classes"]["glide"]["kappa"] * gamma_fast, rel=1e-5)
        assert (v["rate"], v["approach_rate"], v["resume"]) == ("0.1", "0.5", "yes")
        ckpt = restart_step(v["restart_file"])
        a, b = read_series(first / "shear.csv"), read_series(second / "shear.csv")
        turn = turn_start_strain(float(v["approach_strain"]), 0.5, 0.1, shear_ramp_of_case(first))
        assert 0 < ckpt and b["step"][0] == ckpt
        # the checkpoint is the newest one before the turn (one every restart_every steps)
        every = int(PRESETS[PRESET]["variables"]["restart_every"])
        gamma_a = dict(zip(a["step"].astype(int), a["gamma"]))
        assert gamma_a[ckpt] <= turn < gamma_a[ckpt + every], name
        # up to the turn both passes are the same shear: the wall's strain exactly, the stresses as after a
        # mid-shear resume (tests/python/decks/test_restart_resume.py): on the checkpoint's own step, re-evaluated
        # after read_restart with full-step velocities, 2.5e-6 of the stress scale measured; 3e-8 afterwards
        before = b["gamma"] < turn
        steps = b["step"][before]
        ia = np.searchsorted(a["step"], steps)
        assert len(steps) >= 1 and np.array_equal(a["step"][ia], steps)
        compared += len(steps)
        np.testing.assert_allclose(b["gamma"][before], a["gamma"][ia], rtol=0, atol=1e-12)
        scale = np.abs(a["sxy_top"]).max()
        for col in STRESSES:
            diff = np.abs(b[col][before] - a[col][ia])
            assert diff[0] <= 1e-5 * scale and np.all(diff[1:] <= 1e-6 * scale), (name, col, diff / scale)
        # after the turn the wall shears at the slow rate
        after = b["gamma"] > float(v["approach_strain"])
        rate = np.diff(b["gamma"][after]) / np.diff(b["time"][after])
        np.testing.assert_allclose(rate, 0.1, rtol=1e-9)
        # pass 1's checkpoints are gone once pass 2 has finished; pass 2 keeps none of its own
        assert not list(first.glob("shear.*.restart")) and not list(second.glob("shear.*.restart"))
        # the yield search starts the spec's settle time after the turn
        start = yield_rule_of_case(second)["start"]
        assert start == pytest.approx(float(v["approach_strain"]) + 0.1 * spec["settle"], rel=1e-6)
        assert v["approach_settle"] == str(spec["settle"])
    assert compared >= 4     # rows compared before the turn, over both cases


@pytest.mark.lammps
def test_results_row_has_the_slow_first_drop_and_the_fast_class(two_pass):
    out, _ = two_pass
    rows = {r["case"]: r for r in read_results(out / "results.csv")}
    assert sorted(rows) == sorted(case_dirs())
    for name, row in rows.items():
        first, second = out / name, out / name / PASS2_DIR
        b = read_series(second / "shear.csv")
        y = find_yield(b["gamma"], *wall_mean(b), **yield_rule_of_case(second))
        assert y is not None and y.gamma >= yield_rule_of_case(second)["start"]
        assert row["sigma_xy_star_over_E"] == pytest.approx(y.sxy, rel=1e-7)
        assert row["gamma_star"] == pytest.approx(y.gamma, rel=1e-7)
        assert (row["rate"], row["yield_rate"]) == (0.5, 0.1)
        s1 = json.loads((first / "summary.json").read_text())
        assert row["class"] == s1["sweep"]["class"]
        done1 = json.loads((first / "done.json").read_text())
        done2 = json.loads((second / "done.json").read_text())
        v2 = json.loads((second / "case.json").read_text())["variables"]
        assert row["shear_steps"] == done1["shear_steps"] + done2["shear_steps"] - restart_step(v2["restart_file"])


@pytest.mark.lammps
def test_rerun_changes_nothing(two_pass):
    out, _ = two_pass
    stamps = {p: p.stat().st_mtime_ns for p in out.glob("*/**/done.json")}
    assert len(stamps) == 2 * len(case_dirs())
    proc = sweep(out)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert {p: p.stat().st_mtime_ns for p in out.glob("*/**/done.json")} == stamps


def same_value(a, b):
    try:
        return float(a) == float(b)
    except ValueError:
        return str(a) == str(b)


def test_paper_stepped_small_mu_cases_are_those_of_paper(tmp_path):
    """At mu <= 0.01 paper-stepped runs the 'paper' preset's case up to its first drop: every deck variable
    the same (a variable that one of them leaves unset has the deck's default), so also its sampling and
    undamped relaxation, but for where the shear stops: STEPPED_POST_YIELD after the first drop, and the
    strains STEPPED_NO_YIELD_CAPS without one at mu <= 1e-3 and 3e-3 (all earlier than paper's), and for the
    rate at mu = 3e-3: CROSSOVER_RATE, as at mu = 0.01."""
    defaults = deck_defaults()
    caps = {0.0: STEPPED_NO_YIELD_CAPS[0], 1e-4: STEPPED_NO_YIELD_CAPS[0], 1e-3: STEPPED_NO_YIELD_CAPS[0],
            3e-3: STEPPED_NO_YIELD_CAPS[1]}
    for mu in (0.0, 1e-4, 1e-3, 3e-3, 0.01):
        a = make_case(tmp_path / "a", 0.95, mu, "paper")["variables"]
        b = make_case(tmp_path / "b", 0.95, mu, "paper-stepped")["variables"]
        for k in sorted(set(a) | set(b)):
            if k not in ("post_yield", "strain", "rate"):
                assert same_value(a.get(k, defaults[k]), b.get(k, defaults[k])), (mu, k, a.get(k), b.get(k))
        assert float(b["post_yield"]) == STEPPED_POST_YIELD < float(a["post_yield"]) == SMALL_MU_POST_YIELD
        assert float(b["strain"]) == caps.get(mu, float(a["strain"])) <= float(a["strain"])
        assert float(b["rate"]) == (CROSSOVER_RATE if mu == 3e-3 else float(a["rate"]))
    assert float(make_case(tmp_path / "a", 0.95, 3e-3, "paper")["variables"]["rate"]) == SMALL_MU_RATE
    assert defaults["peierls_samples"] == str(FAST_DECK_SAMPLES)
    assert STEPPED_NO_YIELD_CAPS == (0.0018, 0.003)


def test_paper_stepped_gives_a_second_pass_at_mu_above_the_small_mu_regimes(tmp_path):
    assert (STEPPED_FAST_RATE, STEPPED_SLOW_RATE, STEPPED_KAPPA) == (0.353, 0.02, 0.7)
    assert (STEPPED_BREAKAGE_RATE, STEPPED_BREAKAGE_KAPPA) == ("deck", 0.3)
    assert (STEPPED_BREAKAGE_KAPPA_MAX, STEPPED_BREAKAGE_KAPPA_PER_DEPARTURE) == (0.8, 0.8)
    cases = grid_cases(tmp_path, "paper-stepped")
    assert len(cases) == 65
    for c in cases:
        mu, v = float(c["variables"]["mu"]), c["variables"]
        if mu <= 0.01:      # the small-mu regimes of 'paper': one pass at their rate, the deck's relaxation
            assert "second_pass" not in c and not c.get("keep_restarts") and v["rate"] in ("0.001", "0.003")
            assert float(v["relax_tol_ke"]) == DECK_RELAX_TOL_KE
            assert float(v["relax_damp"]) == 0 and int(v["relax_damp_from"]) == 0
        else:
            assert float(v["relax_tol_ke"]) == STEPPED_RELAX_TOL_KE
            assert float(v["relax_damp"]) == STEPPED_RELAX_DAMP
            assert int(v["relax_damp_from"]) == STEPPED_RELAX_DAMP_FROM
            assert c["second_pass"]["classes"] == {"glide": dict(rate=STEPPED_SLOW_RATE, kappa=STEPPED_KAPPA,
                                                                 shear_stop=STEPPED_GLIDE_STOP),
                                                   "breakage": dict(rate=STEPPED_BREAKAGE_RATE,
                                                                    kappa=STEPPED_BREAKAGE_KAPPA,
                                                                    kappa_max=STEPPED_BREAKAGE_KAPPA_MAX,
                                                                    kappa_per_departure=STEPPED_BREAKAGE_KAPPA_PER_DEPARTURE)}
            assert c["keep_restarts"]
            assert v["rate"] == "0.353" and v["restart_every"] == "1000" and v["peierls_samples"] == "5"
            assert c["second_pass"]["variables"] == {"peierls_samples": FAST_DECK_SAMPLES}
    ctrl = make_case(tmp_path, 0.93, 0.0, "paper-stepped", dislocation="no")
    assert ctrl["variables"]["rate"] == "0.353" and ctrl["second_pass"]


@pytest.mark.lammps
def test_pass2_takes_the_rate_and_kappa_of_its_class(two_pass, tmp_path):
    """second_pass_case picks the spec's entry for the case's pass-1 class (a copy of a finished pass 1 without
    its pass 2), and gives no pass 2 to a class the spec leaves out."""
    out, _ = two_pass
    name = case_dirs()[0]
    case = make_case(out, *PRESETS[PRESET]["alphas"][:1], PRESETS[PRESET]["mus"][0], PRESET)
    assert case["name"] == name
    copy = tmp_path / name
    shutil.copytree(out / name, copy, ignore=shutil.ignore_patterns(PASS2_DIR))
    gamma_fast = json.loads((copy / "summary.json").read_text())["results"]["yield"]["gamma"]
    spec = PRESETS[PRESET]["second_pass"]
    for cls_spec in (dict(rate=0.25, kappa=0.4), dict(rate=0.05, kappa=0.0)):
        p2 = second_pass_case(dict(case, dir=str(copy), second_pass=dict(spec, classes={"glide": cls_spec})))
        v = p2["variables"]
        assert float(v["rate"]) == cls_spec["rate"]
        if cls_spec["kappa"] * gamma_fast > 0:
            assert float(v["approach_strain"]) == pytest.approx(cls_spec["kappa"] * gamma_fast, rel=1e-5)
        else:       # no fast approach: the slow rate throughout
            assert float(v["approach_strain"]) == 0 and v["approach_rate"] == v["rate"]
    assert second_pass_case(dict(case, dir=str(copy), second_pass=dict(spec, classes={"breakage": spec["classes"]["glide"]}))) is None
    # the deck's own rate needs the fast deck's rate rule (params.json), which the main deck (tiny-stepped) has not
    with pytest.raises(RuntimeError, match="no rate rule in params.json"):
        second_pass_case(dict(case, dir=str(copy), second_pass=dict(spec, classes={"glide": dict(rate="deck", kappa=0.5)})))
    params = json.loads((copy / "params.json").read_text())
    assert params["derived"]["rate_rule"] is None
    params["derived"]["rate_rule"] = 0.0676519                # as inputs/in.fast.lmp would have written it
    (copy / "params.json").write_text(json.dumps(params))
    assert rate_rule_of_case(copy) == "0.0676519"
    v = second_pass_case(dict(case, dir=str(copy), second_pass=dict(spec, classes={"glide": dict(rate="deck", kappa=0.5)})))["variables"]
    assert v["rate"] == "0.0676519"
    # the same case read as breakage (its summary's class edited) takes the breakage entry
    both = {"glide": dict(rate=0.25, kappa=0.4), "breakage": dict(rate=0.125, kappa=0.6)}
    summary = json.loads((copy / "summary.json").read_text())
    summary["sweep"]["class"] = "breakage"
    (copy / "summary.json").write_text(json.dumps(summary))
    v = second_pass_case(dict(case, dir=str(copy), second_pass=dict(spec, classes=both)))["variables"]
    assert float(v["rate"]) == 0.125 and float(v["approach_strain"]) == pytest.approx(0.6 * gamma_fast, rel=1e-5)


@pytest.mark.lammps
def test_fast_deck_logs_its_rate_rule_also_when_the_rate_is_overridden(tmp_path):
    """in.fast.lmp's 'Rate rule:' line: v_core / (Nx sqrt(3) (Ny+1) alpha d / 2) to 6 digits, the deck's own
    rate by default and the same number under -var rate (a bad mu makes the deck return before any run)."""
    d = deck_defaults()
    for alpha, override in ((0.97, {}), (0.91, {"rate": 0.353})):
        out = tmp_path / f"a{alpha}"
        out.mkdir()
        proc = run_lammps(ROOT / "inputs" / "in.fast.lmp", variables=dict(alpha=alpha, mu=-1, on_error="next",
                          outdir=str(out), **override), extra_args=("-log", str(out / "log.lammps")), check=False)
        rule = float(d["v_core"]) / (int(d["Nx"]) * np.sqrt(3.0) * (int(d["Ny"]) + 1) * alpha * float(d["d"]) / 2.0)
        assert rate_rule_of_case(out) == format(rule, ".6g"), proc.stdout[-2000:]
        assert f"the case runs at {override.get('rate', format(rule, '.6g'))} 1/s" in (out / "log.lammps").read_text()


@pytest.mark.parametrize("arg, message", [
    ("breakage=0.07", "RATE:KAPPA must be two numbers"),
    ("breakage=0.07:x", "RATE:KAPPA must be two numbers"),
    ("breakage=fast:0.3", "RATE:KAPPA must be two numbers"),
    ("breakage=0:0.3", "needs RATE > 0 and 0 <= KAPPA < 1"),
    ("breakage=inf:0.3", "needs RATE > 0 and 0 <= KAPPA < 1"),
    ("glide=0.02:1", "needs RATE > 0 and 0 <= KAPPA < 1"),
    ("glide=0.02:-0.1", "needs RATE > 0 and 0 <= KAPPA < 1"),
    ("no-yield=0.02:0.5", "expects glide|breakage=RATE:KAPPA or =none"),
])
def test_second_pass_option_refuses_bad_values(tmp_path, arg, message):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, "-m", "analysis", "sweep", "run", "--preset", "paper-stepped", "--out",
                           str(tmp_path / "s"), "--second-pass", arg], cwd=str(ROOT), env=env, capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode != 0 and message in proc.stderr, proc.stderr
    assert not (tmp_path / "s").exists()


def test_second_pass_option_changes_only_the_named_class():
    spec = PRESETS["paper-stepped"]["second_pass"]
    got = parse_second_pass(["breakage=0.07:0.3"], "paper-stepped")
    assert got["classes"]["breakage"] == dict(rate=0.07, kappa=0.3)
    assert got["classes"]["glide"] == spec["classes"]["glide"]
    assert {k: v for k, v in got.items() if k != "classes"} == {k: v for k, v in spec.items() if k != "classes"}
    assert "glide" not in parse_second_pass(["glide=none"], "paper-stepped")["classes"]
    assert parse_second_pass(["breakage=deck:0.3"], "paper-stepped")["classes"]["breakage"] == dict(rate="deck", kappa=0.3)
    assert parse_second_pass(None, "paper-stepped") is None
    # a new rate and kappa keep the class's own pass-2 length (a glide pass 2 resolves the glide peak)
    assert parse_second_pass(["glide=0.01:0.5"], "paper-stepped")["classes"]["glide"] == dict(
        rate=0.01, kappa=0.5, shear_stop=STEPPED_GLIDE_STOP)
    with pytest.raises(SystemExit, match="has no second pass"):
        parse_second_pass(["glide=0.02:0.7"], "paper")


@pytest.mark.lammps
def test_pass2_at_the_deck_rate_without_its_rate_rule_is_a_named_error(two_pass, tmp_path):
    """A finished pass 1 without the fast deck's rate rule (the main deck's, or one run before the fast deck
    recorded it) and a pass 2 at the deck's rate: the sweep stops with a message naming the case and the
    remedy, exit 1, no traceback, no pass 2 started."""
    out, _ = two_pass
    copy = tmp_path / "sweep"
    for name in case_dirs():
        shutil.copytree(out / name, copy / name, ignore=shutil.ignore_patterns(PASS2_DIR))
    proc = sweep(copy, "--second-pass", "glide=deck:0.5")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "sweep: ERROR: " in proc.stderr and "no rate rule in params.json or log.lammps" in proc.stderr
    assert "--second-pass glide=RATE:KAPPA" in proc.stderr and "Traceback" not in proc.stderr
    assert not list(copy.glob(f"*/{PASS2_DIR}"))
