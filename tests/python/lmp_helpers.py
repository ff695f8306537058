"""Shared helpers for the plugin's pytest files: inline-script headers, dump and thermo parsing, error runs.

Imported by the test files (conftest.py puts this directory and the repository root on sys.path). LAMMPS is
run through analysis.run.lammps_run, which reads LMP_BINARY, DISLOCATION_PLUGIN, MPIEXEC from the environment (set
by CTest) or falls back to the bootstrap's locations.
"""
import csv
import math
import os
import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]

from analysis.run.lammps_run import run_case, run_lammps, run_script  # noqa: E402,F401

INCLUDE = ROOT / "inputs" / "include"


def deck_defaults():
    """The index variables' defaults of the fast deck: its own first, then those of the main deck it includes
    (LAMMPS keeps the first definition of an index variable)."""
    out = {}
    for deck in ("in.fast.lmp", "in.dislocation.lmp"):
        for name, value in re.findall(r"^variable\s+(\w+)\s+index\s+(\S+)", (ROOT / "inputs" / deck).read_text(), re.M):
            out.setdefault(name, value)
    return out


def box_script(nx, ny, alpha, d, boundary="p f p", atom_style="sphere", dimension=2, ntypes=3,
               xlo="0.0", ylo="0.0", width_factor=1.0, height_factor=1.0):
    """Commands up to create_box for an Nx x Ny lattice: L = Nx*alpha*d, H = sqrt(3)*(Ny+1)*alpha*d/2."""
    return f"""plugin load ${{plugin}}
units si
dimension {dimension}
atom_style {atom_style}
boundary {boundary}
comm_modify vel yes
newton on
variable L equal {width_factor}*{nx}*{alpha}*{d}
variable H equal {height_factor}*sqrt(3.0)*({ny}+1)*{alpha}*{d}/2.0
variable xlo equal {xlo}
variable ylo equal {ylo}
region box block ${{xlo}} $(v_xlo+v_L:%.17g) ${{ylo}} $(v_ylo+v_H:%.17g) -{d} {d}
create_box {ntypes} box
"""


def lattice_script(nx, ny, alpha=0.93, d=1.0e-3, rho=1000.0, fix_args="", fix_id="lattice", **box_kw):
    """Box plus `fix lattice all dislocation/lattice ...` and the deck's three groups."""
    fix = f"fix {fix_id} all dislocation/lattice {nx} {ny} {alpha} {d} {rho} {fix_args}"
    return box_script(nx, ny, alpha, d, **box_kw) + fix + """
group bulk type 1
group bottom type 2
group top type 3
"""


def model_script(mu=0.1, E=1.0e6, nu=0.45, e=0.6, d=1.0e-3, dt=8.9e-6, skin=1.0e-4):
    """The deck's contact model (inputs/include/model.lmp) with its variables defined first."""
    return f"""variable E index {E}
variable e index {e}
variable nu index {nu}
variable mu index {mu}
variable d index {d}
variable damping index paper
variable dt index {dt}
variable skin index {skin}
include {INCLUDE / 'model.lmp'}
"""


def read_dump(path):
    """Parse a one-or-more-snapshot LAMMPS custom dump. Returns a list of dicts:
    {'step', 'natoms', 'box' (3x2 array), 'columns' (names), 'data' (dict name -> float array), 'lines'}."""
    text = Path(path).read_text().splitlines()
    snaps = []
    i = 0
    while i < len(text):
        assert text[i].startswith("ITEM: TIMESTEP"), text[i]
        step = int(text[i + 1])
        natoms = int(text[i + 3])
        box = np.array([[float(v) for v in text[i + 5 + k].split()[:2]] for k in range(3)])
        columns = text[i + 8].split()[2:]
        lines = text[i + 9:i + 9 + natoms]
        values = np.array([[float(v) for v in line.split()] for line in lines]).reshape(natoms, len(columns))
        snaps.append({"step": step, "natoms": natoms, "box": box, "columns": columns,
                      "data": {name: values[:, k] for k, name in enumerate(columns)}, "lines": lines})
        i += 9 + natoms
    return snaps


def thermo_rows(output):
    """All thermo rows of a LAMMPS screen output: list of dicts keyed by the header's column names."""
    rows = []
    header = None
    for line in output.splitlines():
        words = line.split()
        if words and words[0] == "Step":
            header = words
            continue
        if header is None:
            continue
        if line.startswith("Loop time"):
            header = None
            continue
        if len(words) == len(header):
            try:
                rows.append(dict(zip(header, (float(w) for w in words))))
            except ValueError:
                pass
    return rows


def empty_box_script(boundary, dimension, groups):
    """An empty unit box with one atom type per group ({name: type}), the plugin loaded and the groups
    defined: the start of a script whose next command must refuse the box."""
    lines = ["units si", f"dimension {dimension}", "atom_style sphere", f"boundary {boundary}",
             "region box block 0 1 0 1 -0.1 0.1", f"create_box {len(groups)} box", "plugin load ${plugin}"]
    lines += [f"group {name} type {t}" for name, t in groups.items()]
    return "\n".join(lines) + "\n"


def expect_error(script, workdir, substrings, nprocs=1):
    """Run a script that must fail with a LAMMPS ERROR (exit status 1, not a signal) whose text
    contains every given substring. Returns the output."""
    proc = run_script(script, workdir, nprocs=nprocs, check=False, timeout=120)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1, f"exit status {proc.returncode} (expected 1):\n{out[-2000:]}"
    assert "ERROR" in out, out[-2000:]
    for s in substrings:
        assert s in out, f"missing {s!r} in:\n{out[-2000:]}"
    return out


def lattice_sites(nx, ny, alpha, d, dislocation=True, xlo=0.0, ylo=0.0):
    """Independent reference for the lattice (header of fix_dislocation_lattice.cpp): per tag 1..N,
    (crystal, row, column, x, y), tags row-major from the bottom row."""
    a = alpha * d
    h = math.sqrt(3.0) / 2.0 * a
    s = nx / (nx + 1) if dislocation else 1.0
    sites = []
    for r in range(ny):
        upper = r >= ny // 2
        for c in range(nx + (1 if (upper and dislocation) else 0)):
            u = c + 0.25 + 0.5 * (r % 2)
            if upper:
                sites.append((1, r, c, xlo + u * a * s, ylo + ny * h - (ny - 1 - r) * h * s))
            else:
                sites.append((0, r, c, xlo + u * a, ylo + (r + 1) * h))
    return np.array(sites, dtype=float)


# results.csv columns that depend on the run rather than the physics
DEPENDS_ON_RUN = {"wall_time_s"}


def results_rows(path):
    """A sweep's results.csv as {case: {column: text}}, without the columns that depend on the run: two sweeps of
    the same cases, interrupted or not, must give equal ones."""
    with open(path, newline="") as fh:
        return {r["case"]: {k: v for k, v in r.items() if k not in DEPENDS_ON_RUN} for r in csv.DictReader(fh)}


def processes_naming(text):
    """pids of the processes (other than this one) whose command line contains text, e.g. a sweep's --out."""
    found = []
    for d in Path("/proc").iterdir():
        try:
            if d.name.isdigit() and int(d.name) != os.getpid() and text.encode() in (d / "cmdline").read_bytes():
                found.append(int(d.name))
        except OSError:
            continue
    return found
