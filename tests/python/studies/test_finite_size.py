"""analysis.studies.finite_size: the forms sigma_inf + a L^-p recover what they were made from, the rows that
take part, and the size-fit command on the committed size study."""
import subprocess
import sys

import pytest

from analysis.io.files import ROOT
from analysis.studies.finite_size import fit, fit_table, free_fit, series, size_for

SIZE_CSV = ROOT / "docs" / "images" / "reproduction" / "size" / "size_study_2026-12-22.csv"


def _row(nx, sigma, ny=60, series="Nx", alpha="0.93", mu="0"):
    return {"series": series, "alpha": alpha, "mu": mu, "Nx": str(nx), "Ny": str(ny),
            "sigma_xy_star_over_E": repr(sigma)}


@pytest.mark.parametrize("p", [0.7, 1.0, 2.0])
def test_a_form_is_recovered_from_its_own_points(p):
    ls = [75, 150, 300, 600]
    sigmas = [2.2e-5 - 4e-4 * n ** -p for n in ls]
    f = fit(ls, sigmas, p)
    assert f.sigma_inf == pytest.approx(2.2e-5, rel=1e-12) and f.a == pytest.approx(-4e-4, rel=1e-9)
    assert f.rms < 1e-12 and f.err < 1e-15
    free = free_fit(ls, sigmas)
    assert free.p == pytest.approx(p, abs=1e-3) and free.sigma_inf == pytest.approx(2.2e-5, rel=1e-3)
    # the size for 1 %: where the correction is 1 % of sigma_inf
    n1 = size_for(f, 0.01)
    assert 4e-4 * n1 ** -p == pytest.approx(0.01 * 2.2e-5, rel=1e-9)


def test_the_wrong_form_shows_in_its_residual():
    ls = [75, 150, 300, 600]
    sigmas = [2.2e-5 - 4e-4 / n for n in ls]
    assert fit(ls, sigmas, 2).rms > 0.01 > fit(ls, sigmas, 1).rms


def test_series_keeps_the_size_series_and_resolved_stresses():
    rows = [_row(75, 1.4e-7), _row(150, 2.5e-6), _row(300, 2.9e-6), _row(300, 2.8e-6, series="v_core 0.26"),
            _row(600, 3.0e-6), _row(150, 1.8e-5, alpha="0.95"), _row(300, 2.5e-6, ny=30, series="Ny")]
    got = series(rows, "Nx")
    # N_x = 75 is within ten times the deck's yield_floor (1e-7): not resolved; the v_core 0.26 row is a rate check
    assert got[(0.93, 0.0, 60)] == [(150, 2.5e-6), (300, 2.9e-6), (600, 3.0e-6)]
    assert got[(0.95, 0.0, 60)] == [(150, 1.8e-5)] and got[(0.93, 0.0, 30)] == [(300, 2.5e-6)]
    by_ny = series(rows, "Ny")
    assert by_ny[(0.93, 0.0, 300)] == [(30, 2.5e-6), (60, 2.9e-6)]


def test_a_turning_series_has_no_free_exponent_and_no_size():
    rows = [_row(n, s) for n, s in ((75, 2.28e-3), (150, 2.26e-3), (300, 2.29e-3), (600, 2.35e-3))]
    table = fit_table(rows)
    assert "| a/L^p | – | no p in 0.05–4 fits | – | – | – |" in table
    assert all(line.endswith("| – | – |") for line in table.splitlines()[2:])     # no form is good to 1 %


def test_size_fit_on_the_committed_study():
    proc = subprocess.run([sys.executable, "-m", "analysis", "size-fit", str(SIZE_CSV)], cwd=str(ROOT),
                          capture_output=True, text=True, check=True)
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("| α | μ | along |") and len(lines) > 2
    assert all(line.count("|") == 12 for line in lines)


def test_the_reproduction_page_shows_the_fits_of_the_committed_study():
    """docs/reproduction.md's fit table is the command's output on the committed CSV: a row added to the study
    without the page's table redone fails here."""
    import csv
    with open(SIZE_CSV, newline="") as fh:
        table = fit_table(list(csv.DictReader(fh)))
    assert table in (ROOT / "docs" / "reproduction.md").read_text()
