"""The order a launch hands its cases to the partitions (analysis.run.launch.longest_first): the dearest shear
first by particles x steps to the strain cap, the grid's order otherwise."""
import pytest

from analysis.run.launch import longest_first, shear_cost_bound
from analysis.run.presets import grid_cases


def case(name, **variables):
    return {"name": name, "variables": {k: str(v) for k, v in variables.items()}}


def test_the_bound_is_particles_times_steps_to_the_cap():
    assert shear_cost_bound(dict(Nx="10", Ny="9", strain="0.1", rate="0.01")) == 10 * 10 * 10.0
    # a rate-stepped pass: its approach at approach_rate, the rest at rate
    v = dict(Nx=10, Ny=9, strain=0.1, rate=0.01, approach_strain=0.06, approach_rate=0.3)
    assert shear_cost_bound(v) == pytest.approx(100 * (0.06 / 0.3 + 0.04 / 0.01), rel=1e-12)
    for missing in ("Nx", "Ny", "strain", "rate"):
        assert shear_cost_bound({k: x for k, x in v.items() if k != missing}) is None
    assert shear_cost_bound(dict(v, rate="deck")) is None and shear_cost_bound(dict(v, rate=0)) is None


def test_longest_first_and_ties_keep_their_order():
    cs = [case("short", Nx=10, Ny=9, strain=0.1, rate=0.1), case("long", Nx=10, Ny=9, strain=0.1, rate=0.001),
          case("big", Nx=100, Ny=9, strain=0.1, rate=0.1), case("short2", Nx=10, Ny=9, strain=0.1, rate=0.1)]
    assert [c["name"] for c in longest_first(cs)] == ["long", "big", "short", "short2"]
    # one case without a bound (its rate from the deck's rule): the launch keeps the grid's order
    cs.append(case("rule", Nx=10, Ny=9, strain=0.1))
    assert longest_first(cs) == cs


def test_a_paper_stepped_grid_starts_with_its_slow_small_mu_cases(tmp_path):
    cases = grid_cases(tmp_path, "paper-stepped")
    ordered = longest_first(cases)
    assert sorted(c["name"] for c in ordered) == sorted(c["name"] for c in cases)
    small = [c for c in cases if float(c["variables"]["mu"]) <= 0.01]
    assert {c["name"] for c in ordered[:len(small)]} == {c["name"] for c in small}
    # the 'paper' preset's mu >= 0.03 cases take the fast deck's rate rule: no bound, the grid's order
    assert longest_first(grid_cases(tmp_path, "paper")) == grid_cases(tmp_path, "paper")
