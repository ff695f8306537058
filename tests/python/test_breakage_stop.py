"""-var breakage_stop D (inputs/include/breakage_stop.lmp): the post-yield window ends once the classifier's
breakage test (analysis/classify.py) holds, and nothing read from the shear changes: the first drop
(sigma*_xy, sigma*_yy, gamma*) and the class are those of the full window.

A 40 x 16 crystal at the paper-stepped preset's pass-1 settings (0.353 1/s, 5 rows per Peierls period, a 0.03
window). At alpha 0.97, mu 0.5 it breaks: D_Z, the contact ends changed per lattice column, passes 0.5 before
the first drop (so D = 0.5 ends the shear at the drop), and 1.5 only inside the window (so D = 1.5 ends it
there). At alpha 0.93, mu 0.1 it glides: D_Z stays below 0.5, and the run must be the one without the rule.
"""
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

from lmp_helpers import ROOT, run_lammps
from analysis.case_summary import summarize
from analysis.classify import CLASSIFIER_DEFAULTS, classify_case
from analysis.series import read_series
from analysis.sweep.results import summarize_case

DECK = ROOT / "inputs" / "in.fast.lmp"
PASS1 = dict(Nx=40, Ny=16, rate=0.353, peierls_samples=5, post_yield=0.03, relax_tol_ke=1e-6, guard_every=100)
BREAKS = dict(alpha=0.97, mu=0.5)
GLIDES = dict(alpha=0.93, mu=0.1)
NX = PASS1["Nx"]


def shear(out, **variables):
    out.mkdir(parents=True, exist_ok=True)
    proc = run_lammps(DECK, variables=dict(PASS1, outdir=str(out), **variables), extra_args=("-log", str(out / "log.lammps")))
    return proc.stdout


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("breakage_stop")
    stop = CLASSIFIER_DEFAULTS["dz_threshold"]
    cases = {"break": (BREAKS, 0), "break_stop": (BREAKS, stop), "break_stop_late": (BREAKS, 1.5),
             "glide": (GLIDES, 0), "glide_stop": (GLIDES, stop)}
    out = {}
    for name, (physics, d) in cases.items():
        stdout = shear(base / name, breakage_stop=d, **physics)
        out[name] = dict(dir=base / name, stdout=stdout, series=read_series(base / name / "shear.csv"),
                         done=json.loads((base / name / "done.json").read_text()))
    return out


def first_drop(run):
    """The analysis's first drop of the case (sigma_xy, sigma_yy, gamma, step)."""
    return summarize(run["dir"])["results"]["yield"]


def test_broken_at_the_first_drop_stops_there(runs):
    full, cut = runs["break"], runs["break_stop"]
    assert "Breakage stop: broken at the first drop" in cut["stdout"]
    y_full, y_cut = first_drop(full), first_drop(cut)
    assert y_full is not None and y_cut is not None
    for key in ("sxy", "syy", "gamma", "step"):
        assert y_cut[key] == y_full[key], key
    # the shear ended at the deck's detection of that drop, where the window had 0.03 strain more
    assert cut["done"]["shear_steps"] < full["done"]["shear_steps"]
    assert full["done"]["final_strain"] - cut["done"]["final_strain"] == pytest.approx(0.03, abs=1e-3)
    c_full, c_cut = classify_case(full["dir"], True), classify_case(cut["dir"], True)
    assert c_full["class"] == c_cut["class"] == "breakage"
    # up to its end the cut series is the full one, row for row
    n = len(cut["series"]["step"])
    for col in ("sxy_top", "sxy_bot", "syy_top", "Zbar"):
        assert np.array_equal(cut["series"][col][:n - 1], full["series"][col][:n - 1]), col


def test_broken_inside_the_window_stops_at_the_first_check_past_the_bound(runs):
    full, cut = runs["break"], runs["break_stop_late"]
    assert "Breakage stop: broken at the first drop" not in cut["stdout"]
    assert "Fix halt condition for fix-id stop_on_breakage met" in cut["stdout"]
    assert first_drop(cut)["sxy"] == first_drop(full)["sxy"]
    c_cut = classify_case(cut["dir"], True, dz_threshold=1.5)
    assert c_cut["class"] == "breakage"
    # it stopped at the first row past 1.5 + half a contact end per column, not before and not later
    per_col = c_cut["per_column"]
    z = np.asarray(cut["series"]["Zbar"], float)
    dz = np.abs(z - z[0]) * per_col
    assert dz[-1] > 1.5 + 0.5 / NX
    assert np.all(dz[:-2] <= 1.5 + 0.5 / NX)         # (the last row is written twice: at the stop and at the end)
    assert cut["done"]["shear_steps"] < full["done"]["shear_steps"]


def test_glide_is_untouched(runs):
    """D_Z never reaches the bound: the run with the rule is the run without it, byte for byte."""
    a, b = runs["glide"], runs["glide_stop"]
    assert (a["dir"] / "shear.csv").read_bytes() == (b["dir"] / "shear.csv").read_bytes()
    assert a["done"] == b["done"]
    assert classify_case(b["dir"], True)["class"] == "glide"


def test_reclassifying_above_the_bound_is_refused(runs):
    """A case cut at D holds its class for dz_threshold <= D only."""
    cdir = runs["break_stop"]["dir"]
    (cdir / "case.json").write_text(json.dumps({"variables": {"breakage_stop": "0.5"}}))
    assert summarize_case(cdir)["sweep"]["class"] == "breakage"
    with pytest.raises(ValueError, match="breakage_stop 0.5"):
        summarize_case(cdir, dz_threshold=2.0)


def test_aggregate_above_the_bound_names_the_case(runs, tmp_path):
    """The sweep's CLI refuses such a threshold with the message and exit status 1, not a traceback."""
    case = tmp_path / "sweep" / "a0.97_mu0.5"
    shutil.copytree(runs["break_stop"]["dir"], case)
    (case / "case.json").write_text(json.dumps({"variables": {"breakage_stop": "0.5"}}))
    proc = subprocess.run([sys.executable, "-m", "analysis.sweep", "aggregate", "--out", str(tmp_path / "sweep"),
                           "--dz-threshold", "2.0"], cwd=str(ROOT), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1
    assert "breakage_stop 0.5" in proc.stderr and str(case) in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "sweep" / "results.csv").exists()
