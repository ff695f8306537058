"""compute stress/wall: {sigma_xy, sigma_yy} of the top wall, then of the bottom wall, as sigma/E.

Reference: stock `fix store/force` (defined before the wall constraints, so it sees the pair forces before
setforce/aveforce change them; the compute itself sees them wherever it is defined) reduced with `compute reduce sum` over each wall group, divided by L*d*E with the
signs of the compute's header comment:
    top:    sigma_xy = -Fx/A,  sigma_yy = +Fy/A        bottom: sigma_xy = +Fx/A,  sigma_yy = -Fy/A
"""
import numpy as np
import pytest

from lmp_helpers import empty_box_script, expect_error, lattice_script, model_script, run_script, thermo_rows

pytestmark = pytest.mark.lammps

NX, NY = 12, 10            # 125 particles
D, E = 1.0e-3, 1.0e6
RELAX_STEPS, SHEAR_STEPS = 3000, 2000
VW = 0.2                   # top wall speed in shear [m/s] (rate ~ 23/s)

REFERENCE = f"""compute walls all stress/wall bottom top thickness {D} modulus {E}
fix sf all store/force
compute fxb bottom reduce sum f_sf[1]
compute fyb bottom reduce sum f_sf[2]
compute fxt top reduce sum f_sf[1]
compute fyt top reduce sum f_sf[2]
compute fyt_after top reduce sum fy
thermo_style custom step lx c_walls[1] c_walls[2] c_walls[3] c_walls[4] c_fxt c_fyt c_fxb c_fyb c_fyt_after
thermo_modify format float %.17g
thermo 100
"""

RELAX = """fix move_bulk bulk nve/sphere
fix move_top top nve
fix top_rigid_x top aveforce 0.0 NULL NULL
fix top_fixed_y top setforce NULL 0.0 NULL
fix plane all enforce2d
run {relax}
"""

SHEAR = f"""unfix top_rigid_x
unfix top_fixed_y
unfix move_top
velocity top set {VW} 0.0 0.0
fix shear_top top move linear {VW} 0.0 0.0
run {SHEAR_STEPS}
"""


def stress_script(relax=RELAX_STEPS, shear=True, grid=None):
    head = f"processors {grid}\n" if grid else ""
    return (head + lattice_script(NX, NY, d=D) + model_script(d=D, E=E) + REFERENCE + RELAX.format(relax=relax)
            + (SHEAR if shear else ""))


def split_runs(rows):
    """Thermo rows of the relaxation and of the shear run (the shear run's setup repeats its first step)."""
    n_relax = RELAX_STEPS // 100 + 1
    assert [r["Step"] for r in rows[:n_relax + 1]] == [100.0 * k for k in range(n_relax)] + [RELAX_STEPS]
    return rows[:n_relax], rows[n_relax + 1:]


def expected(row):
    area_e = row["Lx"] * D * E
    return np.array([-row["c_fxt"], row["c_fyt"], row["c_fxb"], -row["c_fyb"]]) / area_e


def got(row):
    return np.array([row[f"c_walls[{k}]"] for k in range(1, 5)])


@pytest.fixture(scope="module", params=[1, 2], ids=["np1", "np2"])
def stress_run(request, tmp_path_factory):
    work = tmp_path_factory.mktemp(f"stress_np{request.param}")
    grid = "2 1 1" if request.param == 2 else None
    out = run_script(stress_script(grid=grid), work, nprocs=request.param, timeout=120).stdout
    return split_runs(thermo_rows(out))


def test_matches_store_force(stress_run):
    relax, shear = stress_run
    assert len(relax) == RELAX_STEPS // 100 + 1 and len(shear) == SHEAR_STEPS // 100
    for row in relax + shear:
        g, x = got(row), expected(row)
        assert np.all(np.abs(g - x) <= 1e-10 * np.abs(x)), (row["Step"], g, x)
    # the reference is not trivially zero, and the constraints do hide the wall forces from a late reduction:
    # during relaxation setforce zeroes the top wall's fy, yet sigma_yy(top) is the compression
    for row in relax[1:]:
        assert row["c_fyt_after"] == 0.0
        assert got(row)[1] > 1e-3
    for row in relax + shear:
        assert np.all(np.abs(got(row)[[1, 3]]) > 0)


def test_signs_in_shear(stress_run):
    """Top wall pushed in +x at VW: the medium resists it (sigma_xy(top) > 0) and drags the bottom wall along
    (sigma_xy(bottom) > 0); both walls are compressed (sigma_yy > 0)."""
    _, shear = stress_run
    late = shear[len(shear) // 2:]
    for row in late:
        sxy_top, syy_top, sxy_bot, syy_bot = got(row)
        assert sxy_top > 0 and sxy_bot > 0
        assert syy_top > 0 and syy_bot > 0


def test_relaxed_top_and_bottom_agree(tmp_path):
    """After a 20000-step relaxation the bulk is close to static equilibrium, so the y forces on the two walls
    balance: sigma_yy(top) = sigma_yy(bottom). Measured |top - bottom| / top on this 125-particle case:
    2.6e-5 at step 3000, 5e-7 at 5000, 2.6e-10 at 10000, 1.5e-11 at 20000; tolerance 1e-8 (a wrong normal,
    area or sign is off by O(1))."""
    script = (lattice_script(NX, NY, d=D) + model_script(d=D, E=E) + REFERENCE.replace("thermo 100", "thermo 5000")
              + RELAX.format(relax=20000))
    out = run_script(script, tmp_path, timeout=120).stdout
    last = thermo_rows(out)[-1]
    assert last["Step"] == 20000
    syy_top, syy_bot = got(last)[[1, 3]]
    assert syy_top > 1e-3
    assert abs(syy_top - syy_bot) <= 1e-8 * syy_top



SCHEDULE_STEPS = 600


def schedule_script(grid, thermo_every, consumers):
    """The relaxation of stress_script, with the walls read by `consumers` (a fix print every 7 steps and
    whatever else) and thermo every thermo_every steps."""
    head = f"processors {grid}\n" if grid else ""
    row = "$(step) $(c_walls[1]:%.17g) $(c_walls[2]:%.17g) $(c_walls[3]:%.17g) $(c_walls[4]:%.17g)"
    return (head + lattice_script(NX, NY, d=D) + model_script(d=D, E=E)
            + f"compute walls all stress/wall bottom top thickness {D} modulus {E}\n"
            + f"thermo_style custom step c_walls[2]\nthermo {thermo_every}\n"
            + f'fix rows all print 7 "{row}" file rows.txt screen no\n' + consumers
            + RELAX.format(relax=SCHEDULE_STEPS)
            + f'print "{row}" append rows.txt screen no\n')


@pytest.mark.parametrize("nprocs", [1, 2])
def test_sums_only_on_scheduled_steps_are_those_of_every_step(tmp_path, nprocs):
    """The internal fix sums the wall forces only on the steps its compute is scheduled for: the rows that a
    fix print every 7 steps, a fix vector every 5 steps, a fix halt every 3 steps (which never fires) and the
    print after the run read are bitwise those of a run whose thermo reads the compute on every step."""
    grid = "2 1 1" if nprocs == 2 else None
    more = ("variable sxy equal c_walls[1]\nfix hist all vector 5 v_sxy\n"
            "fix never all halt 3 v_sxy > 1.0e30 error hard\n")
    got_rows = {}
    for name, thermo_every, consumers in (("every_step", 1, ""), ("scheduled", 1000, ""),
                                          ("scheduled_more", 1000, more)):
        work = tmp_path / name
        work.mkdir()
        run_script(schedule_script(grid, thermo_every, consumers), work, nprocs=nprocs, timeout=120)
        got_rows[name] = (work / "rows.txt").read_text().splitlines()
    reference = got_rows["every_step"]
    assert len(reference) == SCHEDULE_STEPS // 7 + 3    # title, step 0, every 7th step, the print after the run
    assert reference[-1].split()[0] == str(SCHEDULE_STEPS)
    assert float(reference[-1].split()[2]) > 1e-3        # sigma_yy of the top wall: a real compression
    assert got_rows["scheduled"] == reference
    assert got_rows["scheduled_more"] == reference

# ---- errors ------------------------------------------------------------------------------------------------

def base():
    return lattice_script(6, 4, d=D) + model_script(d=D, E=E)


@pytest.mark.parametrize("nprocs", [1, 2])
def test_defined_after_the_constraints_still_sees_the_pair_forces(tmp_path, nprocs):
    """The wall forces are summed before any fix's post_force: a compute defined after setforce/aveforce on the
    top wall equals the store/force reference defined before them (to the rounding of the division by L*d*E) (regression: this used to be
    an error, and a whitelist of fix styles decided which earlier fixes were allowed)."""
    reference = "\n".join(ln for ln in REFERENCE.splitlines()
                          if not ln.startswith(("compute walls", "thermo_style"))) + "\n"
    late = f"compute walls all stress/wall bottom top thickness {D} modulus {E}\n"
    script = (("processors 2 1 1\n" if nprocs == 2 else "") + lattice_script(NX, NY, d=D) + model_script(d=D, E=E)
              + reference + RELAX.format(relax=0).replace("run 0\n", "") + late
              + "thermo_style custom step lx c_walls[1] c_walls[2] c_walls[3] c_walls[4] c_fxt c_fyt c_fxb c_fyb "
                "c_fyt_after\nthermo_modify format float %.17g\nrun 1000\n")
    rows = thermo_rows(run_script(script, tmp_path, nprocs=nprocs, timeout=120).stdout)
    assert len(rows) == 11
    for row in rows[1:]:
        assert row["c_fyt_after"] == 0.0          # setforce did zero the top wall's fy before the late reduction
        g, x = got(row), expected(row)
        assert np.all(np.abs(g - x) <= 1e-10 * np.abs(x)), (row["Step"], g, x)
        assert got(row)[1] > 1e-3


def test_error_group_not_all(tmp_path):
    """The compute's group is not a silent no-op: anything but all is an error naming it."""
    expect_error(base() + f"compute walls bulk stress/wall bottom top thickness {D} modulus {E}\n", tmp_path,
                 ["Compute stress/wall: its group must be all, not bulk"])


def test_error_internal_fix_replaced(tmp_path):
    """Another fix under the internal fix's ID is an error, not a null dereference (regression: a crash)."""
    script = base() + f"""compute walls all stress/wall bottom top thickness {D} modulus {E}
unfix walls_STORE
fix walls_STORE all nve
thermo_style custom step c_walls[2]
run 0
"""
    expect_error(script, tmp_path, ["Compute stress/wall: fix walls_STORE is a fix nve, not its internal "
                                    "STRESS/WALL/STORE fix"])


def test_enforce2d_and_store_force_before_are_fine(tmp_path):
    script = base() + f"""fix plane all enforce2d
fix sf all store/force
compute walls all stress/wall bottom top thickness {D} modulus {E}
thermo_style custom step c_walls[2]
run 0
"""
    rows = thermo_rows(run_script(script, tmp_path, timeout=60).stdout)
    assert rows[0]["c_walls[2]"] > 0


def test_error_outside_run(tmp_path):
    """During minimization the internal fix does not store the wall forces: the compute refuses stale values."""
    script = base() + f"""compute walls all stress/wall bottom top thickness {D} modulus {E}
thermo_style custom step c_walls[2]
minimize 0.0 0.0 10 10
"""
    expect_error(script, tmp_path, ["Compute stress/wall: no wall forces stored on step 0"])


def test_error_internal_fix_deleted(tmp_path):
    script = base() + f"""compute walls all stress/wall bottom top thickness {D} modulus {E}
unfix walls_STORE
thermo_style custom step c_walls[2]
run 0
"""
    expect_error(script, tmp_path, ["Compute stress/wall: its internal fix walls_STORE was deleted"])


def test_error_overlapping_wall_groups(tmp_path):
    script = base() + f"""group both_walls type 2 3
compute walls all stress/wall bottom both_walls thickness {D} modulus {E}
thermo_style custom step c_walls[2]
run 0
"""
    expect_error(script, tmp_path, ["Compute stress/wall:", "atoms belong to both wall groups bottom and both_walls"])


BAD_ARGS = {
    "too few": ("bottom top", "Illegal compute stress/wall command"),
    "missing thickness": (f"bottom top modulus {E}", "keyword 'thickness' is required"),
    "thickness no value": (f"bottom top modulus {E} thickness", "keyword thickness needs a value"),
    "thickness zero": (f"bottom top thickness 0 modulus {E}", "thickness 0 must be > 0"),
    "thickness negative": (f"bottom top thickness -0.001 modulus {E}", "thickness -0.001 must be > 0"),
    "modulus negative": (f"bottom top thickness {D} modulus -5", "modulus -5 must be > 0"),
    "modulus zero": (f"bottom top thickness {D} modulus 0", "modulus 0 must be > 0"),
    "unknown bottom group": (f"floor top thickness {D}", "bottom wall group floor does not exist"),
    "unknown top group": (f"bottom ceiling thickness {D}", "top wall group ceiling does not exist"),
    "same group twice": (f"top top thickness {D}", "bottom and top wall groups must differ"),
    "unknown keyword": (f"bottom top thickness {D} area 3", "unknown keyword 'area'"),
}


@pytest.mark.parametrize("case", list(BAD_ARGS), ids=list(BAD_ARGS))
def test_bad_args(tmp_path, case):
    args, message = BAD_ARGS[case]
    expect_error(base() + f"compute walls all stress/wall {args}\n", tmp_path, [message])


@pytest.mark.parametrize("boundary,dimension,message", [
    ("p f p", 3, "Compute stress/wall requires dimension 2"),
    ("f f p", 2, "Compute stress/wall requires a periodic x boundary"),
])
def test_bad_box(tmp_path, boundary, dimension, message):
    script = empty_box_script(boundary, dimension, dict(bottom=1, top=2))
    expect_error(script + f"compute walls all stress/wall bottom top thickness {D}\n", tmp_path, [message])
