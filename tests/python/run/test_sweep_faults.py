"""Faults of a long sweep (docs/reliability.md, "Faults of a long sweep"): what prepare_case repairs before a
launch (a newest checkpoint cut short by a kill, an unfinished case of other variables in the way), a second
sweep on the same directory, and the sweep's own process killed with SIGKILL."""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from lmp_helpers import processes_naming, results_rows

from analysis.io.files import ROOT
from analysis.run.lammps_run import run_case
from analysis.run.cases import LOCK, MOVED_ASIDE, case_dirs, is_finished, prepare_case, restart_step, sweep_lock

TINY = dict(Nx=12, Ny=8, alpha=0.93, mu=0.3, relax_steps=3000, relax_stop="converged", relax_min=1000, rate=0.5,
            strain=0.06, out_every=250, restart_every=2000)


def case_of(out, variables):
    return {"name": "a0.93_mu0.3", "dir": str(out / "a0.93_mu0.3"), "preset": "tiny",
            "deck": "inputs/in.dislocation.lmp", "variables": {k: str(v) for k, v in variables.items()}}


@pytest.mark.lammps
def test_a_checkpoint_cut_short_is_deleted_and_the_next_older_one_used(tmp_path):
    case = case_of(tmp_path, TINY)
    cdir = tmp_path / "a0.93_mu0.3"
    run_case(cdir, **TINY)
    (cdir / "done.json").unlink()
    (cdir / "case.json").write_text(json.dumps({k: case[k] for k in ("name", "preset", "deck", "variables")}))
    newest, older = sorted(cdir.glob("shear.*.restart"), key=restart_step)[-1:-3:-1]
    newest.write_bytes(newest.read_bytes()[: newest.stat().st_size // 2])       # a kill while it was written
    messages = []
    variables = prepare_case(case, log=messages.append)
    assert variables["resume"] == "yes" and variables["restart_file"] == str(older)
    assert not newest.exists()
    assert messages[:2] == [f"sweep: a0.93_mu0.3: restart file {newest.name} is not readable; deleting it",
                            f"sweep: a0.93_mu0.3: resuming from {older.name}"]
    # then the series and snapshots are cut back to that checkpoint (trim_to_checkpoint)
    assert all(" cut back to step " in m for m in messages[2:])


def test_an_unfinished_case_of_other_variables_is_moved_aside(tmp_path):
    cdir = tmp_path / "a0.93_mu0.3"
    cdir.mkdir()
    other = dict(TINY, rate=0.1)
    (cdir / "case.json").write_text(json.dumps(dict(case_of(tmp_path, other), dir=None)))
    (cdir / "relax.csv").write_text("step\n")
    messages = []
    prepare_case(case_of(tmp_path, TINY), log=messages.append)
    moved = list((tmp_path / MOVED_ASIDE).iterdir())
    assert len(moved) == 1 and moved[0].name.startswith("a0.93_mu0.3.") and (moved[0] / "relax.csv").exists()
    assert "moved aside to" in messages[0] and "'rate': '0.1'" in messages[0]
    assert json.loads((cdir / "case.json").read_text())["variables"]["rate"] == "0.5"   # the case anew
    assert case_dirs(tmp_path) == [cdir]                                                # the old one is not a case


def _processes_in(work):
    """pids of the processes (mpirun, lmp) whose working directory is a sweep's launch folder."""
    pids = []
    for d in Path("/proc").iterdir():
        try:
            if d.name.isdigit() and os.readlink(d / "cwd") == str(work):
                pids.append(int(d.name))
        except OSError:
            continue
    return pids


def _sweep(*args):
    return [sys.executable, "-m", "analysis", "sweep", *map(str, args)]


def test_a_second_sweep_on_the_same_out_refuses(tmp_path):
    """Two sweeps on one --out: the second refuses (exit 1, naming the holder's pid and the lock) before it
    touches a case; the lock is an flock, so a holder killed with SIGKILL leaves none behind."""
    out = tmp_path / "sweep"
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time\nfrom analysis.run.cases import sweep_lock\n"
                               f"with sweep_lock({str(out)!r}):\n    print('held', flush=True)\n    time.sleep(600)\n"],
                              cwd=str(ROOT), stdout=subprocess.PIPE, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    try:
        assert holder.stdout.readline().strip() == "held"
        for command in ("run", "study", "muc"):
            extra = ("--alpha", "0.93") if command == "muc" else ()
            proc = subprocess.run(_sweep(command, "--preset", "tiny", "--out", out, "--no-progress", *extra),
                                  cwd=str(ROOT), capture_output=True, text=True, timeout=120,
                                  env=dict(os.environ, PYTHONPATH=str(ROOT)))
            assert proc.returncode == 1, proc.stderr
            assert f"is in use by another sweep (pid {holder.pid}, lock {out / LOCK})" in proc.stderr
        assert sorted(p.name for p in out.iterdir()) == [LOCK]          # nothing else was written
    finally:
        holder.kill()
        holder.wait()
    with sweep_lock(out):                                              # the dead holder's lock is gone
        assert (out / LOCK).read_text().strip() == str(os.getpid())


@pytest.mark.lammps
def test_a_sweep_killed_with_sigkill_leaves_no_mpirun(tmp_path):
    """SIGKILL of the sweep's own process mid-case (no handler can run): its mpirun gets SIGTERM from the kernel
    (PR_SET_PDEATHSIG) and ends its ranks, so no launch runs on unsupervised; the resume then finishes every
    case."""
    out = tmp_path / "sweep"
    # rate 0.005: a shear of about a minute, which the kill interrupts
    args = ("run", "--preset", "tiny", "--out", out, "--mus", "0.3", "--set", "rate=0.005", "--no-progress")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen(_sweep(*args), cwd=str(ROOT), env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    work = out / ".sweep"
    t0 = time.time()
    while time.time() - t0 < 120 and not any((out / c / "shear.csv").exists() for c in ("a0.93_mu0.3", "a0.97_mu0.3")):
        time.sleep(0.05)
    assert _processes_in(work), "no launch seen"
    proc.kill()
    proc.wait()
    t0 = time.time()
    while _processes_in(work) and time.time() - t0 < 10:
        time.sleep(0.1)
    assert _processes_in(work) == [], "mpirun or lmp outlived the sweep"
    assert not any(is_finished(out / c) for c in ("a0.93_mu0.3", "a0.97_mu0.3"))   # ended by the kill
    resumed = subprocess.run(_sweep(*args), cwd=str(ROOT), env=env, capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert all(is_finished(out / c) for c in ("a0.93_mu0.3", "a0.97_mu0.3"))


@pytest.mark.lammps
@pytest.mark.parametrize("cut", ["shear.csv", "relax.csv", "shear.dump"])
def test_a_finished_case_whose_data_was_cut_short_runs_again(tmp_path, cut):
    """done.json says complete but a file lost its end afterwards: the summary refuses the case, naming the
    file and the steps, and the next sweep runs it again from scratch to the same series."""
    from analysis.results.case_summary import IncompleteCase, summarize
    out = tmp_path / "sweep"
    args = ("run", "--preset", "tiny", "--out", out, "--alphas", "0.93", "--mus", "0.3", "--no-progress")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    first = subprocess.run(_sweep(*args), cwd=str(ROOT), env=env, capture_output=True, text=True, timeout=600)
    cdir = out / "a0.93_mu0.3"
    assert first.returncode == 0 and is_finished(cdir), first.stderr[-2000:]
    series = (cdir / "shear.csv").read_text()
    path = cdir / cut
    path.write_bytes(path.read_bytes()[: int(path.stat().st_size * 0.7)])     # a copy or a disk that gave out
    with pytest.raises(IncompleteCase, match=f"done.json says complete, but {cut} ends at step"):
        summarize(cdir)
    again = subprocess.run(_sweep(*args), cwd=str(ROOT), env=env, capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr[-2000:]
    assert f"a0.93_mu0.3: done.json says complete, but {cut} ends at step" in again.stderr
    assert (cdir / "shear.csv").read_text() == series
    assert summarize(cdir)["done"] == json.loads((cdir / "done.json").read_text())    # summarised again


MARK = 'print "EDITED_DECK_WAS_READ"'


def _edit_decks(inputs):
    """An edit a case would show in its log.lammps: a print at the top of the main deck and of the shear's part."""
    for name in ("in.dislocation.lmp", "include/shear.lmp"):
        (inputs / name).write_text(MARK + "\n" + (inputs / name).read_text())


@pytest.mark.lammps
def test_decks_edited_while_a_sweep_runs_do_not_reach_its_cases(tmp_path, monkeypatch):
    """inputs/ edited while a sweep runs (here a copy of it, analysis.run.decks.INPUTS): the sweep's cases keep the
    decks it started with, read from the copy in OUT/.sweep/decks/DIGEST (digest in each case.json); an
    interrupted sweep resumed after the edit keeps them too, for the case it had not reached as well (every
    case of a launch is prepared when it starts); a case added later takes inputs/ as it is."""
    import shutil
    import threading
    from analysis.run import decks, runner
    from analysis.run.presets import grid_cases
    inputs = tmp_path / "inputs"
    shutil.copytree(ROOT / "inputs", inputs)
    monkeypatch.setattr(decks, "INPUTS", inputs)
    monkeypatch.setattr(decks, "_TAKEN", None)
    out = tmp_path / "sweep"

    def cases(mus):
        # rate 0.02: a shear of seconds, so the second case is still running when the signal ends the sweep
        cs = grid_cases(out, "tiny", alphas=[0.93], mus=mus, overrides={"rate": "0.02"})
        for c in cs:
            c["deck"] = str(inputs / Path(c["deck"]).relative_to(ROOT / "inputs"))
        return cs
    first, second, later = (out / f"a0.93_mu{m}" for m in ("0.1", "0.3", "0.5"))
    seen = {}

    def edit_then_stop():
        """Edit the decks once the first case relaxes, then stop the sweep (SIGTERM, as a scheduler would) once
        the second case has a shear checkpoint."""
        t0 = time.time()
        while not (first / "relax.csv").exists() and time.time() - t0 < 120:
            time.sleep(0.01)
        seen["first finished at the edit"] = is_finished(first)
        _edit_decks(inputs)
        while not list(second.glob("shear.*.restart")) and time.time() - t0 < 300:
            time.sleep(0.01)
        os.kill(os.getpid(), signal.SIGTERM)
    thread = threading.Thread(target=edit_then_stop)
    thread.start()
    with pytest.raises(runner.SweepInterrupted):
        runner.run_cases(cases(["0.1", "0.3", "0.5"]), nprocs=1, partitions=1, progress=False, log=lambda m: None)
    thread.join()
    started = decks.taken()[0]
    assert seen["first finished at the edit"] is False
    assert is_finished(first) and not is_finished(second) and not (later / "relax.csv").exists()

    # a new process resumes it (the decks it takes are the edited ones)
    monkeypatch.setattr(decks, "_TAKEN", None)
    logged = []
    res = runner.run_cases(cases(["0.1", "0.3", "0.5"]), nprocs=1, partitions=1, progress=False, log=logged.append)
    assert res["failed"] == {} and all(is_finished(c) for c in (first, second, later))
    assert decks.taken()[0] != started
    assert any("inputs/ changed since 2 unfinished case(s) started (a0.93_mu0.3, a0.93_mu0.5)" in m and started in m
               for m in logged), logged
    assert any("a0.93_mu0.3: resuming from shear." in m for m in logged), logged
    for c in (first, second, later):
        assert MARK not in (c / "log.lammps").read_text(), c.name
        assert json.loads((c / "case.json").read_text())["decks"] == started
    assert (out / ".sweep" / "inputs").resolve() == (out / ".sweep" / "decks" / started / "inputs").resolve()

    # a case added to the same --out takes inputs/ as it is now
    newest = out / "a0.97_mu0.1"
    res = runner.run_cases([c for c in grid_cases(out, "tiny", alphas=[0.97], mus=["0.1"])
                            if c.update(deck=str(inputs / "in.dislocation.lmp")) is None],
                           nprocs=1, partitions=1, progress=False, log=lambda m: None)
    assert is_finished(newest) and MARK in (newest / "log.lammps").read_text()
    assert json.loads((newest / "case.json").read_text())["decks"] == decks.taken()[0]


# a short shear (8 s for both cases here) with the exact resume of pair granular/hmt, for kills mid-case
KILL_SWEEP = ("--preset", "tiny", "--mus", "0.3", "--set", "rate=0.02", "--set", "pair=granular/hmt", "--no-progress")
KILL_CASES = ("a0.93_mu0.3", "a0.97_mu0.3")


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    """results.csv rows (all columns but the wall time) and each case's series of the KILL_SWEEP, run whole."""
    from analysis.io.series import read_series
    out = tmp_path_factory.mktemp("uninterrupted") / "sweep"
    proc = subprocess.run(_sweep("run", *KILL_SWEEP, "--out", out), cwd=str(ROOT), capture_output=True, text=True,
                          timeout=600, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert proc.returncode == 0, proc.stderr[-3000:]
    return results_rows(out / "results.csv"), {c: read_series(out / c / "shear.csv") for c in KILL_CASES}


def _start_and_wait_mid_shear(out, min_step=60000):
    """Start the KILL_SWEEP on out; return (process, its stderr file) once every case has a shear checkpoint past
    min_step and none has finished."""
    err = open(out.parent / "sweep.err", "w+")
    proc = subprocess.Popen(_sweep("run", *KILL_SWEEP, "--out", out), cwd=str(ROOT), stdout=subprocess.DEVNULL,
                            stderr=err, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    t0 = time.time()
    while time.time() - t0 < 300 and proc.poll() is None:
        steps = [max([restart_step(r) for r in (out / c).glob("shear.*.restart")] or [-1]) for c in KILL_CASES]
        if min(steps) >= min_step:
            break
        time.sleep(0.01)
    assert proc.poll() is None and not any(is_finished(out / c) for c in KILL_CASES), "the sweep ended first"
    return proc, err


def _children(pid):
    try:
        return [int(p) for p in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    except OSError:
        return []


@pytest.mark.lammps
@pytest.mark.parametrize("victim", ["lmp", "mpirun"])
def test_sigkill_of_a_rank_or_of_mpirun_mid_case(tmp_path, uninterrupted, victim):
    """SIGKILL of one lmp rank, or of mpirun, mid-case: the launch ends early (its exit status and the cases'
    done.json are checked), the sweep launches the cases again, they resume from their checkpoints, and the
    results equal the uninterrupted run's; no process is left."""
    out = tmp_path / "sweep"
    proc, err = _start_and_wait_mid_shear(out)
    # the launcher (mpirun, or MPIEXEC as CTest sets it: mpiexec) is the sweep's child whose children are the ranks
    mpirun = next(p for p in _children(proc.pid)
                  if any(b"lmp" in Path(f"/proc/{c}/cmdline").read_bytes() for c in _children(p)))
    os.kill(_children(mpirun)[0] if victim == "lmp" else mpirun, signal.SIGKILL)
    assert proc.wait(timeout=600) == 0
    err.seek(0)
    text = err.read()
    early = re.search(r"launch 1 \(exit status -?\d+\) ended before (\d+) of its cases finished", text)
    assert early, text[-3000:]
    if victim == "mpirun":   # its ranks run on: the sweep ends them before it launches the cases again
        assert "process(es) of the launch outlived it" in text, text[-3000:]
    # (a case may finish between the wait and the kill: the other one is then the one interrupted)
    assert text.count("resuming from shear.") == int(early[1]) >= 1, text[-3000:]
    assert results_rows(out / "results.csv") == uninterrupted[0]
    assert _processes_in(out / ".sweep") == []


@pytest.mark.lammps
def test_a_kill_while_a_row_a_frame_or_done_json_is_written(tmp_path, uninterrupted):
    """SIGTERM mid-case, at the moment a shear.csv row, a shear.dump frame and done.json were being written
    (LAMMPS has no handler: its ranks die with the text they had not yet written): the case is unfinished (a
    half-written done.json is not 'complete'), the resume cuts the series and the dump back to its checkpoint,
    so what it appends does not merge with a half line, and the results and series equal the uninterrupted
    run's."""
    from analysis.io.series import read_series
    out = tmp_path / "sweep"
    proc, err = _start_and_wait_mid_shear(out)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=60) == 143
    case = out / KILL_CASES[0]
    with open(case / "shear.csv", "a") as fh:
        fh.write("99999999,0.01,")                       # a row cut short
    frame = (case / "shear.dump").read_text().split("ITEM: TIMESTEP")[-1]
    with open(case / "shear.dump", "a") as fh:
        fh.write("ITEM: TIMESTEP" + frame[: len(frame) // 2])   # a frame cut short, mid-line
    (case / "done.json").write_text('{"status": "comp')  # done.json cut short
    assert not is_finished(case)
    resumed = subprocess.run(_sweep("run", *KILL_SWEEP, "--out", out), cwd=str(ROOT), capture_output=True,
                             text=True, timeout=600, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert f"{KILL_CASES[0]}: shear.csv cut back to step" in resumed.stderr
    assert f"{KILL_CASES[0]}: shear.dump cut back to step" in resumed.stderr
    assert results_rows(out / "results.csv") == uninterrupted[0]
    for c in KILL_CASES:
        # one row per step; up to the checkpoint, the rows reported before the kill; after it the resumed
        # run's, which part from the uninterrupted ones in the last bits (the first force evaluation after
        # read_restart, test_restart_resume.py)
        series, whole = read_series(out / c / "shear.csv"), uninterrupted[1][c]
        np.testing.assert_array_equal(series["step"], whole["step"])
        resumed_at = re.search(rf"{c}: resuming from shear\.(\d+)\.restart", resumed.stderr)
        before = whole["step"] < (int(resumed_at[1]) if resumed_at else whole["step"][-1] + 1)
        for col in ("sxy_top", "syy_top", "sxy_bot", "syy_bot"):
            np.testing.assert_array_equal(series[col][before], whole[col][before])
            assert np.abs(series[col] - whole[col]).max() <= 1e-6 * np.abs(whole[col]).max(), col
    assert _processes_in(out / ".sweep") == []


def _frame(step, natoms=2):
    atoms = "".join(f"{k + 1} 1 {0.1 * k} 0.2 0.0\n" for k in range(natoms))
    return (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{natoms}\nITEM: BOX BOUNDS pp ff pp\n0 1\n0 1\n"
            f"-0.5 0.5\nITEM: ATOMS id type x y z\n{atoms}")


def _series(steps):
    return "step,gamma,sxy_top\n" + "".join(f"{s},{s * 1e-6},{s * 1e-9}\n" for s in steps)


def test_a_resume_cuts_series_and_dump_back_to_its_checkpoint(tmp_path):
    """trim_to_checkpoint (what prepare_case does before a resume from the checkpoint at step 200): rows and
    frames past it go, and so does a row or frame a kill left half-written, even one followed by whole ones (a
    garbled file); a repeated header stays; the files are rewritten only when something goes."""
    from analysis.run.cases import trim_to_checkpoint
    whole = _series([0, 100, 200])
    frames = _frame(0) + _frame(100) + _frame(200)
    cases = {
        "past": (whole + "300,0.0003,3e-07\n", frames + _frame(300)),
        "cut": (whole + "300,0.00", frames + _frame(300)[:60]),
        "garbled": (_series([0, 100])[:-8] + "200,0.0002,2e-07\n", _frame(0) + _frame(100)[:70] + _frame(200)),
        "repeated header": (_series([0, 100]) + _series([100, 200]), frames),
        "blank line": (_series([0, 100]) + "\n" + _series([200])[len("step,gamma,sxy_top\n"):], frames),
    }
    expect = {"past": (whole, frames), "cut": (whole, frames),
              "garbled": (_series([0, 100])[:_series([0, 100]).rindex("100,")], _frame(0)),
              "repeated header": (_series([0, 100]) + _series([100, 200]), frames),
              "blank line": (_series([0, 100]) + "\n" + _series([200])[len("step,gamma,sxy_top\n"):], frames)}
    for name, (csv_text, dump_text) in cases.items():
        d = tmp_path / name.replace(" ", "_")
        d.mkdir()
        (d / "shear.csv").write_text(csv_text)
        (d / "shear.dump").write_text(dump_text)
        logged = []
        trim_to_checkpoint(d, 200, log=logged.append, name=name)
        assert ((d / "shear.csv").read_text(), (d / "shear.dump").read_text()) == expect[name], name
        assert len(logged) == (csv_text != expect[name][0]) + (dump_text != expect[name][1]), (name, logged)


def test_missing_data_names_a_dump_that_does_not_parse(tmp_path):
    """A finished case whose shear.dump is garbled in the middle (not only cut at its end): missing_data says so,
    and the sweep reruns the case, instead of the check itself failing."""
    from analysis.run.cases import missing_data
    (tmp_path / "done.json").write_text(json.dumps({"status": "complete", "relax_steps": 100, "shear_steps": 200}))
    (tmp_path / "relax.csv").write_text(_series([0, 100]))
    (tmp_path / "shear.csv").write_text(_series([0, 100, 200]))
    (tmp_path / "shear.dump").write_text(_frame(0) + _frame(100)[:70] + _frame(200))
    assert missing_data(tmp_path).startswith("shear.dump does not parse (")


@pytest.fixture
def small_disk(tmp_path):
    """A 3 MB tmpfs (root only: CI runs as root): the KILL_SWEEP's checkpoints fill it mid-shear."""
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    mnt = tmp_path / "disk"
    mnt.mkdir()
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=3m", "tmpfs", str(mnt)], check=True)
    yield mnt
    subprocess.run(["umount", "-l", str(mnt)], check=False)


@pytest.mark.lammps
def test_a_full_disk_stops_the_sweep_and_the_resume_completes(small_disk, uninterrupted):
    """The sweep's output on a disk that fills up mid-case: LAMMPS stops at its failed write, the sweep stops
    with a message naming the disk (exit 1), records no case as failed, leaves no process; once space is freed
    (the tmpfs grown) the same command resumes and the results equal the uninterrupted run's."""
    out = small_disk / "sweep"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    full = subprocess.run(_sweep("run", *KILL_SWEEP, "--out", out), cwd=str(ROOT), capture_output=True, text=True,
                          timeout=600, env=env)
    assert full.returncode == 1, full.stderr[-3000:]
    assert f"sweep: ERROR: the disk holding {out} (mounted at {small_disk}) is full" in full.stderr, full.stderr[-3000:]
    assert "run the same command again to resume" in full.stderr and "Traceback" not in full.stderr
    assert not list(out.glob("*/failed.json"))
    assert _processes_in(out / ".sweep") == []
    assert not all(is_finished(out / c) for c in KILL_CASES)
    subprocess.run(["mount", "-o", "remount,size=64m", str(small_disk)], check=True)
    resumed = subprocess.run(_sweep("run", *KILL_SWEEP, "--out", out), cwd=str(ROOT), capture_output=True,
                             text=True, timeout=600, env=env)
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert results_rows(out / "results.csv") == uninterrupted[0]


@pytest.mark.lammps
def test_sigkill_of_the_sweep_mid_summary(tmp_path, uninterrupted):
    """SIGKILL of the sweep's process while it summarises its finished cases (after the launch: on 2 cores the
    summaries wait for it): its summary workers end soon after it (a worker finishes the summary it holds, and
    exits when it finds its parent gone), a summary.json is whole or absent (atomic writes), and the next run
    summarises what is missing, to the uninterrupted results."""
    out = tmp_path / "sweep"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for attempt in range(3):
        proc = subprocess.Popen(_sweep("run", *KILL_SWEEP, "--out", out), cwd=str(ROOT), env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        t0 = time.time()
        while not all(is_finished(out / c) for c in KILL_CASES) and time.time() - t0 < 300:
            time.sleep(0.005)
        while _processes_in(out / ".sweep") and time.time() - t0 < 300:      # the launch has ended
            time.sleep(0.005)
        proc.kill()
        proc.wait()
        unsummarized = [c for c in KILL_CASES if not (out / c / "summary.json").exists()]
        if unsummarized or attempt == 2:
            break
        shutil.rmtree(out)           # the summaries were done before the kill: again
    assert unsummarized, "the kill never came before the summaries were written"
    t0 = time.time()
    while processes_naming(str(out)) and time.time() - t0 < 10:
        time.sleep(0.05)
    assert processes_naming(str(out)) == [], "a summary worker outlived the sweep"
    for c in set(KILL_CASES) - set(unsummarized):
        json.loads((out / c / "summary.json").read_text())
    resumed = subprocess.run(_sweep("run", *KILL_SWEEP, "--out", out), cwd=str(ROOT), capture_output=True,
                             text=True, timeout=600, env=env)
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert "resuming" not in resumed.stderr        # nothing ran again
    assert results_rows(out / "results.csv") == uninterrupted[0]


def test_a_launch_that_ends_early_without_an_error_is_one(tmp_path):
    """A launch that exits 0 having run nothing (here the launcher is `true`): the sweep checks the cases'
    done.json, not only the exit status, says which ended early, launches them again, and after three launches
    in a row without a finished case gives up with an error, exit 1 (it used to relaunch such a launch forever)."""
    out = tmp_path / "sweep"
    proc = subprocess.run(_sweep("run", "--preset", "tiny", "--mus", "0.3", "--out", out, "--no-progress"),
                          cwd=str(ROOT), capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, PYTHONPATH=str(ROOT), MPIEXEC="true"))
    assert proc.returncode == 1, proc.stderr
    for k in (1, 2, 3):
        assert (f"launch {k} (exit status 0) ended before 2 of its cases finished: a0.93_mu0.3, a0.97_mu0.3"
                in proc.stderr), proc.stderr
    assert "sweep: ERROR: three launches in a row finished none of their cases; giving up" in proc.stderr
    assert "0/2 cases finished, 0 failed, 2 unfinished" in proc.stderr
    assert not list(out.glob("*/failed.json"))
