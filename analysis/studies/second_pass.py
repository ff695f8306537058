"""The rate-stepped second pass of a two-pass preset (PRESETS[...]['second_pass'], docs/sweeps.md).

Pass 1 shears a case at the preset's fast rate with the classifier's window after the first drop: it gives
the class and the fast first-drop strain gamma_f, and writes a checkpoint (shear.<step>.restart) every
restart_every steps. A case whose class is a key of the spec's 'classes' then gets pass 2 in OUT/<name>/pass2,
with that class's slow rate (a number, or presets.DECK_RATE: the same case's rate in the one-pass 'paper'
preset) and kappa (a number, or one set by where pass 1's sigma_xy left its elastic line, kappa_of_case): resumed from pass 1's newest checkpoint before the rate-stepping turn, the wall at the
fast rate up to kappa*gamma_f and at the slow rate from there to its own first drop (inputs/include/approach.lmp).
The slow first drop and the fast class come together in one results.csv row (results.case_row).
"""
import json
from pathlib import Path

from ..io.params import case_parameters
from ..io.series import gamma_at_step, read_series, wall_mean
from ..measures.elastic_departure import departure_fraction
from ..run.cases import PASS2_DIR, is_finished, restart_readable, restart_step
from ..run.presets import DECK_RATE, fmt_num
from ..run.runner import map_in_processes, run_cases
from ..results.sweep import ensure_summary

# files of pass 1 a pass-2 directory starts with: the deck's resume reads shear_start.lmp; the summary and the
# classifier read the relaxation's series and snapshot
SEED_FILES = ("shear_start.lmp", "relax.csv", "relaxed.dump")
class SecondPassError(RuntimeError):
    """A finished pass 1 that a pass 2 cannot start from (the message says why and what to do)."""




def stepped_pass(fast_rate, gamma_fast, slow, kappa, restart_file, resume="relaxed", settle=0.0, post_yield="5e-4",
                 shear_stop="yield"):
    """Deck variables of a rate-stepped pass after a fast pass whose first drop came at strain gamma_fast:
    fast_rate up to kappa*gamma_fast, then `slow` until its own first drop (post_yield past it; with shear_stop
    'peak' until the glide peak after it has stood its window; capped 0.01 past gamma_fast), looked for from
    `settle` seconds after the turn on. resume 'relaxed': from the fast
    pass's relaxed crystal (restart_file = its relaxed.restart); 'yes': from a checkpoint of the fast shear
    itself, before the turn."""
    return dict(rate=fmt_num(slow), approach_rate=f"{float(fast_rate):.6g}", approach_settle=fmt_num(settle),
                approach_strain=f"{kappa * gamma_fast:.6g}", shear_stop=shear_stop, post_yield=str(post_yield),
                strain=f"{gamma_fast + 0.01:.6g}", resume=resume, restart_file=str(restart_file))


def turn_start_strain(approach_strain, approach_rate, rate, shear_ramp):
    """Strain at which the wall's turn from approach_rate to rate starts (inputs/include/approach.lmp)."""
    return approach_strain - 0.5 * (approach_rate + rate) * shear_ramp


def shear_ramp_of_case(case_dir):
    """The shear_ramp [s] a case ran with (analysis.io.params.case_parameters), or None."""
    return case_parameters(case_dir).get("shear_ramp")


def rate_rule_of_case(case_dir):
    """The rate [1/s] the fast deck's rule gives a case, as text (6 digits, as inputs/in.fast.lmp rounds it), or
    None for a case of another deck."""
    rule = case_parameters(case_dir).get("rate_rule")
    return None if rule is None else f"{rule:.6g}"


def kappa_of_case(series, per_class, gamma_fast):
    """The turn's kappa for a class entry of the spec: its 'kappa'; with a 'kappa_max', kappa_per_departure
    times the strain fraction at which pass 1's sigma_xy (series: its shear.csv) left its elastic line
    (analysis.measures.elastic_departure), clipped to [kappa, kappa_max], and kappa_max where it did not leave it
    before the first drop."""
    if "kappa_max" not in per_class:
        return per_class["kappa"]
    sxy, _ = wall_mean(series)
    f = departure_fraction(series["gamma"], sxy, gamma_fast)
    if f is None:
        return per_class["kappa_max"]
    return min(per_class["kappa_max"], max(per_class["kappa"], per_class["kappa_per_departure"] * f))


def checkpoint_before(case_dir, strain, series):
    """Newest readable shear.<step>.restart of a case whose step lies at or below `strain` (from the case's
    own series, its shear.csv), or None."""
    case_dir = Path(case_dir)
    for path in sorted(case_dir.glob("shear.*.restart"), key=restart_step, reverse=True):
        g = gamma_at_step(restart_step(path), series)
        if g is not None and g <= strain and restart_readable(path):
            return path
    return None


def second_pass_case(case):
    """The pass-2 case dict of a finished pass-1 case (make_case dict with a 'second_pass' spec), or None when
    its class or first drop calls for none. Pass 2 resumes pass 1's newest checkpoint before the turn; without
    one it shears pass 1's relaxed crystal, rate-stepped; a first drop too early for the start ramp and the
    turn (approach strain below (2 fast + slow) shear_ramp/2) is sheared at the slow rate throughout. An
    existing pass-2 directory keeps the variables it was started with (its checkpoint may be gone once it
    has finished)."""
    spec = case.get("second_pass")
    cdir = Path(case["dir"])
    if not spec or not is_finished(cdir):
        return None
    pdir = cdir / PASS2_DIR
    record = None
    try:
        record = json.loads((pdir / "case.json").read_text())
    except (OSError, ValueError):
        pass
    if record is None:
        summary = ensure_summary(cdir)
        y = summary["results"]["yield"]
        per_class = spec["classes"].get(summary["sweep"]["class"])
        if per_class is None or y is None:
            return None
        v = case["variables"]
        slow = per_class["rate"]
        if slow == DECK_RATE:
            slow = rate_rule_of_case(cdir)
            if slow is None:
                raise SecondPassError(f"{cdir}: no rate rule in params.json or log.lammps (a pass 2 at the deck's rate needs "
                                      "a pass 1 run by inputs/in.fast.lmp since 2026-12-21): delete that case "
                                      "directory to run it again, or give its pass 2 a number, --second-pass "
                                      f"{summary['sweep']['class']}=RATE:KAPPA")
        fast, slow = float(v["rate"]), float(slow)
        ramp = shear_ramp_of_case(cdir)
        if ramp is None:
            raise SecondPassError(f"{cdir}: no shear_ramp in params.json or log.lammps (a second pass needs the ramped shear)")
        series = read_series(cdir / "shear.csv")
        kappa = kappa_of_case(series, per_class, y["gamma"])
        stepped = stepped_pass(fast, y["gamma"], slow, kappa, cdir / "relaxed.restart", settle=spec["settle"],
                               post_yield=fmt_num(per_class.get("post_yield", spec["post_yield"])),
                               shear_stop=per_class.get("shear_stop", "yield"))
        approach = float(stepped["approach_strain"])
        if approach < 0.5 * (2.0 * fast + slow) * ramp:
            # too early a first drop for the start ramp and the turn: the whole shear at the slow rate
            stepped.update(approach_strain="0", approach_rate=stepped["rate"])
        else:
            ckpt = checkpoint_before(cdir, turn_start_strain(approach, fast, slow, ramp), series)
            if ckpt is not None:   # else: stepped from the relaxed crystal
                stepped.update(resume="yes", restart_file=str(ckpt))
        variables = dict(v, snap_strain="1", restart_every=str(spec["restart_every"]),
                         **{k: str(x) for k, x in spec.get("variables", {}).items()}, **stepped)
        record = {"name": case["name"] + "_" + PASS2_DIR, "preset": case["preset"], "deck": case["deck"],
                  "variables": variables}
    return dict(record, dir=str(pdir), seed_files=[str(cdir / f) for f in SEED_FILES])


def prune_checkpoints(case, keep=None):
    """Delete pass 1's checkpoints except `keep` (a path)."""
    for r in Path(case["dir"]).glob("shear.*.restart"):
        if keep is None or r.resolve() != Path(keep).resolve():
            r.unlink(missing_ok=True)


def run_two_pass(cases, work=None, **run_kw):
    """Run pass 1 of every case, then pass 2 of those whose spec and class call for it; prune pass 1's
    checkpoints as they stop being needed (unless prune_restarts=False). Returns run_cases' dict over both
    passes ('second' lists the pass-2 cases). Each finished case is summarised (ensure_summary) unless
    run_kw gives another `summarize`."""
    run_kw.setdefault("summarize", ensure_summary)
    res = run_cases(cases, **run_kw)
    prune = run_kw.get("prune_restarts", True)
    second = []
    firsts = [c for c in cases if c.get("second_pass")]
    for c, (p2, exc) in zip(firsts, map_in_processes(second_pass_case, firsts)):
        if exc is not None:
            raise exc
        if prune:
            prune_checkpoints(c, keep=p2["variables"]["restart_file"] if p2 else None)
        if p2 is not None:
            second.append(p2)
    if second:
        out_root = Path(cases[0]["dir"]).parent
        res2 = run_cases(second, work=work or out_root / ".sweep-pass2", **run_kw)
        for p2 in second:
            if prune and is_finished(p2["dir"]):
                prune_checkpoints({"dir": str(Path(p2["dir"]).parent)})
        res = {"finished": res["finished"], "failed": {**res["failed"], **res2["failed"]},
               "unfinished": res["unfinished"] + res2["unfinished"],
               "unsummarized": {**res["unsummarized"], **res2["unsummarized"]},
               "launches": res["launches"] + res2["launches"], "second": res2["finished"]}
    return res

