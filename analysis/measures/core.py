"""Locate the dislocation core in a snapshot (a frame of relaxed.dump / shear.dump).

The core is where the two crystals are out of registry: the particles of the two rows next to the
interface lose contacts there (paper Fig. 1b: red particles, fewer than six neighbours). The rule:

1. defect particles: bulk particles (type in bulk_types) whose coordination (dump column c_coord, the
   contact count of compute coord/mean) differs from 6;
2. keep those within `band` of the interface line y_int (default band = 1.0 row pitch h: the two interface
   rows sit at y_int -/+ h/2). y_int is the midpoint of the two wall rows (types 2 and 3), which is the
   box midpoint H/2 by construction (wall rows at h and Ny*h, H = (Ny+1)h); the box midpoint is used if a
   frame has no wall particles;
3. x is periodic: put the kept x on the circle of circumference L, split them into clusters wherever two
   neighbours (along the circle) are more than `cluster_gap` apart (default 3 lattice spacings), take the
   cluster with the most particles (ties: the more compact one), and return its mean x measured along
   the arc (the circular mean of that cluster), wrapped into [xlo, xhi).

The lattice spacing a = L/Nx uses Nx = the number of bottom-wall particles (the lower crystal's row
length); h = sqrt(3)/2 a. Returns None when no particle passes steps 1-2 (no core: the control crystal,
or a perfectly healed interface).
"""
from dataclasses import dataclass

import numpy as np

from ..io.atom_types import BOTTOM as BOTTOM_TYPE
from ..io.atom_types import BULK_TYPES
from ..io.atom_types import TOP as TOP_TYPE


@dataclass
class Core:
    x: float           # core position along x (box units), in [xlo, xhi)
    y: float           # interface line y_int
    n: int             # particles in the chosen cluster
    n_defects: int     # defect particles in the interface band (all clusters)
    n_clusters: int
    width: float       # arc length spanned by the chosen cluster (first to last particle)
    spacing: float     # lattice spacing a used for the defaults

    def as_dict(self):
        return dict(self.__dict__)


def lattice_spacing(frame):
    """a = L / (number of bottom-wall particles); None if the frame has no bottom-wall particles."""
    c = frame["columns"]
    nbot = int(np.sum(c["type"] == BOTTOM_TYPE))
    if nbot == 0:
        return None
    return float(frame["box"][0, 1] - frame["box"][0, 0]) / nbot


def frame_extent(frame, spacing=None):
    """(xlo, length, a) of a frame: the box's x origin and length, and the lattice spacing (spacing if given,
    else lattice_spacing); ValueError where neither gives one."""
    xlo, xhi = (float(v) for v in frame["box"][0])
    a = spacing if spacing is not None else lattice_spacing(frame)
    if a is None:
        raise ValueError("no bottom-wall particles to infer the lattice spacing: pass spacing=")
    return xlo, xhi - xlo, a


def interface_y(frame):
    """Midpoint between the mean y of the bottom and top wall rows (box midpoint if either is absent)."""
    c = frame["columns"]
    bot, top = c["type"] == BOTTOM_TYPE, c["type"] == TOP_TYPE
    if bot.any() and top.any():
        return 0.5 * (float(np.mean(c["y"][bot])) + float(np.mean(c["y"][top])))
    return 0.5 * float(frame["box"][1, 0] + frame["box"][1, 1])


def _clusters_on_circle(x, length, gap):
    """Split sorted positions x (in [0, length)) into clusters on a circle; returns lists of indices
    into x, each in circular order, and whether the points form one closed ring (no gap > gap at all)."""
    n = len(x)
    gaps = np.diff(np.append(x, x[0] + length))   # gap after each point, the last wraps around
    cuts = np.nonzero(gaps > gap)[0]
    if len(cuts) == 0:
        return [list(range(n))], True              # one ring around the whole box
    clusters = []
    for k in range(len(cuts)):
        start = (cuts[k - 1] + 1) % n if k else (cuts[-1] + 1) % n
        end = cuts[k]
        idx, i = [], start
        while True:
            idx.append(i)
            if i == end:
                break
            i = (i + 1) % n
        clusters.append(idx)
    return clusters, False


def find_core(frame, band=None, cluster_gap=None, bulk_types=BULK_TYPES, coord_column="c_coord",
              ideal=6, spacing=None):
    """Core of one dump frame (rule in the module docstring): a Core, or None if there is no defect.

    band, cluster_gap: in box units (defaults 1.0*h and 3.0*a); spacing: a, if the frame has no walls.
    """
    c = frame["columns"]
    if coord_column not in c:
        raise KeyError(f"frame has no '{coord_column}' column (columns: {list(c)})")
    xlo, length, a = frame_extent(frame, spacing)
    h = np.sqrt(3.0) / 2.0 * a
    band = 1.0 * h if band is None else band
    cluster_gap = 3.0 * a if cluster_gap is None else cluster_gap
    y_int = interface_y(frame)

    bulk = np.isin(c["type"], bulk_types)
    defect = bulk & (np.rint(c[coord_column]) != ideal) & (np.abs(c["y"] - y_int) <= band)
    if not defect.any():
        return None
    x = np.sort(np.mod(c["x"][defect] - xlo, length))
    clusters, ring = _clusters_on_circle(x, length, cluster_gap)

    def arc(idx):
        # unwrap along the circle from the cluster's first particle
        xs = x[idx]
        return xs[0] + np.mod(xs - xs[0], length)

    def key(idx):
        ys = arc(idx)
        return (len(idx), -(ys[-1] - ys[0]))

    best = max(clusters, key=key)
    xs = arc(best)
    if ring:
        # a ring around the whole box: no arc to measure along; fall back to the circular mean
        theta = 2.0 * np.pi * x / length
        xc = np.mod(np.arctan2(np.mean(np.sin(theta)), np.mean(np.cos(theta))) / (2.0 * np.pi) * length, length)
        width = length
    else:
        xc = np.mod(np.mean(xs), length)
        width = float(xs[-1] - xs[0])
    return Core(x=float(xlo + xc), y=float(y_int), n=len(best), n_defects=int(defect.sum()),
                n_clusters=len(clusters), width=width, spacing=float(a))

