#!/usr/bin/python3
"""Benchmark: cost of one evaluation of compute dislocation/core on a configuration (e.g. paper size).

    /usr/bin/python3 benchmarks/core_cost.py --restart runs/CASE/final.restart [--steps 1000] [--copies 20]
        [--repeats 3]

Reads the restart and runs --steps MD steps on the frozen configuration (forces computed, nothing
integrated) with thermo every step printing c_coord ('coord') or c_coord and the sum of c_coreK[3] of
--copies instances of the compute ('coord+core'; that variable's evaluation counts in the cost; coord/mean's
per-atom counts are computed once per step and shared, as in the deck). The copies amplify the signal: on a shared machine the process CPU time of one run varies
by a few per cent, more than one evaluation per step costs. Cost per evaluation = (CPU of 'coord+core' - CPU
of 'coord') / (copies * steps), from paired runs (variants alternate); the median and the range over the
repeats are printed as JSON, with the CPU time of an MD step of the frozen configuration.
"""
import argparse
import json
import resource
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis.run.lammps_run import run_script  # noqa: E402

SCRIPT = """plugin load ${{plugin}}
read_restart {restart}
reset_timestep 0
comm_modify vel yes
variable E index 1.0e6
variable e index 0.6
variable nu index 0.45
variable mu index 0.1
variable d index 1.0e-3
variable damping index paper
variable dt index 8.9e-6
variable skin index 1.0e-4
include {model}
compute coord bulk coord/mean
{computes}
thermo_style custom {columns}
thermo_modify format float %.10g
thermo {every}
run {steps}
"""


def run_variant(restart, steps, copies, every=1):
    root = Path(__file__).resolve().parent.parent
    computes = "\n".join(f"compute core{k} bulk dislocation/core coord bottom top" for k in range(copies))
    # one thermo column for all copies (a sum), so that printing does not grow with the copies
    if copies:
        computes += "\nvariable cores equal " + "+".join(f"c_core{k}[3]" for k in range(copies))
    columns = "step c_coord" + (" v_cores" if copies else "")
    text = SCRIPT.format(restart=Path(restart).resolve(), model=root / "inputs" / "include" / "model.lmp",
                         computes=computes, columns=columns, every=every, steps=steps)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory() as tmp:
        run_script(text, tmp, timeout=3600)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--restart", required=True)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--copies", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    per_eval, coord, setup = [], [], []
    for _ in range(args.repeats):
        base = run_variant(args.restart, args.steps, 0)
        core = run_variant(args.restart, args.steps, args.copies)
        zero = run_variant(args.restart, 0, 0)
        coord.append(base)
        setup.append(zero)
        per_eval.append((core - base) / (args.copies * args.steps) * 1e3)
        print(json.dumps({"cpu_coord_s": base, "cpu_coord+core_s": core, "cpu_setup_s": zero,
                          "core_ms_per_eval": per_eval[-1]}), file=sys.stderr, flush=True)
    step_ms = [(c - z) / args.steps * 1e3 for c, z in zip(coord, setup)]
    print(json.dumps({"restart": str(args.restart), "steps": args.steps, "copies": args.copies,
                      "repeats": args.repeats,
                      "core_ms_per_eval_median": statistics.median(per_eval),
                      "core_ms_per_eval_range": [min(per_eval), max(per_eval)],
                      "md_step_with_coord_ms_median": statistics.median(step_ms)}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
