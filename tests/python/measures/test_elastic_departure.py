"""analysis.measures.elastic_departure on synthetic pass-1 series, and the breakage turn it sets
(analysis.studies.second_pass.kappa_of_case): a straight rise has no departure (kappa_max), a rise that bends
at a known fraction reports the window that starts there, a series too sparse or without a rising reference
reports the earliest fraction (the earliest turn), and kappa is clipped to the class entry's range."""
import numpy as np
import pytest

from analysis.measures.elastic_departure import DEFAULTS, departure_fraction
from analysis.io.series import COLUMNS, read_series
from analysis.run.presets import PRESETS
from analysis.studies.second_pass import kappa_of_case

GAMMA_F = 0.03


def bent(bend, n=4000, soft=0.5, noise=0.0, seed=1):
    """sigma_xy rising with slope 1 up to bend*GAMMA_F and with slope `soft` after it, up to GAMMA_F."""
    g = np.linspace(0.0, GAMMA_F, n)
    s = np.where(g < bend * GAMMA_F, g, bend * GAMMA_F + soft * (g - bend * GAMMA_F))
    return g, s + noise * np.random.default_rng(seed).standard_normal(n) * GAMMA_F


def test_a_straight_rise_has_no_departure():
    g, s = bent(2.0)
    assert departure_fraction(g, s, GAMMA_F) is None
    # a slope still above slope_frac of the reference's everywhere is no departure either
    assert departure_fraction(*bent(0.5, soft=DEFAULTS["slope_frac"] + 0.05), GAMMA_F) is None


@pytest.mark.parametrize("bend", [0.3, 0.45, 0.6, 0.85])
def test_the_window_that_starts_at_the_bend_is_the_departure(bend):
    assert departure_fraction(*bent(bend), GAMMA_F) == pytest.approx(bend)
    # a bend inside a window: that window (its fitted slope below 0.8 of the reference slope) is the departure
    assert departure_fraction(*bent(bend + 0.01), GAMMA_F) == pytest.approx(bend)


def test_noise_of_a_percent_of_the_rise_does_not_move_it():
    assert departure_fraction(*bent(0.6, noise=1e-4), GAMMA_F) == pytest.approx(0.6)
    assert departure_fraction(*bent(2.0, noise=1e-4), GAMMA_F) is None


def test_a_steeper_window_is_a_departure_too():
    """A staircase of slips (flat, then steep) is no elastic line: the first window steeper than
    1/slope_frac of the reference slope is the departure."""
    assert departure_fraction(*bent(0.5, soft=1.0 / DEFAULTS["slope_frac"] + 0.1), GAMMA_F) == pytest.approx(0.5)
    assert departure_fraction(*bent(0.5, soft=1.0 / DEFAULTS["slope_frac"] - 0.05), GAMMA_F) is None


def test_a_bend_in_the_last_rows_before_the_drop_is_not_a_departure():
    assert departure_fraction(*bent(DEFAULTS["stop"] + 0.01), GAMMA_F) is None


def test_what_cannot_be_measured_reads_as_the_earliest_departure():
    g, s = bent(2.0, n=40)          # 2 rows per window: no slope can be fitted
    assert departure_fraction(g, s, GAMMA_F) == DEFAULTS["start"]
    g, s = bent(2.0)
    assert departure_fraction(g, -s, GAMMA_F) == DEFAULTS["start"]     # a falling reference
    with pytest.raises(ValueError, match="gamma_f"):
        departure_fraction(g, s, 0.0)
    with pytest.raises(ValueError, match="gamma_f"):
        departure_fraction(g, s, float("nan"))


def write_shear_csv(path, g, s):
    cols = {c: np.zeros_like(g) for c in COLUMNS}
    cols.update(step=np.arange(len(g)), gamma=g, sxy_top=s, sxy_bot=s)
    np.savetxt(path, np.column_stack([cols[c] for c in COLUMNS]), delimiter=",", header=",".join(COLUMNS),
               comments="")


@pytest.mark.parametrize("bend, kappa", [(2.0, 0.8), (0.85, 0.68), (0.6, 0.48), (0.35, 0.3), (0.3, 0.3)])
def test_the_paper_stepped_breakage_turn(tmp_path, bend, kappa):
    entry = PRESETS["paper-stepped"]["second_pass"]["classes"]["breakage"]
    write_shear_csv(tmp_path / "shear.csv", *bent(bend))
    series = read_series(tmp_path / "shear.csv")
    assert kappa_of_case(series, entry, GAMMA_F) == pytest.approx(kappa)
    # an entry without kappa_max (glide, or --second-pass CLASS=RATE:KAPPA) keeps its own kappa
    assert kappa_of_case(series, dict(rate="deck", kappa=0.3), GAMMA_F) == 0.3
