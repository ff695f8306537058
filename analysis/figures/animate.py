"""Animation of a case's shear run (the paper's SM movies): MP4 (ffmpeg) or, without ffmpeg, GIF (Pillow).

Top: the crystal of each shear.dump frame, discs to scale coloured by contacts (6 yellow, fewer red, walls
grey) with ⊥ at the core (analysis.measures.core.find_core on that frame). Bottom: sigma_xy/E (wall mean, shear.csv)
against gamma with a marker at the frame's strain. The same artists are updated every frame (one
EllipseCollection: offsets and colours), not redrawn from scratch.

CLI:  /usr/bin/python3 -m analysis animate CASE_DIR [--out FILE] [--frames N] [--fps F] [--width PX]
          [--format mp4|gif] [--from-strain G] [--quiet]
Defaults: CASE_DIR/shear.mp4, at most 200 frames evenly spread over shear.dump, 12 frames/s, 1280 px wide
(height from the box: 840 px for the paper's 150 x 60 crystal); progress on stderr.
"""
import shutil
import sys
import time
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib import animation

from ..io.dump import frame_steps, iter_dump_steps
from ..io.series import gamma_at_step, read_series, wall_mean
from ..measures.core import find_core
from .discs import MM, CoreMarker, DiscArtist, contact_counts, image_slots
from .paper import case_params
from .style import plt

DPI = 100


class AnimationError(RuntimeError):
    """A case directory that cannot be animated (no shear.dump frames, no shear.csv)."""


def pick_steps(steps, n_frames):
    """At most n_frames timesteps spread evenly over `steps` (first and last kept); duplicates dropped."""
    steps = sorted(set(steps))
    if n_frames is None or len(steps) <= n_frames:
        return steps
    idx = np.unique(np.rint(np.linspace(0, len(steps) - 1, n_frames)).astype(int))
    return [steps[k] for k in idx]


def ffmpeg_available():
    return shutil.which(matplotlib.rcParams["animation.ffmpeg_path"]) is not None or \
        shutil.which("ffmpeg") is not None


def make_writer(fmt, fps):
    if fmt == "mp4":
        return animation.FFMpegWriter(fps=fps, codec="libx264", bitrate=-1,
                                      extra_args=["-pix_fmt", "yuv420p", "-preset", "veryfast", "-crf", "23"])
    return animation.PillowWriter(fps=fps)


def animate_case(case_dir, out=None, n_frames=200, fps=12, width_px=1280, fmt=None, progress=True,
                 from_strain=None):
    """Render the shear run of case_dir; returns {'out', 'format', 'frames', 'seconds', 'size'}. from_strain:
    only the frames at gamma >= from_strain (e.g. the part of a resumed run with dense snapshots), the
    stress panel cut to them."""
    case = Path(case_dir)
    dump, csv = case / "shear.dump", case / "shear.csv"
    if not dump.exists() or not csv.exists():
        raise AnimationError(f"{case}: needs shear.dump and shear.csv")
    if fmt is None:
        fmt = Path(out).suffix.lstrip(".").lower() if out else ("mp4" if ffmpeg_available() else "gif")
        if fmt not in ("mp4", "gif"):
            fmt = "mp4" if ffmpeg_available() else "gif"
    if fmt == "mp4" and not ffmpeg_available():
        print("animate: ffmpeg not found, writing a GIF instead (apt-get install ffmpeg for MP4)", file=sys.stderr)
        fmt = "gif"
    out = Path(out) if out else case / f"shear.{fmt}"
    if out.suffix.lower() != f".{fmt}":
        out = out.with_suffix(f".{fmt}")

    series = read_series(csv)
    if len(series) < 2:
        raise AnimationError(f"{csv}: fewer than two rows")
    g_series = np.asarray(series["gamma"], float)
    sxy, _ = wall_mean(series)
    steps = frame_steps(dump)
    if from_strain is not None:
        steps = [s for s in steps if (gamma_at_step(s, series) or 0.0) >= from_strain]
    steps = pick_steps(steps, n_frames)
    if not steps:
        raise AnimationError(f"{dump}: no complete frame" + ("" if from_strain is None else f" at gamma >= {from_strain}"))
    frames = iter_dump_steps(dump, steps)
    first = next(frames)

    (xlo, xhi), (ylo, yhi) = first["box"][0], first["box"][1]
    ratio = (yhi - ylo) / (xhi - xlo)
    width_in = width_px / DPI
    crystal_h = 0.94 * width_in * ratio
    series_h = 0.24 * width_in
    height_in = crystal_h + series_h + 1.1
    height_in = 2 * round(height_in * DPI / 2) / DPI        # even pixel counts for H.264
    fig = plt.figure(figsize=(width_in, height_in), dpi=DPI)
    ax = fig.add_axes([0.04, (series_h + 0.75) / height_in, 0.94, crystal_h / height_in])
    ax.set_xlabel("x (mm)", fontsize=8, labelpad=1)
    ax.tick_params(labelsize=7)
    sax = fig.add_axes([0.07, 0.38 / height_in, 0.91, (series_h - 0.1) / height_in])
    shown = np.ones(g_series.size, bool) if from_strain is None else g_series >= from_strain
    sax.plot(g_series[shown], sxy[shown], color="k", lw=1.0)
    sax.set_xlabel(r"shear strain $\gamma$", fontsize=8, labelpad=1)
    sax.set_ylabel(r"$\sigma_{xy}/E$", fontsize=8)
    sax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    sax.tick_params(labelsize=7)
    sax.grid(alpha=0.3)
    (dot,) = sax.plot([], [], "o", ms=7, color="tab:red", zorder=5)
    vline = sax.axvline(0.0, color="tab:red", lw=0.8, alpha=0.6)
    if from_strain is not None:
        sax.set_xlim(g_series[shown].min(), g_series[shown].max())

    params = case_params(case)
    label = (rf"$\alpha$ = {params[0]:g}, $\mu$ = {params[1]:g}" if params else case.name)
    title = fig.text(0.5, 1.0 - 0.12 / height_in, "", ha="center", va="top", fontsize=10)

    discs = DiscArtist(ax, first, n_images=image_slots(first), edge_width=0.15)
    marker = CoreMarker(ax, fontsize=18)

    def draw(frame):
        discs.update(frame)
        core = find_core(frame) if "c_coord" in frame["columns"] else None
        marker.update(core)
        g = gamma_at_step(frame["timestep"], series)
        g = float("nan") if g is None else g
        s = float(np.interp(g, g_series, sxy)) if np.isfinite(g) else float("nan")
        dot.set_data([g], [s])
        vline.set_xdata([g, g])
        nz = contact_counts(frame)
        core_txt = f"core x = {core.x * MM:.1f} mm" if core is not None else "no core"
        title.set_text(f"{label}    γ = {g:.4f}    step {frame['timestep']}    {core_txt}    "
                       f"bulk with < 6 contacts: {nz['fewer']}")

    writer = make_writer(fmt, fps)
    t0 = time.perf_counter()
    n = len(steps)
    done = 0
    with writer.saving(fig, str(out), DPI):
        draw(first)
        writer.grab_frame()
        done = 1
        for frame in frames:
            draw(frame)
            writer.grab_frame()
            done += 1
            if progress and (done % max(1, n // 20) == 0 or done == n):
                el = time.perf_counter() - t0
                print(f"animate: frame {done}/{n}  {el:.1f} s elapsed, ~{el / done * (n - done):.0f} s left",
                      file=sys.stderr, flush=True)
    plt.close(fig)
    size = (int(round(width_in * DPI)), int(round(height_in * DPI)))
    return {"out": str(out), "format": fmt, "frames": done, "seconds": round(time.perf_counter() - t0, 2),
            "size": list(size)}
