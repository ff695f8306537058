"""How the shear starts (inputs/include/shear.lmp): the smooth velocity ramp moves the top wall as written,
and -var resume relaxed shears the very crystal another case relaxed."""
import numpy as np
import pytest

from analysis.io.dump import read_dump
from analysis.run.lammps_run import run_case
from analysis.io.series import read_series

pytestmark = pytest.mark.lammps

CASE = dict(Nx=12, Ny=8, alpha=0.93, mu=0.1, relax_steps=3000, rate=0.5, strain=0.02, out_every=100,
            snap_strain=0.005)
STRESSES = ("sxy_top", "syy_top", "sxy_bot", "syy_bot")
D, DT = 1.0e-3, 8.9e-6


@pytest.fixture(scope="module")
def relaxed(tmp_path_factory):
    out = tmp_path_factory.mktemp("relaxed")
    run_case(out, **CASE)
    return out


def wall_x(frame):
    c = frame["columns"]
    order = np.argsort(c["id"])
    return c["x"][order][c["type"][order] == 3]


def test_resume_relaxed_shears_the_same_crystal(relaxed, tmp_path):
    assert (relaxed / "relaxed.restart").exists() and (relaxed / "relaxed.restart.lmp").exists()
    run_case(tmp_path, resume="relaxed", restart_file=relaxed / "relaxed.restart", **CASE)
    first = read_series(relaxed / "shear.csv")
    again = read_series(tmp_path / "shear.csv")
    np.testing.assert_array_equal(first["step"], again["step"])
    np.testing.assert_array_equal(first["gamma"], again["gamma"])
    scale = np.abs(first["sxy_top"]).max()
    for col in STRESSES:
        # as for a mid-shear restart (test_restart_resume): the first force evaluation after read_restart
        # uses full-step velocities, a difference of ~1e-7 of the stress scale
        assert np.abs(first[col] - again[col]).max() <= 1e-6 * scale, col
    relax = read_series(tmp_path / "relax.csv")
    assert len(relax) == 1                                           # the relaxed state's one row
    done = (tmp_path / "done.json").read_text()
    assert '"relax_steps": ' + (relaxed / "relaxed.restart.lmp").read_text().split()[-1] in done


def test_ramp_moves_the_wall_as_prescribed(relaxed, tmp_path):
    ramp = 0.002                                                     # s: 225 steps
    run_case(tmp_path, resume="relaxed", restart_file=relaxed / "relaxed.restart", shear_ramp=ramp, **CASE)
    frames = read_dump(tmp_path / "shear.dump")
    x0 = wall_x(frames[0])
    H = np.sqrt(3.0) * (CASE["Ny"] + 1) * CASE["alpha"] * D / 2.0
    vw = CASE["rate"] * H
    L = CASE["Nx"] * CASE["alpha"] * D
    for fr in frames[1:]:
        t = fr["timestep"] * DT
        expect = vw * (0.5 * (t - ramp / np.pi * np.sin(np.pi * t / ramp)) if t < ramp else t - 0.5 * ramp)
        dx = (wall_x(fr) - x0 + 0.5 * L) % L - 0.5 * L                 # the wall row crosses the periodic box
        # dump positions carry 6 significant digits: 1e-7 m at x ~ 1e-2 m
        np.testing.assert_allclose(dx, expect, rtol=0, atol=2.0e-7)
        assert np.ptp(dx) <= 2.0e-7                                     # the wall moves as one rigid row
    s = read_series(tmp_path / "shear.csv")
    t = s["step"] * DT
    wall = vw * np.where(t < ramp, 0.5 * (t - ramp / np.pi * np.sin(np.pi * t / ramp)), t - 0.5 * ramp)
    np.testing.assert_allclose(s["gamma"], wall / H, rtol=1e-9, atol=1e-15)   # gamma = wall displacement / H
    assert s["gamma"][-1] >= CASE["strain"]


def approach_displacement(t, va, vw, T, xs):
    """Top wall displacement of the rate-stepped shear (inputs/include/approach.lmp), written out again: at
    va, then turning over T so that it is at vw from displacement xs on."""
    x1 = xs - 0.5 * (va + vw) * T
    t1 = x1 / va + 0.5 * T
    tau = t - t1
    return np.select(
        [t < T, tau < 0.0, tau < T],
        [0.5 * va * (t - T / np.pi * np.sin(np.pi * t / T)), va * (t - 0.5 * T),
         x1 + vw * tau + 0.5 * (va - vw) * (tau + T / np.pi * np.sin(np.pi * tau / T))],
        x1 + vw * tau + 0.5 * (va - vw) * T)


def test_approach_moves_the_wall_as_prescribed(relaxed, tmp_path):
    """Rate stepping: the wall runs at approach_rate, turns smoothly to rate over shear_ramp so that it is at
    rate from approach_strain on, and the strain column is its displacement over H; the cap is reached at
    `rate`."""
    ramp, fast, x_strain = 0.002, 2.0, 0.008                   # approach: 4x the rate, to strain 0.008
    run_case(tmp_path, resume="relaxed", restart_file=relaxed / "relaxed.restart", shear_ramp=ramp,
             approach_rate=fast, approach_strain=x_strain, **CASE)
    H = np.sqrt(3.0) * (CASE["Ny"] + 1) * CASE["alpha"] * D / 2.0
    va, vw = fast * H, CASE["rate"] * H
    s = read_series(tmp_path / "shear.csv")
    t = s["step"] * DT
    np.testing.assert_allclose(s["gamma"], approach_displacement(t, va, vw, ramp, x_strain * H) / H,
                               rtol=1e-9, atol=1e-15)
    t1 = (x_strain * H - 0.5 * (va + vw) * ramp) / va + 0.5 * ramp
    # the displacement written out is continuous, with the velocity expected, across every phase boundary
    # (a jump of either would launch an elastic wave)
    for tb in (ramp, t1, t1 + ramp):
        x = approach_displacement(np.array([tb - 1e-9, tb + 1e-9]), va, vw, ramp, x_strain * H)
        assert abs((x[1] - x[0]) / 2e-9 - (va if tb <= t1 else vw)) < 1e-6 * va
    late = t > t1 + ramp
    assert np.allclose(np.diff(s["gamma"][late]) / np.diff(t[late]), CASE["rate"], rtol=1e-9)
    assert abs(s["gamma"][late][0] - x_strain) < CASE["rate"] * CASE["out_every"] * DT   # at rate from approach_strain
    assert s["gamma"][-1] >= CASE["strain"] and s["gamma"][-2] < CASE["strain"]
    frames = read_dump(tmp_path / "shear.dump")
    x0 = wall_x(frames[0])
    L = CASE["Nx"] * CASE["alpha"] * D
    for fr in frames[1:]:
        dx = (wall_x(fr) - x0 + 0.5 * L) % L - 0.5 * L
        np.testing.assert_allclose(dx, approach_displacement(fr["timestep"] * DT, va, vw, ramp, x_strain * H),
                                   rtol=0, atol=2.0e-7)
    # fewer steps than the whole shear at `rate`: the approach ran 4x faster
    steps_at_rate = np.ceil((CASE["strain"] / CASE["rate"] + 0.5 * ramp) / DT)
    assert s["step"][-1] < 0.8 * steps_at_rate


def test_approach_starts_the_yield_rule_after_the_turn(relaxed, tmp_path):
    """With shear_stop yield the stop rule is defined once the shear is at `rate` (the turn's dip cannot
    stop it), and the log tells the analysis where the yield search starts."""
    from analysis.measures.yield_point import yield_rule_of_case
    x_strain = 0.008
    run_case(tmp_path, resume="relaxed", restart_file=relaxed / "relaxed.restart", shear_ramp=0.002,
             approach_rate=2.0, approach_strain=x_strain, shear_stop="yield", post_yield=0.002,
             **dict(CASE, strain=0.03))
    log = (tmp_path / "log.lammps").read_text()
    assert f"Yield search starts at strain {x_strain} " in log
    assert yield_rule_of_case(tmp_path)["start"] == x_strain
    # the approach ran as a run of its own up to the end of the turn, before fix stop_after_yield was defined
    end = int(log.split(f"Yield search starts at strain {x_strain} (step ")[1].split(",")[0])
    assert f"\nrun {end} upto" in log
    assert log.index(f"\nrun {end} upto") < log.rindex("fix stop_after_yield all halt")
    s = read_series(tmp_path / "shear.csv")
    assert s["gamma"][-1] > x_strain


def test_ramp_lowers_the_start_transient(relaxed, tmp_path):
    """The wall's velocity jump launches an elastic wave that the bottom wall feels as a stress jump; over
    the first strain 1e-3 the ramped start's top-bottom wall stress difference is smaller."""
    series = {}
    for ramp in (0.0, 0.004):
        out = tmp_path / f"ramp{ramp}"
        run_case(out, resume="relaxed", restart_file=relaxed / "relaxed.restart", shear_ramp=ramp,
                 **dict(CASE, out_every=10, strain=1e-3))
        series[ramp] = read_series(out / "shear.csv")

    def imbalance(s):
        early = s["gamma"] <= 1e-3
        return np.abs(s["sxy_top"][early] - s["sxy_bot"][early]).max()

    assert imbalance(series[0.004]) < 0.5 * imbalance(series[0.0])


def test_quench_starts_the_shear_from_rest(relaxed, tmp_path):
    """shear_quench yes zeroes the bulk's velocities and spins at the start of shear: with the ramp (top
    wall at rest too) the first series row has no kinetic energy; without it the relaxed crystal still moves."""
    kw = dict(CASE, resume="relaxed", restart_file=relaxed / "relaxed.restart", shear_ramp=0.002)
    run_case(tmp_path / "q", shear_quench="yes", **kw)
    run_case(tmp_path / "n", shear_quench="no", **kw)
    assert read_series(tmp_path / "q" / "shear.csv")["ke"][0] == 0.0
    assert read_series(tmp_path / "n" / "shear.csv")["ke"][0] > 0.0
    log = (tmp_path / "q" / "log.lammps").read_text()
    assert "velocity bulk set 0.0 0.0 0.0" in log and "set group bulk omega 0.0 0.0 0.0" in log
