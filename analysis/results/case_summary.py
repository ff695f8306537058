"""Summarise one finished case directory into summary.json.

    /usr/bin/python3 -m analysis summary runs/case [--drop-frac 0.05 ...] [-o other.json]

Refuses (exit 3, message on stderr) a directory without done.json: the deck writes done.json last, so a
missing one means the case is still running, was killed, or failed. summary.json is written atomically
(analysis.io.files): a reader never sees a half-written file.

summary.json:
  case        the directory
  analysis_digest  ANALYSIS_DIGEST: analysis.io.files.code_digest of the results layer and all it imports,
              as the process that wrote it loaded them (a sweep recomputes a summary whose digest
              differs; edits elsewhere, to the runner, the figures or the command line, leave it current)
  done        done.json as written by the deck (status, relax_steps, shear_steps, final_strain, inertial_number)
  parameters  the case's parameters (analysis.io.params.case_parameters: its params.json, or for a case from
              before params.json the echoed commands of its log.lammps): Nx Ny alpha d rho dislocation E e
              nu mu damping dt skin out_every relax_steps shear_steps rate strain snap_strain H natoms;
              missing ones are left out, and 'parameters_missing' lists them
  yield_rule  the yield-rule parameters used (analysis.measures.yield_point)
  results     yield: the first drop (gamma, sigma_xy/E, sigma_yy/E, index, step, or null with the reason),
              glide_peak (analysis.measures.yield_point.glide_peak: index, gamma, sxy, syy, or null where not resolved),
              end of relaxation (sigma/E of both walls, Zbar, ke, core position), end of shear
              (gamma, sigma/E, Zbar, ke), core in the last shear.dump frame
"""
import json
import re
from pathlib import Path

from ..io.dump import last_frame
from ..io.files import code_digest, json_safe
from ..io.params import case_parameters
from ..io.series import gamma_at_step, read_series, wall_mean
from ..measures.core import find_core
from ..measures.yield_point import yield_report, yield_rule_of_case
from ..run.cases import missing_data

# taken when the module is imported: the code this process runs (its forked workers inherit it), not sources
# edited while a long sweep runs, which would mark summaries its old code wrote as current
ANALYSIS_DIGEST = code_digest(__package__)

PARAMETERS = ("Nx", "Ny", "alpha", "d", "rho", "dislocation", "E", "e", "nu", "mu", "damping", "dt", "skin",
              "out_every", "relax_steps", "shear_steps", "rate", "strain", "snap_strain", "H", "natoms")


class IncompleteCase(RuntimeError):
    pass


# LAMMPS's note at the first run after read_restart when no fix took a restart file's per-atom data back
LOST_HISTORY = re.compile(r"^Unused restart file peratom fix info:\n(?:  fix style: .*\n)*?"
                          r"  fix style: NEIGH_HISTORY, fix ID: (\S+)", re.M)


def lost_history(log_text):
    """The ID of a restart file's contact history that a resumed run did not read back (None if none)."""
    m = LOST_HISTORY.search(log_text)
    return m[1] if m else None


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
    lost = lost_history((case / "log.lammps").read_text(errors="replace")) if (case / "log.lammps").exists() else None
    if lost:
        # stock pair granular of LAMMPS 2023+ names its history fix after its instance number in the process,
        # so a case resumed as another instance (another place in a sweep partition's list) starts its resumed
        # part without contact history: at mu > 0 that shear is not the case's
        raise IncompleteCase(f"{case}: a resumed run did not read its restart file's contact history back (fix "
                             f"{lost}, 'Unused restart file peratom fix info' in log.lammps): the shear after the "
                             "resume is not this case's; rerun it from scratch, or run it with -var pair "
                             "granular/hmt, which reads the file's history under any fix ID")
    lacking = missing_data(case)
    if lacking:
        raise IncompleteCase(f"{case}: done.json says complete, but {lacking}: rerun the case (a sweep does so "
                             "itself)")
    params = case_parameters(case)
    # done.json (written by the deck itself) is the authority on the step counts
    for key in ("relax_steps", "shear_steps"):
        if isinstance(done.get(key), (int, float)):
            params[key] = int(done[key])
    relax = read_series(case / "relax.csv") if (case / "relax.csv").exists() else None
    shear = read_series(case / "shear.csv")
    # the deck's own yield rule (params.json), unless parameters are given explicitly
    rule = dict(yield_rule_of_case(case))
    rule.update({k: v for k, v in yield_params.items() if v is not None})
    yrep = yield_report(case / "shear.csv", Nx=params.get("Nx"), Ny=params.get("Ny"), **rule)
    results = {
        "yield": yrep["yield"],
        "yield_reason": yrep["reason"],
        "glide_peak": yrep["glide_peak"],
        "relaxation_end": _series_end(relax),
        "core_relaxed": _core(case / "relaxed.dump"),
        "shear_end": _series_end(shear),
        "Zbar_end": float(shear["Zbar"][-1]) if len(shear) else None,
        "core_shear_last_frame": _core(case / "shear.dump", shear),
        "shear_samples": int(len(shear)),
    }
    return json_safe({"case": str(case), "analysis_digest": ANALYSIS_DIGEST, "done": done, "parameters": params,
                   "parameters_missing": [k for k in PARAMETERS if k not in params],
                   "yield_rule": yrep["params"], "results": results})
