"""relax_damp: a drag -m Gamma v on the bulk during the relaxation only. It is the fix viscous of the stated
rate (gamma = Gamma rho pi d^3 / 6), removed before the shear, and at a rate below the crystal's slow modes
it reaches the undamped relaxation's structure (Z-bar, core position) in fewer steps."""
import math

import pytest

from analysis.io.series import read_series
from lmp_helpers import run_case

pytestmark = pytest.mark.lammps

CASE = dict(Nx=20, Ny=10, mu=0.1, relax_stop="converged", relax_steps=100000, relax_min=1000, out_every=100,
            strain=1e-9)
RHO, D = 1000.0, 1.0e-3


def relax(tmp_path, damp, **extra):
    out = tmp_path / ("_".join([f"damp{damp}"] + [f"{k}{v}" for k, v in extra.items()]))
    run_case(out, relax_damp=damp, timeout=300, **CASE, **extra)
    return (out / "log.lammps").read_text(), read_series(out / "relax.csv")


def test_drag_during_relaxation_only(tmp_path):
    text, _ = relax(tmp_path, 500)
    gamma = 500 * RHO * math.pi * D**3 / 6.0
    lines = text.splitlines()
    fix = [k for k, line in enumerate(lines) if line.startswith("fix relax_drag bulk viscous ")]
    assert fix, "the drag fix was not defined"
    assert math.isclose(float(lines[fix[-1]].split()[-1]), gamma, rel_tol=1e-9)
    unfix = lines.index("unfix relax_drag")
    shear = next(k for k, line in enumerate(lines) if line.startswith("fix shear_top"))
    assert fix[-1] < unfix < shear


def test_same_relaxed_structure_in_fewer_steps(tmp_path):
    text0, free = relax(tmp_path, 0)
    text1, damped = relax(tmp_path, 500)
    assert not any(line.startswith("fix relax_drag") for line in text0.splitlines())
    assert damped["step"][-1] < free["step"][-1]
    assert damped["Zbar"][-1] == free["Zbar"][-1]
    assert abs(damped["core_x"][-1] - free["core_x"][-1]) < 0.01 * D


def test_delayed_drag_leaves_the_first_steps_alone(tmp_path):
    """relax_damp_from N: the relaxation's first N steps are the undamped ones, row for row; the drag acts
    from step N on, and the converged rule still waits for relax_min."""
    text0, free = relax(tmp_path, 0)
    text1, late = relax(tmp_path, 500, relax_damp_from=600)
    lines = text1.splitlines()
    first = next(k for k, line in enumerate(lines) if line.startswith("run 600"))
    fix = next(k for k, line in enumerate(lines) if line.startswith("fix relax_drag bulk viscous "))
    assert first < fix < lines.index("unfix relax_drag")
    # (the row at step 600 is the second run's setup evaluation, whose forces see v at the full step)
    upto = sum(1 for s in late["step"] if s < 600)
    assert upto == 6 and list(late["step"][:upto + 2]) == list(free["step"][:upto + 2]) == [*range(0, 800, 100)]
    for col in ("syy_top", "sxy_top", "ke", "Zbar"):
        assert list(late[col][:upto]) == list(free[col][:upto]), col
    assert late["ke"][upto + 1] != free["ke"][upto + 1]
    assert CASE["relax_min"] <= late["step"][-1] < free["step"][-1]
    assert late["Zbar"][-1] == free["Zbar"][-1]
