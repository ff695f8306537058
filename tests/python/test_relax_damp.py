"""relax_damp: a drag -m Gamma v on the bulk during the relaxation only. It is the fix viscous of the stated
rate (gamma = Gamma rho pi d^3 / 6), removed before the shear, and at a rate below the crystal's slow modes
it reaches the undamped relaxation's structure (Z-bar, core position) in fewer steps."""
import math

from analysis.series import read_series
from lmp_helpers import run_case

CASE = dict(Nx=20, Ny=10, mu=0.1, relax_stop="converged", relax_steps=100000, relax_min=1000, out_every=100,
            strain=1e-9)
RHO, D = 1000.0, 1.0e-3


def relax(tmp_path, damp):
    out = tmp_path / f"damp{damp}"
    run_case(out, relax_damp=damp, timeout=300, **CASE)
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
