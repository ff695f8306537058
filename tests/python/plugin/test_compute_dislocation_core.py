"""compute dislocation/core: the core's unwrapped x, width and defect counts, against analysis/measures/core.py.

Reference: analysis.measures.core.find_core on a full-precision dump of the same step (the same rule: bulk particles
with != 6 contacts within one row pitch of the interface line, clustered on the periodic circle, the largest
cluster's arc mean). Agreement asked: x and width to 1e-12 L, the three counts exactly. The deck's own
CSV columns are checked against its default-precision (%g) dumps to 1e-6 L.
"""
import math

import numpy as np
import pytest

from analysis.measures.core import find_core
from analysis.io.dump import read_dump
from analysis.io.series import read_series
from lmp_helpers import empty_box_script, expect_error, lattice_script, model_script, run_case, run_script, thermo_rows

pytestmark = pytest.mark.lammps

NX, NY = 24, 10            # 245 particles; the relaxed core holds ~10 defect particles
CASE = dict(Nx=NX, Ny=NY, alpha=0.93, mu=0.1, relax_steps=3000, out_every=500)
TOL_X = 1e-12              # of L, full-precision dumps
COLS = ["c_core[1]", "c_core[2]", "c_core[3]", "c_core[4]", "c_core[5]"]


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    """Three short deck runs: 'relaxed' (3000 relaxation steps, one shear step), 'gliding' (strain 0.04 at
    rate 0.5/s: the core has moved), 'sheared' (strain 0.3 at 20/s: the crystal flows, many defects)."""
    base = tmp_path_factory.mktemp("cases")
    run_case(base / "relaxed", rate=1.0e-3, strain=1.0e-9, **CASE)
    run_case(base / "gliding", nprocs=2, rate=0.5, strain=0.04, snap_strain=0.01, **CASE)
    run_case(base / "sheared", nprocs=2, rate=20.0, strain=0.3, snap_strain=0.3, **CASE)
    return {name: base / name for name in ("relaxed", "gliding", "sheared")}


# after read_restart the contact model is defined again (pair granular does not restore its cutoff from a
# restart file, see test_compute_coord_mean.py)
CHECK = """{head}plugin load ${{plugin}}
read_restart {restart}
reset_timestep 0
comm_modify vel yes
{model}
compute coord bulk coord/mean
compute core bulk dislocation/core coord bottom top
thermo_style custom step c_core[1] c_core[2] c_core[3] c_core[4] c_core[5]
thermo_modify format float %.17g
thermo {every}
dump d all custom {every} core.dump id type x y radius c_coord
dump_modify d sort id format float %.17g
run 0
{more}
"""

INTEGRATE = """fix integrate bulk nve/sphere
fix plane all enforce2d
run {steps}
"""


def run_check(restart, workdir, nprocs=1, grid=None, steps=0, every=200, more=None):
    head = f"processors {grid}\n" if grid else ""
    if more is None:
        more = INTEGRATE.format(steps=steps) if steps else ""
    script = CHECK.format(head=head, restart=restart, model=model_script(), every=every, more=more)
    out = run_script(script, workdir, nprocs=nprocs, timeout=120).stdout
    rows = {}
    for row in thermo_rows(out):
        rows[int(row["Step"])] = row       # step 0 appears in both runs' setup; same values
    return rows, read_dump(workdir / "core.dump")


def wrap(x, frame):
    xlo, xhi = frame["box"][0]
    return xlo + math.fmod(x - xlo, xhi - xlo) % (xhi - xlo)


def assert_matches_python(row, frame, tol=TOL_X):
    core = find_core(frame)
    length = frame["box"][0, 1] - frame["box"][0, 0]
    assert core is not None
    assert row["c_core[3]"] == core.n_defects
    assert row["c_core[4]"] == core.n
    assert row["c_core[5]"] == core.n_clusters
    dx = wrap(row["c_core[1]"], frame) - core.x
    dx -= length * round(dx / length)
    assert abs(dx) <= tol * length, (dx / length, row, core)
    assert abs(row["c_core[2]"] - core.width) <= tol * length
    return core


@pytest.mark.parametrize("state", ["relaxed", "gliding", "sheared"])
def test_matches_analysis_core(cases, tmp_path, state):
    rows, frames = run_check(cases[state] / "final.restart", tmp_path, nprocs=2, steps=600)
    assert [f["timestep"] for f in frames] == [0, 200, 400, 600]
    cores = [assert_matches_python(rows[f["timestep"]], f) for f in frames]
    assert all(c.n_clusters == 1 and 5 <= c.n_defects <= 30 for c in cores)     # one compact core


A = 0.93e-3
H_ROW = math.sqrt(3.0) / 2.0 * A
KEYWORDS = {
    # gap below the defects' spacing: many clusters of 1-2 particles, ties broken by width, then by order
    "small_gap": (None, 0.3 * A),
    # a band of 2.5 rows takes in the next rows too (the core stays confined to the two interface rows)
    "wide_band": (2.5 * H_ROW, 3.0 * A),
    # a gap as long as the box: no cut anywhere, the defects ring the box (circular mean, width L)
    "ring": (None, NX * A),
}


@pytest.mark.parametrize("state", ["relaxed", "sheared"])
@pytest.mark.parametrize("case", list(KEYWORDS), ids=list(KEYWORDS))
def test_keywords_match_analysis_core(cases, tmp_path, case, state):
    band, gap = KEYWORDS[case]
    words = (f" band {band!r}" if band else "") + f" gap {gap!r}"
    script = CHECK.format(head="", restart=cases[state] / "final.restart", model=model_script(), every=1,
                          more="").replace("coord bottom top\n", f"coord bottom top{words}\n")
    assert words in script
    rows = {int(r["Step"]): r for r in thermo_rows(run_script(script, tmp_path, timeout=120).stdout)}
    frame = read_dump(tmp_path / "core.dump")[0]
    core = find_core(frame, band=band, cluster_gap=gap)
    row = rows[0]
    length = frame["box"][0, 1] - frame["box"][0, 0]
    assert (row["c_core[3]"], row["c_core[4]"], row["c_core[5]"]) == (core.n_defects, core.n, core.n_clusters)
    dx = wrap(row["c_core[1]"], frame) - core.x
    assert abs(dx - length * round(dx / length)) <= TOL_X * length
    assert abs(row["c_core[2]"] - core.width) <= TOL_X * length
    if case == "small_gap":
        assert core.n_clusters > 3
    if case == "ring":
        assert core.n_clusters == 1 and core.width == length
    if case == "wide_band":
        assert core.n_defects == find_core(frame).n_defects


@pytest.mark.parametrize("state", ["relaxed", "sheared"])
def test_same_on_one_and_two_ranks(cases, tmp_path, state):
    """x and y processor splits: the defect set is gathered and sorted, so run 0 gives bitwise the same
    vector; after 600 MD steps trajectories differ by round-off only (1e-12 L asked)."""
    ref, _ = run_check(cases[state] / "final.restart", tmp_path / "one", nprocs=1, steps=600)
    for grid in ("2 1 1", "1 2 1"):
        rows, frames = run_check(cases[state] / "final.restart", tmp_path / grid.replace(" ", ""), nprocs=2,
                                 grid=grid, steps=600)
        for col in COLS:
            assert rows[0][col] == ref[0][col], (grid, col)
        length = frames[0]["box"][0, 1] - frames[0]["box"][0, 0]
        for step in (200, 400, 600):
            for col in COLS[2:]:
                assert rows[step][col] == ref[step][col], (grid, step, col)
            for col in COLS[:2]:
                assert abs(rows[step][col] - ref[step][col]) <= TOL_X * length, (grid, step, col)


def test_deck_csv_columns(cases):
    """The deck's CSVs carry core_x (unwrapped) and core_n; their last rows match analysis.measures.core on the
    deck's own dumps (positions written with 6 significant digits: 1e-6 L)."""
    for state, csv, dump in (("relaxed", "relax.csv", "relaxed.dump"), ("gliding", "shear.csv", "shear.dump")):
        s = read_series(cases[state] / csv)
        assert "core_x" in s.dtype.names and "core_n" in s.dtype.names
        frame = read_dump(cases[state] / dump)[-1]
        assert s["step"][-1] == frame["timestep"]
        core = find_core(frame)
        length = frame["box"][0, 1] - frame["box"][0, 0]
        assert s["core_n"][-1] == core.n_defects
        dx = wrap(s["core_x"][-1], frame) - core.x
        assert abs(dx - length * round(dx / length)) <= 1e-6 * length
    s = read_series(cases["gliding"] / "shear.csv")
    assert np.all(s["core_n"] > 0) and np.all(np.isfinite(s["core_x"]))
    # unwrapped: no jump of about L between rows, and the core has moved
    length = NX * 0.93e-3
    assert np.abs(np.diff(s["core_x"])).max() < 0.25 * length
    assert abs(s["core_x"][-1] - s["core_x"][0]) > 2 * 0.93e-3


TRANSLATE = """fix translate all move linear {v} 0.0 0.0
run {steps}
"""


@pytest.mark.parametrize("nprocs", [1, 2])
def test_unwrapped_under_rigid_translation(cases, tmp_path, nprocs):
    """A rigid translation keeps every contact: the unwrapped x must advance by v*t, across the periodic
    boundary more than once, while the wrapped position still matches analysis.measures.core."""
    v, steps, every = 4.0, 1500, 100            # v*dt*steps = 0.0534 m = 2.4 L
    rows, frames = run_check(cases["relaxed"] / "final.restart", tmp_path, nprocs=nprocs, every=every,
                             more=TRANSLATE.format(v=v, steps=steps))
    x0 = rows[0]["c_core[1]"]
    dt = 8.9e-6
    length = frames[0]["box"][0, 1] - frames[0]["box"][0, 0]
    for f in frames:
        step = f["timestep"]
        assert rows[step]["c_core[1]"] == pytest.approx(x0 + v * dt * step, abs=1e-9 * length)
        assert_matches_python(rows[step], f, tol=1e-9)
    assert rows[steps]["c_core[1]"] - x0 > 2 * length


RESTART_A = TRANSLATE + "write_restart moved.restart\n"
RESTART_B = """plugin load ${{plugin}}
read_restart {restart}
comm_modify vel yes
{model}
compute coord bulk coord/mean
compute core bulk dislocation/core coord bottom top
thermo_style custom step c_core[1]
thermo_modify format float %.17g
thermo 100
fix translate all move linear {v} 0.0 0.0
run 300
"""


def test_unwrapping_survives_a_restart_file(cases, tmp_path):
    v = 4.0
    rows_a, _ = run_check(cases["relaxed"] / "final.restart", tmp_path, every=100,
                          more=RESTART_A.format(v=v, steps=800))
    out = run_script(RESTART_B.format(restart=tmp_path / "moved.restart", model=model_script(), v=v),
                     tmp_path / "b", timeout=120).stdout
    rows_b = {int(r["Step"]): r["c_core[1]"] for r in thermo_rows(out)}
    x0 = rows_a[0]["c_core[1]"]
    length = NX * 0.93e-3
    assert rows_a[800]["c_core[1]"] - x0 > length          # it went round once before the restart
    assert rows_b[800] == rows_a[800]["c_core[1]"]
    assert rows_b[1100] == pytest.approx(x0 + v * 8.9e-6 * 1100, abs=1e-9 * length)


def test_no_core_in_the_control_crystal(tmp_path):
    """dislocation no: no defect in the interface band, so x and width are NaN and the counts 0, in the
    compute and in the deck's CSV."""
    out = tmp_path / "control"
    run_case(out, dislocation="no", rate=1.0e-3, strain=1.0e-9, **CASE)
    s = read_series(out / "relax.csv")
    assert np.all(s["core_n"][1:] == 0) and np.all(np.isnan(s["core_x"][1:]))
    assert find_core(read_dump(out / "relaxed.dump")[-1]) is None
    rows, _ = run_check(out / "final.restart", tmp_path / "check")
    assert math.isnan(rows[0]["c_core[1]"]) and math.isnan(rows[0]["c_core[2]"])
    assert rows[0]["c_core[3]"] == rows[0]["c_core[4]"] == rows[0]["c_core[5]"] == 0


# ---- errors ------------------------------------------------------------------------------------------------

BASE = lattice_script(6, 4) + model_script() + "compute coord bulk coord/mean\n"

BAD_ARGS = {
    "too_few": ("coord bottom", "Illegal compute dislocation/core command: expected"),
    "no_bottom": ("coord nosuch top", "Compute dislocation/core: bottom wall group nosuch does not exist"),
    "no_top": ("coord bottom nosuch", "Compute dislocation/core: top wall group nosuch does not exist"),
    "same_walls": ("coord bottom bottom", "Compute dislocation/core: bottom and top wall groups must differ"),
    "band_no_value": ("coord bottom top band", "Compute dislocation/core: keyword band needs a value"),
    "band_negative": ("coord bottom top band -1e-3", "Compute dislocation/core: band -1e-3 must be > 0"),
    "band_not_number": ("coord bottom top band wide", "Compute dislocation/core: band value 'wide' is not a number"),
    "gap_zero": ("coord bottom top gap 0", "Compute dislocation/core: gap 0 must be > 0"),
    "ideal_not_integer": ("coord bottom top ideal 5.5",
                          "Compute dislocation/core: ideal value '5.5' is not an integer"),
    "ideal_zero": ("coord bottom top ideal 0", "Compute dislocation/core: ideal 0 must be >= 1"),
    "unknown_keyword": ("coord bottom top width 1", "Compute dislocation/core: unknown keyword 'width'"),
}


@pytest.mark.parametrize("case", list(BAD_ARGS), ids=list(BAD_ARGS))
def test_bad_args(tmp_path, case):
    args, message = BAD_ARGS[case]
    expect_error(BASE + f"compute core bulk dislocation/core {args}\n", tmp_path, [message])


BAD_SETUP = {
    "no_coord_compute": ("compute core bulk dislocation/core nosuch bottom top\n",
                         "Compute dislocation/core: coordination compute nosuch does not exist"),
    "coord_not_peratom": ("compute ke all ke\ncompute core bulk dislocation/core ke bottom top\n",
                          "Compute dislocation/core: compute ke does not compute a per-atom vector"),
    "empty_bottom": ("group nobody empty\ncompute core bulk dislocation/core coord nobody top\n",
                     "Compute dislocation/core: bottom wall group nobody has no atoms"),
}


@pytest.mark.parametrize("case", list(BAD_SETUP), ids=list(BAD_SETUP))
def test_bad_setup(tmp_path, case):
    lines, message = BAD_SETUP[case]
    expect_error(BASE + lines + "thermo_style custom step c_core[1]\nrun 0\n", tmp_path, [message])


@pytest.mark.parametrize("boundary,dimension,message", [
    ("p f p", 3, "Compute dislocation/core requires dimension 2"),
    ("f f p", 2, "Compute dislocation/core requires a periodic x boundary"),
])
def test_bad_box(tmp_path, boundary, dimension, message):
    script = empty_box_script(boundary, dimension, dict(bulk=1, bottom=2, top=3))
    expect_error(script + "compute core bulk dislocation/core coord bottom top\n", tmp_path, [message])
