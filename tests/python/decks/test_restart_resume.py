"""A case restarted mid-shear in a new process continues the uninterrupted time series, and the same case
on 1 and 2 MPI ranks gives the same shear response (docs/reliability.md states the tolerances)."""
import shutil

import numpy as np
import pytest

from analysis.run.lammps_run import run_case
from analysis.io.series import read_series

pytestmark = pytest.mark.lammps

CASE = dict(Nx=12, Ny=8, alpha=0.93, mu=0.1, relax_steps=3000, rate=0.5, strain=0.06, out_every=250,
            snap_strain=0.02)
STRESSES = ("sxy_top", "syy_top", "sxy_bot", "syy_bot")


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("full")
    run_case(out, restart_every=4000, **CASE)
    return out


def test_resume_from_mid_shear_restart_continues_the_series(uninterrupted, tmp_path):
    full = read_series(uninterrupted / "shear.csv")
    restart = uninterrupted / "shear.8000.restart"    # 8000 steps into the shear
    assert restart.exists()
    # what an interrupted case holds: its files up to the kill (here: rows up to a step past the restart)
    shutil.copy(uninterrupted / "shear_start.lmp", tmp_path)
    lines = (uninterrupted / "shear.csv").read_text().splitlines()
    kept = [ln for ln in lines if ln.startswith("step") or int(ln.split(",")[0]) <= 9000]
    (tmp_path / "shear.csv").write_text("\n".join(kept) + "\n")

    run_case(tmp_path, resume="yes", restart_file=restart, **CASE)
    resumed = read_series(tmp_path / "shear.csv")
    assert (tmp_path / "done.json").exists()
    np.testing.assert_array_equal(resumed["step"], full["step"])
    after = resumed["step"] >= 8000    # the restart step itself is evaluated again on resume
    scale = np.abs(full["sxy_top"]).max()
    for col in STRESSES:
        # the first force evaluation after read_restart uses full-step velocities instead of half-step ones;
        # measured difference 2e-7 of the stress scale on that step, 5e-9 afterwards
        diff = np.abs(resumed[col][after] - full[col][after]).max()
        assert diff <= 1e-6 * scale, (col, diff / scale)
    np.testing.assert_allclose(resumed["gamma"], full["gamma"], rtol=0, atol=1e-12)
    # before the restart step the series is what was reported then, untouched
    before = resumed["step"] < 8000
    for col in STRESSES:
        np.testing.assert_array_equal(resumed[col][before], full[col][before])


def test_one_and_two_ranks_give_the_same_shear_response(uninterrupted, tmp_path):
    run_case(tmp_path, nprocs=2, **CASE)
    one = read_series(uninterrupted / "shear.csv")
    two = read_series(tmp_path / "shear.csv")
    np.testing.assert_array_equal(one["step"], two["step"])
    mean1 = 0.5 * (one["sxy_top"] + one["sxy_bot"])
    mean2 = 0.5 * (two["sxy_top"] + two["sxy_bot"])
    # summation order differs across ranks; round-off grows but stays far below the signal
    assert abs(mean1.max() - mean2.max()) <= 1e-6 * mean1.max()
    assert np.abs(mean1 - mean2).max() <= 1e-5 * mean1.max()


YIELD_CASE = dict(Nx=40, Ny=16, alpha=0.93, mu=0.1, rate=1.0, pair="granular/hmt", relax_stop="converged",
                  relax_steps=20000, relax_min=2000, shear_ramp=0.005, shear_stop="yield", post_yield=0.02,
                  out_every=22, restart_every=1000)


@pytest.mark.parametrize("where", ["before", "after"])
def test_a_shear_resumed_around_its_first_drop_stops_where_the_uninterrupted_one_does(tmp_path, where):
    """shear_stop yield: fix yield/drop keeps the rule's state in the checkpoints, so a shear resumed before its
    first drop finds the same drop, and one resumed after it (inside the post_yield window) runs only to the end
    of that window, not on to the strain cap (which it did while the rule's history was lost on resume)."""
    import json
    import re
    full = tmp_path / "full"
    run_case(full, **YIELD_CASE)
    done = json.loads((full / "done.json").read_text())
    drop = int(re.search(r"stop_after_yield met on step (\d+)", (full / "log.lammps").read_text())[1])
    steps = sorted(int(p.name.split(".")[1]) for p in full.glob("shear.*.restart"))
    checkpoint = max(s for s in steps if s < drop) if where == "before" else min(s for s in steps if s > drop)
    assert checkpoint < done["shear_steps"], (checkpoint, done)
    resumed = tmp_path / "resumed"
    shutil.copytree(full, resumed)
    (resumed / "done.json").unlink()
    run_case(resumed, resume="yes", restart_file=resumed / f"shear.{checkpoint}.restart", **YIELD_CASE)
    again = json.loads((resumed / "done.json").read_text())
    assert again["shear_steps"] == done["shear_steps"] and again["final_strain"] == done["final_strain"], (again, done)
    if where == "before":   # the resumed run's own halt (the log is appended to) is on the drop's step
        assert re.findall(r"stop_after_yield met on step (\d+)", (resumed / "log.lammps").read_text())[-1] == str(drop)
