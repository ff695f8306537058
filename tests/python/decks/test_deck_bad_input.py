"""Malformed deck variables stop the run before anything is simulated, with an error naming the variable
and a non-zero exit, and leave no done.json (the marker of a finished case). Table: docs/reliability.md."""
import os

import pytest

from analysis.run.lammps_run import run_case

pytestmark = pytest.mark.lammps


def beyond_double_range(name, value):
    """A number beyond the double range: LAMMPS 2025+ refuses its text ('out of range', the echoed command names
    the variable); 29 Sep 2021 reads it as inf and the deck's finiteness check names it."""
    if os.environ.get("LAMMPS_RELEASE") == "2021":
        return (f"deck variable {name} = {value} is not a finite number",)
    return (f"Floating point number {value} in input script or data file is out of range", f"{name}_must_be_a_number")


# (variable, value, texts the error must contain). Every numeric variable is checked for its range and for
# finiteness by the deck (inputs/include/check_params.lmp) before LAMMPS uses it; geometry that fix
# dislocation/lattice would reject fails there first, with the variable's name.
BAD = [
    ("mu", "-0.1", "deck variable mu = -0.1 must be >= 0"),
    ("mu", "abc", "Expected floating point parameter instead of 'abc'", "mu_must_be_a_number"),
    ("mu", "nan", "Expected floating point parameter instead of 'nan'", "mu_must_be_a_number"),
    ("mu", "inf", "Expected floating point parameter instead of 'inf'", "mu_must_be_a_number"),
    ("mu", "1e400", *beyond_double_range("mu", "1e400")),
    ("E", "0", "deck variable E = 0 must be > 0"),
    ("E", "-1e400", *beyond_double_range("E", "-1e400")),
    ("nu", "0.6", "deck variable nu = 0.6 must lie in (-1, 0.5]"),
    ("nu", "-1", "deck variable nu = -1 must lie in (-1, 0.5]"),
    ("e", "1.5", "deck variable e = 1.5 must lie in (0, 1]"),
    ("e", "0", "deck variable e = 0 must lie in (0, 1]"),
    ("dt", "-1e-6", "deck variable dt = -1e-6 must be > 0"),
    ("dt", "5e-5", "ERROR: timestep dt = 5e-5 s exceeds the safe limit"),
    ("rate", "0", "deck variable rate = 0 must be > 0"),
    ("rate", "fast", "Expected floating point parameter instead of 'fast'", "rate_must_be_a_number"),
    ("strain", "-1", "deck variable strain = -1 must be > 0"),
    ("relax_steps", "-5", "deck variable relax_steps = -5 must be an integer >= 0"),
    ("relax_steps", "1e3", "Expected integer parameter instead of '1e3'", "relax_steps_must_be_an_integer"),
    ("relax_min", "-1", "deck variable relax_min = -1 must be an integer >= 0"),
    ("out_every", "0", "deck variable out_every = 0 must be an integer >= 1"),
    ("out_every", "2.5", "Expected integer parameter instead of '2.5'", "out_every_must_be_an_integer"),
    ("relax_every", "0", "deck variable relax_every = 0 must be an integer >= 1"),
    ("relax_every", "2.5", "Expected integer parameter instead of '2.5'", "relax_every_must_be_an_integer"),
    ("guard_every", "-3", "deck variable guard_every = -3 must be an integer >= 1"),
    ("guard_every", "inf", "Expected floating point parameter instead of 'inf'", "guard_every_must_be_a_number"),
    ("snap_strain", "0", "deck variable snap_strain = 0 must be > 0"),
    ("skin", "0", "deck variable skin = 0 must be > 0"),
    ("restart_every", "-1", "deck variable restart_every = -1 must be an integer >= 0"),
    ("relax_tol_ke", "0", "deck variable relax_tol_ke = 0 must be > 0"),
    ("relax_tol_sxy", "-1", "deck variable relax_tol_sxy = -1 must be > 0"),
    ("relax_damp", "-1", "deck variable relax_damp = -1 must be >= 0"),
    ("relax_damp", "fast", "Expected floating point parameter instead of 'fast'", "relax_damp_must_be_a_number"),
    ("relax_damp_from", "-1", "deck variable relax_damp_from = -1 must be an integer >= 0"),
    ("relax_damp_from", "soon", "Expected floating point parameter instead of 'soon'", "relax_damp_from_must_be_a_number"),
    ("relax_damp_from", "50", "deck variable relax_damp_from = 50 needs relax_damp > 0 (it delays the drag)"),
    ("damping", "bogus", "deck variable damping = bogus must be paper or restitution"),
    ("dislocation", "maybe", "deck variable dislocation = maybe must be yes or no"),
    ("resume", "perhaps", "deck variable resume = perhaps must be yes, no or relaxed"),
    ("approach_settle", "-1", "deck variable approach_settle = -1 must be >= 0"),
    ("relax_stop", "never", "deck variable relax_stop = never must be steps or converged"),
    ("shear_stop", "soon", "deck variable shear_stop = soon must be strain, yield or peak"),
    ("yield_drop", "1.5", "deck variable yield_drop = 1.5 must lie in [0, 1)"),
    ("post_yield", "0", "deck variable post_yield = 0 must be > 0"),
    ("yield_after", "-1", "deck variable yield_after = -1 must be >= 0"),
    ("yield_floor", "-1e-7", "deck variable yield_floor = -1e-7 must be >= 0"),
    ("shear_ramp", "-0.01", "deck variable shear_ramp = -0.01 must be >= 0"),
    ("approach_strain", "-0.01", "deck variable approach_strain = -0.01 must be >= 0"),
    ("approach_rate", "0", "deck variable approach_rate = 0 must be > 0"),
    ("approach_strain", "0.0005", "deck variable approach_strain = 0.0005 > 0 needs shear_ramp > 0"),
    ("shear_quench", "maybe", "deck variable shear_quench = maybe must be yes or no"),
    ("thermo_every", "0", "deck variable thermo_every = 0 must be an integer >= 1"),
    ("thermo_every", "1.5", "Expected integer parameter instead of '1.5'", "thermo_every_must_be_an_integer"),
    ("on_error", "ignore", "deck variable on_error = ignore must be quit or next"),
    # geometry: the deck's check, not the fix's error
    ("Nx", "1", "deck variable Nx = 1 must be an integer >= 2"),
    ("Nx", "2.5", "Expected integer parameter instead of '2.5'", "Nx_must_be_an_integer"),
    ("Ny", "7", "deck variable Ny = 7 must be an even integer >= 4"),
    ("Ny", "2", "deck variable Ny = 2 must be an even integer >= 4"),
    ("Ny", "8.0", "Expected integer parameter instead of '8.0'", "Ny_must_be_an_integer"),
    ("alpha", "0.5", "deck variable alpha = 0.5 must lie in [0.8, 1.0]"),
    ("alpha", "1.01", "deck variable alpha = 1.01 must lie in [0.8, 1.0]"),
    ("alpha", "x", "Expected floating point parameter instead of 'x'", "alpha_must_be_a_number"),
    ("d", "-1e-3", "deck variable d = -1e-3 must be > 0"),
    ("rho", "0", "deck variable rho = 0 must be > 0"),
    ("plugin", "/nonexistent/plugin.so", "/nonexistent/plugin.so"),
    ("pair", "hertz", "deck variable pair = hertz must be granular or granular/hmt"),
    ("integrator", "verlet", "deck variable integrator = verlet must be stock or inplane"),
    ("wall_motion", "rigid", "deck variable wall_motion = rigid must be stock or ramp"),
    # a retired variable is an error, not silently ignored
    ("breakage_stop", "0.5", "deck variable breakage_stop is no longer read"),
]


@pytest.mark.parametrize("name,value,message", [(b[0], b[1], b[2:]) for b in BAD], ids=[f"{b[0]}={b[1]}" for b in BAD])
def test_bad_deck_variable_is_rejected(tmp_path, name, value, message):
    proc = run_case(tmp_path, check=False, **{"Nx": 10, "Ny": 6, "relax_steps": 100, "rate": 1.0,
                                              "strain": 0.001, name: value})
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1, (proc.returncode, out[-1500:])
    assert "ERROR" in out and all(m in out for m in message), out[-1500:]
    assert "Fix dislocation/lattice:" not in out          # the deck's check came first
    if name != "plugin":                                  # the case's own log has the message too
        log = (tmp_path / "log.lammps").read_text()
        assert all(m in log for m in message), log[-1500:]
    assert not (tmp_path / "done.json").exists()
    assert not (tmp_path / "shear.csv").exists()


@pytest.mark.parametrize("extra,message", [
    (dict(approach_strain=0.01), "approach_strain = 0.01 must be < strain = 0.001"),
    (dict(approach_strain=0.0005, approach_rate=2.0), "approach_strain = 0.0005 must be >= (2 approach_rate + rate) shear_ramp/2 = 0.025"),
], ids=["beyond the cap", "inside the start ramp"])
def test_bad_rate_stepping_is_rejected(tmp_path, extra, message):
    """Rate stepping (inputs/include/approach.lmp) needs its approach to end after the start ramp and before
    the strain cap."""
    proc = run_case(tmp_path, check=False, Nx=10, Ny=6, relax_steps=100, rate=1.0, strain=0.001, shear_ramp=0.01,
                    **extra)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1 and f"ERROR: deck variable {message}" in out, out[-1500:]
    assert not (tmp_path / "shear.csv").exists()


@pytest.mark.parametrize("extra,message", [
    (dict(relax_damp_from=100), "relax_damp_from = 100 must be < relax_steps = 100"),
    (dict(relax_damp_from=2000, relax_stop="converged", relax_min=1000, relax_steps=5000),
     "relax_damp_from = 2000 must be < relax_min = 1000 (the converged rule would end the relaxation before the drag)"),
    (dict(relax_damp_from="2.5"), "Expected integer parameter instead of '2.5'"),
], ids=["past the relaxation", "past relax_min", "not an integer"])
def test_bad_delayed_drag_is_rejected(tmp_path, extra, message):
    """relax_damp_from must fall inside the relaxation, before the converged rule may end it."""
    proc = run_case(tmp_path, check=False, **{**dict(Nx=10, Ny=6, relax_steps=100, rate=1.0, strain=0.001,
                                                     relax_damp=250), **extra})
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1 and message in out, out[-1500:]
    assert "Fix dislocation/lattice:" not in out
    assert not (tmp_path / "shear.csv").exists()


def test_restitution_below_its_range_is_rejected(tmp_path):
    """damping restitution needs e >= 0.11415: below, the e_pair giving the rebound e is negative."""
    proc = run_case(tmp_path, check=False, Nx=10, Ny=6, relax_steps=100, rate=1.0, strain=0.001, e=0.1,
                    damping="restitution")
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1, out[-1500:]
    assert "deck variable e = 0.1 must be >= 0.11415 with damping = restitution" in out, out[-1500:]
    assert not (tmp_path / "done.json").exists()


def test_nu_one_half_is_accepted(tmp_path):
    """nu = 0.5 (incompressible) is in the range of the pair styles, and now of the deck."""
    proc = run_case(tmp_path, check=False, Nx=10, Ny=6, relax_steps=100, rate=1.0, strain=0.001, nu=0.5,
                    pair="granular/hmt")
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-1500:]
    assert (tmp_path / "done.json").exists()


def test_on_error_next_returns_without_an_error_exit(tmp_path):
    """on_error next (the sweep's driver): the deck prints the error and returns; nothing is simulated."""
    proc = run_case(tmp_path, check=False, Nx=10, Ny=6, nu=0.7, on_error="next")
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-1500:]
    assert "ERROR: deck variable nu = 0.7 must lie in (-1, 0.5]" in out
    assert not (tmp_path / "relax.csv").exists()


@pytest.mark.parametrize("resume", ["yes", "relaxed"])
def test_resume_without_restart_file_is_rejected(tmp_path, resume):
    proc = run_case(tmp_path, check=False, Nx=10, Ny=6, resume=resume, restart_file=tmp_path / "missing.restart")
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1 and "ERROR" in out and "missing.restart" in out, out[-1500:]
    assert "deck variable restart_file" in out and "must be an existing file with resume yes or relaxed" in out


def test_a_bad_value_in_one_partition_ends_every_partition(tmp_path):
    """Under -partition 2x1 a driver gives partition 0 a bad mu and partition 1 a good tiny case (world-style
    variables): partition 0's error ends both partitions promptly with exit status 1 and the error in its log.
    The `quit 1` the deck used to stop with ended only partition 0's ranks, and mpirun then waited for ever
    (partition 1 finished its case and hung: 2026-12-22, LAMMPS 4 Jul 2026)."""
    import subprocess
    from analysis.io.files import ROOT
    from analysis.run.lammps_run import lmp_binary, lmp_env, mpi_prefix, plugin_path
    (tmp_path / "inputs").symlink_to(ROOT / "inputs")
    out = [tmp_path / "p0", tmp_path / "p1"]
    (tmp_path / "driver.lmp").write_text(f"variable mu world -1 0.1\nvariable outdir world {out[0]} {out[1]}\n"
                                         "include inputs/in.dislocation.lmp\n")
    cmd = [*mpi_prefix(2, always=True), lmp_binary(), "-partition", "2x1", "-in", "driver.lmp", "-var", "plugin",
           plugin_path(), "-var", "Nx", "20", "-var", "Ny", "10", "-var", "relax_steps", "20000", "-var", "rate",
           "0.1", "-var", "strain", "0.05"]
    proc = subprocess.run(cmd, cwd=str(tmp_path), capture_output=True, text=True, timeout=300, env=lmp_env())
    assert proc.returncode == 1, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "deck variable mu = -1 must be >= 0" in (out[0] / "log.lammps").read_text()
    assert not (out[1] / "done.json").exists()
