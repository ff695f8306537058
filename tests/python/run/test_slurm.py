"""The sweep under a real SLURM, end to end (issue #29): scripts/slurm-local starts a one-node cluster on this
machine, and scripts/sweep.sbatch, the job script docs/sweeps.md shows, runs a tiny sweep through the srun
launcher. The job has a one-minute limit, so SLURM sends its SIGTERM (`--signal`) while the sweep runs; the script
stops the sweep and requeues the job, whose next run resumes the unfinished cases from their restart files,
until the sweep ends. The results must equal those of the same sweep run uninterrupted with mpirun, and no
process of the job may outlive it.

SLURM makes a requeued job wait about two minutes before it is eligible again; the test lets it start at once
(`scontrol update ... StartTime=now`), which changes nothing else. Open MPI ranks under srun busy-poll, so the
test runs them with mpi_yield_when_idle, as mpirun's --oversubscribe does, for the other tests on the same
cores. Runs on the default LAMMPS release only: the SLURM path is the same whatever the release."""
import os
import re
import subprocess
import time

import pytest

from analysis.run.lammps_run import ROOT, default_release, lmp_env, release_dirs
from lmp_helpers import processes_naming, results_rows

pytestmark = pytest.mark.lammps

SLURM_LOCAL = ROOT / "scripts" / "slurm-local"
JOB_SCRIPT = ROOT / "scripts" / "sweep.sbatch"
# a tiny 2 x 2 grid slowed down 500-fold (about a minute on two cores), so that the time limit falls inside
# it; pair granular/hmt (bitwise stock) because stock pair granular of LAMMPS 4 Jul 2026 names its contact-history
# fix after its instance number in the process, so a case resumed in another position of a partition's case list
# would not read its history back (docs/reliability.md)
SWEEP = ["--preset", "tiny", "--set", "rate=0.001", "--set", "restart_every=50000", "--set", "pair=granular/hmt",
         "--partitions", "2"]


def default_release_only():
    if release_dirs() != release_dirs(default_release()):
        pytest.skip(f"the SLURM path is tested on the default release {default_release()} only")


@pytest.fixture(scope="module")
def slurm():
    default_release_only()
    subprocess.run([str(SLURM_LOCAL), "start"], check=True, timeout=600)
    conf = re.search(r"SLURM_CONF=(\S+)", subprocess.run([str(SLURM_LOCAL), "env"], capture_output=True,
                                                          text=True, check=True).stdout)[1]
    yield dict(os.environ, SLURM_CONF=conf)
    subprocess.run([str(SLURM_LOCAL), "stop"], timeout=120)


def job_state(env, job):
    out = subprocess.run(["scontrol", "show", "job", job], capture_output=True, text=True, env=env).stdout
    fields = dict(re.findall(r"(\w+)=(\S*)", out))
    return fields.get("JobState"), fields


def test_the_job_script_is_the_documented_one():
    page = (ROOT / "docs" / "sweeps.md").read_text(encoding="utf-8")
    assert JOB_SCRIPT.read_text() in page, "docs/sweeps.md must show scripts/sweep.sbatch verbatim"


def test_a_sweep_survives_its_time_limit_on_slurm(slurm, tmp_path):
    ref = tmp_path / "uninterrupted"
    local = subprocess.run(["/usr/bin/python3", "-m", "analysis", "sweep", "run", *SWEEP, "--np", "2", "--out",
                            str(ref), "--no-progress"], cwd=ROOT, env=lmp_env(), capture_output=True, text=True,
                           timeout=900)
    assert local.returncode == 0, local.stderr[-3000:]

    out, log = tmp_path / "slurm", tmp_path / "job.log"
    env = dict(lmp_env(), **{k: v for k, v in slurm.items() if k.startswith("SLURM")},
               OMPI_MCA_mpi_yield_when_idle="1")
    submit = subprocess.run(["sbatch", "--parsable", "--ntasks=2", "--time=1", "--signal=B:TERM@50",
                             f"--output={log}", str(JOB_SCRIPT), *SWEEP, "--out", str(out)],
                            cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    job = submit.stdout.strip().split(";")[0]
    deadline = time.time() + 900
    state, fields = job_state(env, job)
    requeued_at = None
    while state not in ("COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY"):
        assert time.time() < deadline, f"job {job} not done in 15 min (state {state}):\n" + log.read_text()[-3000:]
        if state == "PENDING" and fields.get("Reason") == "BeginTime":
            # slurmd refuses a job whose credential dates from the second its last run was revoked in
            requeued_at = requeued_at or time.time()
            if time.time() - requeued_at > 3:
                subprocess.run(["scontrol", "update", f"JobId={job}", "StartTime=now"], env=env)
                requeued_at = None
        time.sleep(0.5)
        state, fields = job_state(env, job)
    text = log.read_text()
    assert state == "COMPLETED", f"job {job} ended {state}:\n{text[-3000:]}"
    assert int(fields["Restarts"]) >= 1 and "stopped by SIGTERM" in text and "requeueing job" in text, text[-3000:]
    assert f"run {fields['Restarts']}," in text and "sweep exit 0" in text, text[-3000:]
    assert "resuming from shear." in text, "no case resumed from a restart file:\n" + text[-3000:]
    assert results_rows(out / "results.csv") == results_rows(ref / "results.csv")
    assert not processes_naming(str(out)), "processes of the job outlived it"
