"""Hard cases stay numerically stable: strong compression, nearly touching lattice, friction extremes,
shear far from quasi-static, an unsafe timestep, and a blow-up stopped by the guards."""
import json

import numpy as np
import pytest

from analysis.run.lammps_run import LammpsError, run_case
from analysis.io.series import read_series

pytestmark = pytest.mark.lammps

SMALL = dict(Nx=16, Ny=8, relax_steps=20000, rate=0.5, strain=0.03, out_every=500, snap_strain=0.03)


def natoms(nx, ny):
    return (2 * nx + 1) * ny // 2


def check_finite_and_complete(out, nx, ny):
    assert json.loads((out / "done.json").read_text())["status"] == "complete"
    for name in ("relax.csv", "shear.csv"):
        s = read_series(out / name)
        for col in s.dtype.names:
            assert np.isfinite(s[col]).all(), (name, col)
    dump = (out / "relaxed.dump").read_text().split("\n")
    assert int(dump[3]) == natoms(nx, ny)    # every particle kept


@pytest.mark.parametrize("alpha", [0.91, 0.99])
def test_strong_compression_and_nearly_touching_relax_cleanly(tmp_path, alpha):
    run_case(tmp_path, alpha=alpha, mu=0.1, **SMALL)
    check_finite_and_complete(tmp_path, 16, 8)
    relax = read_series(tmp_path / "relax.csv")
    last = relax[-1]
    # a hexagonal crystal with one core: almost every bulk particle has 6 contacts
    assert 5.5 <= last["Zbar"] <= 6.0
    # force balance: the two walls carry the same normal stress once relaxed (measured: agree to <1e-6)
    assert abs(last["syy_top"] - last["syy_bot"]) <= 1e-4 * last["syy_top"]
    assert last["syy_top"] > 0.0    # compressed, as the lattice is


def test_friction_extremes_run_finite(tmp_path):
    ratio = {}
    for mu in (0.0, 1.0):
        out = tmp_path / f"mu{mu:g}"
        run_case(out, alpha=0.95, mu=mu, **SMALL)
        check_finite_and_complete(out, 16, 8)
        shear = read_series(out / "shear.csv")
        ratio[mu] = np.abs(shear["sxy_top"]).max() / shear["syy_top"].mean()
    # no friction: only the elastic (Peierls-like) barrier resists; friction carries the shear at mu = 1
    # (seen: max|sigma_xy| / sigma_yy = 5.9e-4 at mu = 0 and 0.32 at mu = 1)
    assert ratio[0.0] < 0.2
    assert ratio[1.0] > 0.1 and ratio[1.0] > 100 * ratio[0.0], ratio


def test_fast_shear_stays_finite_and_says_it_is_not_quasi_static(tmp_path):
    run_case(tmp_path, alpha=0.93, mu=0.1, **dict(SMALL, rate=20.0, strain=0.05))
    check_finite_and_complete(tmp_path, 16, 8)
    info = json.loads((tmp_path / "done.json").read_text())
    assert info["inertial_number"] > 1e-3
    log = (tmp_path / "log.lammps").read_text()
    assert "this shear is not quasi-static" in log


def test_unsafe_timestep_stops_with_a_clear_error(tmp_path):
    with pytest.raises(LammpsError) as err:
        run_case(tmp_path, dt=5e-5, **SMALL)
    assert err.value.returncode == 1
    assert "ERROR: timestep dt = 5e-05 s exceeds the safe limit" in err.value.output
    assert not (tmp_path / "done.json").exists()


def test_timestep_near_limit_warns(tmp_path):
    proc = run_case(tmp_path, dt=1.6e-5, **dict(SMALL, relax_steps=100, strain=0.001))
    assert "WARNING: timestep dt = 1.6e-05 s is above" in proc.stdout


def test_blow_up_is_stopped_and_named(tmp_path):
    # a timestep far past the limit, let through by disabling the check, makes the crystal explode
    with pytest.raises(LammpsError) as err:
        run_case(tmp_path, dt=2e-4, dt_check="no", **SMALL)
    out = err.value.output
    assert err.value.returncode != 0 and err.value.returncode > 0    # an error exit, not a crash
    assert "ERROR: Fix halt condition for fix-id halt_on_" in out, out[-2000:]
    assert not (tmp_path / "done.json").exists()
