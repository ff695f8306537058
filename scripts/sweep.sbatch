#!/bin/bash
#SBATCH --job-name=dislocation-sweep
#SBATCH --ntasks=64 --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --signal=B:TERM@300          # SIGTERM to this shell 5 min before the time limit
#SBATCH --requeue                    # allow the requeue below
#SBATCH --open-mode=append           # a requeued run appends to the same output file
# One sweep as one SLURM job that survives its time limit: sbatch from the repository root,
#
#   sbatch [--ntasks N --time T ...] scripts/sweep.sbatch SWEEP-RUN-ARGS...
#   sbatch scripts/sweep.sbatch --preset paper-stepped --partitions 32 --out runs/paper_stepped
#
# SWEEP-RUN-ARGS are those of `python3 -m analysis sweep run` (docs/cli.md) but --np, which is the job's
# $SLURM_NTASKS. Near the limit SLURM sends SIGTERM; the sweep stops its launch (exit 143) and this script
# requeues the job, whose next run resumes every unfinished case from its newest restart file. A sweep that
# fails otherwise ends the job with its exit status, without a requeue.
set -u
cd "${SLURM_SUBMIT_DIR:?not inside a SLURM job}"
export SWEEP_LAUNCHER=${SWEEP_LAUNCHER:-srun}            # srun -n N lmp -partition KxM ...
export SWEEP_SRUN_FLAGS=${SWEEP_SRUN_FLAGS:---mpi=pmix}  # what the site's srun needs for MPI programs
echo "sweep.sbatch: job $SLURM_JOB_ID, run ${SLURM_RESTART_COUNT:-0}, $SLURM_NTASKS tasks, $(date -u +%FT%TZ)"
stopping=0
trap 'stopping=1; kill -TERM "$pid" 2>/dev/null' TERM
/usr/bin/python3 -m analysis sweep run --np "$SLURM_NTASKS" --no-progress "$@" &
pid=$!
wait "$pid"; rc=$?
while [ "$stopping" = 1 ] && kill -0 "$pid" 2>/dev/null; do wait "$pid"; rc=$?; done   # wait returns at the trap
if [ "$stopping" = 1 ]; then
  echo "sweep.sbatch: stopped by SIGTERM (sweep exit $rc), requeueing job $SLURM_JOB_ID"
  scontrol requeue "$SLURM_JOB_ID" || { echo "sweep.sbatch: ERROR: scontrol requeue failed"; exit 1; }
  exit 0
fi
echo "sweep.sbatch: sweep exit $rc, $(date -u +%FT%TZ)"
exit "$rc"
