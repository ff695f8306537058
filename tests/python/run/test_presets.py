"""The 'paper' preset's regimes: the paper's rate where the Peierls barrier sets the first drop (mu <= 3e-3),
3e-3 1/s in the crossover (mu = 0.01), each stopped soon after its first drop; the fast deck's own rate
elsewhere and for the control crystals, sheared to the classifier's reference strain; and overrides above
all."""
from analysis.measures.classify import REFERENCE_STRAIN
from analysis.run.presets import CROSSOVER_RATE, SMALL_MU_RATE, grid_cases, make_case


def test_small_mu_cases_run_at_the_paper_rate(tmp_path):
    cases = {c["name"]: c["variables"] for c in grid_cases(tmp_path, "paper")}
    assert len(cases) == 65
    assert (SMALL_MU_RATE, CROSSOVER_RATE, REFERENCE_STRAIN) == (1e-3, 3e-3, 0.13)
    for name, v in cases.items():
        mu = float(v["mu"])
        if mu <= 0.01:
            assert v["rate"] == ("0.003" if mu == 0.01 else "0.001"), name
            assert v["shear_stop"] == "yield" and v["post_yield"] == "0.0005", name
            assert v["strain"] == ("0.02" if mu == 0.01 else "0.006"), name
        else:
            assert "rate" not in v, name                       # in.fast.lmp's v_core rate
            assert v["shear_stop"] == "strain" and v["strain"] == "0.13", name
        assert v["Nx"] == "150" and v["Ny"] == "60"


def test_controls_and_overrides(tmp_path):
    ctrl = make_case(tmp_path, 0.93, 0.0, "paper", dislocation="no")["variables"]
    assert "rate" not in ctrl and ctrl["dislocation"] == "no"
    over = make_case(tmp_path, 0.93, 0.0, "paper", overrides={"rate": 0.01})["variables"]
    assert over["rate"] == "0.01"
