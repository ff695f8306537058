"""A resumed case whose restart file's contact history is not read back is refused, never summarised.

Stock pair granular of LAMMPS 2023+ names its history fix NEIGH_HISTORY_GRANULAR<n>, n its instance number in the
process, and a fix of another name does not take the file's history: LAMMPS only notes it ("Unused restart file
peratom fix info"). In a sweep partition the second case is the second instance, so a case checkpointed as the
first of a process and resumed as the second runs on without contact history. analysis.results.case_summary refuses such
a case with a message that says what to do; pair granular/hmt reads the file's history under any name."""
import json
import subprocess
import sys

import pytest

from analysis.results.case_summary import IncompleteCase, lost_history, summarize
from analysis.run.lammps_run import ROOT, lmp_env, release_dirs

NOTE = ("Unused restart file global fix info:\n  fix style: NEIGH_HISTORY, fix ID: NEIGH_HISTORY_GRANULAR1\n"
        "Unused restart file peratom fix info:\n  fix style: move, fix ID: shear_top\n"
        "  fix style: NEIGH_HISTORY, fix ID: NEIGH_HISTORY_GRANULAR1\n")


def test_the_note_is_read():
    assert lost_history("Reading restart file ...\n" + NOTE) == "NEIGH_HISTORY_GRANULAR1"
    assert lost_history("Unused restart file peratom fix info:\n  fix style: move, fix ID: shear_top\n") is None
    assert lost_history("") is None


def test_a_case_with_the_note_is_refused(tmp_path):
    (tmp_path / "done.json").write_text(json.dumps({"status": "complete", "relax_steps": 1, "shear_steps": 2}))
    (tmp_path / "log.lammps").write_text(NOTE)
    with pytest.raises(IncompleteCase, match="did not read its restart file's contact history back .* "
                                             "NEIGH_HISTORY_GRANULAR1.*granular/hmt"):
        summarize(tmp_path)


def sweep(out, *args):
    return subprocess.run([sys.executable, "-m", "analysis", "sweep", "run", "--preset", "tiny", "--mus", "0.3",
                           "--np", "1", "--partitions", "1", "--set", "restart_every=500", "--keep-restarts",
                           "--no-progress", "--out", str(out), *args],
                          cwd=ROOT, env=lmp_env(), capture_output=True, text=True, timeout=600)


def stock_names_history_by_instance():
    """Whether this release's stock pair granular names its history fix by instance number (4 Jul 2026: yes;
    29 Sep 2021 and 4 Feb 2025 use one fixed name, and their resumed cases read the history back)."""
    source = release_dirs()[0] / "lammps" / "src" / "GRANULAR" / "pair_granular.cpp"
    return "std::to_string(instance_me)" in source.read_text()


@pytest.mark.lammps
@pytest.mark.parametrize("pair", ["granular", "granular/hmt"])
def test_a_case_resumed_as_another_pair_instance(tmp_path, pair):
    lost = pair == "granular" and stock_names_history_by_instance()
    out = tmp_path / "sweep"
    first = sweep(out, "--alphas", "0.97", "--set", f"pair={pair}")      # the case alone: instance 0 of its process
    assert first.returncode == 0, first.stderr[-2000:]
    case = out / "a0.97_mu0.3"
    for name in ("done.json", "summary.json", "final.restart"):
        (case / name).unlink()
    checkpoints = sorted(case.glob("shear.*.restart"), key=lambda p: int(p.name.split(".")[1]))
    for late in checkpoints[len(checkpoints) // 2:]:
        late.unlink()                                                    # interrupted halfway through
    # resumed after a fresh case in the same partition: the second pair instance of that process
    second = sweep(out, "--alphas", "0.93", "0.97", "--set", f"pair={pair}")
    log = (case / "log.lammps").read_text()
    assert "resuming from shear." in second.stderr
    if lost:
        assert lost_history(log), "the resumed run read the history back: the scenario did not happen"
        assert second.returncode != 0 and "did not read its restart file's contact history back" in second.stderr
    else:
        assert lost_history(log) is None and second.returncode == 0, second.stderr[-2000:]
