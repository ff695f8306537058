"""Parameter sweeps over (alpha, mu): independent cases run through LAMMPS partitions, resumable, with
aggregation, a glide/breakage classifier, a mu_c(alpha) bracketing tool and the paper's figures.

    /usr/bin/python3 -m analysis.sweep run --preset reduced|paper|tiny [--alphas ...] [--mus ...]
                                           [--np 2] [--partitions 2] [--out runs/sweep] [--set VAR=VALUE ...]
    /usr/bin/python3 -m analysis.sweep aggregate --out runs/sweep        -> runs/sweep/results.csv
    /usr/bin/python3 -m analysis.sweep figures   --out runs/sweep        -> runs/sweep/figures/*.png
    /usr/bin/python3 -m analysis.sweep muc --alpha 0.95 --lo 0 --hi 1 --tol 0.05 [--preset reduced] [--out ...]
    /usr/bin/python3 -m analysis.sweep status    --out runs/sweep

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

Glide/breakage classifier (classify_case; docs/sweeps.md)
---------------------------------------------------------
Dislocation glide moves the core through an otherwise intact crystal: only the O(1) contacts at the core
change. Breakage destroys the crystal along the slip plane over a band of rows: the number of changed
contacts grows with the interface length. Both measures are therefore taken per lattice column
(per_column = N_bulk / Nx):

  D_Z   = max over the shear of |Zbar(gamma) - Zbar(0)| * N_bulk / Nx   (contact ends changed per column;
          Zbar from zbar_trace: series rows + Zbar recounted from the snapshots)
  D_psi = (mean|psi6_i| relaxed - mean|psi6_i| last frame) * N_bulk / Nx   (analysis.hexatic)

  breakage   if D_Z > dz_threshold (0.5) or D_psi > psi6_threshold (0.2);
  glide      otherwise, if the shear stress had a first drop (analysis.yield_point);
  no-yield   otherwise (intact crystal, no drop within the sheared strain).

For mu_c only breakage vs not (glide or no-yield: the crystal kept its order) matters (find_muc).
"""
import argparse
import csv
import io
import json
import math
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from .case_summary import write_json_atomic, write_text_atomic
from .lammps_run import ROOT, lmp_binary, mpi_prefix, plugin_path
from .series import read_series, wall_mean
from .yield_point import DEFAULTS as YIELD_DEFAULTS, find_yield

DECK_MAIN = ROOT / "inputs" / "in.dislocation.lmp"
DECK_FAST = ROOT / "inputs" / "in.fast.lmp"
INCLUDE_DIR = ROOT / "inputs" / "include"

DEFAULT_ALPHAS = (0.91, 0.93, 0.95, 0.97, 0.99)
# mu grid: the constant (Peierls) regime sits where mu*sigma_yy is below the mu = 0 yield stress, i.e. at
# mu <~ 1e-3 (sigma*_xy/E ~ 1e-5 at mu = 0, sigma_yy/E ~ 1e-2): log-spaced points 1e-4 ... 3e-2 resolve
# that plateau and its crossover; 0.05 ... 0.3 resolve the linear regime and the glide-breakage transition
# (mu_c ~ 0.1-0.3 in the paper's Fig. 2); 0.5 and 1 the breakage side; 0.15 is one of Fig. 3's values.
DEFAULT_MUS = (0.0, 1e-4, 1e-3, 3e-3, 0.01, 0.03, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0)

CLASS_GLIDE, CLASS_BREAK, CLASS_NOYIELD = "glide", "breakage", "no-yield"
# thresholds per lattice column (module docstring): contact ends changed per column, hexatic disorder per column
SMALL_MU_RATE = 1e-3    # 1/s, the 'paper' preset's rate at mu <= 0.01: the paper's own (docs/reproduction.md: rate convergence)
CLASSIFIER_DEFAULTS = dict(dz_threshold=0.5, psi6_threshold=0.2)
ZBAR_STRAIN = 0.13      # Fig. 2: structures and Zbar compared at gamma ~ 0.13


# ---- presets ------------------------------------------------------------------------------------------

def _fast_deck_or_main():
    return DECK_FAST if DECK_FAST.exists() else DECK_MAIN


PRESETS = {
    # for tests: ~1-3 s per case on one core
    "tiny": dict(
        deck=lambda: DECK_MAIN,
        variables=dict(Nx=12, Ny=8, relax_steps=3000, relax_stop="converged", relax_min=1000, rate=0.5,
                       strain=0.06, shear_stop="yield", post_yield=0.02, out_every=250, snap_strain=0.02,
                       restart_every=2000),
        alphas=(0.93, 0.97), mus=(0.0, 0.3),
        about="Nx=12, Ny=8 (100 particles), rate 0.5/s, 3000 relaxation steps at most; seconds per case",
    ),
    # the full grid in about an hour on 2 cores (docs/sweeps.md: cost model). Built on inputs/in.fast.lmp
    # (the recommended fast protocol, docs/accuracy-vs-cost.md) when it exists: its timestep, model (pair
    # granular/hmt), relaxation until converged, stop rule (shear_stop yield) and strain cap are kept;
    # changed, for reasons given in docs/sweeps.md:
    #   rate 0.1 (the fast protocol's v_core = 0.52 m/s rule would give 0.16 at this size): the gliding core
    #     moves at v_d = Nx*rate*H = 0.33 m/s, ~2 % of the sound speed, because the glide/breakage
    #     classification happens while the core moves; sigma*_xy is within 0.05 % of its rate -> 0 value;
    #   post_yield 0.05: a window after the first drop in which the core crosses the periodic box ~1.8 times,
    #     for the glide/breakage classifier;
    #   out_every 225 (d(gamma) = 2e-4, the accuracy study's sampling) and snap_strain 0.01 (snapshots for
    #     psi6 and the Zbar recount).
    "reduced": dict(
        deck=_fast_deck_or_main,
        variables=dict(Nx=100, Ny=40, rate=0.1, relax_stop="converged", relax_steps=100000, relax_min=5000,
                       post_yield=0.05, out_every=225, snap_strain=0.01, restart_every=20000),
        fallback=dict(shear_stop="yield", strain=0.15),
        alphas=DEFAULT_ALPHAS, mus=DEFAULT_MUS,
        about="Nx=100, Ny=40 (4020 particles), the fast protocol (inputs/in.fast.lmp, pair granular/hmt) at "
              "rate 0.1/s, relaxation until converged (<= 1e5 steps), shear until 0.05 past the first drop "
              "(capped at 0.15)",
    ),
    # the paper's study at the paper's size (issue #11, docs/reproduction.md): inputs/in.fast.lmp (pair
    # granular/hmt, relaxation until converged, smooth shear start, Peierls-resolved sampling, first-drop stop
    # rule) at the rate the rate study validated per regime (docs/reproduction.md, "Rate convergence"):
    #   mu >= 0.03: the fast deck's rate (dislocation speed 0.52 m/s, 0.0706/s), 0.05 strain after the first drop
    #     for the glide/breakage classifier, snapshots every 0.01;
    #   mu <= 0.01 (the Peierls and crossover regime): SMALL_MU_RATE, 4 Peierls periods after the first drop.
    # Control crystals (no dislocation, no Peierls regime) always use the fast rate.
    "paper": dict(
        deck=lambda: DECK_FAST,
        variables=dict(Nx=150, Ny=60, relax_stop="converged", relax_steps=1000000, post_yield=0.05,
                       snap_strain=0.01, restart_every=20000),
        regimes=((0.01, dict(rate=SMALL_MU_RATE, post_yield=5e-4, snap_strain=1, restart_every=100000)),),
        alphas=DEFAULT_ALPHAS, mus=DEFAULT_MUS,
        about="Nx=150, Ny=60 (9030 particles), the fast protocol (inputs/in.fast.lmp) with the rate validated per "
              f"regime (mu <= 0.01: {SMALL_MU_RATE}/s), shear until after the first drop",
    ),
    # the paper's literal protocol (deck defaults); for clusters
    "paper-literal": dict(
        deck=lambda: DECK_MAIN,
        variables=dict(Nx=150, Ny=60, relax_steps=10000000, rate=1.0e-3, strain=0.15, out_every=10000,
                       snap_strain=0.01, restart_every=500000),
        alphas=DEFAULT_ALPHAS, mus=DEFAULT_MUS,
        about="Nx=150, Ny=60 (9030 particles), 1e7 relaxation steps, rate 1e-3/s to strain 0.15: ~8 core-hours "
              "per case",
    ),
}


def preset_variables(preset):
    """(deck, variables) of a preset. The variables are passed to every case and win over the deck's own
    index defaults; a preset's 'fallback' variables are added only when its deck is the main deck (the
    fast deck sets those itself)."""
    p = PRESETS[preset]
    deck = p["deck"]()
    variables = dict(p["variables"])
    if deck == DECK_MAIN:
        for k, v in p.get("fallback", {}).items():
            variables.setdefault(k, v)
    return deck, variables


# ---- cases --------------------------------------------------------------------------------------------

def fmt_num(x):
    """Canonical short text of a number for case names: 0.93 -> '0.93', 1e-4 -> '0.0001', 0.0625 -> '0.0625'."""
    x = float(x)
    if x == 0:
        return "0"
    s = format(x, ".6g")
    if "e" in s:
        s = format(x, ".10f").rstrip("0").rstrip(".")
    return s


def case_name(alpha, mu, dislocation="yes"):
    name = f"a{fmt_num(alpha)}_mu{fmt_num(mu)}"
    return name if dislocation == "yes" else name + "_nodisl"


def make_case(out, alpha, mu, preset, overrides=None, dislocation="yes"):
    """One case of a sweep: {'name', 'dir', 'deck', 'variables'} (variables as strings, without outdir).
    A preset's 'regimes' ((mu_max, variables), ...) add the variables of the first regime with mu <= mu_max
    to a case with a dislocation; overrides win over both."""
    deck, variables = preset_variables(preset)
    variables = dict(variables)
    if dislocation == "yes":
        for mu_max, extra in PRESETS[preset].get("regimes", ()):
            if float(mu) <= mu_max:
                variables.update(extra)
                break
    variables.update(overrides or {})
    variables.update(alpha=fmt_num(alpha), mu=fmt_num(mu))
    if dislocation != "yes":
        variables["dislocation"] = dislocation
    name = case_name(alpha, mu, dislocation)
    return {"name": name, "dir": str(Path(out).resolve() / name), "deck": str(deck), "preset": preset,
            "variables": {k: str(v) for k, v in variables.items()}}


def grid_cases(out, preset, alphas=None, mus=None, overrides=None, dislocation="yes"):
    p = PRESETS[preset]
    alphas = p["alphas"] if alphas is None else alphas
    mus = p["mus"] if mus is None else mus
    return [make_case(out, a, m, preset, overrides, dislocation) for a in alphas for m in mus]


def read_done(case_dir):
    """done.json as a dict if the case is complete (status 'complete'), else None."""
    path = Path(case_dir) / "done.json"
    try:
        done = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return done if isinstance(done, dict) and done.get("status") == "complete" else None


def is_finished(case_dir):
    return read_done(case_dir) is not None


def restart_step(path):
    m = re.search(r"shear\.(\d+)\.restart$", str(path))
    return int(m[1]) if m else -1


def restart_readable(path, timeout=300):
    """True if lmp can read the restart file back (a file cut short by a kill fails here)."""
    path = Path(path)
    if not path.is_file() or path.stat().st_size == 0:
        return False
    with tempfile.TemporaryDirectory(prefix="restart_check_") as tmp:
        script = Path(tmp) / "in.check"
        script.write_text(f"plugin load {plugin_path()}\nread_restart {path}\nprint \"RESTART_OK $(atoms)\"\n")
        try:
            proc = subprocess.run([lmp_binary(), "-in", str(script), "-log", "none", "-nocite", "-screen", "none"],
                                  cwd=tmp, capture_output=True, text=True, timeout=timeout)
        except (subprocess.TimeoutExpired, OSError):
            return False
        # with -screen none nothing is printed: the exit status tells
        return proc.returncode == 0


def prepare_case(case, log=print):
    """Make an unfinished case ready to launch. Returns the variables to run it with (adds resume/restart_file
    for a resumable one). Cleans a case directory that cannot be resumed."""
    cdir = Path(case["dir"])
    variables = dict(case["variables"])
    record = {k: case[k] for k in ("name", "preset", "deck", "variables")}
    if cdir.exists():
        old = None
        try:
            old = json.loads((cdir / "case.json").read_text())
        except (OSError, ValueError):
            pass
        if old is not None and old.get("variables") != case["variables"]:
            raise SystemExit(f"sweep: {cdir} holds a case with other variables ({old.get('variables')}); "
                             "use another --out or remove it")
        restarts = sorted(cdir.glob("shear.*.restart"), key=restart_step, reverse=True)
        chosen = None
        if (cdir / "shear_start.lmp").exists() and (cdir / "relax.csv").exists():
            for r in restarts:
                if restart_readable(r):
                    chosen = r
                    break
                log(f"sweep: {case['name']}: restart file {r.name} is not readable; deleting it")
                r.unlink()
        if chosen is not None:
            log(f"sweep: {case['name']}: resuming from {chosen.name}")
            for stale in ("final.restart", "failed.json", "summary.json"):
                (cdir / stale).unlink(missing_ok=True)
            variables.update(resume="yes", restart_file=str(chosen))
        else:
            if any(p.name != "case.json" for p in cdir.iterdir()):
                log(f"sweep: {case['name']}: interrupted before any readable restart; rerunning from scratch")
            shutil.rmtree(cdir)
    cdir.mkdir(parents=True, exist_ok=True)
    write_json_atomic(record, cdir / "case.json")
    variables["outdir"] = str(cdir)
    variables["plugin"] = plugin_path()
    return variables


INDEX_RE = re.compile(r"^\s*variable\s+(\w+)\s+index\b", re.M)


def deck_index_variables(decks):
    """Names of every index variable the decks (and inputs/include/*.lmp) define."""
    names = set()
    for f in list(decks) + [DECK_MAIN] + sorted(INCLUDE_DIR.glob("*.lmp")):
        f = Path(f)
        if f.exists():
            names.update(INDEX_RE.findall(f.read_text()))
    return names


def _lmp_value(v):
    v = str(v)
    if not v or re.search(r"\s|[\"'#$&]", v):
        raise ValueError(f"deck variable value {v!r} cannot be passed through a driver file")
    return v


def write_driver(work, launches):
    """driver.lmp + case_<k>.lmp in work for launches = [(case, variables)]; returns the driver path."""
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    for old in work.glob("case_*.lmp"):
        old.unlink()
    decks = {c["deck"] for c, _ in launches}
    names = deck_index_variables(decks) | {k for _, v in launches for k in v}
    names.discard("sweep_case")
    for k, (case, variables) in enumerate(launches, start=1):
        lines = [f"# case {k}: {case['name']} (written by analysis.sweep)",
                 f'print "SWEEP_CASE_BEGIN {case["name"]}"']
        lines += [f"variable {n} delete" for n in sorted(names | {"newton_step"})]
        lines += [f"variable {n} index {_lmp_value(v)}" for n, v in sorted(variables.items())]
        lines += [f"include {case['deck']}", f'print "SWEEP_CASE_END {case["name"]}"']
        write_text_atomic("\n".join(lines) + "\n", work / f"case_{k}.lmp")
    driver = work / "driver.lmp"
    write_text_atomic(
        "# analysis.sweep driver: each partition takes the next case number from the uloop variable\n"
        f"variable sweep_case uloop {len(launches)}\n"
        "label sweep_loop\n"
        "include case_${sweep_case}.lmp\n"
        "clear\n"
        "next sweep_case\n"
        "jump SELF sweep_loop\n", driver)
    link = work / "inputs"
    if not link.exists():
        link.symlink_to(ROOT / "inputs")
    return driver


def layout(nprocs, partitions, ncases):
    """(K partitions, M ranks each): K divides nprocs, K <= ncases (uloop needs a case per partition)."""
    if nprocs < 1 or partitions < 1:
        raise ValueError("--np and --partitions must be >= 1")
    if nprocs % partitions:
        raise ValueError(f"--np {nprocs} is not a multiple of --partitions {partitions}")
    k = min(partitions, ncases)
    while nprocs % k:
        k -= 1
    return k, nprocs // k


def launch_command(driver, nprocs, k, m, launcher=None):
    """The command line of one launch (run in driver's directory):
    mpirun -np P lmp -partition KxM -in driver.lmp (launcher 'mpirun', the default; MPIEXEC and
    MPIEXEC_EXTRA_FLAGS as analysis.lammps_run) or srun -n P lmp ... (launcher 'srun', inside a SLURM
    allocation; extra flags from SWEEP_SRUN_FLAGS, e.g. '--mpi=pmix')."""
    launcher = launcher or os.environ.get("SWEEP_LAUNCHER", "mpirun")
    if launcher == "srun":
        prefix = ["srun", *shlex.split(os.environ.get("SWEEP_SRUN_FLAGS", "")), "-n", str(nprocs)]
    elif launcher == "mpirun":
        prefix = mpi_prefix(nprocs)
        if not prefix:    # one rank still goes through mpirun: -partition needs an MPI launch to be uniform
            mpiexec = os.environ.get("MPIEXEC") or "mpirun"
            prefix = [mpiexec, *shlex.split(os.environ.get("MPIEXEC_EXTRA_FLAGS", ""))]
            if os.geteuid() == 0 and "--allow-run-as-root" not in prefix:
                prefix.append("--allow-run-as-root")
            prefix += ["-np", "1"]
    else:
        raise ValueError(f"launcher {launcher!r}: mpirun or srun")
    return [*prefix, lmp_binary(), "-partition", f"{k}x{m}", "-in", Path(driver).name, "-nocite",
            "-log", "log.universe", "-plog", "log.partition", "-pscreen", "screen.partition"]


# ---- case results -------------------------------------------------------------------------------------

def loop_time(case_dir):
    """Sum of LAMMPS 'Loop time' of the case's log (every run, every attempt): its wall time in s."""
    path = Path(case_dir) / "log.lammps"
    if not path.exists():
        return None
    total, procs = 0.0, None
    for m in re.finditer(r"^Loop time of (\S+) on (\d+) procs", path.read_text(errors="replace"), re.M):
        total += float(m[1])
        procs = int(m[2])
    return total, procs


def zbar_deviation(gamma, zbar):
    """max over the shear of |Zbar(gamma) - Zbar(start)| (0 for fewer than 2 samples)."""
    z = np.asarray(zbar, float)
    z = z[np.isfinite(z)]
    if len(z) < 2:
        return 0.0
    return float(np.max(np.abs(z - z[0])))


def geometric_zbar(frame, bulk_types=(1,)):
    """Mean contact number of the bulk particles of a dump frame recounted from positions and radii
    (|r_ij| <= r_i + r_j, x periodic): the definition of compute coord/mean, independent of its state."""
    from .hexatic import _neighbour_pairs
    c = frame["columns"]
    length = float(frame["box"][0, 1] - frame["box"][0, 0])
    r = np.asarray(c["radius"], float)
    i, j, dx, dy = _neighbour_pairs(np.asarray(c["x"], float), np.asarray(c["y"], float), length,
                                    2.0 * float(r.max()) * (1 + 1e-9))
    touch = dx * dx + dy * dy <= (r[i] + r[j]) ** 2
    z = np.bincount(i[touch], minlength=len(r))
    bulk = np.isin(c["type"], bulk_types)
    return float(z[bulk].mean()), int(bulk.sum())


def zbar_trace(case_dir):
    """(gamma, Zbar, source) of a case's shear: the shear.csv rows (source 0) merged with Zbar recounted from
    every shear.dump frame (geometric_zbar; source 1, an independent check of the compute), sorted by strain."""
    from .dump import iter_dump
    from .series import gamma_at_step, read_series
    cdir = Path(case_dir)
    series = read_series(cdir / "shear.csv")
    gs, zs, src = list(series["gamma"]), list(series["Zbar"]), [0] * len(series)
    if (cdir / "shear.dump").exists():
        frames = {}
        for f in iter_dump(cdir / "shear.dump"):
            frames[f["timestep"]] = f
        for ts, f in sorted(frames.items()):
            gam = gamma_at_step(ts, series)
            if gam is None:
                continue
            gs.append(gam)
            zs.append(geometric_zbar(f)[0])
            src.append(1)
    order = np.argsort(np.asarray(gs, float), kind="stable")
    return np.asarray(gs, float)[order], np.asarray(zs, float)[order], np.asarray(src, int)[order]


def classify(dz_col, has_yield, psi6_col=None, dz_threshold=CLASSIFIER_DEFAULTS["dz_threshold"],
             psi6_threshold=CLASSIFIER_DEFAULTS["psi6_threshold"]):
    """glide / breakage / no-yield from the per-column structural measures (module docstring)."""
    broken = dz_col > dz_threshold or (psi6_col is not None and psi6_col > psi6_threshold)
    if broken:
        return CLASS_BREAK
    return CLASS_GLIDE if has_yield else CLASS_NOYIELD


def classify_series(gamma, zbar, has_yield, per_column=1.0, psi6_drop=None, **thresholds):
    """Classify from a Zbar(gamma) trace: per_column = N_bulk / Nx turns the per-particle change of Zbar into
    contact ends changed per lattice column, and the drop of mean|psi6| into disorder per column."""
    dz = zbar_deviation(gamma, zbar)
    dz_col = dz * per_column
    psi6_col = None if psi6_drop is None else psi6_drop * per_column
    return {"class": classify(dz_col, has_yield, psi6_col, **thresholds), "dz_max": dz, "dz_per_column": dz_col,
            "psi6_drop_per_column": psi6_col, "per_column": per_column}


def value_at_strain(gamma, values, target, tol=0.005):
    """values interpolated at gamma = target, or None if the series does not reach target - tol."""
    g = np.asarray(gamma, float)
    v = np.asarray(values, float)
    if len(g) < 2 or g.max() < target - tol:
        return None
    return float(np.interp(min(target, g.max()), g, v))


def classify_case(case_dir, summary=None, **thresholds):
    """Classification block of a finished case: class, the per-column measures, psi6 of the relaxed and last
    frames, Zbar at gamma ~ 0.13 and at the end (from zbar_trace)."""
    from .dump import last_frame
    from .hexatic import psi6_summary
    cdir = Path(case_dir)
    if summary is None:
        from .case_summary import summarize
        summary = summarize(cdir)
    has_yield = summary["results"]["yield"] is not None
    frames = {k: (last_frame(cdir / n) if (cdir / n).exists() else None)
              for k, n in (("relaxed", "relaxed.dump"), ("end", "shear.dump"))}
    psi = {k: (psi6_summary(f) if f is not None else None) for k, f in frames.items()}
    psi6_drop = None
    if psi["relaxed"] and psi["end"] and psi["relaxed"]["local"] is not None and psi["end"]["local"] is not None:
        psi6_drop = psi["relaxed"]["local"] - psi["end"]["local"]
    per_column, natoms = 1.0, None
    f0 = frames["relaxed"]
    if f0 is not None:
        types = f0["columns"]["type"]
        nbulk, nx = int(np.sum(types == 1)), int(np.sum(types == 2))
        per_column = nbulk / nx if nx else 1.0
        natoms = int(f0["natoms"])
    th = dict(CLASSIFIER_DEFAULTS, **thresholds)
    zg, zz, src = zbar_trace(cdir)
    out = classify_series(zg, zz, has_yield, per_column, psi6_drop, **th)
    from .series import read_series, wall_mean
    shear = read_series(cdir / "shear.csv")
    sxy_max = float(np.max(wall_mean(shear)[0])) if len(shear) else None
    out.update(sxy_max=sxy_max, natoms=natoms, thresholds=th, psi6_relaxed=psi["relaxed"], psi6_end=psi["end"], psi6_drop=psi6_drop,
               Zbar_start=float(zz[0]) if len(zz) else None,
               Zbar_at_0p13=value_at_strain(zg, zz, ZBAR_STRAIN),
               Zbar_end=float(zz[-1]) if len(zz) else None,
               gamma_end=float(zg[-1]) if len(zg) else None,
               zbar_trace={"gamma": zg.tolist(), "Zbar": zz.tolist(), "source": src.tolist()})
    return out


def summarize_case(case_dir, **thresholds):
    """Write CASE/summary.json (analysis.case_summary + a 'sweep' block) atomically; returns the dict."""
    from .case_summary import summarize
    cdir = Path(case_dir)
    summary = summarize(cdir)
    lt = loop_time(cdir)
    block = classify_case(cdir, summary, **thresholds)
    block["wall_time_s"] = lt[0] if lt else None
    block["ranks"] = lt[1] if lt else None
    try:
        block["case"] = json.loads((cdir / "case.json").read_text())
    except (OSError, ValueError):
        block["case"] = None
    summary["sweep"] = block
    from .case_summary import _clean
    summary = _clean(summary)
    write_json_atomic(summary, cdir / "summary.json")
    return summary


def summary_is_current(case_dir):
    s, d = Path(case_dir) / "summary.json", Path(case_dir) / "done.json"
    if not (s.exists() and d.exists()) or s.stat().st_mtime < d.stat().st_mtime:
        return False
    try:
        return "zbar_trace" in json.loads(s.read_text()).get("sweep", {})   # the current summary layout
    except (OSError, ValueError, AttributeError):
        return False


def ensure_summary(case_dir, **thresholds):
    if summary_is_current(case_dir) and not thresholds:
        return json.loads((Path(case_dir) / "summary.json").read_text())
    return summarize_case(case_dir, **thresholds)


# ---- running ------------------------------------------------------------------------------------------

class SweepInterrupted(RuntimeError):
    pass


def _tail(path, nbytes=16384):
    try:
        with open(path, "rb") as fh:
            fh.seek(0, os.SEEK_END)
            size = fh.tell()
            fh.seek(max(0, size - nbytes))
            return fh.read().decode(errors="replace")
    except OSError:
        return ""


def partition_states(work, k):
    """Per partition: 'finished' (lmp printed its total wall time), 'error' (an ERROR after its last case
    began) or 'running', from its screen file."""
    states = []
    for p in range(k):
        text = _tail(Path(work) / f"screen.partition.{p}")
        if "Total wall time" in text:
            states.append("finished")
        elif re.search(r"^ERROR", text[text.rfind("SWEEP_CASE_BEGIN"):] if "SWEEP_CASE_BEGIN" in text else text,
                       re.M):
            states.append("error")
        else:
            states.append("running")
    return states


def failed_cases(work, k):
    """{case name: error text} for partitions whose screen shows an ERROR inside a case."""
    out = {}
    for p in range(k):
        path = Path(work) / f"screen.partition.{p}"
        if not path.exists():
            continue
        text = path.read_text(errors="replace")
        begins = list(re.finditer(r"^SWEEP_CASE_BEGIN (\S+)", text, re.M))
        if not begins:
            continue
        last = begins[-1]
        rest = text[last.end():]
        if re.search(r"^SWEEP_CASE_END " + re.escape(last[1]) + r"\s*$", rest, re.M):
            continue
        err = re.search(r"^ERROR.*$", rest, re.M)
        if err:
            out[last[1]] = err[0]
    return out


def run_cases(cases, nprocs=2, partitions=2, work=None, poll=1.0, progress=True, max_launches=None, log=None,
              summarize=True, prune_restarts=True, launcher=None):
    """Run every unfinished case of `cases` (make_case dicts) to completion. Returns {'finished': [...],
    'failed': {name: error}, 'launches': n}. Resumable: see the module docstring."""
    log = log or (lambda msg: print(msg, file=sys.stderr, flush=True))
    if not cases:
        return {"finished": [], "failed": {}, "launches": 0}
    out_root = Path(cases[0]["dir"]).parent
    work = Path(work) if work else out_root / ".sweep"
    work.mkdir(parents=True, exist_ok=True)
    failed = {}
    launches = 0
    names = [c["name"] for c in cases]
    if len(set(names)) != len(names):
        raise ValueError("duplicate case names in a sweep")
    bar = None
    if progress:
        try:
            from tqdm import tqdm
            bar = tqdm(total=len(cases), initial=sum(is_finished(c["dir"]) for c in cases), unit="case",
                       desc="sweep", file=sys.stderr, dynamic_ncols=True, mininterval=0.5)
        except ImportError:
            bar = None
    seen_done = {c["name"] for c in cases if is_finished(c["dir"])}
    summarized = set()

    def harvest():
        for c in cases:
            if c["name"] in seen_done and c["name"] in summarized:
                continue
            if is_finished(c["dir"]):
                if c["name"] not in seen_done:
                    seen_done.add(c["name"])
                    if bar is not None:
                        bar.update(1)
                if summarize and c["name"] not in summarized:
                    if prune_restarts:
                        # the case is complete (done.json is the deck's last write): its intermediate
                        # restart files are no longer needed (final.restart stays)
                        for r in Path(c["dir"]).glob("shear.*.restart"):
                            r.unlink(missing_ok=True)
                    try:
                        ensure_summary(c["dir"])
                    except Exception as exc:   # noqa: BLE001 - a summary failure must not stop the sweep
                        log(f"sweep: {c['name']}: summary failed: {exc}")
                    summarized.add(c["name"])

    harvest()
    proc = None

    def stop(signum, frame):
        if proc is not None and proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
        raise SweepInterrupted(f"signal {signum}")

    old_handlers = {s: signal.signal(s, stop) for s in (signal.SIGTERM, signal.SIGINT)}
    try:
        while True:
            todo = [c for c in cases if not is_finished(c["dir"]) and c["name"] not in failed]
            if not todo or (max_launches is not None and launches >= max_launches):
                break
            k, m = layout(nprocs, partitions, len(todo))
            launch = [(c, prepare_case(c, log=log)) for c in todo]
            for f in list(work.glob("screen.partition.*")) + list(work.glob("log.partition.*")) + \
                    list(work.glob("tmp.lammps.variable*")):
                f.unlink()
            driver = write_driver(work, launch)
            cmd = launch_command(driver, nprocs, k, m, launcher)
            write_text_atomic(" ".join(cmd) + "\n", work / "command.txt")
            env = dict(os.environ, OMPI_MCA_rmaps_base_oversubscribe="1")
            launches += 1
            if bar is not None:
                bar.set_postfix_str(f"launch {launches}: {len(todo)} cases, {k}x{m}")
            with open(work / "mpirun.out", "w") as out_fh:
                proc = subprocess.Popen(cmd, cwd=str(work), stdout=out_fh, stderr=subprocess.STDOUT, env=env)
                all_stopped_since = None
                while proc.poll() is None:
                    time.sleep(poll)
                    harvest()
                    states = partition_states(work, k)
                    if all(s != "running" for s in states):
                        # every partition is done or stopped on an error but mpirun still waits (a `quit`
                        # inside one partition leaves MPI_Finalize hanging): give it a grace period
                        all_stopped_since = all_stopped_since or time.time()
                        if time.time() - all_stopped_since > 15:
                            log("sweep: all partitions stopped but mpirun did not exit; terminating it")
                            proc.terminate()
                            try:
                                proc.wait(timeout=20)
                            except subprocess.TimeoutExpired:
                                proc.kill()
                    else:
                        all_stopped_since = None
                rc = proc.wait()
            proc = None
            harvest()
            for name, err in failed_cases(work, k).items():
                c = next((c for c in cases if c["name"] == name), None)
                if c is None or is_finished(c["dir"]):
                    continue
                failed[name] = err
                write_json_atomic({"case": name, "error": err, "launch": launches, "mpirun_rc": rc,
                                   "time": time.strftime("%Y-%m-%dT%H:%M:%S")}, Path(c["dir"]) / "failed.json")
                log(f"sweep: {name} failed: {err}")
            if rc != 0 and not failed_cases(work, k):
                remaining = [c["name"] for c in cases if not is_finished(c["dir"])]
                if remaining:
                    tail = _tail(work / "mpirun.out", 3000)
                    log(f"sweep: mpirun exited {rc} with {len(remaining)} case(s) unfinished\n{tail}")
                    if launches >= 3 and not any(is_finished(c["dir"]) for c in todo):
                        log("sweep: three launches in a row made no progress; giving up")
                        break
    finally:
        for s, h in old_handlers.items():
            signal.signal(s, h)
        if bar is not None:
            bar.close()
    finished = [c["name"] for c in cases if is_finished(c["dir"])]
    return {"finished": finished, "failed": failed, "launches": launches}


# ---- aggregation --------------------------------------------------------------------------------------

CSV_COLUMNS = ("case", "alpha", "mu", "dislocation", "Nx", "Ny", "natoms", "rate", "sigma_xy_star_over_E",
               "sigma_yy_star_over_E", "ratio", "gamma_star", "sigma_xy_max_over_E", "Zbar_start", "Zbar_at_0.13", "Zbar_end",
               "gamma_end", "dZbar_max", "dZ_per_column", "psi6_drop_per_column", "psi6_relaxed", "psi6_end", "class", "wall_time_s", "ranks",
               "relax_steps", "shear_steps", "drop_over_E", "drop_over_noise", "sigma_xy_star_drop1pct",
               "sigma_xy_star_drop5pct")
ALT_DROP_FRACS = (0.01, 0.05)   # the rule's drop fraction changed, other parameters kept: the choice's effect


def case_dirs(out):
    """Case directories under out (those with a case.json), sorted by name."""
    out = Path(out)
    return sorted(p.parent for p in out.glob("*/case.json"))


def case_row(case_dir, **thresholds):
    """One CSV row (dict) of a finished case."""
    s = ensure_summary(case_dir, **thresholds)
    p, r, sw = s["parameters"], s["results"], s["sweep"]
    variables = (sw.get("case") or {}).get("variables", {})
    y = r["yield"]

    def par(key, cast=float):
        v = p.get(key, variables.get(key))
        if v is None:
            return None
        try:
            return cast(v)
        except (TypeError, ValueError):
            return v

    sxy = y["sxy"] if y else None
    syy = y["syy"] if y else None
    done = s.get("done") or {}
    alt = {}
    shear = read_series(Path(case_dir) / "shear.csv")
    for frac in ALT_DROP_FRACS:
        rule = dict(s.get("yield_rule") or {}, drop_frac=frac)
        rule = {k: v for k, v in rule.items() if k in YIELD_DEFAULTS}
        yp = find_yield(shear["gamma"], wall_mean(shear)[0], None, **rule)
        alt[frac] = yp.sxy if yp else None
    return {
        "case": Path(case_dir).name, "alpha": par("alpha"), "mu": par("mu"),
        "dislocation": p.get("dislocation", variables.get("dislocation", "yes")),
        "Nx": par("Nx", int), "Ny": par("Ny", int), "natoms": par("natoms", int) or sw.get("natoms"), "rate": par("rate"),
        "sigma_xy_star_over_E": sxy, "sigma_yy_star_over_E": syy,
        "ratio": (sxy / syy) if (sxy is not None and syy) else None,
        "gamma_star": y["gamma"] if y else None,
        "sigma_xy_max_over_E": sw.get("sxy_max"),
        "Zbar_start": sw.get("Zbar_start"), "Zbar_at_0.13": sw.get("Zbar_at_0p13"), "Zbar_end": sw.get("Zbar_end"),
        "gamma_end": sw.get("gamma_end"), "dZbar_max": sw.get("dz_max"),
        "dZ_per_column": sw.get("dz_per_column"), "psi6_drop_per_column": sw.get("psi6_drop_per_column"),
        "psi6_relaxed": (sw.get("psi6_relaxed") or {}).get("local"), "psi6_end": (sw.get("psi6_end") or {}).get("local"),
        "class": sw.get("class"), "wall_time_s": sw.get("wall_time_s"), "ranks": sw.get("ranks"),
        "relax_steps": done.get("relax_steps"), "shear_steps": done.get("shear_steps"),
        "drop_over_E": y.get("drop") if y else None, "drop_over_noise": y.get("drop_over_noise") if y else None,
        "sigma_xy_star_drop1pct": alt[0.01], "sigma_xy_star_drop5pct": alt[0.05],
    }


def _fmt_cell(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return "" if not math.isfinite(v) else format(v, ".8g")
    return str(v)


def aggregate(out, csv_path=None, **thresholds):
    """results.csv of every finished case under out (one row each, none for unfinished ones), written
    atomically. Returns (path, rows)."""
    out = Path(out)
    rows = []
    for cdir in case_dirs(out):
        if is_finished(cdir):
            rows.append(case_row(cdir, **thresholds))
    rows.sort(key=lambda r: (r["dislocation"] != "yes", r["alpha"] or 0, r["mu"] or 0, r["case"]))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for r in rows:
        w.writerow([_fmt_cell(r[c]) for c in CSV_COLUMNS])
    path = Path(csv_path) if csv_path else out / "results.csv"
    write_text_atomic(buf.getvalue(), path)
    return path, rows


def read_results(path):
    """results.csv back as a list of dicts (numbers as floats, empty cells as None)."""
    rows = []
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            row = {}
            for k, v in r.items():
                if v == "":
                    row[k] = None
                else:
                    try:
                        row[k] = float(v)
                    except ValueError:
                        row[k] = v
            rows.append(row)
    return rows


# ---- mu_c ---------------------------------------------------------------------------------------------

def find_muc(evaluate, lo, hi, tol, per_round=1, max_rounds=30):
    """Bracket the glide -> breakage transition in mu.

    evaluate(list of mu) -> {mu: class} (each mu one case). Breakage (crystalline order lost) is the high-mu
    side; glide and no-yield (order kept) the low side: the paper's mu_c separates glide from the
    deterioration of the crystal. Each round evaluates per_round equally spaced interior points of
    the bracket (one per partition), so the width shrinks by per_round + 1 per round, until hi - lo <= tol.
    Returns {'lo', 'hi', 'mu_c', 'uncertainty' (= hi - lo, the bracket width), 'status', 'evaluations'}.
    status: 'bracketed'; 'below_lo' (lo already breaks: mu_c < lo); 'above_hi' (hi still intact:
    mu_c > hi). 'nonmonotonic' lists intact points found above a breakage one (the bracket keeps the
    lowest breakage point).
    """
    if not hi > lo:
        raise ValueError("need hi > lo")
    evals = {}

    def ev(mus):
        mus = [float(m) for m in mus if float(m) not in evals]
        if mus:
            res = evaluate(mus)
            for m in mus:
                evals[m] = res[m] if m in res else res[min(res, key=lambda k: abs(float(k) - m))]
        return evals

    ev([lo, hi])
    glide = lambda m: evals[m] != CLASS_BREAK   # noqa: E731  (the intact side)
    result = {"evaluations": evals, "nonmonotonic": []}
    if not glide(lo):
        result.update(lo=None, hi=lo, mu_c=None, uncertainty=None, status="below_lo")
        return result
    if glide(hi):
        result.update(lo=hi, hi=None, mu_c=None, uncertainty=None, status="above_hi")
        return result
    rounds = 0
    while hi - lo > tol and rounds < max_rounds:
        rounds += 1
        pts = [lo + (hi - lo) * (i + 1) / (per_round + 1) for i in range(per_round)]
        ev(pts)
        inside = sorted(m for m in evals if lo <= m <= hi)
        new_hi = min((m for m in inside if not glide(m)), default=hi)
        new_lo = max((m for m in inside if glide(m) and m < new_hi), default=lo)
        lo, hi = new_lo, new_hi
    result["nonmonotonic"] = sorted(m for m in evals if glide(m) and m > hi)
    result.update(lo=lo, hi=hi, mu_c=0.5 * (lo + hi), uncertainty=hi - lo, status="bracketed", rounds=rounds)
    return result


def muc_for_alpha(alpha, lo, hi, tol, preset, out, nprocs=2, partitions=2, overrides=None, progress=True,
                  launcher=None):
    """find_muc with real cases (run through run_cases, finished ones reused) at one alpha."""
    def evaluate(mus):
        cases = [make_case(out, alpha, m, preset, overrides) for m in mus]
        run_cases(cases, nprocs=nprocs, partitions=partitions, progress=progress, launcher=launcher)
        res = {}
        for m, c in zip(mus, cases):
            if is_finished(c["dir"]):
                res[m] = ensure_summary(c["dir"])["sweep"]["class"]
            else:
                raise RuntimeError(f"case {c['name']} did not finish (see {c['dir']}/failed.json)")
        return res
    per_round = max(1, min(partitions, nprocs))
    result = find_muc(evaluate, lo, hi, tol, per_round=per_round)
    result["alpha"] = alpha
    result["preset"] = preset
    result["evaluations"] = {fmt_num(k): v for k, v in sorted(result["evaluations"].items())}
    write_json_atomic(result, Path(out) / f"muc_a{fmt_num(alpha)}.json")
    return result


def muc_from_grid(rows):
    """Per alpha, the bracket of mu_c a grid gives: (largest intact mu below the smallest breakage mu,
    that smallest breakage mu). {alpha: (lo or None, hi or None)}."""
    by_alpha = {}
    for r in rows:
        if r.get("dislocation", "yes") != "yes" or r.get("class") is None:
            continue
        by_alpha.setdefault(float(r["alpha"]), []).append((float(r["mu"]), r["class"]))
    out = {}
    for a, pts in sorted(by_alpha.items()):
        pts.sort()
        hi = min((m for m, c in pts if c == CLASS_BREAK), default=None)
        lo = max((m for m, c in pts if c != CLASS_BREAK and (hi is None or m < hi)), default=None)
        out[a] = (lo, hi)
    return out


# ---- figures ------------------------------------------------------------------------------------------

def figures(out, csv_path=None):
    """Figs. 2b, 3a-b, 4a-c and mu_c(alpha) as PNG under out/figures from results.csv (made if missing)."""
    from . import sweep_figures
    return sweep_figures.make_all(Path(out), Path(csv_path) if csv_path else None)


# ---- CLI ----------------------------------------------------------------------------------------------

def parse_set(items):
    out = {}
    for it in items or []:
        if "=" not in it:
            raise SystemExit(f"--set expects VAR=VALUE, got {it!r}")
        k, v = it.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def cmd_run(args):
    overrides = parse_set(args.set)
    cases = grid_cases(args.out, args.preset, args.alphas, args.mus, overrides,
                       dislocation="no" if args.control else "yes")
    Path(args.out).mkdir(parents=True, exist_ok=True)
    deck, _ = preset_variables(args.preset)
    extra = f", overridden: {' '.join(f'{k}={v}' for k, v in overrides.items())}" if overrides else ""
    print(f"sweep: {len(cases)} cases, preset {args.preset} ({PRESETS[args.preset]['about']}{extra}), deck "
          f"{Path(deck).relative_to(ROOT)}, {args.np} ranks in {args.partitions} partition(s), out {args.out}",
          file=sys.stderr)
    t0 = time.time()
    try:
        res = run_cases(cases, nprocs=args.np, partitions=args.partitions, progress=not args.no_progress,
                        max_launches=args.max_launches, prune_restarts=not args.keep_restarts,
                        launcher=args.launcher)
    except SweepInterrupted as exc:
        print(f"sweep: interrupted ({exc}); rerun the same command to resume", file=sys.stderr)
        return 143
    elapsed = time.time() - t0
    print(f"sweep: {len(res['finished'])}/{len(cases)} cases finished, {len(res['failed'])} failed, "
          f"{res['launches']} launch(es), {elapsed:.1f} s", file=sys.stderr)
    if not args.no_aggregate:
        path, rows = aggregate(args.out)
        print(path)
    return 0 if len(res["finished"]) == len(cases) else 1


def cmd_aggregate(args):
    th = {}
    if args.dz_threshold is not None:
        th["dz_threshold"] = args.dz_threshold
    if args.psi6_threshold is not None:
        th["psi6_threshold"] = args.psi6_threshold
    path, rows = aggregate(args.out, args.csv, **th)
    print(path)
    return 0


def cmd_figures(args):
    written = figures(args.out, args.csv)
    for p in written:
        print(p)
    return 0


def cmd_muc(args):
    overrides = parse_set(args.set)
    results = []
    for alpha in args.alpha:
        res = muc_for_alpha(alpha, args.lo, args.hi, args.tol, args.preset, args.out, nprocs=args.np,
                            partitions=args.partitions, overrides=overrides, progress=not args.no_progress,
                            launcher=args.launcher)
        results.append(res)
        if res["status"] == "bracketed":
            print(f"alpha = {alpha}: mu_c = {res['mu_c']:.4g} in [{res['lo']:.4g}, {res['hi']:.4g}] "
                  f"(bracket width {res['uncertainty']:.3g}); evaluations {res['evaluations']}")
        else:
            print(f"alpha = {alpha}: {res['status']}; evaluations {res['evaluations']}")
    aggregate(args.out)
    try:
        from . import sweep_figures
        sweep_figures.plot_muc(Path(args.out))
    except Exception as exc:   # noqa: BLE001
        print(f"muc: plot failed: {exc}", file=sys.stderr)
    return 0


def markdown_table(rows, columns=("alpha", "mu", "class", "sigma_xy_star_over_E", "sigma_yy_star_over_E", "ratio",
                                   "gamma_star", "Zbar_start", "Zbar_end", "gamma_end", "dZ_per_column",
                                   "psi6_drop_per_column", "wall_time_s")):
    """results.csv rows as a markdown table (numbers to 4 significant digits)."""
    def cell(v):
        if v is None:
            return ""
        if isinstance(v, float):
            return format(v, ".4g")
        return str(v)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(r.get(c)) for c in columns) + " |" for r in rows]
    return "\n".join(lines)


def cmd_table(args):
    path = Path(args.out) / "results.csv"
    if not path.exists():
        aggregate(args.out)
    rows = read_results(path)
    cols = tuple(args.columns) if args.columns else None
    print(markdown_table(rows, cols) if cols else markdown_table(rows))
    return 0


def cmd_status(args):
    total = done = 0
    for cdir in case_dirs(args.out):
        total += 1
        state = "finished" if is_finished(cdir) else ("failed" if (cdir / "failed.json").exists() else "unfinished")
        done += state == "finished"
        print(f"{cdir.name:32s} {state}")
    print(f"{done}/{total} finished")
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis.sweep", description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)

    def common(p, with_run=True):
        p.add_argument("--out", default="runs/sweep", help="sweep directory (default %(default)s)")
        if with_run:
            p.add_argument("--preset", choices=sorted(PRESETS), default="reduced")
            p.add_argument("--np", type=int, default=2, help="MPI ranks in all (default %(default)s)")
            p.add_argument("--partitions", type=int, default=2,
                           help="LAMMPS partitions = cases run at once (default %(default)s)")
            p.add_argument("--set", action="append", metavar="VAR=VALUE",
                           help="override a deck variable for every case (repeatable)")
            p.add_argument("--no-progress", action="store_true")
            p.add_argument("--launcher", choices=("mpirun", "srun"), default=None,
                           help="MPI launcher (default $SWEEP_LAUNCHER or mpirun; srun inside SLURM jobs)")

    p = sub.add_parser("run", help="run (or resume) a grid of cases")
    common(p)
    p.add_argument("--alphas", type=float, nargs="+", default=None)
    p.add_argument("--mus", type=float, nargs="+", default=None)
    p.add_argument("--control", action="store_true", help="the control crystal (-var dislocation no)")
    p.add_argument("--max-launches", type=int, default=None)
    p.add_argument("--no-aggregate", action="store_true")
    p.add_argument("--keep-restarts", action="store_true",
                   help="keep the shear.<step>.restart files of finished cases (default: deleted, final.restart kept)")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("aggregate", help="write results.csv from the finished cases")
    common(p, with_run=False)
    p.add_argument("--csv", default=None, help="output file (default OUT/results.csv)")
    p.add_argument("--dz-threshold", type=float, default=None)
    p.add_argument("--psi6-threshold", type=float, default=None)
    p.set_defaults(func=cmd_aggregate)

    p = sub.add_parser("figures", help="Figs. 2b, 3a-b, 4a-c, mu_c(alpha) as PNG")
    common(p, with_run=False)
    p.add_argument("--csv", default=None)
    p.set_defaults(func=cmd_figures)

    p = sub.add_parser("muc", help="bracket mu_c(alpha) by bisection (one case per evaluation)")
    common(p)
    p.add_argument("--alpha", type=float, nargs="+", required=True)
    p.add_argument("--lo", type=float, default=0.0)
    p.add_argument("--hi", type=float, default=1.0)
    p.add_argument("--tol", type=float, default=0.05)
    p.set_defaults(func=cmd_muc)

    p = sub.add_parser("table", help="print results.csv as a markdown table")
    common(p, with_run=False)
    p.add_argument("--columns", nargs="+", default=None)
    p.set_defaults(func=cmd_table)

    p = sub.add_parser("status", help="list the cases of a sweep directory")
    common(p, with_run=False)
    p.set_defaults(func=cmd_status)

    args = ap.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
