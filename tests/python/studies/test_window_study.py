"""analysis.studies.window on a synthetic finished case: a crystal that melts a patch 0.012 strain after the first
drop is glide for shorter windows and breakage from that window on, and a window past the end gives the
reference class (analysis.measures.classify): the class is read from the defect counts of the last frame inside the
window."""
import json

import numpy as np

from analysis.io.atom_types import BULK_TYPES
from analysis.measures.classify import classify_case
from analysis.reference.generator import build_atoms
from analysis.studies.window import truncated_classes

NX, NY, ALPHA, D = 24, 16, 0.93, 1.0e-3
G_STAR, G_BREAK, RATE_STEP = 0.01, 0.022, 1e-6     # strain of the first drop, of the breakage; strain per step


def frame_text(step, atoms, melt=False, seed=0):
    pos = atoms.positions.copy()
    if melt:       # a molten patch of radius 3 spacings in the lower crystal
        rng = np.random.default_rng(seed)
        centre = np.array([0.25 * NX * ALPHA * D, 4 * ALPHA * D])
        patch = np.isin(atoms.get_array("type"), BULK_TYPES) & (np.hypot(*(pos[:, :2] - centre).T) < 3 * ALPHA * D)
        r = 3 * ALPHA * D * np.sqrt(rng.random(patch.sum()))
        t = 2 * np.pi * rng.random(patch.sum())
        pos[patch, 0], pos[patch, 1] = centre[0] + r * np.cos(t), centre[1] + r * np.sin(t)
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
    steps = np.arange(0, 0.0301, 0.005) / RATE_STEP          # snapshots every 0.005 strain
    (cdir / "shear.dump").write_text("".join(
        frame_text(int(round(s)), atoms, melt=s * RATE_STEP >= G_BREAK, seed=k) for k, s in enumerate(steps)))
    gamma = np.arange(0, 0.0301, 0.0005)
    rows = ["step,time,gamma,sxy_top,syy_top,sxy_bot,syy_bot,Zbar,ke"]
    rows += [f"{int(round(g / RATE_STEP))},{g},{g},1e-4,1e-2,1e-4,1e-2,6,0" for g in gamma]
    (cdir / "shear.csv").write_text("\n".join(rows) + "\n")
    full = classify_case(cdir, has_yield=True)
    summary = {"results": {"yield": {"gamma": G_STAR}}, "sweep": full}
    (cdir / "summary.json").write_text(json.dumps(summary, default=float))
    return full


def test_window_decides_the_class(tmp_path):
    full = make_case(tmp_path / "case")
    assert full["class"] == "breakage" and full["n_disordered"] == 1 and full["n_dislocations"] == 1
    assert full["first_excess_strain"] == 0.025                 # the first frame past G_BREAK
    res = truncated_classes(tmp_path / "case", [0.005, 0.011, 0.015, 0.1])
    assert res[0.005]["class"] == "glide" and res[0.011]["class"] == "glide"
    assert res[0.011]["class_strain"] == 0.02 and res[0.011]["excess_max"] == 0
    assert res[0.015]["class"] == "breakage" and res[0.015]["excess_max"] == 1
    assert res[0.1]["class"] == full["class"] and res[0.1]["class_strain"] == full["class_strain"]


def test_no_first_drop_is_skipped(tmp_path):
    make_case(tmp_path / "case")
    summary = json.loads((tmp_path / "case" / "summary.json").read_text())
    summary["results"]["yield"] = None
    (tmp_path / "case" / "summary.json").write_text(json.dumps(summary))
    assert truncated_classes(tmp_path / "case", [0.01]) is None
