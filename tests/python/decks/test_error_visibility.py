"""Errors reach a user who redirects the output, as batch jobs do: `mpirun -np 2 lmp -in inputs/in.dislocation.lmp
... > out.txt`, with no stdbuf. LAMMPS 29Sep2021 ends an error on one rank with MPI_Abort, which discards
block-buffered stdout and log-file buffers; the plugin makes both line-buffered when it is loaded
(lammps_plugin/dislocation_plugin.cpp), and the deck checks the restart file itself."""

import subprocess

import pytest

from analysis.run.lammps_run import ROOT, lmp_binary, lmp_env, mpi_prefix, plugin_path

pytestmark = pytest.mark.lammps

SMALL = dict(Nx=10, Ny=6, relax_steps=100, rate=1.0, strain=0.001)


def run_redirected(tmp_path, **variables):
    """The README's command line on 2 ranks, stdout and stderr redirected to files; returns (rc, out, log)."""
    case = tmp_path / "case"
    cmd = [*mpi_prefix(2), lmp_binary(), "-in", "inputs/in.dislocation.lmp", "-nocite", "-log", "none"]
    for k, v in dict(SMALL, plugin=plugin_path(), outdir=case, **variables).items():
        cmd += ["-var", k, str(v)]
    with open(tmp_path / "out.txt", "w") as out, open(tmp_path / "err.txt", "w") as err:
        rc = subprocess.run(cmd, cwd=str(ROOT), stdout=out, stderr=err, timeout=120,
                            env=lmp_env()).returncode
    log = (case / "log.lammps").read_text() if (case / "log.lammps").exists() else ""
    return rc, (tmp_path / "out.txt").read_text(), log


def test_missing_restart_is_named_in_the_output_and_the_log(tmp_path):
    missing = tmp_path / "missing.restart"
    rc, out, log = run_redirected(tmp_path, resume="yes", restart_file=missing)
    text = f"ERROR: deck variable restart_file = {missing} must be an existing file with resume yes or relaxed"
    assert rc != 0
    assert text in out, out[-2000:]
    assert text in log, log[-2000:]


def test_error_before_mpi_abort_reaches_the_output_and_the_log(tmp_path):
    """read_restart of a missing file past the deck's check: an error on rank 0 (Error::one), then MPI_Abort.
    Without the plugin's line buffering the log file is left empty (seen 4 times in 4 with the old plugin)."""
    log = tmp_path / "case.log"
    script = tmp_path / "in.abort"
    script.write_text(f"log {log}\nplugin load {plugin_path()}\nprint 'before the error'\n"
                      f"read_restart {tmp_path / 'missing.restart'}\n")
    cmd = [*mpi_prefix(2), lmp_binary(), "-in", str(script), "-nocite", "-log", "none"]
    with open(tmp_path / "out.txt", "w") as out:
        rc = subprocess.run(cmd, cwd=str(tmp_path), stdout=out, stderr=subprocess.DEVNULL, timeout=120,
                            env=lmp_env()).returncode
    assert rc != 0
    for text in ((tmp_path / "out.txt").read_text(), log.read_text()):
        assert "before the error" in text and "Cannot open restart file" in text, text[-2000:]
