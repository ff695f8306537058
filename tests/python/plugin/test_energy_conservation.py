"""Almost no damping (e = 1) and no friction: total energy (translational + rotational kinetic + Hertz elastic
2/5 k_n xi^(5/2) per contact) is conserved over 1e5 steps, and the error of velocity Verlet shrinks as dt^2."""
import numpy as np
import pytest

from analysis.io.dump import read_dump
from analysis.run.lammps_run import run_script

pytestmark = pytest.mark.lammps

E, NU, D, RHO, ALPHA, NX, NY = 1.0e6, 0.45, 1.0e-3, 1000.0, 0.95, 10, 6
K_N = E * np.sqrt(D) / (3.0 * (1.0 - NU**2))
DT_PAPER = 8.9e-6
DURATION = 1e5 * DT_PAPER    # >= 1e5 steps at the paper's dt

SCRIPT = """
plugin load ${{plugin}}
units si
dimension 2
atom_style sphere
boundary p f p
comm_modify vel yes
variable L equal {nx}*{alpha}*{d}
variable H equal sqrt(3.0)*({ny}+1)*{alpha}*{d}/2.0
region box block 0 ${{L}} 0 ${{H}} -{d} {d}
create_box 3 box
fix lattice all dislocation/lattice {nx} {ny} {alpha} {d} {rho}
group bulk type 1
pair_style granular
pair_coeff * * hertz/material {E} {e} {nu} tangential mindlin NULL 1.0 0.0 damping {damping}
timestep {dt}
neighbor 1e-4 bin
neigh_modify delay 0 every 1 check yes
# walls frozen (not integrated): they do no work; the unrelaxed lattice converts elastic energy into motion
fix move bulk nve/sphere
fix plane all enforce2d
group walls subtract all bulk
write_dump walls custom walls.dump id x y vx vy omegaz modify sort id format float %.17g
dump snap bulk custom {every} snap.dump id x y vx vy omegaz
dump_modify snap sort id format float %.17g
run {steps}
"""


def total_energies(workdir):
    """Energy of the whole system for each dumped frame (walls are static: only their contacts count)."""
    mass = RHO * np.pi * D**3 / 6.0
    inertia = mass * D**2 / 10.0
    wall_xy = np.column_stack([read_dump(workdir / "walls.dump")[0]["columns"][k] for k in ("x", "y")])
    out = []
    for frame in read_dump(workdir / "snap.dump"):
        c = frame["columns"]
        length = frame["box"][0, 1] - frame["box"][0, 0]
        xy = np.vstack([np.column_stack([c["x"], c["y"]]), wall_xy])
        kinetic = 0.5 * mass * (c["vx"]**2 + c["vy"]**2).sum() + 0.5 * inertia * (c["omegaz"]**2).sum()
        dx = xy[:, None, 0] - xy[None, :, 0]
        dx -= length * np.rint(dx / length)    # periodic in x
        dy = xy[:, None, 1] - xy[None, :, 1]
        overlap = np.clip(D - np.hypot(dx, dy), 0.0, None)
        np.fill_diagonal(overlap, 0.0)
        nb = len(c["x"])
        overlap[nb:, nb:] = 0.0    # wall-wall contacts never change: constant, left out
        elastic = 0.5 * (0.4 * K_N * overlap**2.5).sum()
        out.append(kinetic + elastic)
    return np.array(out)


def run_energy(tmp_path, dt, e, damping):
    steps = int(round(DURATION / dt))
    work = tmp_path / f"dt{dt:g}_{damping}"
    script = SCRIPT.format(nx=NX, ny=NY, alpha=ALPHA, d=D, rho=RHO, E=E, nu=NU, e=e, damping=damping,
                           dt=dt, every=steps // 200, steps=steps)
    run_script(script, work)
    return total_energies(work)


@pytest.fixture(scope="module")
def drifts(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("energy")
    out = {}
    for dt in (DT_PAPER, DT_PAPER / 2, DT_PAPER / 4):
        # 'damping velocity' with coefficient 0: no damping at all, isolates the integrator's error
        energy = run_energy(tmp, dt, 0.0, "velocity")
        out[dt] = np.abs(energy - energy[0]).max() / energy[0]
    out["tsuji_e1"] = run_energy(tmp, DT_PAPER, 1.0, "tsuji")
    return out


def test_energy_is_conserved_without_damping(drifts):
    # the largest deviation over 1e5 steps is velocity Verlet's bounded energy oscillation, of order
    # (omega dt)^2/8 for the stiffest contacts; measured 4.9e-3 at the paper's dt, no secular drift
    assert drifts[DT_PAPER] < 1e-2


def test_energy_error_shrinks_as_dt_squared(drifts):
    dts = np.array([DT_PAPER, DT_PAPER / 2, DT_PAPER / 4])
    errors = np.array([drifts[dt] for dt in dts])
    order = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert 1.6 < order < 2.4, (order, errors)    # velocity Verlet is second order


def test_tsuji_with_e_one_only_dissipates(drifts):
    # kappa(e=1) of the Tsuji polynomial is 3e-4, not 0: over 1e5 steps of persistent contacts that is a
    # real loss; energy may fall, never rise beyond the integrator's own error
    energy = drifts["tsuji_e1"]
    assert np.isfinite(energy).all()
    rise = np.maximum.accumulate(energy[::-1])[::-1]    # largest energy at or after each frame
    assert (rise <= energy * (1.0 + 2.0 * drifts[DT_PAPER])).all()
    assert energy[-1] < energy[0]
