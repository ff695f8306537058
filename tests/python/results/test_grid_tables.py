"""analysis.results.grid_tables: the grid cases of a results.csv pivoted mu down, alpha across; bisection and
control rows left out; a case without a first drop shows its largest stress in brackets."""
from analysis.results.grid_tables import grid_rows, grid_tables


def row(alpha, mu, cls="glide", sxy=1e-3, dislocation="yes", **kw):
    r = dict(alpha=alpha, mu=mu, dislocation=dislocation, **{"class": cls}, sigma_xy_star_over_E=sxy,
             sigma_xy_max_over_E=2e-3, sigma_yy_star_over_E=1e-2, ratio=0.1, gamma_star=0.02, dZ_per_column=0.04,
             drop_over_E=1e-6, drop_over_noise=300.0, wall_time_s=61.0, relax_steps=10000.0, shear_steps=50000.0)
    r.update(kw)
    return r


def test_pivot():
    rows = [row(0.93, 0.1, excess_max=0.0, glide_ratio=1.006, class_dz_psi6="breakage"),
            row(0.97, 0.1, cls="breakage", dZ_per_column=1.5, excess_max=5.0, glide_ratio=0.11,
                class_dz_psi6="breakage"),
            row(0.93, 0.0, cls="no-yield", sxy=None),
            row(0.93, 0.116667, cls="breakage"), row(0.93, 0.1, dislocation="no", cls="breakage")]
    grid = grid_rows(rows, alphas=(0.93, 0.97), mus=(0.0, 0.1))
    assert set(grid) == {(0.93, 0.1), (0.97, 0.1), (0.93, 0.0)}
    text = grid_tables(rows, alphas=(0.93, 0.97), mus=(0.0, 0.1))
    assert "| μ | α = 0.93 | α = 0.97 |" in text
    assert "| 0.1 | G 0 / 1.01 (was B) | B 5 / 0.11 |" in text
    assert "| 0 | N – / – |  |" in text
    assert "| 0.1 | 0.04 | 1.5 |" in text
    assert "| 0 | (0.002) |  |" in text           # no first drop: the largest sigma_xy
    assert "| 0.1 | 61 / 60000 | 61 / 60000 |" in text
    assert "1e-06 / 3e+02" in text


def test_headline_event_is_marked_and_the_first_drop_shown_beside_it():
    rows = [row(0.93, 0.1, sxy=1.1e-3, yield_event="glide peak", sigma_xy_first_drop_over_E=1.0e-3),
            row(0.97, 0.1, cls="breakage", sxy=2e-3, yield_event="first drop", sigma_xy_first_drop_over_E=2e-3)]
    text = grid_tables(rows, alphas=(0.93, 0.97), mus=(0.1,))
    assert "| 0.1 | 0.0011^ | 0.002 |" in text                  # ^: the glide peak
    assert "| 0.1 | 0.001 (-9.1 %) | 0.002 |" in text          # the first drop, 9.1 % below the peak
