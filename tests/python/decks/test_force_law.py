"""The deck's contact law (inputs/include/model.lmp, included as is) against the paper's Eqs. (3)-(4) as
written independently in analysis/reference/force_law.py. Two particles of the paper's diameter and mass
(d = 1 mm, m = rho pi d^3 / 6), units si, dimension 2, like the deck.

  a. normal force vs overlap (particles at rest, no integration): k_n xi^(3/2), 1e-10 relative
  b. damping at imposed velocities (run 0): normal eta v_n, tangential eta v_t, 'paper' and 'restitution'
     eta, 1e-8 relative
  c. head-on collisions with fix nve/sphere: the rebound equals predicted_restitution(e, convention) to
     2e-4 (dt = 1e-7 s resolves a contact in >= 2600 steps; the error is first order in dt and <= 5e-5 here,
     which the dt/2 rerun checks); with 'paper' e = 0.6 rebounds with 0.699, with 'restitution' with 0.6
  d. tangential spring k_tau sqrt(xi) xi_t + eta v_t at a fixed overlap (rotation: exact; translation:
     1e-6), then the Coulomb cap |F_t| = mu F_n for mu = 0.1 and 0.5
  plus the deck's Newton solve for e_pair, and the error for an unknown -var damping.
"""
import math
import os
from pathlib import Path

import numpy as np
import pytest

from analysis.io.files import ROOT as REPO_ROOT
from scipy.optimize import brentq

from analysis.reference import force_law as fl
from analysis.run.lammps_run import LammpsError, run_case, run_script

pytestmark = pytest.mark.lammps

ROOT = Path(os.environ.get("PROJECT_ROOT", REPO_ROOT))
MODEL = ROOT / "inputs" / "include" / "model.lmp"

D, RHO, E, NU = 1.0e-3, 1000.0, 1.0e6, 0.45      # the paper's Table 1
M = fl.particle_mass(D, RHO)
KN = fl.k_n(E, NU, D)
KT = fl.k_tau(E, NU, D)


def f17(x):
    return format(float(x), ".17g")


def two_particles(x1, x2, *, e=0.6, mu=0.5, damping="paper", dt=1.0e-7, body=""):
    """Script: two particles at positions x1, x2 (3-vectors, z = 0), then model.lmp, then body. The model's
    variables are set here as the deck sets them (index variables E e nu mu damping dt skin)."""
    return f"""
variable E index {f17(E)}
variable e index {f17(e)}
variable nu index {f17(NU)}
variable mu index {f17(mu)}
variable damping index {damping}
variable dt index {f17(dt)}
variable skin index 1.0e-4
units si
dimension 2
atom_style sphere
atom_modify map array
boundary f f p
comm_modify vel yes
newton on
region box block -0.01 0.01 -0.01 0.01 {f17(-D)} {f17(D)}
create_box 1 box
create_atoms 1 single {f17(x1[0])} {f17(x1[1])} 0.0
create_atoms 1 single {f17(x2[0])} {f17(x2[1])} 0.0
set atom * diameter {f17(D)}
set atom * mass {f17(M)}
velocity all set 0.0 0.0 0.0
include {MODEL}
thermo_style custom step
{body}
print "RESULT e_pair=$(v_e_pair:%.17g) m1=$(mass[1]:%.17g) x1=$(x[1]:%.17g) y1=$(y[1]:%.17g) x2=$(x[2]:%.17g) y2=$(y[2]:%.17g) vx1=$(vx[1]:%.17g) vy1=$(vy[1]:%.17g) vx2=$(vx[2]:%.17g) vy2=$(vy[2]:%.17g) fx1=$(fx[1]:%.17g) fy1=$(fy[1]:%.17g) fx2=$(fx[2]:%.17g) fy2=$(fy[2]:%.17g)"
"""


def run(tmp_path, name, script, **kw):
    proc = run_script(script, tmp_path / name, **kw)
    lines = [l for l in proc.stdout.splitlines() if l.startswith("RESULT ")]
    assert lines, proc.stdout[-2000:]
    vals = dict(kv.split("=") for kv in lines[-1].split()[1:])
    return {k: float(v) for k, v in vals.items()}


def contact_at(xi, angle=0.0):
    """Particle 1 at the origin, particle 2 at distance d - xi in direction angle."""
    r = D - xi
    return (0.0, 0.0), (r * math.cos(angle), r * math.sin(angle))


def overlap(res):
    return D - math.hypot(res["x2"] - res["x1"], res["y2"] - res["y1"])


def unit_normal(res):
    """Unit vector from particle 1 to particle 2."""
    n = np.array([res["x2"] - res["x1"], res["y2"] - res["y1"]])
    return n / np.linalg.norm(n)


# ---- a. normal force vs overlap ------------------------------------------------------------------------

@pytest.mark.parametrize("xi,angle", [(1e-7, 0.0), (1e-6, 0.0), (1e-5, 0.0), (5e-5, 0.0),
                                      (1e-6, 0.5236), (3e-5, 2.2)])
def test_normal_force_is_hertz(tmp_path, xi, angle):
    p1, p2 = contact_at(xi, angle)
    res = run(tmp_path, "a", two_particles(p1, p2, body="run 0"))
    assert res["m1"] == pytest.approx(M, rel=1e-15)
    xi_l = overlap(res)
    f1, f2 = np.array([res["fx1"], res["fy1"]]), np.array([res["fx2"], res["fy2"]])
    np.testing.assert_allclose(f1, -f2, rtol=0, atol=1e-15 * np.linalg.norm(f1))
    n = unit_normal(res)
    expected = fl.normal_force(xi_l, 0.0, E, NU, D, M, 0.6)
    assert expected == pytest.approx(KN * xi_l**1.5, rel=1e-14)
    assert np.dot(f2, n) == pytest.approx(expected, rel=1e-10)       # repulsive, on 2 along +n
    assert abs(n[0] * f2[1] - n[1] * f2[0]) <= 1e-12 * expected       # nothing tangential


# ---- b. damping at imposed velocities ------------------------------------------------------------------

@pytest.mark.parametrize("damping", ["paper", "restitution"])
@pytest.mark.parametrize("v_n", [0.1, -0.03])
def test_normal_damping(tmp_path, damping, v_n):
    xi = 1e-5
    p1, p2 = contact_at(xi)
    # v_n > 0: approaching (particle 1 moves towards 2)
    body = f"set atom 1 vx {f17(v_n / 2)}\nset atom 2 vx {f17(-v_n / 2)}\nrun 0"
    res = run(tmp_path, "b", two_particles(p1, p2, damping=damping, body=body))
    xi_l = overlap(res)
    F = res["fx2"]
    F_el = KN * xi_l**1.5
    expected = fl.normal_force(xi_l, v_n, E, NU, D, M, 0.6, damping)
    assert F == pytest.approx(expected, rel=1e-8)
    assert (F - F_el) == pytest.approx(fl.eta(xi_l, 0.6, M, KN, damping) * v_n, rel=1e-8)
    # the other convention is far off: a wrong mass under the square root shows
    other = "restitution" if damping == "paper" else "paper"
    assert abs((F - F_el) / (fl.eta(xi_l, 0.6, M, KN, other) * v_n) - 1.0) > 0.2
    assert abs(res["fy2"]) <= 1e-12 * abs(F)


@pytest.mark.parametrize("damping", ["paper", "restitution"])
def test_tangential_damping_equals_normal_eta(tmp_path, damping):
    """run 0 does not update the history: F_t = eta v_t alone, with the normal eta (paper: same eta)."""
    xi, v_t = 1e-5, 0.01
    p1, p2 = contact_at(xi)
    body = f"set atom 2 vy {f17(v_t)}\nrun 0"
    res = run(tmp_path, "bt", two_particles(p1, p2, damping=damping, mu=0.5, body=body))
    xi_l = overlap(res)
    F_n = res["fx2"]
    Ft2 = fl.tangential_force(xi_l, [0.0, 0.0], [0.0, v_t], F_n, E, NU, D, M, 0.6, 0.5, damping)
    assert F_n == pytest.approx(KN * xi_l**1.5, rel=1e-10)             # v_t _|_ n: no normal damping
    assert res["fy2"] == pytest.approx(Ft2[1], rel=1e-8)
    assert res["fy2"] == pytest.approx(-fl.eta(xi_l, 0.6, M, KN, damping) * v_t, rel=1e-8)
    assert abs(res["fy2"]) < 0.5 * 0.5 * F_n                           # well below the Coulomb cap


# ---- c. restitution of head-on collisions ---------------------------------------------------------------

DT_COLLISION = 1.0e-7
TOL_COLLISION = 2.0e-4      # vs the ODE; at dt = 1e-7 LAMMPS is within 5e-5 of it (docs/force-law.md)
TOL_TSUJI_FIT = 2.0e-3      # 'restitution' vs the requested e: Tsuji's fit itself is off by up to 1.1e-3


def collision_time(v0):
    """Hertz contact duration 2.94 (m_eff^2 / (k_n^2 v0))^(1/5) (Hertz), with margin for the damping."""
    return 3.22 * ((M / 2) ** 2 / (KN**2 * v0)) ** 0.2


def collide(tmp_path, name, e, v0, damping, dt=DT_COLLISION):
    """Particles touching at t = 0, approaching at relative speed v0; returns the measured restitution."""
    p1, p2 = contact_at(0.0)
    nsteps = int(math.ceil(2.0 * collision_time(v0) / dt))
    body = (f"set atom 1 vx {f17(v0 / 2)}\nset atom 2 vx {f17(-v0 / 2)}\n"
            f"fix integrate all nve/sphere\nfix plane all enforce2d\nrun {nsteps}")
    res = run(tmp_path, name, two_particles(p1, p2, e=e, damping=damping, dt=dt, body=body))
    assert res["x2"] - res["x1"] > D, "the collision has not ended"
    assert res["fx1"] == 0.0 and res["fx2"] == 0.0
    assert res["vx1"] == pytest.approx(-res["vx2"], rel=1e-12)
    return (res["vx2"] - res["vx1"]) / v0, res


@pytest.mark.parametrize("damping", ["paper", "restitution"])
@pytest.mark.parametrize("v0", [0.01, 0.1])
@pytest.mark.parametrize("e", [0.3, 0.6, 0.9])
def test_collision_restitution(tmp_path, e, v0, damping):
    e_meas, _ = collide(tmp_path, "c", e, v0, damping)
    predicted = fl.predicted_restitution(e, damping)
    assert e_meas == pytest.approx(predicted, abs=TOL_COLLISION)
    if damping == "restitution":
        assert e_meas == pytest.approx(e, abs=TOL_TSUJI_FIT)
    else:
        # the paper's eta (Tsuji's fit with half the mass it was made for) rebounds faster than asked
        assert e_meas - e > {0.3: 0.13, 0.6: 0.09, 0.9: 0.025}[e]
    if e == 0.6:
        assert e_meas == pytest.approx({"paper": 0.699, "restitution": 0.6}[damping], abs=1.5e-3)


@pytest.mark.parametrize("v0", [0.01, 0.1])
@pytest.mark.parametrize("e", [0.3, 0.6, 0.9])
def test_stock_coeff_restitution_damping(tmp_path, e, v0):
    """Stock 'damping coeff_restitution' (LAMMPS 2023 and later; not the deck's: pair granular/hmt models
    tsuji only) with the requested e rebounds with e (measured on 4 Jul 2026: within 5.3e-5 at dt = 1e-7);
    LAMMPS 29 Sep 2021 has no such damping model and refuses it."""
    p1, p2 = contact_at(0.0)
    nsteps = int(math.ceil(2.0 * collision_time(v0) / DT_COLLISION))
    body = (f"pair_coeff * * hertz/material ${{E}} {f17(e)} ${{nu}} tangential mindlin NULL 1.0 ${{mu}} "
            f"damping coeff_restitution\n"
            f"set atom 1 vx {f17(v0 / 2)}\nset atom 2 vx {f17(-v0 / 2)}\n"
            f"fix integrate all nve/sphere\nfix plane all enforce2d\nrun {nsteps}")
    script = two_particles(p1, p2, e=e, dt=DT_COLLISION, body=body)
    proc = run_script(script, tmp_path / "c", check=False)
    out = proc.stdout + proc.stderr
    if proc.returncode != 0 and "Illegal pair_coeff command" in out:
        pytest.skip("this LAMMPS has no damping coeff_restitution")
    assert proc.returncode == 0, out[-2000:]
    line = [l for l in proc.stdout.splitlines() if l.startswith("RESULT ")][-1]
    res = {k: float(v) for k, v in (kv.split("=") for kv in line.split()[1:])}
    assert res["x2"] - res["x1"] > D, "the collision has not ended"
    assert (res["vx2"] - res["vx1"]) / v0 == pytest.approx(e, abs=TOL_COLLISION)


@pytest.mark.parametrize("e,damping", [(0.3, "restitution"), (0.6, "paper")])
def test_collision_dt_converged(tmp_path, e, damping):
    """The velocity-Verlet error of the rebound is first order in dt (the damping sees half-step
    velocities), so 2 |e(dt) - e(dt/2)| estimates the error at dt: it must be well inside TOL_COLLISION.
    e = 0.3 'restitution' (the strongest damping tested) is the worst case."""
    e1, _ = collide(tmp_path, "dt1", e, 0.1, damping, DT_COLLISION)
    e2, _ = collide(tmp_path, "dt2", e, 0.1, damping, DT_COLLISION / 2)
    assert 2 * abs(e1 - e2) < TOL_COLLISION / 2
    assert abs(e2 - fl.predicted_restitution(e, damping)) < abs(e1 - fl.predicted_restitution(e, damping)) + 1e-5


# ---- d. tangential spring and Coulomb limit ------------------------------------------------------------

XI_T = 1e-5                  # fixed overlap


def spin_run(tmp_path, name, omega, nsteps, mu, dt=1.0e-6):
    """Both particles held in place (no integrator); particle 2 spins at omega about z, so the contact point
    slides at v_t = (d/2) omega with the overlap and the normal fixed; nsteps steps accumulate xi_t."""
    p1, p2 = contact_at(XI_T)
    body = f"set atom 2 omega 0.0 0.0 {f17(omega)}\nrun {nsteps}"
    return run(tmp_path, name, two_particles(p1, p2, mu=mu, dt=dt, body=body))


@pytest.mark.parametrize("mu", [0.1, 0.5])
def test_tangential_spring_rotation(tmp_path, mu):
    omega, nsteps, dt = 0.2, 100, 1.0e-6                 # contact slides 1e-4 m/s, xi_t = 1e-8 m
    res = spin_run(tmp_path, "d", omega, nsteps, mu, dt)
    xi_l = overlap(res)
    v_c = np.array([0.0, -D / 2 * omega])                # contact point of 2 relative to 1 (omega z x (-d/2 x))
    xi_t = v_c * nsteps * dt
    F_n = res["fx2"]
    assert F_n == pytest.approx(KN * xi_l**1.5, rel=1e-10)
    expected = fl.tangential_force(xi_l, xi_t, v_c, F_n, E, NU, D, M, 0.6, mu)
    spring = KT * math.sqrt(xi_l) * np.linalg.norm(xi_t)
    damp = fl.eta(xi_l, 0.6, M, KN) * np.linalg.norm(v_c)
    assert spring > 2 * damp > 0                         # both terms matter
    assert np.linalg.norm(expected) < 0.9 * mu * F_n     # below the cap: the spring is tested
    assert res["fy2"] == pytest.approx(expected[1], rel=1e-9)
    assert res["fy2"] == pytest.approx(spring + damp, rel=1e-9)


def test_tangential_spring_translation(tmp_path):
    """Particle 2 slides along y at constant speed (fix move), particle 1 stays: the accumulated tangential
    displacement is v t; the normal turns by < 1e-4 rad, hence the 1e-6 tolerance."""
    v, nsteps, dt, mu = 2e-4, 50, 1.0e-6, 0.5
    p1, p2 = contact_at(XI_T)
    body = (f"group mover id 2\nfix slide mover move linear 0.0 {f17(v)} 0.0\nrun {nsteps}")
    res = run(tmp_path, "dtr", two_particles(p1, p2, mu=mu, dt=dt, body=body))
    assert res["y2"] == pytest.approx(v * nsteps * dt, rel=1e-12)
    xi_l = overlap(res)
    n = unit_normal(res)
    t = np.array([-n[1], n[0]])
    f2 = np.array([res["fx2"], res["fy2"]])
    F_n, F_t = np.dot(f2, n), np.dot(f2, t)
    v_t = v * t[1]
    v_n = v * n[1]                                        # separating: v_n < 0 in the paper's sign
    assert F_n == pytest.approx(fl.normal_force(xi_l, -v_n, E, NU, D, M, 0.6), rel=1e-6)
    expected = KT * math.sqrt(xi_l) * v * nsteps * dt + fl.eta(xi_l, 0.6, M, KN) * v_t
    assert abs(F_t) < 0.9 * mu * F_n                      # below the cap
    assert -F_t == pytest.approx(expected, rel=1e-6)       # opposes the sliding (+y) of 2


@pytest.mark.parametrize("mu", [0.1, 0.5])
def test_coulomb_limit(tmp_path, mu):
    omega, nsteps = 20.0, 1000                           # xi_t = 1e-5 m: trial force > 2 mu F_n
    res = spin_run(tmp_path, "dc", omega, nsteps, mu)
    xi_l = overlap(res)
    F_n = res["fx2"]
    assert F_n == pytest.approx(KN * xi_l**1.5, rel=1e-10)
    trial = KT * math.sqrt(xi_l) * D / 2 * omega * nsteps * 1e-6
    assert trial > 2 * mu * F_n
    assert res["fy2"] > 0                                # opposes the sliding of 2's contact point (-y)
    assert res["fy2"] == pytest.approx(mu * F_n, rel=1e-10)
    expected = fl.tangential_force(xi_l, [0.0, -trial], [0.0, -D / 2 * omega], F_n, E, NU, D, M, 0.6, mu)
    assert res["fy2"] == pytest.approx(expected[1], rel=1e-10)


# ---- model.lmp's own logic -------------------------------------------------------------------------------

@pytest.mark.parametrize("e", [0.11415, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9, 0.99, 1.0])
def test_restitution_newton_solve(tmp_path, e):
    p1, p2 = contact_at(0.0)
    res = run(tmp_path, "n", two_particles(p1, p2, e=e, damping="restitution", body=""))
    assert res["e_pair"] == pytest.approx(fl.e_pair_for(e), abs=1e-12)
    assert fl.kappa(res["e_pair"]) == pytest.approx(math.sqrt(2) * fl.kappa(e), rel=1e-12)
    if e in (0.3, 0.6):
        res = run(tmp_path, "p", two_particles(p1, p2, e=e, damping="paper", body=""))
        assert res["e_pair"] == e                          # 'paper' passes e through untouched


def test_restitution_below_the_fit_is_an_error(tmp_path):
    """Below e = 0.1141407 (sqrt(2) kappa(e) = kappa(0)) the e_pair giving the rebound e is negative: model.lmp
    stops, and the deck's own check (check_relations.lmp) uses that root rounded up."""
    root = brentq(lambda e: math.sqrt(2) * fl.kappa(e) - fl.kappa(0.0), 0.01, 0.5, xtol=1e-15)
    assert fl.e_pair_for(0.11415) >= 0.0 > fl.e_pair_for(0.11414)
    assert math.ceil(root * 1e5) / 1e5 == 0.11415
    deck = (ROOT / "inputs/include/check_relations.lmp").read_text()
    assert '${damping} == restitution && ${e} < 0.11415"' in deck
    p1, p2 = contact_at(0.0)
    with pytest.raises(LammpsError) as err:
        run(tmp_path, "low", two_particles(p1, p2, e=0.05, damping="restitution", body="run 0"))
    assert "ERROR: -var damping restitution needs e >= 0.1141407, not 0.05" in err.value.output


def test_unknown_damping_is_an_error(tmp_path):
    p1, p2 = contact_at(0.0)
    with pytest.raises(LammpsError) as err:
        run(tmp_path, "bogus", two_particles(p1, p2, damping="bogus", body="run 0"))
    assert err.value.returncode != 0
    assert "ERROR: -var damping must be paper or restitution, not bogus" in err.value.output
    assert "RESULT" not in err.value.output


def test_unknown_damping_stops_the_deck(tmp_path):
    """The main deck itself (a tiny lattice) stops before any run with a non-zero exit and an ERROR line
    that names the variable and its value (whichever include catches it first)."""
    with pytest.raises(LammpsError) as err:
        run_case(tmp_path / "case", Nx=10, Ny=6, damping="bogus", relax_steps=10, timeout=120)
    assert err.value.returncode != 0
    errors = [l for l in err.value.output.splitlines() if l.startswith("ERROR")]
    assert errors and "damping" in errors[0] and "bogus" in errors[0], err.value.output[-2000:]
    assert "Loop time" not in err.value.output
