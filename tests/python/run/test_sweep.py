"""The sweep (analysis.run, analysis.studies, `analysis sweep`): a tiny grid through LAMMPS partitions, kill-and-resume, atomic aggregation, the
glide/breakage classifier on synthetic series, psi6, and the mu_c bisection with a mocked case runner."""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from analysis.io.files import ROOT  # noqa: E402

from analysis.measures.classify import classify_series  # noqa: E402
from analysis.measures.coordination import geometric_zbar  # noqa: E402
from analysis.measures.hexatic import neighbour_pairs, psi6_summary  # noqa: E402
from analysis.run import presets  # noqa: E402
from analysis.studies import muc  # noqa: E402
from analysis.run.cases import is_finished  # noqa: E402
from analysis.run.launch import layout, write_driver  # noqa: E402
from analysis.results.sweep import CSV_COLUMNS, aggregate  # noqa: E402


PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def env():
    return dict(os.environ, PYTHONPATH=str(ROOT), MPLBACKEND="Agg")


def cli(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "analysis", "sweep", *map(str, args)], cwd=str(ROOT), env=env(),
                          capture_output=True, text=True, timeout=timeout)


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("tiny") / "sweep"
    proc = cli("run", "--preset", "tiny", "--out", out, "--np", 2, "--partitions", 2)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out, proc


@pytest.mark.lammps
def test_tiny_preset_runs_and_aggregates(tiny):
    out, proc = tiny
    p = presets.PRESETS["tiny"]
    names = {presets.case_name(a, m) for a in p["alphas"] for m in p["mus"]}
    assert len(names) == 4
    for n in names:
        assert is_finished(out / n)
        s = json.loads((out / n / "summary.json").read_text())
        assert s["sweep"]["class"] in ("glide", "breakage", "no-yield")
        assert s["parameters"]["Nx"] == 12 and s["parameters"]["Ny"] == 8
    # the cases went through a 2x1 partition launch of one driver
    cmd = (out / ".sweep" / "command.txt").read_text()
    assert "-partition 2x1" in cmd and "driver.lmp" in cmd
    assert (out / ".sweep" / "screen.partition.1").exists()
    rows = read_csv(out / "results.csv")
    assert sorted(r["case"] for r in rows) == sorted(names)
    assert set(rows[0]) == set(CSV_COLUMNS)
    for r in rows:
        assert r["Nx"] == "12" and float(r["wall_time_s"]) > 0 and r["class"]
    # Zbar recounted from a dump's positions and radii equals compute coord/mean's per-atom counts
    from analysis.io.dump import last_frame
    f = last_frame(out / sorted(names)[0] / "relaxed.dump")
    bulk = f["columns"]["type"] == 1
    assert geometric_zbar(f)[0] == pytest.approx(float(np.mean(f["columns"]["c_coord"][bulk])), abs=1e-12)
    # a second run skips everything
    before = {n: (out / n / "done.json").stat().st_mtime_ns for n in names}
    again = cli("run", "--preset", "tiny", "--out", out, "--no-progress")
    assert again.returncode == 0, again.stderr
    assert "0 launch(es)" in again.stderr
    assert before == {n: (out / n / "done.json").stat().st_mtime_ns for n in names}


@pytest.mark.lammps
def test_figures_from_tiny(tiny):
    out, _ = tiny
    proc = cli("figures", "--out", out)
    assert proc.returncode == 0, proc.stderr
    pngs = [Path(x) for x in proc.stdout.split()]
    # fig4_yield.png needs a case with a first drop, which the tiny preset need not have
    assert {"fig2b_zbar.png", "fig3_alpha0.93.png", "muc_vs_alpha.png"} <= {p.name for p in pngs}
    import matplotlib.image as mpimg
    # mu_c(alpha) draws a bracket only where the grid has a breakage case: the 12 x 8 crystal may make no
    # defect at mu = 0.3 (analysis.measures.classify)
    broken = any(r["class"] == "breakage" for r in read_csv(out / "results.csv"))
    for p in pngs:
        assert p.read_bytes()[:8] == PNG_MAGIC
        img = mpimg.imread(p)
        assert img.shape[0] > 300 and img.shape[1] > 500, (p, img.shape)
        rgb = img[..., :3]
        assert np.std(rgb) > 0.05, p                       # not blank
        # drawn content beyond white background and axes: some pixels are coloured (not grey); fig4 and
        # no_yield.png may hold only the one or two cases that have (or lack) a first drop
        coloured = np.mean(np.ptp(rgb, axis=-1) > 0.2)
        if p.name == "muc_vs_alpha.png" and not broken:
            continue
        assert coloured > (1e-3 if p.name in ("fig2b_zbar.png", "fig3_alpha0.93.png", "muc_vs_alpha.png") else 1e-4), p


def _lmp_pids_in(work):
    """lmp processes whose working directory is this sweep's .sweep folder (the ones this test started)."""
    pids = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            if os.readlink(d / "cwd") == str(work) and b"lmp" in (d / "cmdline").read_bytes():
                pids.append(int(d.name))
        except OSError:
            continue
    return pids


@pytest.mark.lammps
def test_kill_mid_case_then_resume(tmp_path):
    out = tmp_path / "sweep"
    # pair granular/hmt: the resumed case may take another place in its partition's list than before the kill,
    # and stock pair granular (LAMMPS 2023+) then does not read its contact history back; that case is refused
    # by design (test_resume_history.py), and which place it takes depends on the timing of the kill
    args = ["run", "--preset", "tiny", "--out", str(out), "--mus", "0.1", "0.3", "--set", "rate=0.1",
            "--set", "pair=granular/hmt", "--no-progress", "--keep-restarts"]

    def start_and_kill():
        """Start the sweep, kill it (ranks first) once a case is past a complete shear restart and another
        has finished; returns (victim, had_restart)."""
        proc = subprocess.Popen([sys.executable, "-m", "analysis", "sweep", *args], cwd=str(ROOT), env=env(),
                                start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        t0 = time.time()
        victim = None

        def complete_restart(cdir):
            """A shear restart of cdir followed by a later series row (so the restart was written whole)."""
            steps = [int(p.name.split(".")[1]) for p in cdir.glob("shear.*.restart")]
            if not steps:
                return False
            try:
                rows = (cdir / "shear.csv").read_text().splitlines()
                last = int(rows[-2].split(",")[0]) if len(rows) > 2 else -1   # the last line may be partial
            except (OSError, ValueError, IndexError):
                return False
            return last > max(steps)
        while time.time() - t0 < 300 and victim is None and proc.poll() is None:   # 300 s: the cores may be shared
            for cdir in sorted(out.glob("a*_mu*")):
                if (cdir / "done.json").exists():
                    continue
                if complete_restart(cdir) and any((c / "done.json").exists() for c in out.glob("a*_mu*")):
                    victim = cdir
                    break
            time.sleep(0.02)
        assert victim is not None, ("no case got past a shear restart with another finished within 300 s "
                                    f"(sweep exit status {proc.poll()})")
        # the deck itself writes done.json, so the LAMMPS ranks go first: a rank outliving the runner could
        # otherwise finish the victim. Open MPI puts its ranks in their own process group: found by pid.
        work = out / ".sweep"
        for pid in _lmp_pids_in(work):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        for _ in range(50):
            pids = _lmp_pids_in(work)
            if not pids:
                break
            for pid in pids:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
            time.sleep(0.1)
        assert not _lmp_pids_in(work)

        had_restart = {c.name for c in out.glob("a*_mu*")
                       if not (c / "done.json").exists() and list(c.glob("shear.*.restart"))}
        return victim, had_restart

    # the victim may still finish between its choice and the kill (the deck writes done.json itself): then
    # nothing was interrupted, and the scenario is run again from a fresh sweep directory
    for attempt in range(3):
        victim, had_restart = start_and_kill()
        if not (victim / "done.json").exists() or attempt == 2:
            break
        shutil.rmtree(out)
    assert victim.name in had_restart, "the killed case had no restart file"
    finished = {c.name: (c / "done.json").stat().st_mtime_ns for c in out.glob("a*_mu*") if (c / "done.json").exists()}
    unfinished = [c.name for c in out.glob("a*_mu*") if not (c / "done.json").exists()]
    assert finished and unfinished
    # aggregating now lists the finished cases only
    path, rows = aggregate(out)
    assert sorted(r["case"] for r in read_csv(path)) == sorted(finished)

    resumed = cli("run", *args[1:], timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert {n: (out / n / "done.json").stat().st_mtime_ns for n in finished} == finished   # untouched
    assert f"{victim.name}: resuming from shear." in resumed.stderr, resumed.stderr
    for n in had_restart:   # an interrupted case with a restart file continued from it
        assert f"{n}: resuming from shear." in resumed.stderr, resumed.stderr
    for n in set(unfinished) - had_restart:
        assert f"{n}: resuming" not in resumed.stderr
    all_cases = {presets.case_name(a, m) for a in (0.93, 0.97) for m in (0.1, 0.3)}
    for n in all_cases:
        assert is_finished(out / n), n
    rows = read_csv(out / "results.csv")
    assert sorted(r["case"] for r in rows) == sorted(all_cases)          # every case exactly once
    from analysis.io.series import read_series
    for n in had_restart:
        # a resumed case's series is whole: one row per step, strain up to the end
        s = read_series(out / n / "shear.csv")
        assert np.all(np.diff(s["step"]) > 0)
        final = json.loads((out / n / "done.json").read_text())["final_strain"]
        assert s["gamma"][-1] == pytest.approx(final, rel=1e-6)
        assert s["step"][0] == 0 and np.all(np.diff(s["step"]) <= 250 + 1)


@pytest.mark.lammps
def test_study_grid_controls_muc(tmp_path, tiny):
    """`study` on a copy of the tiny grid: the grid is reused (no launch), the control crystal runs, and
    mu_c is bisected to the preset's tolerance wherever the grid brackets it; study.json times each stage."""
    import shutil
    from analysis.results.sweep import muc_from_grid
    out, _ = tiny
    copy = tmp_path / "sweep"
    shutil.copytree(out, copy, ignore=shutil.ignore_patterns(".sweep"))
    proc = cli("study", "--preset", "tiny", "--out", copy, "--no-progress")
    assert proc.returncode == 0, proc.stderr
    rep = json.loads((copy / "study.json").read_text())
    assert rep["stages"]["grid"] == dict(cases=4, finished=4, failed=[], wall_s=rep["stages"]["grid"]["wall_s"])
    assert rep["stages"]["controls"]["finished"] == 1 and is_finished(copy / "a0.93_mu0.3_nodisl")
    spec = presets.PRESETS["tiny"]["study"]
    for alpha, (lo, hi) in muc_from_grid(read_csv(out / "results.csv")).items():
        m = rep["muc"][str(alpha)]
        if lo is None or hi is None:
            assert m["status"] == "no bracket in the grid"
        else:
            assert m["status"] == "bracketed" and lo <= m["lo"] < m["hi"] <= hi
            assert m["hi"] - m["lo"] <= spec["muc_tol"] + 1e-12
    rows = read_csv(copy / "results.csv")
    assert any(r["dislocation"] == "no" for r in rows)
    # a preset without a study is refused by name
    bad = cli("study", "--preset", "reduced", "--out", tmp_path / "x")
    assert bad.returncode != 0 and "defines no study" in bad.stderr


@pytest.mark.lammps
def test_summary_recomputed_when_analysis_code_changed(tmp_path, tiny):
    """A summary.json written by other analysis code (its analysis_digest differs) is not reused."""
    import shutil
    from analysis.results.case_summary import ANALYSIS_DIGEST
    from analysis.results.sweep import ensure_summary, summary_is_current
    out, _ = tiny
    case = tmp_path / "case"
    shutil.copytree(sorted(out.glob("a*_mu*"))[0], case)
    s = json.loads((case / "summary.json").read_text())
    assert s["analysis_digest"] == ANALYSIS_DIGEST and summary_is_current(case)
    s["analysis_digest"] = "0" * 16
    s["results"]["yield"] = "stale"
    (case / "summary.json").write_text(json.dumps(s))
    assert not summary_is_current(case)
    fresh = ensure_summary(case)
    assert fresh["analysis_digest"] == ANALYSIS_DIGEST and fresh["results"]["yield"] != "stale"
    assert summary_is_current(case)


@pytest.mark.lammps
def test_no_row_without_done_json(tmp_path, tiny):
    out, _ = tiny
    import shutil
    copy = tmp_path / "sweep"
    shutil.copytree(out, copy, ignore=shutil.ignore_patterns(".sweep"))
    victim = sorted(copy.glob("a*_mu*"))[0]
    (victim / "done.json").unlink()
    _, rows = aggregate(copy)
    assert victim.name not in [r["case"] for r in rows]
    assert len(rows) == 3


@pytest.mark.lammps
def test_csv_write_is_atomic(tmp_path, tiny, monkeypatch):
    out, _ = tiny
    path, rows = aggregate(out, tmp_path / "results.csv")
    good = path.read_text()
    # a crash in the middle of the write leaves the previous file whole and no temporary file
    real_fsync = os.fsync

    def boom(fd):
        raise OSError("disk went away")
    monkeypatch.setattr(os, "fsync", boom)
    with pytest.raises(OSError):
        aggregate(out, path)
    monkeypatch.setattr(os, "fsync", real_fsync)
    assert path.read_text() == good
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".results.csv")]
    # a reader polling during repeated writes only ever sees complete files
    seen, stop = [], threading.Event()

    def reader():
        while not stop.is_set():
            seen.append(path.read_text())
    t = threading.Thread(target=reader)
    t.start()
    for _ in range(20):
        aggregate(out, path)
    stop.set()
    t.join()
    assert seen and all(text == good for text in seen)


def test_classifier_on_synthetic_zbar():
    """Thresholds are per lattice column: per_column = N_bulk / Nx (~Ny) scales the per-particle change."""
    nx, ny = 100, 40
    nbulk = nx * ny - 181
    per_column = nbulk / nx
    g = np.linspace(0, 0.1, 200)
    rng = np.random.default_rng(1)
    core = 6.0 - 14 / nbulk
    # glide: the core moves through the crystal; a few contacts at the core flicker
    glide = core + rng.choice([-4, -2, 0, 0, 0, 2, 4], size=len(g)) / nbulk
    r = classify_series(g, glide, True, per_column)
    assert r["class"] == "glide" and r["dz_per_column"] < 0.1
    # no drop and intact: no-yield
    assert classify_series(g, glide, False, per_column)["class"] == "no-yield"
    # breakage: a band of the crystal loses contacts after gamma = 0.04 (here 1.5 contact ends per column)
    broken = core - np.clip(g - 0.04, 0, None) / 0.06 * 1.5 / per_column
    res = classify_series(g, broken, True, per_column)
    assert res["class"] == "breakage" and res["dz_per_column"] == pytest.approx(1.5, rel=1e-6)
    # the same per-particle change is breakage in a small box only if it is extensive per column
    assert classify_series(g, broken, True, per_column / 10)["class"] == "glide"
    # just below / above the threshold (0.5 contact ends per column)
    for dz, cls in ((0.49, "glide"), (0.51, "breakage")):
        step = np.where(g > 0.05, core - dz / per_column, core)
        assert classify_series(g, step, True, per_column)["class"] == cls
        step = np.where(g > 0.05, core + dz / per_column, core)    # gaining contacts counts the same
        assert classify_series(g, step, True, per_column)["class"] == cls
    # the hexatic criterion alone (0.2 of |psi6| lost per column)
    assert classify_series(g, glide, True, per_column, psi6_drop=0.3 / per_column)["class"] == "breakage"
    assert classify_series(g, glide, True, per_column, psi6_drop=0.05 / per_column)["class"] == "glide"
    assert classify_series(g, broken, True, per_column, dz_threshold=2.0)["class"] == "glide"


def _hex_frame(nx=20, ny=10, a=1.0e-3, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    h = np.sqrt(3) / 2 * a
    xs, ys, types = [], [], []
    for j in range(ny + 2):
        for i in range(nx):
            xs.append((i + 0.5 * (j % 2)) * a)
            ys.append(j * h)
            types.append(2 if j == 0 else (3 if j == ny + 1 else 1))
    x = np.array(xs) + noise * a * rng.standard_normal(len(xs))
    y = np.array(ys) + noise * a * rng.standard_normal(len(xs))
    return {"timestep": 0, "natoms": len(x), "box": np.array([[0, nx * a], [-h, (ny + 2) * h], [-a, a]]),
            "columns": {"x": x, "y": y, "type": np.array(types)}}


def test_psi6_perfect_and_disordered():
    perfect = psi6_summary(_hex_frame())
    assert perfect["local"] == pytest.approx(1.0, abs=1e-12)
    assert perfect["global"] == pytest.approx(1.0, abs=1e-12)
    assert perfect["n"] == 200
    disordered = psi6_summary(_hex_frame(noise=0.25))
    assert disordered["local"] < 0.8


def _all_pairs(x, y, length, r_cut):
    """The definition neighbour_pairs implements: every ordered pair with 0 < |r_j - r_i| < r_cut, x minimum
    image, in (i, j) order."""
    dx = x[None, :] - x[:, None]
    dx -= length * np.rint(dx / length)
    dy = y[None, :] - y[:, None]
    r2 = dx * dx + dy * dy
    i, j = np.nonzero((r2 < r_cut * r_cut) & (r2 > 0.0))
    return i, j, dx[i, j], dy[i, j]


@pytest.mark.parametrize("noise", [0.0, 0.05, 0.3])
def test_neighbour_pairs_are_the_all_pairs_search(noise):
    """The k-d tree search gives the all-pairs result element for element (the order sets psi6's sums),
    also with atoms outside the periodic box, a duplicated position and pairs near r_cut."""
    f = _hex_frame(nx=30, ny=12, noise=noise, seed=3)
    x, y = np.asarray(f["columns"]["x"], float), np.asarray(f["columns"]["y"], float)
    length = float(f["box"][0, 1] - f["box"][0, 0])
    x[:5] += length                 # unwrapped atoms, as between reneighbourings
    x[7] = x[8]
    y[7] = y[8]
    for r_cut in (1.2e-3, 1.0e-3, 1.0e-3 * (1 + 1e-12), 2.0e-3):     # (a = 1e-3: the lattice bonds sit at r_cut)
        got, want = neighbour_pairs(x, y, length, r_cut), _all_pairs(x, y, length, r_cut)
        assert len(want[0]) > 0
        for g, w in zip(got, want):
            assert np.array_equal(g, w)


def test_bisection_finds_muc_within_tol():
    for mu_c in (0.037, 0.37, 0.9):
        for per_round in (1, 2):
            calls = []

            def evaluate(mus):
                calls.append(list(mus))
                return {m: ("glide" if m < mu_c else "breakage") for m in mus}
            r = muc.find_muc(evaluate, 0.0, 1.0, 0.05, per_round=per_round)
            assert r["status"] == "bracketed"
            assert r["lo"] < mu_c <= r["hi"] and r["uncertainty"] <= 0.05
            assert abs(r["mu_c"] - mu_c) <= 0.025
            assert all(len(c) <= max(2, per_round) for c in calls)
    r = muc.find_muc(lambda mus: {m: "breakage" for m in mus}, 0.1, 1.0, 0.05)
    assert r["status"] == "below_lo"
    r = muc.find_muc(lambda mus: {m: "glide" for m in mus}, 0.0, 0.5, 0.05)
    assert r["status"] == "above_hi"
    # no-yield (intact crystal, no drop) counts on the low side: mu_c is where the order is lost
    r = muc.find_muc(lambda mus: {m: ("no-yield" if m < 0.01 else "glide" if m < 0.2 else "breakage")
                                    for m in mus}, 0.0, 1.0, 0.05)
    assert r["lo"] < 0.2 <= r["hi"]


def test_muc_with_mocked_case_runner(tmp_path, monkeypatch):
    """muc_for_alpha drives real case descriptions through a mocked runner: one case per evaluation."""
    muc_true = 0.23
    ran = []

    def fake_run_cases(cases, **kw):
        for c in cases:
            ran.append(c["name"])
            d = Path(c["dir"])
            d.mkdir(parents=True, exist_ok=True)
            mu = float(c["variables"]["mu"])
            (d / "done.json").write_text(json.dumps({"status": "complete"}))
            (d / "summary.json").write_text(json.dumps({"sweep": {"class": "glide" if mu < muc_true else "breakage"}}))
        return {"finished": [c["name"] for c in cases], "failed": {}, "launches": 1}
    monkeypatch.setattr(muc, "run_two_pass", fake_run_cases)
    monkeypatch.setattr(muc, "ensure_summary", lambda d, **kw: json.loads((Path(d) / "summary.json").read_text()))
    r = muc.muc_for_alpha(0.95, 0.0, 1.0, 0.05, "tiny", tmp_path, nprocs=2, partitions=2, progress=False)
    assert r["status"] == "bracketed" and r["lo"] < muc_true <= r["hi"] and r["uncertainty"] <= 0.05
    assert len(ran) == len(set(ran)) == len(r["evaluations"])
    assert json.loads((tmp_path / "muc_a0.95.json").read_text())["mu_c"] == pytest.approx(r["mu_c"])


def test_driver_files(tmp_path):
    cases = presets.grid_cases(tmp_path, "tiny", alphas=[0.93], mus=[0.0, 0.1])
    launch = [(c, dict(c["variables"], outdir=c["dir"], plugin="/x/p.so")) for c in cases]
    driver = write_driver(tmp_path / "work", launch)
    text = driver.read_text()
    assert "uloop 2" in text and "next sweep_case" in text and "clear" in text
    case1 = (tmp_path / "work" / "case_1.lmp").read_text().splitlines()
    # every index variable of the deck is deleted before the case's own are defined
    for name in ("alpha", "mu", "Nx", "relax_stop", "restart_file", "resume", "plugin"):
        assert f"variable {name} delete" in case1
    assert case1.index("variable alpha delete") < case1.index("variable alpha index 0.93")
    assert case1[-2] == "include inputs/in.dislocation.lmp"
    # the work folder's inputs link names the copy of inputs/ the sweep took (analysis.run.decks), even if an
    # earlier launch left one naming another (the cases would silently run other decks)
    from analysis.run.decks import taken
    link = tmp_path / "work" / "inputs"
    copy = tmp_path / "work" / "decks" / taken()[0] / "inputs"
    assert link.resolve() == copy.resolve()
    assert sorted(str(p.relative_to(copy)) for p in copy.rglob("*") if p.is_file()) == sorted(taken()[1])
    assert all((copy / n).read_bytes() == (ROOT / "inputs" / n).read_bytes() for n in taken()[1])
    link.unlink()
    link.symlink_to(ROOT / "inputs")
    write_driver(tmp_path / "work", launch)
    assert link.resolve() == copy.resolve()
    assert layout(2, 2, 5) == (2, 1)
    assert layout(2, 2, 1) == (1, 1)      # a case keeps its ranks when fewer cases are left
    assert layout(4, 2, 9) == (2, 2)
    with pytest.raises(ValueError):
        layout(3, 2, 4)
    assert presets.case_name(0.93, 1e-4) == "a0.93_mu0.0001"
    assert presets.case_name(0.9, 0.0625, "no") == "a0.9_mu0.0625_nodisl"


@pytest.mark.lammps
def test_rejected_case_ends_cleanly_under_partitions(tmp_path):
    """A case the deck rejects (nu = 0.7) returns to the driver (on_error next): its partition goes on with
    the next case and mpirun exits by itself, status 0, with no watchdog (regression: with `quit` the other
    partition finished and mpirun then hung in MPI_Finalize)."""
    from analysis.run.lammps_run import lmp_env
    from analysis.run.cases import prepare_case
    from analysis.run.launch import launch_command
    from analysis.run.runner import failed_cases
    out = tmp_path / "sweep"
    bad = presets.make_case(out, 0.93, 0.0, "tiny", overrides={"nu": "0.7"})
    good = [presets.make_case(out, a, 0.3, "tiny") for a in (0.93, 0.97)]
    cases = [bad] + good
    work = out / ".sweep"
    driver = write_driver(work, [(c, prepare_case(c, log=lambda m: None)) for c in cases])
    cmd = launch_command(driver, 2, 2, 1)
    t0 = time.time()
    proc = subprocess.run(cmd, cwd=str(work), capture_output=True, text=True, timeout=120,
                          env=lmp_env())
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert time.time() - t0 < 120
    assert all(is_finished(c["dir"]) for c in good)
    assert not is_finished(bad["dir"])
    assert failed_cases(work, 2) == {bad["name"]: "ERROR: deck variable nu = 0.7 must lie in (-1, 0.5] "
                                                  "(inputs/include/check_params.lmp)"}
    assert "nu = 0.7 must lie in (-1, 0.5]" in (Path(bad["dir"]) / "log.lammps").read_text()


def _interrupted_summary(case_dir):
    # module level: the summaries run in worker processes, which take the function by name
    from analysis.run import runner
    raise runner.SweepInterrupted("signal 15")


@pytest.mark.lammps
def test_signal_during_a_summary_stops_the_sweep(tmp_path, tiny, monkeypatch):
    """A SIGTERM that arrives while a finished case is summarised stops the sweep (SweepInterrupted), like one
    arriving anywhere else: before the fix the summary's error handler took it for a failed summary, the
    sweep went on and relaunched the cases the signal had already terminated."""
    from analysis.run import runner
    out, _ = tiny
    copy = tmp_path / "sweep"
    shutil.copytree(out, copy, ignore=shutil.ignore_patterns(".sweep"))
    cases = presets.grid_cases(copy, "tiny")
    assert all(is_finished(c["dir"]) for c in cases)

    logged = []
    with pytest.raises(runner.SweepInterrupted):
        runner.run_cases(cases, progress=False, log=logged.append, summarize=_interrupted_summary)
    assert not any("summary failed" in m for m in logged)


def _failing_summary(case_dir):
    raise ValueError(f"cannot summarise {Path(case_dir).name}")


@pytest.mark.lammps
def test_a_failed_summary_is_reported(tmp_path, tiny, monkeypatch, capsys):
    """A finished case whose summary fails (a file it reads is broken) does not stop the sweep, but is reported:
    run_cases lists it under 'unsummarized' (it has no results.csv row), and the run command exits 1, saying
    how many."""
    from analysis.run import runner
    out, _ = tiny
    copy = tmp_path / "sweep"
    shutil.copytree(out, copy, ignore=shutil.ignore_patterns(".sweep"))
    cases = presets.grid_cases(copy, "tiny")
    for c in cases:
        (Path(c["dir"]) / "summary.json").unlink()
    logged = []
    res = runner.run_cases(cases, progress=False, log=logged.append, summarize=_failing_summary)
    assert sorted(res["unsummarized"]) == sorted(c["name"] for c in cases)
    assert res["unsummarized"][cases[0]["name"]] == f"cannot summarise {cases[0]['name']}"
    # the command line: the same sweep exits 1, naming the cases
    from analysis.cli import sweep as sweep_cli
    from analysis.studies import second_pass
    monkeypatch.setattr(second_pass, "ensure_summary", _failing_summary)
    assert sweep_cli.main(["run", "--preset", "tiny", "--out", str(copy), "--no-progress", "--no-aggregate"]) == 1
    assert f"{len(cases)} without a summary" in capsys.readouterr().err


def _square_or_fail(x):
    if x == 3:
        raise ValueError("three")
    return x * x, os.getpid()


@pytest.mark.parametrize("workers", [1, 2])
def test_map_in_processes(workers):
    """The summaries between launches: results in the items' order, an item's exception returned in its place
    (the others still done), one worker in this process, more in others."""
    from analysis.run.runner import map_in_processes
    out = map_in_processes(_square_or_fail, range(6), workers)
    assert [r[0] if r else None for r, _ in out] == [0, 1, 4, None, 16, 25]
    assert [type(e).__name__ if e else None for _, e in out] == [None] * 3 + ["ValueError"] + [None] * 2
    pids = {r[1] for r, _ in out if r}
    assert (pids == {os.getpid()}) == (workers == 1)


def test_figures_from_a_csv_alone(tmp_path):
    """Fig. 4 and mu_c need the CSV alone; the series figures are skipped, with a message, without case directories."""
    csv_path = ROOT / "docs" / "images" / "levers" / "stepped_grid65_2026-12-22_1652.csv"
    proc = cli("figures", "--out", tmp_path / "out", "--csv", csv_path)
    assert proc.returncode == 0, proc.stderr
    assert {Path(x).name for x in proc.stdout.split()} == {"fig4_yield.png", "muc_vs_alpha.png"}
    assert "65 of the CSV's 65 cases have no directory" in proc.stderr and "a0.91_mu0" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert (tmp_path / "out" / "figures" / "fig4_yield.png").read_bytes()[:8] == PNG_MAGIC
