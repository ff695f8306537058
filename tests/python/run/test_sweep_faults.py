"""Faults of a long sweep (docs/reliability.md, "Faults of a long sweep"): what prepare_case repairs before a
launch (a newest checkpoint cut short by a kill, an unfinished case of other variables in the way), a second
sweep on the same directory, and the sweep's own process killed with SIGKILL."""
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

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
    assert messages == [f"sweep: a0.93_mu0.3: restart file {newest.name} is not readable; deleting it",
                        f"sweep: a0.93_mu0.3: resuming from {older.name}"]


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
    import signal
    import threading
    from analysis.run import decks, runner
    from analysis.run.presets import grid_cases
    inputs = tmp_path / "inputs"
    shutil.copytree(ROOT / "inputs", inputs)
    monkeypatch.setattr(decks, "INPUTS", inputs)
    monkeypatch.setattr(decks, "_TAKEN", None)
    out = tmp_path / "sweep"

    def cases(mus):
        cs = grid_cases(out, "tiny", alphas=[0.93], mus=mus, overrides={"rate": "0.1"})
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
