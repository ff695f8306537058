"""analysis.studies.rate on synthetic finished cases: the cases it builds (the fastest rate relaxes, the shear
limits per mu, the rate-stepped second pass from the fast case's first drop) and the stepping table."""
import json

import numpy as np
import pytest

from analysis.studies.rate import (STRAIN_CAP, case_name, stepping_cases, stepping_name, stepping_table,
                                 study_cases)
from analysis.io.series import COLUMNS, OPTIONAL_COLUMNS
from analysis.measures.classify import REFERENCE_STRAIN

DT = 8.9e-6


def write_case(cdir, rate, gamma_drop, sxy_peak, n=400):
    """A finished case sheared at `rate`: sigma_xy rises linearly to sxy_peak at gamma_drop, then falls 5 %."""
    cdir.mkdir(parents=True)
    step = np.arange(n) * 10
    gamma = rate * DT * step
    sxy = np.where(gamma <= gamma_drop, sxy_peak * gamma / gamma_drop, 0.95 * sxy_peak)
    cols = dict(step=step, time=step * DT, gamma=gamma, sxy_top=sxy, syy_top=np.full(n, 0.015), sxy_bot=sxy,
                syy_bot=np.full(n, 0.015), Zbar=np.full(n, 5.99), ke=np.zeros(n), core_x=np.full(n, 0.07),
                core_n=np.full(n, 14.0))
    names = COLUMNS + OPTIONAL_COLUMNS
    rows = [",".join(names)] + [",".join(f"{cols[c][i]:.10g}" for c in names) for i in range(n)]
    (cdir / "shear.csv").write_text("\n".join(rows) + "\n")
    (cdir / "log.lammps").write_text("Yield rule: yield_drop 0.002 yield_floor 1e-7 yield_after 6.3e-05\n")
    (cdir / "done.json").write_text(json.dumps({"status": "complete", "relax_steps": 1000,
                                                "shear_steps": int(step[-1]), "final_strain": gamma[-1]}))


def test_study_cases_relax_at_the_fastest_rate_and_set_the_limits_per_mu(tmp_path):
    first, rest = study_cases(tmp_path, alphas=(0.93,), mus=(0.0, 0.1), rates=(0.02, 0.353, 0.0706))
    assert [c["name"] for c in first] == [case_name(0.93, 0.0, 0.353), case_name(0.93, 0.1, 0.353)]
    small = {c["name"]: c["variables"] for c in first + rest if "_mu0_" in c["name"] and "jump" not in c["name"]}
    large = {c["name"]: c["variables"] for c in first + rest if "_mu0.1_" in c["name"]}
    assert all(v["post_yield"] == "5e-4" and float(v["strain"]) == STRAIN_CAP[0.0] for v in small.values())
    assert all(v["shear_stop"] == "strain" and float(v["strain"]) == REFERENCE_STRAIN for v in large.values())
    assert all(v["yield_after"] == "0.5" for v in {**small, **large}.values())     # Peierls periods
    relaxed = tmp_path.resolve() / case_name(0.93, 0.1, 0.353) / "relaxed.restart"
    for name, v in large.items():
        if name != case_name(0.93, 0.1, 0.353):
            assert v["resume"] == "relaxed" and v["restart_file"] == str(relaxed)


def test_stepping_case_approaches_to_kappa_times_the_fast_first_drop(tmp_path):
    write_case(tmp_path / case_name(0.93, 0.1, 0.353), 0.353, 0.02, 2.3e-3, n=1000)
    (case,) = stepping_cases(tmp_path, (0.93,), (0.1,), 0.353, 0.02, 0.7)
    v = case["variables"]
    assert case["name"] == stepping_name(0.93, 0.1, 0.02, 0.353, 0.7)
    gamma_fast = float(v["strain"]) - 0.01                      # the cap: 0.01 past the fast first drop
    assert 0.0195 < gamma_fast <= 0.0201                         # the sample at the peak
    assert float(v["approach_strain"]) == pytest.approx(0.7 * gamma_fast, rel=1e-5)
    assert (v["rate"], v["approach_rate"], v["post_yield"], v["resume"]) == ("0.02", "0.353", "5e-4", "relaxed")
    assert v["restart_file"].endswith(case_name(0.93, 0.1, 0.353) + "/relaxed.restart")


def test_stepping_without_a_finished_fast_case_is_an_error(tmp_path):
    with pytest.raises(SystemExit, match="a0.93_mu0.1_r0.353 has no finished first drop"):
        stepping_cases(tmp_path, (0.93,), (0.1,), 0.353, 0.02, 0.7)


def test_stepping_table_compares_with_the_plain_slow_case(tmp_path):
    write_case(tmp_path / case_name(0.93, 0.1, 0.02), 0.02, 0.0180, 1.000e-3, n=12000)
    write_case(tmp_path / stepping_name(0.93, 0.1, 0.02, 0.353, 0.7), 0.02, 0.0180, 1.002e-3, n=12000)
    (row,) = stepping_table(tmp_path, (0.93,), (0.1,), 0.353, 0.02, 0.7)
    assert row["sigma_xy_star_slow"] == pytest.approx(1.0e-3, rel=1e-3)
    assert row["err"] == pytest.approx(0.002, abs=2e-4)
    # steps to the first drop, read from each series: 0.018 / (0.02 * DT) ~ 101 000
    assert 100000 <= row["steps_to_yield_slow"] <= 102000
    assert stepping_table(tmp_path, (0.97,), (0.1,), 0.353, 0.02, 0.7) == []      # cases not run: no row
