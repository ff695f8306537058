"""The rule of compute dislocation/core on its own (lammps_plugin/dislocation_core_rule.h, run on dump frames by
core_rule_check of tests/cpp, no LAMMPS) against analysis.measures.core.find_core on the same frames.

Frames: the two committed relaxed paper-size crystals (tests/data, 9030 atoms, one core each) and frames derived
from them and written here at %.17g: rigidly shifted along x so that the core sits on or across the periodic
boundary, some with x outside [xlo, xhi); extra defects sprinkled along the interface (many clusters of
different sizes); every contact number raised by one (read with ideal 7). Parameters: the defaults, a small gap
(clusters of 1-2 particles, ties broken by width), a gap of L (a ring), a wide band, a band with no defect in it.

Asked: the three counts exactly (the same selection and clustering), y_int, x (minimum image) and width within
1e-12 L. The two sides evaluate the same formulas in double and differ in summation order only (numpy's pairwise
sums in np.mean against running sums in C++, for the wall rows' mean y and the arc mean), i.e. by n eps |value|
at most: below 2e-13 L for the at most few hundred terms here.
"""
import gzip
import math
import os
import subprocess

import numpy as np
import pytest

from analysis.io.files import ROOT

from analysis.io import atom_types
from analysis.run import lammps_run
from analysis.measures.core import find_core
from analysis.io.dump import read_dump

pytestmark = pytest.mark.lammps        # needs the plugin's build tree (core_rule_check), not lmp

DATA = ROOT / "tests" / "data"
CRYSTALS = ["relaxed_a0.91_mu0.1.dump.gz", "relaxed_a0.99_mu0.1.dump.gz"]
TOL = 1e-12                            # of L
INT_COLUMNS = {"id", "type"}


@pytest.fixture(scope="module")
def check_exe():
    path = os.environ.get("CORE_RULE_CHECK") or str(lammps_run.release_dirs()[1] / "tests" / "core_rule_check")
    if not os.access(path, os.X_OK):
        pytest.fail(f"core_rule_check {path} is not built (it is built with the plugin)")
    return path


def write_dump(path, frames):
    """Frames as a LAMMPS text dump, floats at %.17g (they read back exactly)."""
    with open(path, "w") as out:
        for f in frames:
            out.write(f"ITEM: TIMESTEP\n{f['timestep']}\nITEM: NUMBER OF ATOMS\n{f['natoms']}\n")
            out.write(f"ITEM: BOX BOUNDS {' '.join(f['boundary'])}\n")
            for lo, hi in f["box"]:
                out.write(f"{lo:.17g} {hi:.17g}\n")
            out.write(f"ITEM: ATOMS {' '.join(f['names'])}\n")
            cols = [f["columns"][n] for n in f["names"]]
            fmt = " ".join("%d" if n in INT_COLUMNS else "%.17g" for n in f["names"])
            np.savetxt(out, np.column_stack(cols), fmt=fmt)


def derived(frame, timestep, x=None, coord=None):
    columns = dict(frame["columns"])
    if x is not None:
        columns["x"] = x
    if coord is not None:
        columns["c_coord"] = coord
    return dict(frame, timestep=timestep, columns=columns)


@pytest.fixture(scope="module")
def frames(tmp_path_factory):
    """{name: (dump path, its frames)}: per crystal the frame itself and the derived frames (module doc)."""
    base = tmp_path_factory.mktemp("frames")
    out = {}
    for name in CRYSTALS:
        (base / name).write_bytes(gzip.decompress((DATA / name).read_bytes()))
        f = read_dump(base / name)[0]
        c = f["columns"]
        xlo, xhi = f["box"][0]
        length = xhi - xlo
        core = find_core(f)
        # shifts putting the core's centre, or about its first or its last particle, on the boundary (wrapped
        # here), and plain ones leaving x outside the box (wrapped by both sides)
        to_boundary = [xhi - core.x, xhi - core.x + 0.5 * core.width, xhi - core.x - 0.5 * core.width]
        shifts = to_boundary + [0.25 * length, -0.5 * length, 1.5 * length, -to_boundary[0]]
        derived_frames = [derived(f, k + 1, x=c["x"] + s if k >= 3 else xlo + np.mod(c["x"] + s - xlo, length))
                          for k, s in enumerate(shifts)]
        # extra defects along the interface, 5 to 60 of them
        rng = np.random.default_rng(27)
        h = math.sqrt(3.0) / 2.0 * core.spacing
        near = np.nonzero((c["type"] == atom_types.BULK) & (np.abs(c["y"] - core.y) <= h))[0]
        for k, extra in enumerate((5, 12, 25, 60)):
            coord = c["c_coord"].copy()
            coord[rng.choice(near, size=extra, replace=False)] = 4.0
            derived_frames.append(derived(f, 100 + k, coord=coord))
        stem = name.removesuffix(".dump.gz")
        out[stem] = (base / f"{stem}.derived.dump", [f] + derived_frames)
        write_dump(out[stem][0], out[stem][1])
        # ideal 7 on contact numbers one higher
        out[stem + "+1"] = (base / f"{stem}.plus1.dump", [derived(f, 0, coord=c["c_coord"] + 1.0)])
        write_dump(out[stem + "+1"][0], out[stem + "+1"][1])
    return out


def run_check(exe, path, **params):
    args = [exe, str(path), str(atom_types.BULK), str(atom_types.BOTTOM), str(atom_types.TOP)]
    for key, value in params.items():
        args += [key, repr(value)]
    out = subprocess.run(args, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    rows = []
    for line in out.stdout.splitlines():
        step, y, x, width, ndefects, ncore, nclusters = line.split()
        rows.append(dict(step=int(step), y=float(y), x=float(x), width=float(width), n_defects=int(ndefects),
                         n=int(ncore), n_clusters=int(nclusters)))
    return rows


def compare(row, frame, **params):
    """The C++ row against find_core on the same frame; returns find_core's Core (None without defects)."""
    core = find_core(frame, **params)
    length = frame["box"][0, 1] - frame["box"][0, 0]
    assert row["step"] == frame["timestep"]
    if core is None:
        assert (row["n_defects"], row["n"], row["n_clusters"]) == (0, 0, 0)
        assert math.isnan(row["x"]) and math.isnan(row["width"])
        return None
    assert (row["n_defects"], row["n"], row["n_clusters"]) == (core.n_defects, core.n, core.n_clusters), core
    dx = row["x"] - core.x
    dx -= length * round(dx / length)
    assert abs(dx) <= TOL * length, (dx / length, row, core)
    assert abs(row["width"] - core.width) <= TOL * length, (row, core)
    assert abs(row["y"] - core.y) <= TOL * length, (row, core)
    return core


@pytest.mark.parametrize("name", [n.removesuffix(".dump.gz") for n in CRYSTALS])
def test_rule_matches_analysis_core(check_exe, frames, name):
    """Default band and gap, every frame: one core, wherever it sits relative to the periodic boundary."""
    path, fs = frames[name]
    rows = run_check(check_exe, path)
    assert len(rows) == len(fs)
    cores = [compare(row, f) for row, f in zip(rows, fs)]
    length = fs[0]["box"][0, 1] - fs[0]["box"][0, 0]
    assert all(c.n_clusters == 1 for c in cores[:8])
    # the shifted frames' cores: on the boundary, and across it (the arc from the first particle passes xhi)
    xhi = fs[0]["box"][0, 1]
    assert any(abs(c.x - fs[0]["box"][0, 0]) < 1e-9 * length or abs(c.x - xhi) < 1e-9 * length for c in cores[1:4])
    assert all(c.n_clusters > 1 for c in cores[-3:])               # sprinkled defects: several clusters
    # the same defects with every contact number one higher and ideal 7
    path, (frame,) = frames[name + "+1"]
    (row,) = run_check(check_exe, path, ideal=7)
    assert compare(row, frame, ideal=7) == cores[0]


PARAMS = {
    # below the defects' spacing: clusters of 1-2 particles, ties in size broken by width, then by order
    "small_gap": lambda a, h, length: dict(cluster_gap=0.3 * a),
    # no cut anywhere: the defects ring the box (circular mean, width L)
    "ring": lambda a, h, length: dict(cluster_gap=length),
    # 2.5 rows: the next rows too
    "wide_band": lambda a, h, length: dict(band=2.5 * h),
    # 0.1 row pitch: the interface rows sit at y_int -/+ h/2, no defect in the band
    "narrow_band": lambda a, h, length: dict(band=0.1 * h),
}


@pytest.mark.parametrize("case", list(PARAMS))
@pytest.mark.parametrize("name", [n.removesuffix(".dump.gz") for n in CRYSTALS])
def test_parameters_match_analysis_core(check_exe, frames, name, case):
    path, fs = frames[name]
    a = find_core(fs[0]).spacing
    length = fs[0]["box"][0, 1] - fs[0]["box"][0, 0]
    params = PARAMS[case](a, math.sqrt(3.0) / 2.0 * a, length)
    exe_params = {"gap" if k == "cluster_gap" else k: v for k, v in params.items()}
    rows = run_check(check_exe, path, **exe_params)
    cores = [compare(row, f, **params) for row, f in zip(rows, fs)]
    if case == "small_gap":
        assert all(c.n_clusters > 3 for c in cores)
    if case == "ring":
        assert all(c.n_clusters == 1 and c.width == length for c in cores)
    if case == "narrow_band":
        assert all(c is None for c in cores)
