"""A case restarted mid-shear in a new process continues the uninterrupted time series, and the same case
on 1 and 2 MPI ranks gives the same shear response (docs/reliability.md states the tolerances)."""
import shutil

import numpy as np
import pytest

from analysis.lammps_run import run_case
from analysis.series import read_series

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
