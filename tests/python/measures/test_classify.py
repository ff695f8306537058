"""The defect classifier (analysis.measures.classify): breakage where the shear made a defect beyond the relaxed
crystal's, at the frame nearest the reference strain; glide where the one dislocation is alone and the stress
dropped, or without a drop glides at v_d = N_x v_w over the shear's last window; no-yield otherwise; a shear
that ended early is read at its last frame."""
import numpy as np
import pytest

from analysis.measures.classify import (GLIDE_RATIO_TOL, REFERENCE_STRAIN, classify_excess, core_kinematics,
                                        defect_class)
from analysis.measures.glide import WINDOW_PERIODS, peierls_strain
from analysis.measures.defect_trace import truncated


def counts(excess, n_disl=None, step=0.005):
    n = len(excess)
    n_disl = n_disl or [1 + e for e in excess]
    return {"gamma": [k * step for k in range(n)], "n_dislocations": n_disl, "n_point": [0] * n,
            "n_disordered": [0] * n, "disordered_sites": [0] * n, "defect_sites": [3] * n,
            "max_rows_from_glide_plane": [0.3] * n, "excess": list(excess)}


def test_excess_and_ratio_rule():
    assert classify_excess(0, True) == "glide" and classify_excess(0, True, ratio=1.006) == "glide"
    assert classify_excess(0, False) == "no-yield"
    assert classify_excess(1, True) == "breakage" and classify_excess(1, False) == "breakage"
    # the one dislocation does not carry the strain: a dipole came and went between two frames
    assert classify_excess(0, True, ratio=1.0 - GLIDE_RATIO_TOL - 0.01) == "breakage"
    assert classify_excess(0, True, ratio=1.0 - GLIDE_RATIO_TOL + 0.01) == "glide"
    # no first drop: the ratio is that of the shear's last window
    assert classify_excess(0, False, ratio=0.0) == "no-yield"                         # pinned core: elastic
    assert classify_excess(0, False, ratio=1.0 - GLIDE_RATIO_TOL + 0.01) == "glide"   # glides below the floor
    assert classify_excess(0, False, ratio=1.0 - GLIDE_RATIO_TOL - 0.01) == "no-yield"
    assert classify_excess(1, False, ratio=1.0) == "breakage"


def core_series(gamma, core_x):
    return np.rec.fromarrays([np.asarray(gamma, float), np.asarray(core_x, float)], names="gamma,core_x")


def test_without_a_first_drop_the_kinematics_are_those_of_the_last_window():
    Nx, Ny, b = 150, 60, 1e-3
    gp = peierls_strain(Nx, Ny)
    g = np.linspace(0.0, 24 * gp, 24 * 25 + 1)
    # pinned for 12 periods, then one site per period (v_d = N_x v_w): the last window glides
    x = np.where(g < 12 * gp, 0.0, (g - 12 * gp) / gp * b)
    kin, why = core_kinematics(core_series(g, x), None, Nx, Ny, b)
    assert why is None and kin["ratio"] == pytest.approx(1.0, abs=1e-9)
    assert kin["periods"] == pytest.approx(WINDOW_PERIODS, abs=0.05)
    # from the first sample the same track gives half the speed: the window is what makes it glide
    assert core_kinematics(core_series(g, x), 0, Nx, Ny, b)[0]["ratio"] < 0.6
    # pinned throughout: ratio 0; a shear shorter than MIN_PERIODS periods: not measured
    assert core_kinematics(core_series(g, 0 * x), None, Nx, Ny, b)[0]["ratio"] == pytest.approx(0.0, abs=1e-12)
    short = g <= 3 * gp
    assert core_kinematics(core_series(g[short], x[short]), None, Nx, Ny, b)[0] is None


def test_read_up_to_the_reference_strain():
    c = counts([0] * 20 + [2] * 5 + [0] * 6)          # defects made at 0.1, gone again by 0.125
    assert REFERENCE_STRAIN == 0.13
    block = defect_class(c, True)
    assert block["class"] == "breakage" and block["class_strain"] == pytest.approx(0.13)
    assert block["excess"] == 0 and block["excess_max"] == 2 and block["first_excess_strain"] == pytest.approx(0.1)
    assert defect_class(c, True, at=0.095)["class"] == "glide"


def test_a_short_shear_is_read_at_its_end():
    c = truncated(counts([0] * 10 + [3] * 21), 0.048)    # defects from the frame at 0.05 on
    block = defect_class(c, True)
    assert block["class_strain"] == pytest.approx(0.045) and block["class"] == "glide"
    assert defect_class(truncated(counts([0] * 10 + [3] * 21), 0.05), True)["class"] == "breakage"
    assert defect_class(truncated(counts([0, 0]), -1.0), True)["class"] is None
