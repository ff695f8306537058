"""Malformed deck variables stop the run before anything is simulated, with an error naming the variable
and a non-zero exit, and leave no done.json (the marker of a finished case). Table: docs/reliability.md."""
import pytest

from analysis.lammps_run import run_case

# (variable, value, text the error must contain)
BAD = [
    ("mu", "-0.1", "deck variable mu = -0.1 must be >= 0"),
    ("mu", "abc", "Variable mu_must_be_a_number"),
    ("E", "0", "deck variable E = 0 must be > 0"),
    ("nu", "0.5", "deck variable nu = 0.5 must lie in (-1, 0.5)"),
    ("e", "1.5", "deck variable e = 1.5 must lie in (0, 1]"),
    ("e", "0", "deck variable e = 0 must lie in (0, 1]"),
    ("dt", "-1e-6", "deck variable dt = -1e-6 must be > 0"),
    ("dt", "5e-5", "ERROR: timestep dt = 5e-5 s exceeds the safe limit"),
    ("rate", "0", "deck variable rate = 0 must be > 0"),
    ("rate", "fast", "Variable rate_must_be_a_number"),
    ("strain", "-1", "deck variable strain = -1 must be > 0"),
    ("relax_steps", "-5", "deck variable relax_steps = -5 must be >= 0"),
    ("relax_steps", "1e3", "Expected integer parameter instead of '1e3'"),
    ("out_every", "0", "deck variable out_every = 0 must be >= 1"),
    ("snap_strain", "0", "deck variable snap_strain = 0 must be > 0"),
    ("skin", "0", "deck variable skin = 0 must be > 0"),
    ("restart_every", "-1", "deck variable restart_every = -1 must be >= 0"),
    ("damping", "bogus", "deck variable damping = bogus must be paper or restitution"),
    ("dislocation", "maybe", "deck variable dislocation = maybe must be yes or no"),
    ("resume", "perhaps", "deck variable resume = perhaps must be yes, no or relaxed"),
    ("relax_stop", "never", "deck variable relax_stop = never must be steps or converged"),
    ("shear_stop", "soon", "deck variable shear_stop = soon must be strain or yield"),
    ("yield_drop", "1.5", "deck variable yield_drop = 1.5 must lie in [0, 1)"),
    ("post_yield", "0", "deck variable post_yield = 0 must be > 0"),
    ("yield_after", "-1", "deck variable yield_after = -1 must be >= 0"),
    ("yield_floor", "-1e-7", "deck variable yield_floor = -1e-7 must be >= 0"),
    ("shear_ramp", "-0.01", "deck variable shear_ramp = -0.01 must be >= 0"),
    ("thermo_every", "0", "deck variable thermo_every = 0 must be >= 1"),
    ("Nx", "1", "Fix dislocation/lattice: Nx = 1 must be >= 2"),
    ("Nx", "2.5", "Expected integer parameter instead of '2.5'"),
    ("Ny", "7", "Fix dislocation/lattice: Ny = 7 must be even and >= 4"),
    ("alpha", "0.5", "Fix dislocation/lattice: alpha = 0.5 outside [0.8, 1.0]"),
    ("alpha", "x", "Variable alpha_must_be_a_number"),
    ("d", "-1e-3", "deck variable d = -1e-3 must be > 0"),
    ("rho", "0", "deck variable rho = 0 must be > 0"),
    ("plugin", "/nonexistent/plugin.so", "/nonexistent/plugin.so"),
    ("pair", "hertz", "deck variable pair = hertz must be granular or granular/hmt"),
]


@pytest.mark.parametrize("name,value,message", BAD, ids=[f"{n}={v}" for n, v, _ in BAD])
def test_bad_deck_variable_is_rejected(tmp_path, name, value, message):
    proc = run_case(tmp_path, check=False, **{"Nx": 10, "Ny": 6, "relax_steps": 100, "rate": 1.0,
                                              "strain": 0.001, name: value})
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1, (proc.returncode, out[-1500:])
    assert "ERROR" in out and message in out, out[-1500:]
    assert not (tmp_path / "done.json").exists()
    assert not (tmp_path / "shear.csv").exists()


def test_resume_without_restart_file_is_rejected(tmp_path):
    proc = run_case(tmp_path, check=False, Nx=10, Ny=6, resume="yes", restart_file=tmp_path / "missing.restart")
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1 and "ERROR" in out and "missing.restart" in out, out[-1500:]
