"""analysis.figures.paper (Figs. 1b, 2a, S1) and analysis.figures.animate on a tiny 2 x 2 (alpha, mu) sweep.

The images must exist with the size asked for, not be blank, and show yellow (6 contacts), red (fewer) and
grey (wall) discs; the animation must hold the frames asked for.
"""
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from analysis.figures import animate, paper as figures_paper
from analysis.io.dump import frame_steps, iter_dump_steps, read_dump
from lmp_helpers import ROOT, run_case

pytestmark = pytest.mark.lammps

SMALL = dict(Nx=16, Ny=8, relax_steps=2000, out_every=250, rate=2.0, strain=0.02, snap_strain=0.005)
GRID = [(0.93, 0.1), (0.93, 0.3), (0.97, 0.1), (0.97, 0.3)]


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    for alpha, mu in GRID:
        run_case(out / f"a{alpha:g}_mu{mu:g}", alpha=alpha, mu=mu, **SMALL)
    return out


def pixels(png):
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    return img


def colour_counts(img):
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return {
        "non_white": int(np.sum((r < 245) | (g < 245) | (b < 245))),
        "yellow": int(np.sum((r > 200) & (g > 170) & (b < 90))),       # #f5d000
        "red": int(np.sum((r > 170) & (g < 90) & (b < 90))),           # #d62728
        "grey": int(np.sum((abs(r - 154) < 12) & (abs(g - 154) < 12) & (abs(b - 154) < 12))),   # #9a9a9a
    }


def check_image(png, min_fraction=0.05):
    img = pixels(png)
    n = colour_counts(img)
    assert n["non_white"] > min_fraction * img.shape[0] * img.shape[1], n
    assert n["yellow"] > 100 and n["red"] > 20 and n["grey"] > 20, n
    return img


def test_dump_step_index(sweep):
    dump = sweep / "a0.93_mu0.1" / "shear.dump"
    frames = read_dump(dump)
    assert frame_steps(dump) == [f["timestep"] for f in frames]
    picked = list(iter_dump_steps(dump, [frames[2]["timestep"]]))
    assert len(picked) == 1 and np.array_equal(picked[0]["columns"]["x"], frames[2]["columns"]["x"])
    # the deck's final write_dump repeats the last snapshot's step: one frame, the last
    assert frames[-1]["timestep"] == frames[-2]["timestep"]
    last = list(iter_dump_steps(dump, [frames[-1]["timestep"]]))
    assert len(last) == 1 and np.array_equal(last[0]["columns"]["x"], frames[-1]["columns"]["x"])


def test_find_cases_names_and_explicit_dirs(sweep):
    cases = figures_paper.find_cases([sweep])
    assert [(c["alpha"], c["mu"]) for c in cases] == GRID
    two = figures_paper.find_cases([sweep / "a0.97_mu0.3", sweep / "a0.93_mu0.1"])
    assert [(c["alpha"], c["mu"]) for c in two] == [(0.93, 0.1), (0.97, 0.3)]
    assert [c["mu"] for c in figures_paper.one_per_alpha(cases, 0.25)] == [0.3, 0.3]


def test_fig1b(sweep, tmp_path):
    done = figures_paper.make(["fig1b"], [sweep], out=tmp_path, dpi=100)
    info = done["fig1b"]
    img = check_image(info["png"])
    assert img.shape[1] == 700                     # 7 in at 100 dpi
    assert [p["alpha"] for p in info["panels"]] == [0.93, 0.97]
    assert all(p["core_n"] > 0 for p in info["panels"])


def test_fig2a_gamma_reached_and_not(sweep, tmp_path):
    done = figures_paper.make(["fig2a"], [sweep], out=tmp_path, gamma=0.13, dpi=100)
    panels = done["fig2a"]["panels"]
    assert len(panels) == 4
    # the runs stop at gamma = 0.02: the last frame, flagged
    assert all(not p["reached"] and p["gamma"] == pytest.approx(0.02, abs=1e-3) for p in panels)
    img = check_image(done["fig2a"]["png"], min_fraction=0.03)
    assert img.shape[1] == 2 * 320                 # two mu columns of 3.2 in at 100 dpi
    panels = figures_paper.make(["fig2a"], [sweep], out=tmp_path, gamma=0.011, dpi=100)["fig2a"]["panels"]
    assert all(p["reached"] and p["gamma"] == pytest.approx(0.01, abs=1e-3) for p in panels)


def test_figS1(sweep, tmp_path):
    done = figures_paper.make(["figS1"], [sweep], out=tmp_path, dpi=100)
    img = pixels(done["figS1"]["png"])
    assert img.shape[:2] == (360, 500)
    assert colour_counts(img)["non_white"] > 0.05 * img.shape[0] * img.shape[1]
    assert [p["alpha"] for p in done["figS1"]["panels"]] == [0.93, 0.97]
    # denser crystals press harder on the walls (paper Fig. 3b / S1)
    assert done["figS1"]["panels"][0]["final_syy"] > done["figS1"]["panels"][1]["final_syy"] > 0


def test_figures_cli(sweep, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "analysis", "figures", "all", str(sweep), "--out", str(tmp_path),
                           "--dpi", "60"], cwd=ROOT, capture_output=True, text=True, timeout=1200)
    assert proc.returncode == 0, proc.stderr
    done = json.loads(proc.stdout)
    assert set(done) == {"fig1b", "fig2a", "figS1"}
    assert all((tmp_path / f"{k}.png").exists() for k in done)
    bad = subprocess.run([sys.executable, "-m", "analysis", "figures", "fig1b", str(tmp_path)], cwd=ROOT,
                         capture_output=True, text=True, timeout=600)
    assert bad.returncode == 1 and "no case directories" in bad.stderr


def test_animation_gif(sweep, tmp_path):
    out = tmp_path / "anim.gif"
    info = animate.animate_case(sweep / "a0.93_mu0.1", out=out, n_frames=3, width_px=400, progress=False)
    assert info["format"] == "gif" and info["frames"] == 3
    img = Image.open(out)
    assert img.n_frames == 3
    assert list(img.size) == info["size"] and img.size[0] == 400
    img.seek(2)
    n = colour_counts(np.asarray(img.convert("RGB")).astype(int))
    assert n["yellow"] > 100 and n["red"] > 5 and n["grey"] > 5, n


def test_animation_from_strain(sweep, tmp_path):
    """--from-strain keeps only the later frames; past the last frame it is refused with the reason."""
    from analysis.io.dump import frame_steps
    from analysis.io.series import gamma_at_step, read_series
    case = sweep / "a0.93_mu0.1"
    series = read_series(case / "shear.csv")
    gammas = sorted(gamma_at_step(s, series) for s in frame_steps(case / "shear.dump"))
    cut = 0.5 * (gammas[-2] + gammas[-1])
    info = animate.animate_case(case, out=tmp_path / "late.gif", width_px=300, progress=False, from_strain=cut)
    assert info["frames"] == 1
    with pytest.raises(animate.AnimationError, match="no complete frame at gamma >="):
        animate.animate_case(case, out=tmp_path / "none.gif", width_px=300, progress=False, from_strain=1.0)


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg not installed (the GIF fallback is tested)")
def test_animation_mp4_cli(sweep, tmp_path):
    case = sweep / "a0.97_mu0.3"
    out = tmp_path / "movie.mp4"
    proc = subprocess.run([sys.executable, "-m", "analysis", "animate", str(case), "--out", str(out), "--frames", "4",
                           "--width", "480"], cwd=ROOT, capture_output=True, text=True, timeout=1200)
    assert proc.returncode == 0, proc.stderr
    info = json.loads(proc.stdout)
    assert info["format"] == "mp4" and info["frames"] == 4 and out.stat().st_size > 1000
    assert "animate: frame 4/4" in proc.stderr            # progress lines
    if shutil.which("ffprobe"):
        probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                "stream=nb_read_frames,width,height", "-of", "json", str(out)],
                               capture_output=True, text=True, timeout=600)
        stream = json.loads(probe.stdout)["streams"][0]
        assert int(stream["nb_read_frames"]) == 4
        assert [stream["width"], stream["height"]] == info["size"]
