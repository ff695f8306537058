"""The analysis CLIs on a real tiny case: plots make readable PNGs, case_summary writes summary.json
atomically and refuses a case without done.json, yield_point prints JSON."""
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from analysis.io.files import ROOT  # noqa: E402

from analysis.run.lammps_run import run_case  # noqa: E402

pytestmark = pytest.mark.lammps

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def cli(command, *args):
    env = dict(os.environ, PYTHONPATH=str(ROOT), MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-m", "analysis", command, *map(str, args)], cwd=str(ROOT),
                          capture_output=True, text=True, timeout=120, env=env)


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    """Nx = 20, Ny = 10, mu = 0.3, fast shear to gamma = 0.14, through its first drop (~7 s)."""
    out = tmp_path_factory.mktemp("cli") / "case"
    run_case(out, Nx=20, Ny=10, mu=0.3, relax_steps=20000, rate=0.1, strain=0.14, out_every=500,
             snap_strain=0.035, timeout=300)
    return out


def test_plots(case):
    proc = cli("plots", case, "--all-frames")
    assert proc.returncode == 0, proc.stderr
    written = json.loads(proc.stdout)
    for name in ("series", "relaxed", "shear_last"):
        assert name in written
    pngs = [case / "series.png", case / "relaxed.png", case / "shear_last.png"]
    pngs += sorted(case.glob("shear_step*.png"))
    assert len(pngs) > 3
    import matplotlib.image as mpimg
    for png in pngs:
        data = png.read_bytes()
        assert data[:8] == PNG_MAGIC, png
        img = mpimg.imread(png)
        assert img.shape[0] > 300 and img.shape[1] > 600, (png, img.shape)
        assert np.std(img[..., :3]) > 0.05, png          # not blank


def test_case_summary(case):
    proc = cli("summary", case)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((case / "summary.json").read_text())
    assert not list(case.glob(".summary.json.*"))      # no temporary file left behind
    p, r = summary["parameters"], summary["results"]
    assert (p["Nx"], p["Ny"], p["alpha"], p["mu"], p["rate"], p["strain"]) == (20, 10, 0.93, 0.3, 0.1, 0.14)
    assert p["relax_steps"] == 20000 and summary["done"]["status"] == "complete"
    assert r["Zbar_end"] > 5 and r["Zbar_end"] <= 6
    core = r["core_relaxed"]
    assert core["found"] and 0 <= core["x"] < core["L"]
    assert r["yield"] is not None and r["yield"]["gamma"] > 0, r["yield_reason"]
    # the same numbers as the library
    from analysis.io.series import read_series
    from analysis.measures.yield_point import yield_from_series
    shear = read_series(case / "shear.csv")
    assert r["Zbar_end"] == shear["Zbar"][-1]
    assert r["yield"]["index"] == yield_from_series(shear).index


def test_case_summary_refuses_incomplete_case(case, tmp_path):
    partial = tmp_path / "partial"
    shutil.copytree(case, partial)
    (partial / "done.json").unlink()
    (partial / "summary.json").unlink(missing_ok=True)
    proc = cli("summary", partial)
    assert proc.returncode != 0
    assert "not complete" in proc.stderr and "done.json" in proc.stderr
    assert not (partial / "summary.json").exists()


def test_yield_point_cli(case):
    proc = cli("yield", case / "shear.csv")
    assert proc.returncode == 0, proc.stderr
    rep = json.loads(proc.stdout)
    assert set(rep) >= {"file", "samples", "params", "yield", "reason"}
    missing = cli("yield", case / "no_such.csv")
    assert missing.returncode != 0 and "no_such.csv" in missing.stderr


def test_generator_cli_bad_arguments(tmp_path):
    proc = cli("generator", "--Nx", "20", "--Ny", "9", "--alpha", "0.93", "-o", tmp_path / "x.data")
    assert proc.returncode != 0 and "Ny" in proc.stderr
    assert not (tmp_path / "x.data").exists()


def test_summary_keys_are_on_the_output_files_page(case):
    """Every top-level key of the tiny case's summary.json, and every key of its 'results', has a row in the
    summary.json section of docs/output-files.md (top-level table, then the results table)."""
    from page_tables import section_tables
    proc = cli("summary", case)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((case / "summary.json").read_text())
    tables = section_tables()["summary.json"]
    assert len(tables) == 2, f"docs/output-files.md, summary.json: {len(tables)} tables, expected 2"
    top, results = tables
    missing_top = [k for k in summary if k not in top]
    missing_results = [k for k in summary["results"] if k not in results]
    assert not missing_top, f"summary.json top-level keys missing from docs/output-files.md: {missing_top}"
    assert not missing_results, f"summary.json results keys missing from docs/output-files.md: {missing_results}"
