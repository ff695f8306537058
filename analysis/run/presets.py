"""Sweep presets and cases: the named parameter sets (PRESETS), the canonical case names, and the case dicts
of a grid ({'name', 'dir', 'deck', 'preset', 'variables'}) that the sweep passes around (analysis.run, analysis.results, analysis.studies)."""
from pathlib import Path

from ..io.files import ROOT
from ..measures.classify import REFERENCE_STRAIN

DECK_MAIN = ROOT / "inputs" / "in.dislocation.lmp"
DECK_FAST = ROOT / "inputs" / "in.fast.lmp"
INCLUDE_DIR = ROOT / "inputs" / "include"

DEFAULT_ALPHAS = (0.91, 0.93, 0.95, 0.97, 0.99)
# mu grid: the constant (Peierls) regime sits where mu*sigma_yy is below the mu = 0 yield stress, i.e. at
# mu <~ 1e-3 (sigma*_xy/E ~ 1e-5 at mu = 0, sigma_yy/E ~ 1e-2): log-spaced points 1e-4 ... 3e-2 resolve
# that plateau and its crossover; 0.05 ... 0.3 resolve the linear regime and the glide-breakage transition
# (mu_c ~ 0.1-0.3 in the paper's Fig. 2); 0.5 and 1 the breakage side; 0.15 is one of Fig. 3's values.
DEFAULT_MUS = (0.0, 1e-4, 1e-3, 3e-3, 0.01, 0.03, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0)
# The 'paper' preset's rates below mu = 0.03 [1/s] (docs/reproduction.md, "Rate convergence"): the paper's own
# 1e-3 where no faster rate stays within 2 % of it (mu = 0 and 1e-3; 3e-3 untested, kept there), 3e-3 at
# mu = 0.01 (within 0.2 % of 1e-3 at every alpha)
SMALL_MU_RATE = 1e-3
CROSSOVER_RATE = 3e-3
# the 'paper' preset's strain caps there: 3.3x the latest first drop at mu <= 3e-3 (0.0018), and at mu = 0.01
# (0.0055); (mu_max, rate, cap) per regime
SMALL_MU_REGIMES = ((3e-3, SMALL_MU_RATE, 0.006), (0.01, CROSSOVER_RATE, 0.02))
# post_yield there: 4 Peierls periods (1.26e-4 each at the paper's size)
SMALL_MU_POST_YIELD = 5e-4
# mu >= 0.03 shears to the classifier's reference strain (the paper's gamma ~ 0.13): a window of 0.03 after the
# first drop gave another class on 2 of the 75 paper-size grid and bisection cases, 0.05 on 1
# (analysis.studies.window, docs/reproduction.md); the small-mu regimes' short shears give the reference class
# on all 25 grid cases there (no defect made in any frame up to 0.13)
CLASS_SHEAR = dict(shear_stop="strain", strain=REFERENCE_STRAIN)
# the 'paper-stepped' preset at mu >= 0.03 (docs/notebook/2026-12-accuracy-vs-cost.md 5.12): pass 1 at 5x the fast
# deck's rate (class and fast first drop), a glide case's pass 2 rate-stepped to 0.02/s from kappa times the fast
# first-drop strain (the slow first drops came at >= 0.79 of the fast one in the rate ladder, section 5.7)
STEPPED_FAST_RATE = 0.353
STEPPED_SLOW_RATE = 0.02
STEPPED_KAPPA = 0.7
# a breakage case's pass 2: at 0.353/s its first drop is often not the early slip that ends the elastic rise at
# slower rates (up to +82 % in sigma*_xy), and that slip came at 0.41-1.06 of the fast first-drop strain, so
# pass 2 turns at 0.3 of it to the fast deck's own rate (the 'paper' preset's, 0.066-0.072/s): 5 % off that
# rate moved two first drops by -12 % and +50 % (docs/notebook/2026-12-accuracy-vs-cost.md 5.18). DECK_RATE as a
# pass-2 rate means that rate: the fast deck's rule for the case, its 'Rate rule:' log line (inputs/in.fast.lmp).
STEPPED_BREAKAGE_RATE = DECK_RATE = "deck"
STEPPED_BREAKAGE_KAPPA = 0.3
# ... or later where pass 1 shows no early slip: an early slip bends pass 1's sigma_xy from about its strain on
# (analysis.measures.elastic_departure). On the 20 grid cases where pass 1 bent, the slow first drop came at 1.01-3.5x
# the fraction where the bend began; on the 5 where it did not, at 0.91-1.00 of gamma_f. So pass 2 turns at
# 0.8 of that fraction, at least at 0.3, and at 0.8 where pass 1 does not bend: 56 % fewer steps at the
# slow rate on the grid, and the `paper` sigma* to 0.46 % on the five breakage cases of its mu_c bisection
# (docs/notebook/2026-12-accuracy-vs-cost.md 5.19)
STEPPED_BREAKAGE_KAPPA_MAX = 0.8
STEPPED_BREAKAGE_KAPPA_PER_DEPARTURE = 0.8
# the second pass looks for its first drop from this long [s] after the turn on: the turn sets the crystal
# ringing, and at mu = 0.03 that ringing alone exceeded the rule's 0.2 % drop
# (docs/notebook/2026-12-accuracy-vs-cost.md 5.12)
STEPPED_SETTLE = 0.02
# series rows per Peierls period in pass 1: 5 at 0.353/s is a row every 8 steps, as the fast deck's 25 at
# 0.0706/s (25 would be a row, and every observable, every 2 steps: the shear's step 1.7x dearer); pass 2
# samples 25 again, for the slow first drop's precursor slips
STEPPED_FAST_SAMPLES = 5
# the fast deck's own sampling (inputs/in.fast.lmp's peierls_samples default), which pass 2 and the small-mu
# regimes go back to
FAST_DECK_SAMPLES = 25
# pass 2 stops this much strain after its first drop: pass 1 gives the class, and the yield rule is causal
# (the analysis finds the same first drop in a series that ends at the deck's detection, docs/notebook/
# 2026-12-accuracy-vs-cost.md §5.14); about 10 series rows at 0.02/s
STEPPED_POST_YIELD = 5e-5
# ... but a glide case's pass 2 runs on to resolve its headline event, the glide peak (analysis.measures.yield_point.glide_peak:
# a maximum that stands for 10 Peierls periods, 1.3e-3 of strain at the paper's size), and stops where it has
# (shear_stop peak, fix yield/peak: the series up to there gives the same glide peak by construction,
# tests/python/decks/test_peak_stop_rule.py): it came up to 7.7e-3 after the first drop on the 19 glide cases
# at mu >= 0.03 (docs/reproduction.md, "The yield point"); against going on 0.01 past the first drop, the stop
# saves 47 % of the glide passes' steps after the turn on the grid (docs/notebook/2026-12-22-grid-levers.md);
# the pass is still capped 0.01 past the fast first drop (second_pass.stepped_pass)
STEPPED_GLIDE_STOP = "peak"
# the relaxation's kinetic-energy bound: 10x the deck's 1e-7, 18-43 % fewer relaxation steps, sigma*_xy within
# 0.16 % (glide) and 0.35 % (breakage) of the 1e-7 preset's on nine cases; 1e-5 put alpha 0.95, mu 0.05 at
# +1.47 % (docs/notebook/2026-12-accuracy-vs-cost.md 5.12, 5.14)
STEPPED_RELAX_TOL_KE = 1e-6
# its small-mu regimes keep the deck's own bound (inputs/in.dislocation.lmp), not validated at 1e-6 there
DECK_RELAX_TOL_KE = 1e-7
# ... and stop STEPPED_POST_YIELD after the first drop (nothing reads the rows after it: the class there is
# glide with a margin of 10x on the classifier's thresholds), and where none comes at 1.7x the latest first
# drop of the regime on the grid: 0.0018 at mu <= 1e-3 (0.00105; 14 Peierls periods, so the classifier's window
# of 10 reads the glide of a core below the floor) and 0.003 at mu = 3e-3 (0.0018; 24 periods): the same
# sigma*, gamma* and class as 'paper' by construction, the series a prefix of its (docs/notebook/
# 2026-12-accuracy-vs-cost.md 5.20, docs/notebook/2026-12-22-grid-levers.md). At mu = 3e-3 the rate is
# CROSSOVER_RATE: the first drop +0.26 ... +0.59 % above 1e-3/s on the grid's five alphas (the notebook page).
STEPPED_NO_YIELD_CAPS = (0.0018, 0.003)
STEPPED_SMALL_MU_REGIMES = ((1e-3, SMALL_MU_RATE, STEPPED_NO_YIELD_CAPS[0]),
                            (3e-3, CROSSOVER_RATE, STEPPED_NO_YIELD_CAPS[1])) + SMALL_MU_REGIMES[1:]
# a drag on the bulk (relax_damp, 1/s) from relax_damp_from steps into the relaxation on: the core has formed
# by then (within 1000 steps at alpha 0.93, mu 0.1) and what is left is the walls' breathing mode, which the
# drag removes; the rule then ends the relaxation at the deck's relax_min (10000) instead of 12 000-69 000
# steps later. sigma*_xy is that of the undamped relaxation to 0.21 % on nine cases, a drag twice as strong
# gives the same to 0.06 %, and where the undamped rule's ringing moved the first drop (1.7-11 %) the drag
# gives a 300 000-step relaxation's to 0.05-2.3 % (docs/notebook/2026-12-accuracy-vs-cost.md 5.17). From step 0 on it
# reached another state (5.5).
STEPPED_RELAX_DAMP = 250.0
STEPPED_RELAX_DAMP_FROM = 5000


# ---- presets ------------------------------------------------------------------------------------------

def small_mu_regimes(table, post_yield, **variables):
    """A preset's 'regimes' from a (mu_max, rate, cap) table: per regime its rate and strain cap, post_yield
    past the first drop, snapshots at the ends only, rare checkpoints, and the given variables."""
    return tuple((mu_max, dict(rate=rate, shear_stop="yield", post_yield=post_yield, strain=cap, snap_strain=1,
                               restart_every=100000, **variables))
                 for mu_max, rate, cap in table)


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
        study=dict(control_alphas=(0.93,), control_mus=(0.3,), muc_tol=0.15),
        about="Nx=12, Ny=8 (100 particles), rate 0.5/s, 3000 relaxation steps at most; seconds per case",
    ),
    # for tests of the two-pass protocol (analysis.studies.second_pass): 'tiny' with a ramped start, a fine
    # checkpoint interval and a second pass at a fifth of the rate
    "tiny-stepped": dict(
        deck=lambda: DECK_MAIN,
        variables=dict(Nx=12, Ny=8, relax_steps=3000, relax_stop="converged", relax_min=1000, rate=0.5,
                       shear_ramp=0.005, strain=0.06, shear_stop="yield", post_yield=0.02, out_every=25,
                       snap_strain=0.02, restart_every=200),
        second_pass=dict(classes={"glide": dict(rate=0.1, kappa=0.7)}, settle=0.002, post_yield=STEPPED_POST_YIELD,
                         restart_every=400),
        alphas=(0.93,), mus=(0.03, 0.1),
        about="'tiny' in two passes: 0.5/s, a glide case's first drop again at 0.1/s; seconds per case",
    ),
    # the full grid at a reduced size (docs/sweeps.md: cost model). Built on inputs/in.fast.lmp (the
    # recommended fast protocol, docs/accuracy-vs-cost.md) when it exists: its timestep, model (pair
    # granular/hmt) and relaxation until converged are kept; changed, for reasons given in docs/sweeps.md:
    #   rate 0.1 (the fast protocol's v_core = 0.52 m/s rule would give 0.16 at this size): the gliding core
    #     moves at v_d = Nx*rate*H = 0.33 m/s, ~2 % of the sound speed, because the glide/breakage
    #     classification happens while the core moves; sigma*_xy is within 0.05 % of its rate -> 0 value;
    #   the shear to the classifier's reference strain (CLASS_SHEAR);
    #   out_every 225 (d(gamma) = 2e-4, the accuracy study's sampling) and snap_strain 0.01 (snapshots for
    #     psi6 and the Zbar recount).
    "reduced": dict(
        deck=_fast_deck_or_main,
        variables=dict(Nx=100, Ny=40, rate=0.1, relax_stop="converged", relax_steps=100000, relax_min=5000,
                       **CLASS_SHEAR, out_every=225, snap_strain=0.01, restart_every=20000),
        alphas=DEFAULT_ALPHAS, mus=DEFAULT_MUS,
        about="Nx=100, Ny=40 (4020 particles), the fast protocol (inputs/in.fast.lmp, pair granular/hmt) at "
              f"rate 0.1/s, relaxation until converged (<= 1e5 steps), shear to strain {REFERENCE_STRAIN}",
    ),
    # the paper's study at the paper's size (issue #11, docs/reproduction.md): inputs/in.fast.lmp (pair
    # granular/hmt, relaxation until converged, smooth shear start, Peierls-resolved sampling, first-drop stop
    # rule), with the rate per regime (docs/reproduction.md, "Rate convergence"):
    #   mu >= 0.03: the fast deck's rate (dislocation speed 0.52 m/s, 0.0706/s), to the classifier's reference
    #     strain (CLASS_SHEAR), snapshots every 0.01;
    #   mu <= 0.01 (the Peierls and crossover regime): SMALL_MU_RATE (CROSSOVER_RATE at mu = 0.01), 4 Peierls
    #     periods after the first drop, capped at strain 0.006 (mu <= 3e-3: first drops by 0.0018) and 0.02
    #     (mu = 0.01: by 0.0055); at alpha = 0.99 there is none above the floor at mu <= 3e-3, and the cap
    #     is what such a case costs (0.006 at 1e-3/s: 674 000 steps).
    # Control crystals (no dislocation, no Peierls regime) always use the fast rate.
    "paper": dict(
        deck=lambda: DECK_FAST,
        variables=dict(Nx=150, Ny=60, relax_stop="converged", relax_steps=1000000, **CLASS_SHEAR,
                       snap_strain=0.01, restart_every=20000),
        regimes=small_mu_regimes(SMALL_MU_REGIMES, SMALL_MU_POST_YIELD),
        alphas=DEFAULT_ALPHAS, mus=DEFAULT_MUS,
        # `analysis sweep study`: control crystals (no dislocation) and mu_c bisected to +-0.01 (issue #11)
        study=dict(control_alphas=(0.93, 0.99), control_mus=(0.0, 0.1), muc_tol=0.02),
        about="Nx=150, Ny=60 (9030 particles), the fast protocol (inputs/in.fast.lmp) with the rate set per "
              f"regime (mu <= 3e-3: {SMALL_MU_RATE}/s, mu = 0.01: {CROSSOVER_RATE}/s, shear until after the first "
              f"drop; mu >= 0.03: to strain {REFERENCE_STRAIN})",
    ),
    # the 'paper' study in two passes at mu >= 0.03 (analysis.studies.second_pass): pass 1 at STEPPED_FAST_RATE
    # to the classifier's reference strain with a checkpoint every 1000 steps; the first drop is then measured again
    # from a checkpoint of pass 1 (rate stepping): a glide case's at STEPPED_SLOW_RATE, a breakage case's at
    # STEPPED_BREAKAGE_RATE. The relaxation is damped from STEPPED_RELAX_DAMP_FROM steps on and stops at
    # STEPPED_RELAX_TOL_KE. The small-mu regimes are those of
    # 'paper' (one pass, the deck's undamped relaxation, its bound and its sampling: tests/python/studies/test_second_pass.py;
    # the drag moved one of ten small-mu cases by -8 %, docs/notebook/2026-12-accuracy-vs-cost.md 5.17), but for where
    # the shear stops (STEPPED_POST_YIELD after the first drop, STEPPED_NO_YIELD_CAPS without one) and the
    # rate at mu = 3e-3 (CROSSOVER_RATE).
    "paper-stepped": dict(
        deck=lambda: DECK_FAST,
        variables=dict(Nx=150, Ny=60, relax_stop="converged", relax_steps=1000000, relax_tol_ke=STEPPED_RELAX_TOL_KE,
                       rate=STEPPED_FAST_RATE, peierls_samples=STEPPED_FAST_SAMPLES, **CLASS_SHEAR,
                       snap_strain=0.01, restart_every=1000,
                       relax_damp=STEPPED_RELAX_DAMP, relax_damp_from=STEPPED_RELAX_DAMP_FROM),
        regimes=small_mu_regimes(STEPPED_SMALL_MU_REGIMES, STEPPED_POST_YIELD, relax_tol_ke=DECK_RELAX_TOL_KE,
                                 relax_damp=0, relax_damp_from=0, peierls_samples=FAST_DECK_SAMPLES),
        second_pass=dict(classes={"glide": dict(rate=STEPPED_SLOW_RATE, kappa=STEPPED_KAPPA,
                                                shear_stop=STEPPED_GLIDE_STOP),
                                  "breakage": dict(rate=STEPPED_BREAKAGE_RATE, kappa=STEPPED_BREAKAGE_KAPPA,
                                                   kappa_max=STEPPED_BREAKAGE_KAPPA_MAX,
                                                   kappa_per_departure=STEPPED_BREAKAGE_KAPPA_PER_DEPARTURE)},
                         settle=STEPPED_SETTLE,
                         post_yield=STEPPED_POST_YIELD,
                         restart_every=10000, variables=dict(peierls_samples=FAST_DECK_SAMPLES)),
        alphas=DEFAULT_ALPHAS, mus=DEFAULT_MUS,
        study=dict(control_alphas=(0.93, 0.99), control_mus=(0.0, 0.1), muc_tol=0.02),
        about=f"the 'paper' preset with, at mu >= 0.03, two passes: {STEPPED_FAST_RATE}/s "
              f"for the class, the first drop again at {STEPPED_SLOW_RATE}/s from {STEPPED_KAPPA} of the fast "
              f"first-drop strain on (glide) or at the fast deck's own rate from {STEPPED_BREAKAGE_KAPPA}-"
              f"{STEPPED_BREAKAGE_KAPPA_MAX} of it, before pass 1's sigma_xy bends (breakage)",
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
    index defaults."""
    p = PRESETS[preset]
    return p["deck"](), dict(p["variables"])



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
    to a case with a dislocation; overrides win over both. A case in no regime of a preset with a
    'second_pass' carries that spec (and keeps its checkpoints for it, analysis.studies.second_pass)."""
    deck, variables = preset_variables(preset)
    variables = dict(variables)
    second = PRESETS[preset].get("second_pass")
    if dislocation == "yes":
        for mu_max, extra in PRESETS[preset].get("regimes", ()):
            if float(mu) <= mu_max:
                variables.update(extra)
                second = None
                break
    variables.update(overrides or {})
    variables.update(alpha=fmt_num(alpha), mu=fmt_num(mu))
    if dislocation != "yes":
        variables["dislocation"] = dislocation
    name = case_name(alpha, mu, dislocation)
    case = {"name": name, "dir": str(Path(out).resolve() / name), "deck": str(deck), "preset": preset,
            "variables": {k: str(v) for k, v in variables.items()}}
    if second:
        case.update(second_pass=second, keep_restarts=True)
    return case


def grid_cases(out, preset, alphas=None, mus=None, overrides=None, dislocation="yes"):
    p = PRESETS[preset]
    alphas = p["alphas"] if alphas is None else alphas
    mus = p["mus"] if mus is None else mus
    return [make_case(out, a, m, preset, overrides, dislocation) for a in alphas for m in mus]
