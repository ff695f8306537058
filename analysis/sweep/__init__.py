"""Parameter sweeps over (alpha, mu): independent cases run through LAMMPS partitions, resumable, with
aggregation, the glide/breakage classification (analysis.classify), a mu_c(alpha) bracketing tool and the
paper's figures (analysis.sweep_figures).

    /usr/bin/python3 -m analysis.sweep run --preset reduced|paper|tiny [--alphas ...] [--mus ...]
                                           [--np 2] [--partitions 2] [--out runs/sweep] [--set VAR=VALUE ...]
    /usr/bin/python3 -m analysis.sweep study --preset paper --out runs/paper  (grid + controls + mu_c bisection)
    /usr/bin/python3 -m analysis.sweep aggregate --out runs/sweep        -> runs/sweep/results.csv
    /usr/bin/python3 -m analysis.sweep figures   --out runs/sweep        -> runs/sweep/figures/*.png
    /usr/bin/python3 -m analysis.sweep muc --alpha 0.95 --lo 0 --hi 1 --tol 0.05 [--preset reduced] [--out ...]
    /usr/bin/python3 -m analysis.sweep table     --out runs/sweep        (markdown table of results.csv)
    /usr/bin/python3 -m analysis.sweep status    --out runs/sweep

Modules, in import order (each imports only the ones above it):

    presets   the presets, case naming, the case dicts of a grid
    cases     the state of a case directory: finished, resumable from a restart, or to be rerun
    launch    the uloop driver and the mpirun/srun command line of a launch
    results   summary.json of a finished case (case_summary + classification), results.csv, mu_c of a grid
    runner    launching and supervising the cases until they are all finished or failed
    muc       the mu_c(alpha) bisection on real cases
    cli       the command line (python3 -m analysis.sweep); nothing imports it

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
(polled); each case that finishes gets summary.json (analysis.case_summary plus a "sweep" block with its
classification) as soon as it is seen. A case that stops LAMMPS with an error (which aborts every partition)
is recorded in OUT/<name>/failed.json and not retried in the same invocation; the other, interrupted cases
are relaunched. SIGTERM / SIGINT to `run` stop mpirun (the cases resume on the next `run`).
For mu_c only breakage vs not (glide or no-yield: the crystal kept its order) matters (muc.find_muc).
"""
