"""Layer run: running LAMMPS. The lmp and plugin of a release (lammps_run), the presets and the case dicts of a
grid (presets), the state of a case directory (cases), the uloop driver and mpirun/srun command line (launch),
and the supervision of a launch until every case is finished or failed (runner). What a finished case means
is the layers above's business: the runner takes the summariser as an argument.

    python3 -m analysis sweep run --preset reduced|paper|paper-stepped|tiny [--alphas ...] [--mus ...]
                                  [--np 2] [--partitions 2] [--out runs/sweep] [--set VAR=VALUE ...]
    python3 -m analysis sweep study|aggregate|figures|muc|table|status ...     (analysis/cli/sweep.py)

How a sweep runs (docs/sweeps.md)
---------------------------------
Every case is one directory OUT/<name> (name a<alpha>_mu<mu>, plus _nodisl for the control crystal) holding
case.json (its deck variables, written first) and the deck's outputs. `run` classifies the cases of the grid:

  finished     done.json present with status "complete": skipped (never touched again)
  interrupted  directory without done.json: resumed from its newest readable restart file
               (OUT/<name>/shear.<step>.restart, checked by reading it back with lmp; a newer unreadable one
               is deleted) with -var resume yes, if the case has shear_start.lmp; else cleaned and rerun
  new          no directory yet

writes OUT/.sweep/driver.lmp plus one OUT/.sweep/case_<k>.lmp per unfinished case, and launches

    mpirun -np P lmp -partition KxM -in driver.lmp        (M = P/K ranks per case)

The driver is a LAMMPS `uloop` loop: each partition takes the next case number, includes its case file
(which deletes every index variable of the deck, defines the case's, and includes the deck), `clear`s and
asks for the next one, so the partitions share out the cases with no scheduler of our own. The mpirun runs
in OUT/.sweep (where uloop keeps its lock file tmp.lammps.variable), with a link inputs -> the repository's
inputs/ so the decks' relative includes resolve. Progress is a tqdm bar over done.json files appearing
(polled); each case that finishes gets summary.json (analysis.results.case_summary plus a "sweep" block with its
classification) as soon as it is seen. A case that stops LAMMPS with an error (which aborts every partition)
is recorded in OUT/<name>/failed.json and not retried in the same invocation; the other, interrupted cases
are relaunched. SIGTERM / SIGINT to `run` stop mpirun (the cases resume on the next `run`).
For mu_c only breakage vs not (glide or no-yield: the crystal kept its order) matters
(analysis.studies.muc.find_muc).
"""
