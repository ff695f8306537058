"""A case's parameters as its deck resolved them: params.json (inputs/include/params.lmp writes it once the
checks have passed; docs/output-files.md lists its keys), read back. The one way the analysis learns a case's
parameters; a case directory from before params.json (0.5.0 and older) is read through one fallback, the
echoed commands of its log.lammps (analysis.io.lammps_log).

    read_params(case_dir)       params.json as written, or None where the case has none
    case_parameters(case_dir)   {Nx, Ny, alpha, d, rho, dislocation, natoms, E, e, e_pair, nu, mu, damping,
                                 damping_model, dt, skin, out_every, rate, H, strain, snap_strain, relax_steps,
                                 shear_ramp, rate_rule} (summary.json's "parameters"; keys the source lacks are
                                 absent; rate_rule only from inputs/in.fast.lmp)
    yield_rule(case_dir)        the deck's yield rule as find_yield parameters {drop_frac, abs_threshold, after
                                 [, start]}, {} where the source has none
"""
from pathlib import Path

from .files import read_json
from .lammps_log import deck_parameters, deck_yield_rule

PARAMS = "params.json"
INTS = ("Nx", "Ny", "out_every", "relax_steps")
FLOATS = ("alpha", "d", "rho", "e", "dt", "skin", "rate", "strain", "snap_strain", "shear_ramp")
STRINGS = ("dislocation", "damping")


def read_params(case_dir):
    """params.json of a case directory as a dict, or None where it is missing or unreadable."""
    p = read_json(Path(case_dir) / PARAMS)
    return p if isinstance(p, dict) and isinstance(p.get("variables"), dict) else None


def case_parameters(case_dir):
    """The case's parameters (module docstring), from params.json, else from log.lammps; {} without either."""
    case_dir = Path(case_dir)
    p = read_params(case_dir)
    if p is None:
        log = case_dir / "log.lammps"
        return deck_parameters(log) if log.exists() else {}
    v, derived, pair = p["variables"], p.get("derived", {}), p.get("pair", {})
    out = {k: int(float(v[k])) for k in INTS if k in v}
    out.update({k: float(v[k]) for k in FLOATS if k in v})
    out.update({k: v[k] for k in STRINGS if k in v})
    out.update({k: pair[k] for k in ("E", "e_pair", "nu", "mu") if k in pair})
    if "damping" in pair:
        out["damping_model"] = pair["damping"]
    out.update({k: derived[k] for k in ("natoms", "H", "rate_rule") if derived.get(k) is not None})
    return out


def yield_rule(case_dir):
    """The deck's yield rule of a case as find_yield parameters: drop_frac (yield_drop), abs_threshold
    (yield_floor), after (yield_after Peierls periods, as a strain), and start (where rate stepping starts the
    search) where the shear was rate-stepped; {} for a case whose source records none."""
    case_dir = Path(case_dir)
    p = read_params(case_dir)
    if p is None:
        log = case_dir / "log.lammps"
        return deck_yield_rule(log) if log.exists() else {}
    v, derived = p["variables"], p.get("derived", {})
    rule = {"drop_frac": float(v["yield_drop"]), "abs_threshold": float(v["yield_floor"]),
            "after": float(derived["yield_after_strain"])}
    if float(v.get("approach_strain", 0.0)) > 0.0:
        rule["start"] = float(derived["yield_search_start"])
    return rule
