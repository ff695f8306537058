"""analysis.io.series, analysis.io.dump and analysis.measures.core on hand-made inputs (no LAMMPS)."""
import numpy as np
import pytest

from analysis.measures.core import find_core
from analysis.io.dump import DumpError, read_dump
from analysis.io.series import SeriesError, gamma_at_step, read_series, read_series_dict, wall_mean

HEADER = "step,time,gamma,sxy_top,syy_top,sxy_bot,syy_bot,Zbar,ke\n"


def test_series(tmp_path):
    f = tmp_path / "s.csv"
    f.write_text(HEADER + "100,0.1,0,1e-4,0.02,3e-4,0.04,6,1e-9\n200,0.2,0.001,2e-4,0.02,4e-4,0.04,5.9,2e-9\n"
                 "300,0.3,0.0")   # truncated last line, as from a run still writing
    s = read_series(f)
    assert len(s) == 2 and s["step"].dtype == np.int64 and list(s["step"]) == [100, 200]
    sxy, syy = wall_mean(s)
    assert np.allclose(sxy, [2e-4, 3e-4]) and np.allclose(syy, [0.03, 0.03])
    assert read_series_dict(f)["Zbar"][1] == 5.9
    assert gamma_at_step(300, s) == pytest.approx(0.002)
    # a smooth start: the strain is quadratic in the step at first, so a frame's strain is interpolated
    # between rows, not read off the end-to-end line; a resumed series repeats its restart step
    steps = [0, 100, 200, 300, 300, 400]
    gammas = [0.0, 0.0001, 0.0004, 0.0009, 0.0009, 0.0019]
    ramp = {"step": np.array(steps), "gamma": np.array(gammas)}
    assert gamma_at_step(150, ramp) == pytest.approx(0.00025)
    assert gamma_at_step(300, ramp) == pytest.approx(0.0009)
    assert gamma_at_step(500, ramp) == pytest.approx(0.0029)
    (tmp_path / "bad.csv").write_text("step,gamma\n1,2\n")
    with pytest.raises(SeriesError, match="missing column"):
        read_series(tmp_path / "bad.csv")



def test_series_core_columns_new_and_old(tmp_path):
    """The deck's rows end with core_x,core_n (compute dislocation/core); a CSV from before them reads too,
    with those columns NaN; 'nan' (no core) parses."""
    new = tmp_path / "new.csv"
    new.write_text(HEADER.strip() + ",core_x,core_n\n100,0.1,0,1e-4,0.02,3e-4,0.04,6,1e-9,0.0123,14\n"
                   "200,0.2,0.001,2e-4,0.02,4e-4,0.04,5.9,2e-9,-nan,0\n")
    s = read_series(new)
    assert s["core_x"][0] == 0.0123 and s["core_n"][0] == 14
    assert np.isnan(s["core_x"][1]) and s["core_n"][1] == 0
    old = tmp_path / "old.csv"
    old.write_text(HEADER + "100,0.1,0,1e-4,0.02,3e-4,0.04,6,1e-9\n")
    s = read_series(old)
    assert s.dtype.names[-2:] == ("core_x", "core_n") and np.isnan(s["core_x"]).all() and np.isnan(s["core_n"]).all()
    assert s["Zbar"][0] == 6.0
    assert "core_x" not in read_series(old, optional=()).dtype.names
    assert set(read_series_dict(old)) >= {"core_x", "core_n"}

def frame_text(step, rows, box=((0.0, 10.0), (0.0, 5.0), (-1.0, 1.0))):
    head = (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(rows)}\nITEM: BOX BOUNDS pp ff pp\n"
            + "".join(f"{lo} {hi}\n" for lo, hi in box) + "ITEM: ATOMS id type x y radius c_coord\n")
    return head + "".join(" ".join(str(v) for v in r) + "\n" for r in rows)


def test_dump_frames_and_truncation(tmp_path):
    rows = [(1, 2, 0.5, 0.5, 0.5, 0), (2, 1, 1.5, 2.5, 0.5, 6)]
    text = frame_text(0, rows) + frame_text(100, rows[::-1])
    f = tmp_path / "a.dump"
    f.write_text(text + frame_text(200, rows)[:-20])          # last frame cut short
    frames = read_dump(f)
    assert [fr["timestep"] for fr in frames] == [0, 100]
    assert frames[1]["columns"]["id"].tolist() == [2, 1] and frames[1]["columns"]["id"].dtype == np.int64
    assert frames[0]["box"].tolist() == [[0.0, 10.0], [0.0, 5.0], [-1.0, 1.0]]
    assert frames[0]["boundary"] == ["pp", "ff", "pp"]
    f.write_text(text + frame_text(200, rows)[:-3])           # cut inside the last atom line
    assert [fr["timestep"] for fr in read_dump(f)] == [0, 100]
    bad = tmp_path / "bad.dump"
    bad.write_text(text.replace("ITEM: NUMBER OF ATOMS", "ITEM: NUMBER OF ATOMZ", 1))
    with pytest.raises(DumpError):
        read_dump(bad)


def lattice_frame(nx=20, defect_cols=(), length=20.0):
    """A toy frame: bottom wall row (y = 1), 4 bulk rows, top wall row; bulk particles in the two middle
    rows at the given columns have 5 contacts."""
    a = length / nx
    rows, pid = [], 0
    ys = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    for r, y in enumerate(ys):
        for c in range(nx):
            pid += 1
            typ = 2 if r == 0 else 3 if r == len(ys) - 1 else 1
            z = 5 if (r in (2, 3) and c in defect_cols) else 6
            rows.append((pid, typ, (c + 0.25) * a, y, 0.5, 0 if typ != 1 else z))
    cols = np.array(rows, dtype=float)
    return {"timestep": 0, "box": np.array([[0.0, length], [0.0, 7.0], [-1, 1]]),
            "columns": {"id": cols[:, 0].astype(int), "type": cols[:, 1].astype(int), "x": cols[:, 2],
                        "y": cols[:, 3], "radius": cols[:, 4], "c_coord": cols[:, 5]}}


def test_core_middle_and_periodic_wrap():
    core = find_core(lattice_frame(defect_cols=range(8, 13)))
    assert core.x == pytest.approx((10 + 0.25) * 1.0) and core.n == 10 and core.y == pytest.approx(3.5)
    # a cluster across the periodic boundary (columns 18, 19, 0, 1): centre between columns 19 and 0, x = 19.75
    core = find_core(lattice_frame(defect_cols=(18, 19, 0, 1)))
    expected = np.mod(np.mean([18.25, 19.25, 20.25, 21.25]), 20.0)
    assert core.x == pytest.approx(expected)
    assert core.n_clusters == 1
    # the larger of two clusters wins
    core = find_core(lattice_frame(defect_cols=(2, 3, 12, 13, 14)))
    assert core.x == pytest.approx(13.25) and core.n_clusters == 2


def test_no_core():
    assert find_core(lattice_frame(defect_cols=())) is None
    f = lattice_frame(defect_cols=())
    f["columns"]["c_coord"][(f["columns"]["type"] == 1) & (f["columns"]["y"] == 2.0)] = 5  # far from the interface
    assert find_core(f) is None


def test_deck_parameters_read_both_pair_styles(tmp_path):
    """The material parameters come back from the echoed pair_coeff line of stock pair granular and of
    pair granular/hmt (the paper preset's pair; its E, nu and mu were missing from summary.json)."""
    from analysis.io.lammps_log import deck_parameters
    stock = "pair_coeff * * hertz/material 1.0e6 0.6 0.45 tangential mindlin NULL 1.0 0.116667 damping tsuji"
    for line in (stock, "pair_coeff * * 1.0e6 0.6 0.45 0.116667"):
        log = tmp_path / "log.lammps"
        log.write_text("pair_coeff * * ${E} ${e_pair} ${nu} ${mu}\n" + line + "\ntimestep 8.9e-6\n")
        p = deck_parameters(log)
        assert (p["E"], p["e_pair"], p["nu"], p["mu"], p["damping_model"]) == (1.0e6, 0.6, 0.45, 0.116667, "tsuji")
        assert p["dt"] == 8.9e-6
