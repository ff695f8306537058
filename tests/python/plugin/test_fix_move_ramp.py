"""fix move/ramp moves the top wall bitwise as the decks' fix move variable formulas do (the start ramp of
inputs/include/shear.lmp and the rate-stepping turn of inputs/include/approach.lmp, read from those files):
positions, velocities, spins and forces after a shear through every branch of the motion, on 1 and 2 ranks;
its output vector is the formula's displacement and velocity; the deck's `wall_motion ramp` gives the stock
series, also across a resume from a checkpoint; bad input is refused with a message naming the problem."""
import shutil

import numpy as np
import pytest

from analysis.io.series import read_series

from lmp_helpers import INCLUDE, expect_error, lattice_script, model_script, read_dump, run_case, run_script

pytestmark = pytest.mark.lammps

NX, NY, ALPHA = 14, 8, 0.93
COLUMNS = ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz")
DT = 8.9e-6
# the wall: a start ramp of T = 0.002 s (225 steps) to approach_rate, a turn to rate at about step 440,
# done by step 665; 900 steps cover every branch
MOTION = dict(H=0.01, rate=0.5, approach_rate=5.0, approach_strain=0.02, shear_ramp=0.002, strain=0.1,
              approach_settle=0.0)
STEPS = 900


def deck_lines(path, start_label, names):
    """The deck's own `variable NAME ...` lines for the given names, from the label `start_label` on."""
    lines = path.read_text().splitlines()
    start = lines.index(f"label {start_label}")
    found = {}
    for line in lines[start:]:
        words = line.split()
        if len(words) > 2 and words[0] == "variable" and words[1] in names and words[1] not in found:
            found[words[1]] = line
    assert set(found) == set(names), f"{path.name} no longer defines {set(names) - set(found)}"
    return "\n".join(found[n] for n in names) + "\n"


def wall_script(wall, turn):
    """Relax a dislocated lattice 1000 steps with the top wall free in x, then drive the wall for STEPS
    steps by the deck's formulas (fix move variable) or by fix move/ramp with the deck's arguments."""
    motion = "".join(f"variable {k} index {v}\n" for k, v in MOTION.items())
    motion += "variable vw equal ${rate}*${H}\nvariable t_shear equal step*dt\n"
    motion += deck_lines(INCLUDE / "shear.lmp", "shear_ramped", ["wall_vx", "wall_dx", "wall_ramp_args"])
    if turn:
        motion += f"include {INCLUDE / 'approach.lmp'}\n"
    drive = {"stock": "variable wall_fixed equal 0.0\n"
                      "fix shear_top top move variable v_wall_dx v_wall_fixed NULL v_wall_vx v_wall_fixed NULL\n",
             "ramp": "fix shear_top top move/ramp ${wall_ramp_args}\n"
                     "fix compare all print 25 \"$(v_wall_dx:%.17g) $(f_shear_top[1]:%.17g) "
                     "$(v_wall_vx:%.17g) $(f_shear_top[2]:%.17g)\" screen no file motion.txt\n"}[wall]
    return lattice_script(NX, NY, ALPHA) + model_script(mu=0.3, dt=DT) + f"""
fix move_bulk bulk nve/sphere
fix plane all enforce2d
fix move_top top nve
fix top_x top aveforce 0.0 NULL NULL
fix top_y top setforce NULL 0.0 NULL
run 1000
unfix top_x
unfix top_y
unfix move_top
reset_timestep 0
velocity top set 0.0 0.0 0.0
{motion}{drive}run {STEPS}
write_dump all custom final.dump id {' '.join(COLUMNS)} modify sort id format float %.17g
"""


@pytest.mark.parametrize("turn", [False, True], ids=["ramp", "turn"])
@pytest.mark.parametrize("nprocs", [1, 2])
def test_bitwise_equal_to_the_decks_fix_move_variable(tmp_path, nprocs, turn):
    frames = {}
    for wall in ("stock", "ramp"):
        work = tmp_path / wall
        run_script(wall_script(wall, turn), work, nprocs=nprocs, timeout=300)
        frames[wall] = read_dump(work / "final.dump")[0]
    stock, ramp = frames["stock"], frames["ramp"]
    assert stock["natoms"] == ramp["natoms"] > NX * NY
    assert abs(stock["data"]["omegaz"]).max() > 0.0
    for name in COLUMNS:
        assert (stock["data"][name] == ramp["data"][name]).all(), f"{name}: the trajectories differ"
    # the fix's output vector is the formulas' value on every sampled step, through every branch
    rows = [line.split() for line in (tmp_path / "ramp" / "motion.txt").read_text().splitlines()
            if not line.startswith("#")]
    assert len(rows) == STEPS // 25 + 1
    for dx_formula, dx_fix, vx_formula, vx_fix in rows:
        # a print reads v_wall_dx through its 15-digit text form (fix move reads the formula's double)
        assert float(dx_formula) == float(f"{float(dx_fix):.15g}")
        assert float(vx_formula) == float(f"{float(vx_fix):.15g}")
    speeds = [float(r[3]) for r in rows]
    top = max(speeds)    # v_a with the turn, v_w without
    assert any(0.0 < s < 0.99 * top for s in speeds[:10]), "the start ramp was not sampled"
    assert speeds.count(top) > 1
    if turn:
        k = len(speeds) - 1 - speeds[::-1].index(top)    # the last sample at v_a
        slow = speeds[-1]
        assert slow < 0.2 * top and speeds[-2] == slow
        assert any(1.01 * slow < s < 0.99 * top for s in speeds[k:]), "the turn was not sampled"
    else:
        assert speeds[-1] == top


# the deck with rate stepping: both fixes give the same series, and a checkpoint written with move/ramp
# resumes with it as the stock fix's resumes with the stock fix
# (guards every 250 steps, off the series' 100: only the guards schedule the wall stresses on their steps)
CASE = dict(Nx=12, Ny=8, alpha=0.93, mu=0.1, relax_steps=3000, rate=0.5, strain=0.05, out_every=100,
            guard_every=250, snap_strain=0.02, shear_ramp=0.004, approach_rate=2.0, approach_strain=0.03,
            restart_every=2000)


@pytest.fixture(scope="module")
def deck_runs(tmp_path_factory):
    runs = {}
    for wall in ("stock", "ramp"):
        out = tmp_path_factory.mktemp(wall)
        proc = run_case(out, wall_motion=wall, timeout=300, **CASE)
        assert '"status": "complete"' in (out / "done.json").read_text(), proc.stdout[-2000:]
        runs[wall] = out
    return runs


def test_deck_wall_motion_ramp_gives_the_stock_series(deck_runs):
    for name in ("relax.csv", "shear.csv"):
        assert (deck_runs["stock"] / name).read_text() == (deck_runs["ramp"] / name).read_text(), name


def test_resume_with_move_ramp_is_the_stock_resume(deck_runs, tmp_path):
    resumed = {}
    for wall, out in deck_runs.items():
        restart = out / "shear.4000.restart"
        assert restart.exists()
        work = tmp_path / wall
        work.mkdir()
        shutil.copy(out / "shear_start.lmp", work)
        lines = (out / "shear.csv").read_text().splitlines()
        (work / "shear.csv").write_text("\n".join(
            ln for ln in lines if ln.startswith("step") or int(ln.split(",")[0]) <= 4000) + "\n")
        run_case(work, wall_motion=wall, resume="yes", restart_file=restart, timeout=300, **CASE)
        resumed[wall] = work / "shear.csv"
    assert resumed["stock"].read_text() == resumed["ramp"].read_text()
    # and it is a whole shear: the steps of the uninterrupted one
    np.testing.assert_array_equal(read_series(resumed["ramp"])["step"],
                                  read_series(deck_runs["ramp"] / "shear.csv")["step"])


def test_resume_with_the_other_wall_motion_is_refused(deck_runs, tmp_path):
    out = deck_runs["ramp"]
    shutil.copy(out / "shear_start.lmp", tmp_path)
    proc = run_case(tmp_path, wall_motion="stock", resume="yes", restart_file=out / "shear.4000.restart",
                    timeout=300, check=False, **CASE)
    text = proc.stdout + proc.stderr
    assert proc.returncode == 1
    assert "this shear was started with wall_motion ramp" in text


def bare(fix_args, before=""):
    return lattice_script(NX, NY, ALPHA) + model_script(mu=0.3) + f"{before}fix w top move/ramp {fix_args}\nrun 1\n"


@pytest.mark.parametrize("fix_args,message", [
    ("0.01", "expected 'fix ID group move/ramp v T [turn x1 t1 v2] [time_digits N]'"),
    ("0.01 0.0", "ramp time T = 0.0 must be > 0"),
    ("0.01 -1", "ramp time T = -1 must be > 0"),
    ("0.01 0.002 twist 1e-4 0.011 0.001", "unknown keyword twist"),
    ("0.01 0.002 turn 1e-4 0.001 0.001", "turn time t1 = 0.001 must be >= the ramp time T = 0.002"),
    ("0.01 0.002 turn 1e-4 0.02 0.001", "turn displacement x1 = 1e-4 is not v (t1 - T/2) = 0.00019"),
    ("0.01 0.002 turn 1e-4 0.011", "turn needs three values"),
    ("0.01 0.002 time_digits 18", "time_digits = 18 must be 0 (off) to 17"),
    ("0.01 abc", "abc"),
])
def test_bad_arguments_are_refused(tmp_path, fix_args, message):
    expect_error(bare(fix_args), tmp_path, ["move/ramp", message])


def test_defined_while_the_motion_is_under_way_is_refused(tmp_path):
    # at step 100 the start ramp has moved the wall: the positions then are not its reference
    expect_error(bare("0.01 0.002", before="run 100\n"), tmp_path,
                 ["Fix move/ramp w: defined at step 100", "no reference positions were read from a restart file"])


def test_refused_resume_ends_cleanly_under_partitions(deck_runs, tmp_path):
    """The same refusal in a sweep's partitioned launch (on_error next): each partition's case prints the error
    and returns to the driver, and mpirun exits by itself, status 0 (regression: the refusal was a `quit`: this
    launch then ended with status 1, and a `quit` in only one partition leaves mpirun hanging in MPI_Finalize)."""
    import subprocess
    from analysis.run.lammps_run import lmp_env, plugin_path
    from analysis.run.launch import launch_command, write_driver
    from analysis.run.presets import DECK_MAIN
    out = deck_runs["ramp"]
    launches = []
    for k in (1, 2):
        work = tmp_path / f"case{k}"
        work.mkdir()
        shutil.copy(out / "shear_start.lmp", work)
        variables = {n: str(v) for n, v in CASE.items()}
        variables.update(wall_motion="stock", resume="yes", restart_file=str(out / "shear.4000.restart"),
                         outdir=str(work), plugin=plugin_path())
        launches.append(({"name": f"refused{k}", "deck": str(DECK_MAIN)}, variables))
    driver = write_driver(tmp_path / "launch", launches)
    proc = subprocess.run(launch_command(driver, 2, 2, 1), cwd=str(driver.parent), capture_output=True, text=True,
                          timeout=120, env=lmp_env())
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    for k in (1, 2):
        log = (tmp_path / f"case{k}" / "log.lammps").read_text()
        assert "this shear was started with wall_motion ramp" in log
        assert not (tmp_path / f"case{k}" / "done.json").exists()
