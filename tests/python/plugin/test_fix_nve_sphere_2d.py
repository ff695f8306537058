"""fix nve/sphere/2d moves a 2d granular crystal bitwise as fix nve/sphere + fix enforce2d do (positions,
velocities, spins and forces after 3000 steps of relaxation and shear, friction on, 1 and 2 ranks, sphere
and disc inertia), the decks' `integrator inplane` gives the same series as `integrator stock`, and bad
input is refused with a message naming the problem (the deck's `integrator` check: test_deck_bad_input)."""
import pytest

from lmp_helpers import expect_error, lattice_script, model_script, read_dump, run_case, run_script

pytestmark = pytest.mark.lammps

NX, NY, ALPHA = 14, 8, 0.93
COLUMNS = ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz")


def integrate(integrator, inertia):
    """Integration commands for the bulk: the stock pair of fixes, or the plugin's in-plane fix."""
    disc = " disc" if inertia == "disc" else ""
    if integrator == "stock":
        return f"fix move_bulk bulk nve/sphere{disc}\nfix plane all enforce2d\n"
    return f"fix move_bulk bulk nve/sphere/2d{disc}\n"


def trajectory_script(integrator, inertia="sphere"):
    """An unrelaxed dislocated lattice (large initial forces) relaxes for 1500 steps with the top wall free
    in x, then the top wall is driven for 1500 steps: friction (mu = 0.3) makes the spins matter."""
    return lattice_script(NX, NY, ALPHA) + model_script(mu=0.3) + integrate(integrator, inertia) + f"""
fix move_top top nve
fix top_x top aveforce 0.0 NULL NULL
fix top_y top setforce NULL 0.0 NULL
run 1500
unfix top_x
unfix top_y
unfix move_top
fix drive top move linear 0.02 0.0 0.0
run 1500
write_dump all custom final.dump id {' '.join(COLUMNS)} modify sort id format float %.17g
"""


@pytest.mark.parametrize("nprocs,inertia", [(1, "sphere"), (2, "sphere"), (1, "disc")])
def test_bitwise_equal_to_nve_sphere_with_enforce2d(tmp_path, nprocs, inertia):
    frames = {}
    for integrator in ("stock", "inplane"):
        work = tmp_path / integrator
        work.mkdir()
        run_script(trajectory_script(integrator, inertia), work, nprocs=nprocs, timeout=300)
        frames[integrator] = read_dump(work / "final.dump")[0]
    stock, inplane = frames["stock"], frames["inplane"]
    assert stock["natoms"] == inplane["natoms"] > NX * NY
    assert abs(stock["data"]["omegaz"]).max() > 0.0, "the test must exercise rotation"
    assert abs(stock["data"]["vx"]).max() > 0.0
    for name in COLUMNS:
        assert (stock["data"][name] == inplane["data"][name]).all(), f"{name}: the trajectories differ"
    assert stock["lines"] == inplane["lines"]

def test_deck_integrator_inplane_gives_the_stock_series(tmp_path):
    series = {}
    for integrator in ("stock", "inplane"):
        proc = run_case(tmp_path / integrator, Nx=12, Ny=8, alpha=0.93, mu=0.3, relax_steps=3000,
                       relax_stop="converged", relax_min=1000, rate=0.5, strain=0.03, out_every=250,
                       integrator=integrator, timeout=300)
        series[integrator] = ((tmp_path / integrator / "relax.csv").read_text(),
                              (tmp_path / integrator / "shear.csv").read_text())
        assert '"status": "complete"' in proc.stdout
    assert series["stock"] == series["inplane"]


def test_refuses_3d(tmp_path):
    script = lattice_script(NX, NY, ALPHA) + model_script(mu=0.3) + """
dimension 3
fix move_bulk bulk nve/sphere/2d
run 1
"""
    expect_error(script, tmp_path, ["dimension"])


@pytest.mark.parametrize("setting", ["omega 1.0 0.0 0.0", "vz 0.1"])
def test_refuses_out_of_plane_motion(tmp_path, setting):
    script = lattice_script(NX, NY, ALPHA) + model_script(mu=0.3) + f"""
fix move_bulk bulk nve/sphere/2d
set type 1 {setting}
run 1
"""
    expect_error(script, tmp_path, ["Fix nve/sphere/2d: atom", "non-zero v_z, omega_x or omega_y"])


def test_refuses_unknown_keyword(tmp_path):
    script = lattice_script(NX, NY, ALPHA) + model_script(mu=0.3) + "fix move_bulk bulk nve/sphere/2d dipole\n"
    expect_error(script, tmp_path, ["unknown keyword dipole"])

