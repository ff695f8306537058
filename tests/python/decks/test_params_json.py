"""params.json, the written contract between the deck and the analysis (inputs/include/params.lmp,
analysis/io/params.py): it lists every variable of the deck in the deck's order, it parses as JSON, it holds
what the case ran with (the variables given, the running LAMMPS release, the plugin's version, the pair's
coefficients as the pair was given them), and the analysis reads it; a case directory from before it reads
through the log fallback to the same parameters and yield rule."""
import json
import re
import shutil

import pytest

from analysis.io import lammps_log
from analysis.io.deck_reference import DECK, deck_variables
from analysis.io.files import ROOT
from analysis.io.params import case_parameters, read_params, yield_rule
from analysis.reference import force_law
from analysis.run.lammps_run import run_case, run_lammps
from lmp_helpers import deck_defaults

PARAMS_LMP = ROOT / "inputs" / "include" / "params.lmp"


def test_params_lmp_lists_every_deck_variable_in_order():
    text = PARAMS_LMP.read_text()
    block = text[text.index('"variables": {'):text.index('"derived"')]
    pairs = re.findall(r'"(\w+)": \$\{params_quote\}\$\{(\w+)\}\$\{params_quote\}', block)
    assert all(key == name for key, name in pairs)
    assert [key for key, _ in pairs] == list(deck_variables(DECK))


def test_a_directory_without_either_reads_as_empty(tmp_path):
    assert read_params(tmp_path) is None
    assert case_parameters(tmp_path) == {} and yield_rule(tmp_path) == {}
    (tmp_path / "params.json").write_text("{not json")
    assert read_params(tmp_path) is None


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    """Three tiny cases: the paper's damping, damping restitution with rate stepping (e_pair != e, a yield
    search start), and inputs/in.fast.lmp (its rate rule); a few seconds each."""
    root = tmp_path_factory.mktemp("params")
    common = dict(Nx=20, Ny=10, relax_steps=2000, rate=0.1, timeout=300)
    paper = root / "paper"
    screen = run_case(paper, alpha=0.95, mu=0.2, strain=0.002, **common).stdout
    stepped = root / "stepped"
    run_case(stepped, damping="restitution", e=0.5, strain=0.004, shear_ramp=0.001, approach_strain=0.002,
             approach_rate=0.2, approach_settle=0.001, **common)
    fast = root / "fast"
    run_lammps(ROOT / "inputs" / "in.fast.lmp", variables=dict(Nx=20, Ny=10, relax_stop="steps", relax_steps=2000,
               shear_stop="strain", strain=0.002, outdir=str(fast)), extra_args=("-log", "none"), timeout=300)
    return {"paper": paper, "stepped": stepped, "fast": fast, "screen": screen}


@pytest.mark.lammps
def test_params_json_holds_what_the_case_ran_with(cases):
    p = json.loads((cases["paper"] / "params.json").read_text())
    assert p["format"] == 1
    assert p["plugin_version"] == (ROOT / "VERSION").read_text().strip()
    header = next(line for line in cases["screen"].splitlines() if line.startswith("LAMMPS ("))
    assert header.startswith(f"LAMMPS ({p['lammps_version']}")          # e.g. "LAMMPS (29 Sep 2021 - Update 2)"
    v = p["variables"]
    assert list(v) == list(deck_variables(DECK))
    assert (v["alpha"], v["mu"], v["Nx"], v["Ny"], v["pair"]) == ("0.95", "0.2", "20", "10", "granular")
    assert v["outdir"] == str(cases["paper"].resolve())
    d = p["derived"]
    assert d["natoms"] == (2 * 20 + 1) * 10 // 2                # N = (2 Nx + 1) Ny / 2
    assert d["H"] == pytest.approx(3 ** 0.5 * 11 * 0.95e-3 / 2, rel=1e-14)
    pair = p["pair"]
    assert (pair["E"], pair["e_pair"], pair["nu"], pair["mu"]) == (1e6, 0.6, 0.45, 0.2)
    assert pair["k_n"] == pytest.approx(force_law.k_n(1e6, 0.45, 1e-3), rel=1e-14)
    assert pair["k_t"] == pytest.approx(force_law.k_tau(1e6, 0.45, 1e-3), rel=1e-14)


@pytest.mark.lammps
def test_restitution_and_rate_stepping_are_recorded(cases):
    p = read_params(cases["stepped"])
    assert p["pair"]["e_pair"] == pytest.approx(force_law.e_pair_for(0.5), rel=1e-12)
    assert p["pair"]["e_pair"] != 0.5
    rule = yield_rule(cases["stepped"])
    assert rule["start"] == pytest.approx(0.002 + 0.1 * 0.001, rel=1e-12)
    assert case_parameters(cases["stepped"])["e_pair"] == p["pair"]["e_pair"]
    assert p["derived"]["rate_rule"] is None                   # the main deck has no rate rule


@pytest.mark.lammps
def test_the_fast_deck_records_its_rate_rule(cases):
    """in.fast.lmp's rate: v_core / (Nx sqrt(3) (Ny+1) alpha d / 2) to 6 digits, the case's own rate here."""
    p = read_params(cases["fast"])
    rule = float(deck_defaults()["v_core"]) / (20 * 3 ** 0.5 * 11 * 0.93e-3 / 2)
    assert p["derived"]["rate_rule"] == float(f"{rule:.6g}") == float(p["variables"]["rate"])
    assert (p["variables"]["pair"], p["pair"]["style"]) == ("granular/hmt", "granular/hmt")


@pytest.mark.lammps
@pytest.mark.parametrize("name", ["paper", "stepped", "fast"])
def test_an_old_directory_reads_the_same_through_its_log(cases, name, tmp_path):
    """Without params.json (a case of 0.5.0 or older) the log fallback gives the same parameters, but for
    relax_steps (the log's first plain run; done.json is the authority on step counts), and the same rule."""
    new = case_parameters(cases[name])
    old_dir = tmp_path / name
    shutil.copytree(cases[name], old_dir)
    (old_dir / "params.json").unlink()
    old = case_parameters(old_dir)
    assert old == lammps_log.deck_parameters(old_dir / "log.lammps")
    shared = (set(new) & set(old)) - {"relax_steps"}
    assert shared >= {"Nx", "Ny", "alpha", "mu", "E", "e_pair", "nu", "dt", "rate", "strain", "natoms", "H"}
    assert {k: new[k] for k in shared} == pytest.approx({k: old[k] for k in shared}, rel=1e-9)
    assert yield_rule(old_dir) == pytest.approx(yield_rule(cases[name]), rel=1e-9)
