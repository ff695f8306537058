"""analysis.window_study on a synthetic finished case: a crystal whose Z-bar falls 0.012 strain after the
first drop is glide for shorter windows and breakage from that window on, D_psi comes from the last frame
inside the window, and a window past the end reproduces the full classifier (analysis.classify)."""
import json

import numpy as np

from analysis.atom_types import BULK_TYPES
from analysis.classify import classify_case
from analysis.coordination import geometric_zbar
from analysis.dump import read_dump
from analysis.generator import build_atoms
from analysis.window_study import truncated_classes

NX, NY, ALPHA, D = 12, 8, 0.93, 1.0e-3
G_STAR, G_BREAK, RATE_STEP = 0.01, 0.022, 1e-6     # strain of the first drop, of the breakage; strain per step


def frame_text(step, atoms, jitter=0.0, seed=0):
    pos = atoms.positions.copy()
    rng = np.random.default_rng(seed)
    bulk = np.isin(atoms.get_array("type"), BULK_TYPES)
    pos[bulk, :2] += jitter * D * rng.standard_normal((bulk.sum(), 2))
    length = NX * ALPHA * D
    height = np.sqrt(3.0) * (NY + 1) * ALPHA * D / 2.0
    head = (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(atoms)}\nITEM: BOX BOUNDS pp ff pp\n"
            f"0 {length}\n0 {height}\n{-D} {D}\nITEM: ATOMS id type x y radius\n")
    return head + "".join(f"{i} {t} {x:.9g} {y:.9g} {D / 2}\n" for i, t, (x, y, _) in
                          zip(atoms.get_array("id"), atoms.get_array("type"), pos))


def make_case(cdir):
    cdir.mkdir()
    atoms = build_atoms(NX, NY, ALPHA, D)
    (cdir / "relaxed.dump").write_text(frame_text(0, atoms))
    # snapshots every 0.005 strain; from G_BREAK on the crystal is disordered (psi6 falls)
    steps = np.arange(0, 0.0301, 0.005) / RATE_STEP
    (cdir / "shear.dump").write_text("".join(
        frame_text(int(round(s)), atoms, jitter=0.15 if s * RATE_STEP >= G_BREAK else 0.0, seed=k)
        for k, s in enumerate(steps)))
    z_intact = geometric_zbar(read_dump(cdir / "relaxed.dump")[0])[0]
    gamma = np.arange(0, 0.0301, 0.0005)
    zbar = np.where(gamma >= G_BREAK, z_intact - 0.5, z_intact)
    rows = ["step,time,gamma,sxy_top,syy_top,sxy_bot,syy_bot,Zbar,ke"]
    rows += [f"{int(round(g / RATE_STEP))},{g},{g},1e-4,1e-2,1e-4,1e-2,{z:.10g},0" for g, z in zip(gamma, zbar)]
    (cdir / "shear.csv").write_text("\n".join(rows) + "\n")
    full = classify_case(cdir, has_yield=True)
    summary = {"results": {"yield": {"gamma": G_STAR}}, "sweep": {"class": full["class"]}}
    (cdir / "summary.json").write_text(json.dumps(summary))
    return full


def test_window_decides_the_class(tmp_path):
    full = make_case(tmp_path / "case")
    assert full["class"] == "breakage"
    res = truncated_classes(tmp_path / "case", [0.005, 0.011, 0.015, 0.1])
    assert res[0.005]["class"] == "glide" and res[0.011]["class"] == "glide"
    assert res[0.005]["psi6_drop_per_column"] == 0.0          # the frame at 0.015 is still intact
    assert res[0.015]["class"] == "breakage" and res[0.015]["dz_per_column"] > 0.5
    assert res[0.015]["gamma_end"] <= G_STAR + 0.015
    assert res[0.1]["class"] == full["class"]
    assert np.isclose(res[0.1]["dz_per_column"], full["dz_per_column"])
    assert np.isclose(res[0.1]["psi6_drop_per_column"], full["psi6_drop_per_column"])


def test_no_first_drop_is_skipped(tmp_path):
    make_case(tmp_path / "case")
    summary = json.loads((tmp_path / "case" / "summary.json").read_text())
    summary["results"]["yield"] = None
    (tmp_path / "case" / "summary.json").write_text(json.dumps(summary))
    assert truncated_classes(tmp_path / "case", [0.01]) is None
