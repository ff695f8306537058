"""Read LAMMPS logs and screen output: the statistics printed after every run, and the parameters a case's
deck ran with.

    runs(text) -> [RunStats]        one per "Loop time of ..." block, in order
    loop_time(path) -> (s, procs)   summed loop time of every run in a log file (None without the file)
    deck_parameters(path) -> dict   the case parameters echoed in a case's log.lammps   } only for cases from
    deck_yield_rule(path) -> dict   its 'Yield rule:' line as find_yield parameters    } before params.json

A run block (LAMMPS 29 Sep 2021, finish.cpp) starts with

    Loop time of T on P procs for S steps with N atoms
    ...
    X% CPU use with ...
    ...
    Section |  min time  |  avg time  |  max time  |%varavg| [%CPU |] %total
    Pair    | ...
    ...
    Neighbor list builds = B

RunStats.sections maps each timer section (Pair, Neigh, Comm, Output, Modify, Other, ...) to its columns:
'min', 'avg', 'max' (seconds over ranks), 'varavg', 'cpu' (only with `timer full`), 'total' (per cent);
None where LAMMPS leaves a column blank (min, max and varavg of Other).
"""
import re
from dataclasses import dataclass, field
from pathlib import Path

LOOP_RE = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.M)
SECTION_RE = re.compile(r"^(\w+)\s*\|(.*)$", re.M)


@dataclass
class RunStats:
    loop_s: float                # wall time of the run's loop [s]
    nprocs: int
    steps: int
    atoms: int
    cpu_use_pct: float = None    # "X% CPU use"
    neigh_builds: int = None
    sections: dict = field(default_factory=dict)


def _number(text):
    try:
        return float(text)
    except ValueError:
        return None


def _sections(block):
    out = {}
    for m in SECTION_RE.finditer(block):
        parts = [_number(c.strip()) for c in m[2].split("|")]
        if m[1] == "Section" or len(parts) < 5 or parts[1] is None:
            continue
        # the Other line leaves min, max and %varavg blank (None here)
        entry = dict(min=parts[0], avg=parts[1], max=parts[2], varavg=parts[3], total=parts[-1])
        if len(parts) >= 6:
            entry["cpu"] = parts[4]
        out[m[1]] = entry
    return out


def runs(text):
    """Statistics of every run in a LAMMPS log or screen text (RunStats list, in order)."""
    matches = list(LOOP_RE.finditer(text))
    out = []
    for k, m in enumerate(matches):
        block = text[m.start():matches[k + 1].start() if k + 1 < len(matches) else len(text)]
        cpu = re.search(r"^(\S+)% CPU use", block, re.M)
        nb = re.search(r"Neighbor list builds = (\d+)", block)
        out.append(RunStats(loop_s=float(m[1]), nprocs=int(m[2]), steps=int(m[3]), atoms=int(m[4]),
                            cpu_use_pct=float(cpu[1]) if cpu else None, neigh_builds=int(nb[1]) if nb else None,
                            sections=_sections(block)))
    return out


def read_runs(path):
    """runs() of a file."""
    return runs(Path(path).read_text(errors="replace"))


def loop_time(path):
    """(sum of the loop times of every run, procs of the last run) of a log file: a case's wall time in s
    over all its runs and attempts. None if the file does not exist."""
    path = Path(path)
    if not path.exists():
        return None
    stats = read_runs(path)
    return sum(r.loop_s for r in stats), (stats[-1].nprocs if stats else None)


RULE_LINE = re.compile(r"^Yield rule: yield_drop (\S+) yield_floor (\S+) yield_after (\S+)\s*$", re.M)
START_LINE = re.compile(r"^Yield search starts at strain (\S+) ", re.M)


def deck_yield_rule(path):
    """The yield rule a case's log.lammps records (its last 'Yield rule:' line, and 'Yield search starts at
    strain' with rate stepping) as find_yield parameters; {} without one. The fallback for case directories
    from before params.json (analysis.io.params.yield_rule)."""
    text = Path(path).read_text(errors="replace")
    found = RULE_LINE.findall(text)
    if not found:
        return {}
    drop, floor, after = (float(v) for v in found[-1])
    rule = {"drop_frac": drop, "abs_threshold": floor, "after": after}
    starts = START_LINE.findall(text)
    if starts:
        rule["start"] = float(starts[-1])
    return rule


def deck_parameters(path):
    """Parameters of the last run recorded in a case's log.lammps (the deck appends on a rerun): read from
    the echoed, fully substituted command lines (those without '$'). Returns a dict (missing keys absent).
    The fallback for case directories from before params.json (analysis.io.params.case_parameters)."""
    lines = Path(path).read_text(errors="replace").splitlines()
    full = [ln.strip() for ln in lines if "$" not in ln]
    starts = [i for i, ln in enumerate(full) if re.match(r"^fix\s+\S+\s+all\s+dislocation/lattice\s", ln)]
    if starts:
        full = full[starts[-1]:]
    p = {}
    run_cmds = []
    for ln in full:
        if m := re.match(r"^fix\s+\S+\s+all\s+dislocation/lattice\s+(\d+)\s+(\d+)\s+(\S+)\s+(\S+)\s+(\S+)(.*)$", ln):
            p.update(Nx=int(m[1]), Ny=int(m[2]), alpha=float(m[3]), d=float(m[4]), rho=float(m[5]))
            dm = re.search(r"\bdislocation\s+(yes|no)\b", m[6])
            p["dislocation"] = dm[1] if dm else "yes"
        elif m := re.match(r"^Fix dislocation/lattice created (\d+) atoms", ln):
            p["natoms"] = int(m[1])
        elif m := re.match(r"^pair_coeff\s+\*\s+\*\s+hertz/material\s+(\S+)\s+(\S+)\s+(\S+)\s+tangential\s+mindlin\s+"
                           r"\S+\s+\S+\s+(\S+)\s+damping\s+(\S+)", ln):
            p.update(E=float(m[1]), e_pair=float(m[2]), nu=float(m[3]), mu=float(m[4]), damping_model=m[5])
        elif m := re.match(r"^pair_coeff\s+\*\s+\*" + r"\s+([-+0-9.eE]+)" * 4 + r"$", ln):
            # pair granular/hmt: E e nu mu (its damping is Tsuji's)
            p.update(E=float(m[1]), e_pair=float(m[2]), nu=float(m[3]), mu=float(m[4]), damping_model="tsuji")
        elif (m := re.match(r"^variable\s+e_pair\s+equal\s+(\S+)$", ln)) and "e" not in p:
            p["e"] = float(m[1])   # first assignment: e_pair = e, before any restitution solve
        elif m := re.match(r"^variable\s+damping_restitution\s+equal\s+([01])$", ln):
            p["damping"] = "restitution" if m[1] == "1" else "paper"
        elif m := re.match(r"^timestep\s+(\S+)$", ln):
            p["dt"] = float(m[1])
        elif m := re.match(r"^neighbor\s+(\S+)\s+bin$", ln):
            p["skin"] = float(m[1])
        elif m := re.match(r"^Time series every (\d+) steps$", ln):
            p["out_every"] = int(m[1])
        elif (m := re.match(r"^thermo\s+(\d+)$", ln)) and "out_every" not in p:
            p["out_every"] = int(m[1])     # logs of decks older than the thermo_every variable
        elif m := re.match(r"^variable\s+vw\s+equal\s+(\S+?)\*(\S+)$", ln):
            p.update(rate=float(m[1]), H=float(m[2]))
        elif m := re.match(r"^variable\s+shear_steps\s+equal\s+ceil\(\((\S+?)/\S+\+0\.5\*\S+\)/\S+\)$", ln):
            p["strain"] = float(m[1])      # a shear with a velocity ramp
        elif m := re.match(r"^variable\s+(?:shear_steps\s+equal|shear_end\s+equal\s+\d+\+)\s*ceil\((\S+?)/\(", ln):
            p["strain"] = float(m[1])
        elif m := re.match(r"^variable\s+snap_every\s+equal\s+ceil\((\S+?)/\(", ln):
            p["snap_strain"] = float(m[1])
        elif (m := re.match(r"^Shear ramp: (\S+) s", ln)) and "shear_ramp" not in p:
            p["shear_ramp"] = float(m[1])
        elif (m := re.match(r"^Rate rule: (\S+) 1/s", ln)) and "rate_rule" not in p:
            p["rate_rule"] = float(m[1])   # inputs/in.fast.lmp's, printed after the case
        elif m := re.match(r"^run\s+(\d+)(\s+upto)?", ln):
            run_cmds.append((int(m[1]), bool(m[2])))
    # the deck's relaxation is 'run N'; its shear was 'run N' (older decks) and is 'run END upto' now
    plain = [n for n, upto in run_cmds if not upto]
    upto = [n for n, u in run_cmds if u]
    if plain:
        p["relax_steps"] = plain[0]
    if upto:
        p["shear_end_step"] = upto[-1]
    elif len(plain) >= 2:
        p["shear_steps"] = plain[1]
    return p
