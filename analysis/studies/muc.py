"""mu_c(alpha): bracketing the glide -> breakage transition in mu by bisection (find_muc), on real cases
(muc_for_alpha: each evaluation is a case run through analysis.run.runner)."""
from pathlib import Path

from ..io.files import write_json_atomic
from ..measures.classify import CLASS_BREAK
from ..run.cases import is_finished
from ..run.presets import fmt_num, make_case
from ..results.sweep import ensure_summary
from .second_pass import run_two_pass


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
    """find_muc with real cases (run through run_two_pass, finished ones reused) at one alpha."""
    def evaluate(mus):
        cases = [make_case(out, alpha, m, preset, overrides) for m in mus]
        run_two_pass(cases, nprocs=nprocs, partitions=partitions, progress=progress, launcher=launcher)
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
