"""The classifier's thresholds are what the committed paper-size grid's clear glide cases give, and its class
column follows from the grid's own measures (docs/images/reproduction/defects/, docs/reproduction.md): a
change of the rule or of a threshold fails here until the grid is rerun and committed again."""
import csv

import pytest

from analysis.io.files import ROOT

from analysis.measures.classify import EXCESS_THRESHOLD, GLIDE_RATIO_TOL, classify_excess

DEFECTS = ROOT / "docs" / "images" / "reproduction" / "defects"
GRID = DEFECTS / "grid_gamma0.15_2026-12-22.csv"


def rows(path=GRID):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def num(v):
    return None if v in ("", None) else float(v)


def test_thresholds_come_from_the_clear_glide_cases():
    base = [r for r in rows() if float(r["mu"]) <= 0.01]
    assert len(base) == 25
    assert max(int(r["excess_max"]) for r in base) == EXCESS_THRESHOLD
    spread = max(float(r["window_ratio_std"]) for r in base)
    assert spread <= GLIDE_RATIO_TOL < spread + 0.01          # the largest spread, rounded up
    assert all(abs(float(r["glide_ratio"]) - 1.0) < 0.01 for r in base)


@pytest.mark.parametrize("path", sorted([*DEFECTS.glob("grid_*.csv"), *DEFECTS.glob("checks_*.csv")]),
                         ids=lambda p: p.name)
def test_every_class_follows_from_its_measures(path):
    for r in rows(path):
        has_yield = r["sigma_xy_star_over_E"] != ""
        assert r["class"] == classify_excess(int(r["excess_max"]), has_yield, num(r["glide_ratio"])), r["case"]
        if r["class"] == "glide":
            assert int(r["n_dislocations"]) == 1 and abs(float(r["glide_ratio"]) - 1.0) <= GLIDE_RATIO_TOL
            assert float(r["class_strain"]) >= 0.125                  # read at the paper's gamma ~ 0.13
