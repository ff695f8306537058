"""analysis.results.claims: the regime fits and the monotonicity verdicts on rows with known answers."""
import numpy as np

from analysis.results.claims import linear_fits, monotonic, report


def rows():
    out = []
    for a, slope, const, syy in ((0.91, 0.03, 2e-5, 0.02), (0.95, 0.02, 3e-5, 0.01), (0.99, 0.01, 1e-5, 0.002)):
        for mu in (0.0, 1e-4, 1e-3, 0.03, 0.05, 0.1, 0.3):
            broken = mu >= 0.3
            sxy = const if mu <= 1e-3 else slope * mu
            out.append({"case": f"a{a}_mu{mu}", "alpha": a, "mu": mu, "dislocation": "yes",
                        "sigma_xy_star_over_E": sxy, "sigma_yy_star_over_E": syy, "ratio": sxy / syy,
                        "class": "breakage" if broken else "glide"})
    return out


def test_monotonic():
    assert monotonic([3, 2, 1]) == "decreasing"
    assert monotonic([1, 2, 3]) == "increasing"
    assert monotonic([2, 3, 1]) == "nonmonotonic"


def test_linear_fit_recovers_slope_and_stops_at_breakage():
    fits = linear_fits(rows(), {})
    assert set(fits) == {0.91, 0.95, 0.99}
    for a, slope, syy in ((0.91, 0.03, 0.02), (0.95, 0.02, 0.01), (0.99, 0.01, 0.002)):
        assert np.isclose(fits[a]["dsxy_dmu"], slope) and abs(fits[a]["sxy_offset"]) < 1e-12
        assert np.isclose(fits[a]["ratio_slope"], slope / syy)
        assert fits[a]["mu_range"] == (0.03, 0.1)          # mu = 0.3 breaks: outside the glide fit


def test_report_names_the_nonmonotonic_constant_regime():
    text = report(rows())
    assert "constant regime" in text and "-> nonmonotonic in alpha" in text.splitlines()[1]
    assert "0.91: (0.1, 0.3]" not in text                     # grid bracket printed in its own format
    assert "grid (0.1, 0.3]" in text
