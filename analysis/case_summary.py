"""Summarise one finished case directory into summary.json.

    /usr/bin/python3 -m analysis.case_summary runs/case [--drop-frac 0.05 ...] [-o other.json]

Refuses (exit 3, message on stderr) a directory without done.json: the deck writes done.json last, so a
missing one means the case is still running, was killed, or failed. summary.json is written atomically
(temporary file in the same directory, fsync, os.replace): a reader never sees a half-written file.

summary.json:
  case        the directory
  done        done.json as written by the deck (relax_steps, shear_steps, shear_start_step)
  parameters  values read back from log.lammps, each only when its fully substituted command line is
              found (Nx Ny alpha d rho dislocation E e nu mu damping dt skin out_every relax_steps
              shear_steps rate strain snap_strain H natoms); missing ones are left out, and
              'parameters_missing' lists them
  yield_rule  the yield-rule parameters used (analysis.yield_point)
  results     yield (gamma*, sigma*_xy/E, sigma*_yy/E, index, step, or null with the reason),
              end of relaxation (sigma/E of both walls, Zbar, ke, core position), end of shear
              (gamma, sigma/E, Zbar, ke), core in the last shear.dump frame
"""
import argparse
import json
import math
import os
import re
import sys
import tempfile
from pathlib import Path

import numpy as np

from .core import find_core
from .dump import last_frame
from .series import gamma_at_step, read_series, wall_mean
from .yield_point import yield_report, yield_rule_of_case

PARAMETERS = ("Nx", "Ny", "alpha", "d", "rho", "dislocation", "E", "e", "nu", "mu", "damping", "dt", "skin",
              "out_every", "relax_steps", "shear_steps", "rate", "strain", "snap_strain", "H", "natoms")


class IncompleteCase(RuntimeError):
    pass


def _num(text):
    v = float(text)
    return int(v) if re.fullmatch(r"[+-]?\d+", text) else v


def parse_log(path):
    """Parameters of the last run recorded in a case's log.lammps (the deck appends on a rerun): read from
    the echoed, fully substituted command lines (those without '$'). Returns a dict (missing keys absent)."""
    lines = Path(path).read_text(errors="replace").splitlines()
    full = [ln.strip() for ln in lines if "$" not in ln]
    starts = [i for i, ln in enumerate(full) if re.match(r"^fix\s+\S+\s+all\s+dislocation/lattice\s", ln)]
    if starts:
        full = full[starts[-1]:]
    p = {}
    runs = []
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
        elif m := re.match(r"^variable\s+(?:shear_steps\s+equal|shear_end\s+equal\s+\d+\+)\s*ceil\((\S+?)/\(", ln):
            p["strain"] = float(m[1])
        elif m := re.match(r"^variable\s+snap_every\s+equal\s+ceil\((\S+?)/\(", ln):
            p["snap_strain"] = float(m[1])
        elif m := re.match(r"^run\s+(\d+)(\s+upto)?", ln):
            runs.append((int(m[1]), bool(m[2])))
    # the deck's relaxation is 'run N'; its shear was 'run N' (older decks) and is 'run END upto' now
    plain = [n for n, upto in runs if not upto]
    upto = [n for n, u in runs if u]
    if plain:
        p["relax_steps"] = plain[0]
    if upto:
        p["shear_end_step"] = upto[-1]
    elif len(plain) >= 2:
        p["shear_steps"] = plain[1]
    return p


def _clean(obj):
    """JSON-safe: numpy scalars to Python, non-finite floats to None."""
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def _series_end(series):
    if series is None or not len(series):
        return None
    last = series[-1]
    sxy, syy = wall_mean(series[-1:])
    return {"step": int(last["step"]), "gamma": float(last["gamma"]), "sxy_top": float(last["sxy_top"]),
            "sxy_bot": float(last["sxy_bot"]), "syy_top": float(last["syy_top"]), "syy_bot": float(last["syy_bot"]),
            "sxy": float(sxy[0]), "syy": float(syy[0]), "Zbar": float(last["Zbar"]), "ke": float(last["ke"])}


def _core(path, series=None):
    if not Path(path).exists():
        return None
    frame = last_frame(path)
    if frame is None:
        return None
    core = find_core(frame)
    length = float(frame["box"][0, 1] - frame["box"][0, 0])
    out = {"timestep": frame["timestep"], "L": length, "found": core is not None}
    if series is not None:
        out["gamma"] = gamma_at_step(frame["timestep"], series)
    if core is not None:
        out.update(core.as_dict())
        out["x_over_L"] = (core.x - float(frame["box"][0, 0])) / length
    return out


def summarize(case_dir, **yield_params):
    """The summary dict of a complete case directory (raises IncompleteCase without done.json)."""
    case = Path(case_dir)
    done_path = case / "done.json"
    if not done_path.exists():
        raise IncompleteCase(f"{case}: case not complete: done.json missing (the deck writes it last; the run "
                             "is still going, was killed or failed)")
    done = json.loads(done_path.read_text())
    if done.get("status") != "complete":
        raise IncompleteCase(f"{case}: done.json status is {done.get('status')!r}, not 'complete'")
    params = parse_log(case / "log.lammps") if (case / "log.lammps").exists() else {}
    # done.json (written by the deck itself) is the authority on the step counts
    for key in ("relax_steps", "shear_start_step", "shear_end_step", "shear_steps"):
        if isinstance(done.get(key), (int, float)):
            params[key] = int(done[key])
    if "shear_steps" not in params and "shear_end_step" in params and "shear_start_step" in params:
        params["shear_steps"] = params["shear_end_step"] - params["shear_start_step"]
    relax = read_series(case / "relax.csv") if (case / "relax.csv").exists() else None
    shear = read_series(case / "shear.csv")
    # the deck's own yield rule (its 'Yield rule:' log line), unless parameters are given explicitly
    rule = dict(yield_rule_of_case(case))
    rule.update({k: v for k, v in yield_params.items() if v is not None})
    yrep = yield_report(case / "shear.csv", **rule)
    results = {
        "yield": yrep["yield"],
        "yield_reason": yrep["reason"],
        "relaxation_end": _series_end(relax),
        "core_relaxed": _core(case / "relaxed.dump"),
        "shear_end": _series_end(shear),
        "Zbar_end": float(shear["Zbar"][-1]) if len(shear) else None,
        "core_shear_last_frame": _core(case / "shear.dump", shear),
        "shear_samples": int(len(shear)),
    }
    return _clean({"case": str(case), "done": done, "parameters": params,
                   "parameters_missing": [k for k in PARAMETERS if k not in params],
                   "yield_rule": yrep["params"], "results": results})


def write_text_atomic(text, path):
    """Write text to path through a temporary file in the same directory, fsync and os.replace: a reader
    sees the old file or the whole new one, never a part."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=str(path.parent), prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_json_atomic(obj, path):
    write_text_atomic(json.dumps(obj, indent=2) + "\n", path)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis.case_summary",
                                 description="Write summary.json for a complete case directory.")
    ap.add_argument("case", help="case directory (with done.json)")
    ap.add_argument("-o", "--output", help="output file (default CASE/summary.json)")
    # the yield rule defaults to the deck's own (its 'Yield rule:' log line, else analysis.yield_point.DEFAULTS)
    ap.add_argument("--drop-frac", type=float, default=None)
    ap.add_argument("--noise-k", type=float, default=None)
    ap.add_argument("--abs-threshold", type=float, default=None)
    ap.add_argument("--min-drop-samples", type=int, default=None)
    args = ap.parse_args(argv)
    case = Path(args.case)
    if not case.is_dir():
        print(f"case_summary: {case} is not a directory", file=sys.stderr)
        return 2
    try:
        summary = summarize(case, drop_frac=args.drop_frac, noise_k=args.noise_k, abs_threshold=args.abs_threshold,
                            min_drop_samples=args.min_drop_samples)
    except IncompleteCase as exc:
        print(f"case_summary: refusing: {exc}", file=sys.stderr)
        return 3
    except (OSError, ValueError) as exc:
        print(f"case_summary: {case}: {exc}", file=sys.stderr)
        return 2
    out = Path(args.output) if args.output else case / "summary.json"
    write_json_atomic(summary, out)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
