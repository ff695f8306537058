"""One launch of a sweep: the order of its cases (longest_first), the uloop driver and per-case include files
(write_driver), the partition layout, and the launcher's command line (launch_command)."""
import os
import re
import shlex
from pathlib import Path

from ..io.files import write_text_atomic
from .decks import deck_path, materialize
from .lammps_run import lmp_binary, mpi_prefix

INDEX_RE = re.compile(r"^\s*variable\s+(\w+)\s+index\b", re.M)


def deck_index_variables(inputs):
    """Names of every index variable the decks of inputs (a copy of inputs/) define."""
    names = set()
    for f in sorted(Path(inputs).rglob("*.lmp")):
        names.update(INDEX_RE.findall(f.read_text()))
    return names


def shear_cost_bound(variables):
    """The most a case's shear can cost, up to a factor common to a grid: particles (Nx (Ny + 1)) times the
    shear's steps to its strain cap (a rate-stepped pass: its approach at approach_rate, the rest at rate),
    in units of the timestep. None where a variable is not a number or not set (a rate from the deck's rule)."""
    try:
        nx, ny = float(variables["Nx"]), float(variables["Ny"])
        cap, rate = float(variables["strain"]), float(variables["rate"])
        approach = min(float(variables.get("approach_strain", 0.0)), cap)
        fast = float(variables.get("approach_rate", rate))
    except (KeyError, TypeError, ValueError):
        return None
    if min(nx, ny + 1, rate, fast) <= 0:
        return None
    return nx * (ny + 1) * (approach / fast + (cap - approach) / rate)


def longest_first(cases):
    """The cases in the order a launch hands them to its partitions: the dearest shear_cost_bound first, so
    that no partition is left with a long case while the others have run out (the uloop driver gives each
    partition the next case when it is free); ties and every case where one has no bound keep their order."""
    bounds = [shear_cost_bound(c.get("variables", {})) for c in cases]
    if any(b is None for b in bounds):
        return list(cases)
    return [c for _, c in sorted(zip(bounds, cases), key=lambda bc: -bc[0])]


def _lmp_value(v):
    v = str(v)
    if not v or re.search(r"\s|[\"'#$&]", v):
        raise ValueError(f"deck variable value {v!r} cannot be passed through a driver file")
    return v


def write_driver(work, launches, inputs=None):
    """driver.lmp + case_<k>.lmp in work for launches = [(case, variables)]; returns the driver path.
    Each case runs with on_error next unless its variables say otherwise (inputs/in.dislocation.lmp).
    The cases' decks are read from inputs, a copy of inputs/ (analysis.run.decks; default: the copy of the
    decks this process took), through the link work/inputs."""
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    for old in work.glob("case_*.lmp"):
        old.unlink()
    inputs = Path(inputs or materialize(work)).resolve()
    names = deck_index_variables(inputs) | {k for _, v in launches for k in v}
    names.discard("sweep_case")
    for k, (case, variables) in enumerate(launches, start=1):
        # a rejected deck variable ends the case, not the partition: the deck returns here (a `quit` inside one
        # partition would leave mpirun hanging in MPI_Finalize), and the runner finds the ERROR line
        variables = dict(variables)
        variables.setdefault("on_error", "next")
        lines = [f"# case {k}: {case['name']} (written by analysis sweep)",
                 f'print "SWEEP_CASE_BEGIN {case["name"]}"']
        lines += [f"variable {n} delete" for n in sorted(names | {"newton_step"})]
        lines += [f"variable {n} index {_lmp_value(v)}" for n, v in sorted(variables.items())]
        lines += [f"include {deck_path(case['deck'])}", f'print "SWEEP_CASE_END {case["name"]}"']
        write_text_atomic("\n".join(lines) + "\n", work / f"case_{k}.lmp")
    driver = work / "driver.lmp"
    write_text_atomic(
        "# analysis sweep driver: each partition takes the next case number from the uloop variable\n"
        f"variable sweep_case uloop {len(launches)}\n"
        "label sweep_loop\n"
        "include case_${sweep_case}.lmp\n"
        "clear\n"
        "next sweep_case\n"
        "jump SELF sweep_loop\n", driver)
    # the decks' relative includes resolve through this link, to the copy this launch runs (never inputs/
    # itself, whose edits would reach the cases still to come)
    link = work / "inputs"
    if link.is_symlink() and Path(os.readlink(link)) != inputs:
        link.unlink()
    if not link.is_symlink():
        link.symlink_to(inputs)
    return driver


def layout(nprocs, partitions, ncases):
    """(K partitions, M ranks each) of a launch: M = nprocs / partitions always, so a case runs on the same
    number of ranks in every launch (a case resumed in a launch with fewer cases left would otherwise get more
    ranks, and its trajectory would part from the uninterrupted one in the last bits); K = min(partitions,
    ncases), since uloop needs a case per partition. The launch then uses K*M of the nprocs ranks."""
    if nprocs < 1 or partitions < 1:
        raise ValueError("--np and --partitions must be >= 1")
    if nprocs % partitions:
        raise ValueError(f"--np {nprocs} is not a multiple of --partitions {partitions}")
    return min(partitions, ncases), nprocs // partitions


def launch_command(driver, nprocs, k, m, launcher=None):
    """The command line of one launch (run in driver's directory):
    mpirun -np P lmp -partition KxM -in driver.lmp (launcher 'mpirun', the default; MPIEXEC and
    MPIEXEC_EXTRA_FLAGS as analysis.run.lammps_run) or srun -n P lmp ... (launcher 'srun', inside a SLURM
    allocation; extra flags from SWEEP_SRUN_FLAGS, e.g. '--mpi=pmix')."""
    launcher = launcher or os.environ.get("SWEEP_LAUNCHER", "mpirun")
    if launcher == "srun":
        prefix = ["srun", *shlex.split(os.environ.get("SWEEP_SRUN_FLAGS", "")), "-n", str(nprocs)]
    elif launcher == "mpirun":
        # one rank still goes through mpirun: -partition needs an MPI launch to be uniform
        prefix = mpi_prefix(nprocs, always=True)
    else:
        raise ValueError(f"launcher {launcher!r}: mpirun or srun")
    return [*prefix, lmp_binary(), "-partition", f"{k}x{m}", "-in", Path(driver).name, "-nocite",
            "-log", "log.universe", "-plog", "log.partition", "-pscreen", "screen.partition"]
