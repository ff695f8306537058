"""Locate the project's lmp and plugin and run LAMMPS inputs (decks or inline scripts).

Paths come from the environment (set by CTest and scripts/*) or default to the bootstrap's locations for the
LAMMPS release LAMMPS_RELEASE (default: the first of scripts/lammps-releases): LMP_BINARY, DISLOCATION_PLUGIN,
MPIEXEC, MPIEXEC_EXTRA_FLAGS.
"""
import os
import shlex
import subprocess
from pathlib import Path

from ..io.files import ROOT

DECK = ROOT / "inputs" / "in.dislocation.lmp"
RELEASES = ROOT / "scripts" / "lammps-releases"


def _release_rows():
    return [line.split() for line in RELEASES.read_text().splitlines() if line.strip() and not line.startswith("#")]


def default_release():
    """The first release of scripts/lammps-releases, the one used when LAMMPS_RELEASE is unset."""
    return _release_rows()[0][0]


def release_dirs(release=None):
    """(deps, plugin build) directories of a LAMMPS release of scripts/lammps-releases: release, else
    LAMMPS_RELEASE, else the first (the default)."""
    rows = _release_rows()
    release = release or os.environ.get("LAMMPS_RELEASE") or rows[0][0]
    for name, deps, build in rows:
        if name == release:
            return ROOT / deps, ROOT / build
    raise ValueError(f"LAMMPS release {release!r} is not in {RELEASES} ({', '.join(r[0] for r in rows)})")


def lmp_binary():
    return os.environ.get("LMP_BINARY") or str(release_dirs()[0] / "prefix" / "bin" / "lmp")


def plugin_path():
    return os.environ.get("DISLOCATION_PLUGIN") or str(release_dirs()[1] / "dislocationplugin.so")


def mpi_prefix(nprocs, always=False):
    """Command prefix for nprocs MPI ranks: MPIEXEC (default mpirun), MPIEXEC_EXTRA_FLAGS, --allow-run-as-root
    for root, --oversubscribe, -np nprocs. Empty for a serial run unless always (a launch that must go
    through the MPI launcher even on one rank)."""
    if nprocs <= 1 and not always:
        return []
    mpiexec = os.environ.get("MPIEXEC") or "mpirun"
    extra = shlex.split(os.environ.get("MPIEXEC_EXTRA_FLAGS", ""))
    if os.geteuid() == 0 and "--allow-run-as-root" not in extra:
        extra.append("--allow-run-as-root")
    return [mpiexec, *extra, "--oversubscribe", "-np", str(nprocs)]


class LammpsError(RuntimeError):
    """A LAMMPS run that exited non-zero; .output holds its stdout+stderr."""

    def __init__(self, message, output, returncode):
        super().__init__(message)
        self.output = output
        self.returncode = returncode


def lmp_env():
    """The environment an lmp launch runs in: Open MPI may oversubscribe the cores, and LMP_PRELOAD (the
    sanitizer runtimes a sanitized plugin needs, tests/check_sanitizers.sh) goes into LD_PRELOAD."""
    env = dict(os.environ, OMPI_MCA_rmaps_base_oversubscribe="1")
    if os.environ.get("LMP_PRELOAD"):
        env["LD_PRELOAD"] = os.environ["LMP_PRELOAD"]
    return env


def run_lammps(input_file, variables=None, nprocs=1, cwd=None, check=True, timeout=None, extra_args=()):
    """Run `lmp -in input_file -var k v ...` with the plugin path preset as variable 'plugin'.

    Returns the CompletedProcess (text). With check=True a non-zero exit raises LammpsError carrying the
    output. cwd defaults to the repository root, where the decks' include paths are relative to.
    """
    vars_ = {"plugin": plugin_path()}
    vars_.update({k: str(v) for k, v in (variables or {}).items()})
    # line-buffered stdout: an error raised on one rank ends in MPI_Abort, which discards buffered output
    cmd = [*mpi_prefix(nprocs), "stdbuf", "-oL", lmp_binary(), "-in", str(input_file), "-nocite", *extra_args]
    for key, value in vars_.items():
        cmd += ["-var", key, value]
    proc = subprocess.run(cmd, cwd=str(cwd or ROOT), capture_output=True, text=True, timeout=timeout, env=lmp_env())
    if check and proc.returncode != 0:
        out = proc.stdout + proc.stderr
        raise LammpsError(f"lmp exited {proc.returncode}: {' '.join(cmd)}\n{out[-3000:]}", out, proc.returncode)
    return proc


def run_script(text, workdir, nprocs=1, check=True, timeout=None, variables=None):
    """Write an inline LAMMPS script to workdir/in.lmp and run it there (plugin path in ${plugin})."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    path = workdir / "in.lmp"
    path.write_text(text)
    return run_lammps(path, variables=variables, nprocs=nprocs, cwd=workdir, check=check, timeout=timeout,
                      extra_args=("-log", str(workdir / "log.lammps")))


def run_case(outdir, nprocs=1, timeout=None, check=True, **variables):
    """Run the main deck for one case into outdir (relative paths resolved against the repository root)."""
    variables = dict(variables, outdir=str(Path(outdir).resolve()))
    return run_lammps(DECK, variables=variables, nprocs=nprocs, timeout=timeout, check=check,
                      extra_args=("-log", "none"))
