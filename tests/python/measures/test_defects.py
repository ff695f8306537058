"""analysis.measures.defects counts lattice defects exactly on constructed crystals with known answers: no defect in a
perfect crystal under affine shear to gamma = 0.05 and 0.15 (where psi6 already reads 2.25 gamma^2 of
disorder), one dislocation in the bicrystal, three with a dipole added, a vacancy as one point defect, a
molten patch as one disordered cluster; and one dislocation in the relaxed paper-size crystals of the grid
(the committed relaxed frames at alpha 0.91 and 0.99, the narrowest and widest cores)."""
import gzip
import math

import numpy as np
import pytest

from analysis.measures.defects import find_defects
from analysis.io.dump import iter_dump
from analysis.reference.generator import box_bounds, build_atoms
from analysis.measures.hexatic import psi6_summary

from analysis.io.files import ROOT  # noqa: E402
DATA = ROOT / "tests" / "data"
NX, NY, ALPHA = 150, 60, 0.93
A = ALPHA * 1e-3
H_ROW = math.sqrt(3.0) / 2.0 * A


def frame(dislocation=True, gamma=0.0, nx=NX, ny=NY, alpha=ALPHA):
    at = build_atoms(nx, ny, alpha, dislocation=dislocation)
    (xl, xh), (yl, yh), _ = box_bounds(nx, ny, alpha)
    pos = at.positions.copy()
    pos[:, 0] = xl + np.mod(pos[:, 0] + gamma * (pos[:, 1] - pos[:, 1].min()) - xl, xh - xl)
    return {"box": np.array([[xl, xh], [yl, yh], [-1e-3, 1e-3]]),
            "columns": {"x": pos[:, 0], "y": pos[:, 1], "type": at.get_array("type").astype(np.int64)}}


def edge_field(x, y, x0, y0, b, nu=1.0 / 3.0):
    """Displacement of a Volterra edge dislocation with Burgers vector (b, 0) at (x0, y0), isotropic elasticity
    (branch cut along -x from the core)."""
    dx, dy = x - x0, y - y0
    r2 = dx * dx + dy * dy
    ux = b / (2 * np.pi) * (np.arctan2(dy, dx) + dx * dy / (2 * (1 - nu) * r2))
    uy = -b / (2 * np.pi) * ((1 - 2 * nu) / (4 * (1 - nu)) * np.log(r2 / A ** 2) + (dx * dx - dy * dy) / (4 * (1 - nu) * r2))
    return ux, uy


def add_dipole(f, x1, sep, row):
    """A glide dipole: +b at x1 and -b at x1 + sep (b = a along x), both between rows `row` and row + 1 of the
    lower crystal; the cut between them is a slip of one lattice spacing."""
    c = f["columns"]
    bulk = c["type"] == 1
    y0 = (row + 1.5) * H_ROW
    x, y = c["x"].copy(), c["y"].copy()
    u1 = edge_field(x, y, x1, y0, A)
    u2 = edge_field(x, y, x1 + sep, y0, -A)
    x[bulk] += (u1[0] + u2[0])[bulk]
    y[bulk] += (u1[1] + u2[1])[bulk]
    c["x"], c["y"] = x, y
    return f


def test_affine_shear_of_a_perfect_crystal_has_no_defect():
    for gamma in (0.0, 0.05, 0.15, -0.15):
        f = frame(dislocation=False, gamma=gamma)
        d = find_defects(f)
        assert d.defects == [] and d.burgers_total == (0, 0), (gamma, d.counts())
        assert np.all(d.coordination == 6)
    # the distortion measure reads the same crystals as disordered: 1 - psi6 = 2.25 gamma^2 (issue #31)
    loss = 1.0 - psi6_summary(frame(dislocation=False, gamma=0.15))["local"]
    assert loss == pytest.approx(2.25 * 0.15 ** 2, rel=0.1)


def test_bicrystal_holds_one_dislocation_at_the_interface():
    for gamma in (0.0, 0.05, 0.15):
        d = find_defects(frame(gamma=gamma))
        assert d.counts() == dict(n_dislocations=1, n_point=0, n_disordered=0, disordered_sites=0,
                                  defect_sites=d.defects[0].sites)
        core = d.defects[0]
        assert core.kind == "dislocation" and core.units == 1 and core.burgers in ((1, 0), (-1, 0))
        assert abs(core.rows_from_glide_plane) < 1.0
        assert core.n5 == 1 and core.n7 == 1
        assert d.burgers_total == core.burgers


def test_added_dipole_gives_three():
    f = add_dipole(frame(gamma=0.05), x1=0.2 * NX * A + 0.13 * A, sep=12 * A, row=8)
    d = find_defects(f)
    assert d.n_dislocations == 3 and d.n_point == 0 and d.n_disordered == 0, d.counts()
    burgers = sorted(x.burgers for x in d.defects)
    assert d.burgers_total == find_defects(frame(gamma=0.05)).burgers_total   # a dipole adds no net b
    assert len(burgers) == 3 and sum(b[0] for b in burgers) in (1, -1)
    rows = sorted(abs(x.rows_from_glide_plane) for x in d.defects)
    assert rows[0] < 1.0 and rows[1] > 15 and rows[2] > 15       # the dipole lies 20 rows below the glide plane


@pytest.mark.parametrize("gamma", [0.0, 0.15])
@pytest.mark.parametrize("where", [(40, 5), (100, 20), (10, 45)])
def test_vacancy_is_one_point_defect(gamma, where):
    f = frame(dislocation=False, gamma=gamma)
    c = f["columns"]
    col, row = where
    k = row * NX + col                      # ids run row by row (analysis.reference.generator)
    assert c["type"][k] == 1
    keep = np.arange(len(c["x"])) != k
    f["columns"] = {n: v[keep] for n, v in c.items()}
    d = find_defects(f)
    assert d.counts()["n_dislocations"] == 0 and d.n_point == 1 and d.n_disordered == 0, d.counts()
    assert d.defects[0].burgers == (0, 0)
    assert abs(d.defects[0].x - c["x"][k]) < 1.5 * A and abs(d.defects[0].y - c["y"][k]) < 1.5 * A


def test_molten_patch_is_one_disordered_cluster():
    f = frame(gamma=0.05)
    c = f["columns"]
    centre = np.array([0.15 * NX * A, 12 * H_ROW])
    r = np.hypot(c["x"] - centre[0], c["y"] - centre[1])
    patch = (c["type"] == 1) & (r < 6 * A)
    rng = np.random.default_rng(7)
    npatch = int(patch.sum())
    rr = 6 * A * np.sqrt(rng.random(npatch))
    th = 2 * np.pi * rng.random(npatch)
    c["x"] = c["x"].copy()
    c["y"] = c["y"].copy()
    c["x"][patch] = centre[0] + rr * np.cos(th)
    c["y"][patch] = centre[1] + rr * np.sin(th)
    d = find_defects(f)
    assert d.n_disordered == 1 and d.n_dislocations == 1 and d.n_point == 0, d.counts()
    molten = [x for x in d.defects if x.kind == "disordered"][0]
    assert molten.sites >= 0.6 * npatch
    assert abs(molten.x - centre[0]) < 2 * A and abs(molten.y - centre[1]) < 2 * A
    assert 8 < molten.extent_x < 16                              # the patch is 12 spacings across


@pytest.mark.parametrize("name", ["relaxed_a0.91_mu0.1.dump.gz", "relaxed_a0.99_mu0.1.dump.gz"])
def test_relaxed_paper_size_crystal_holds_one_dislocation(name, tmp_path):
    path = tmp_path / name.removesuffix(".gz")
    path.write_bytes(gzip.decompress((DATA / name).read_bytes()))
    f = list(iter_dump(path))[-1]
    d = find_defects(f)
    assert d.counts()["n_dislocations"] == 1 and d.n_point == 0 and d.n_disordered == 0, d.counts()
    core = d.defects[0]
    assert abs(core.rows_from_glide_plane) < 1.0
    assert abs((core.x - f["box"][0, 0]) / (f["box"][0, 1] - f["box"][0, 0]) - 0.5) < 0.1   # at the centre


def test_bad_frame_is_refused():
    f = frame()
    f["columns"]["type"] = np.ones_like(f["columns"]["type"])
    with pytest.raises(ValueError, match="bottom-wall"):
        find_defects(f)
