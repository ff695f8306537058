"""Hexatic (six-fold bond-orientational) order psi6 of a dump frame.

For a bulk particle i with geometric neighbours j (centre distance below r_cut, x periodic, y not):

    psi6_i = (1/n_i) sum_j exp(6 i theta_ij),      theta_ij the angle of r_j - r_i to the x axis

A particle in a perfect hexagonal lattice has |psi6_i| = 1; one at the dislocation core or in a disordered
region less. Two frame averages over the bulk (type 1) particles:

    local   = mean_i |psi6_i|       (local hexatic order; 1 for any perfect hexagonal patch, whatever its
                                     orientation: a crystal that breaks into disordered regions loses it)
    global_ = |mean_i psi6_i|        (orientational order of the whole crystal; also lost when it breaks
                                     into grains rotated against each other)

r_cut defaults to 1.2 a, a = L / (number of bottom-wall particles) the lattice spacing (analysis.measures.core):
between the first neighbour shell (a) and the second (sqrt(3) a = 1.73 a) of the hexagonal lattice, with
room for the 1/Nx spacing mismatch of the upper crystal and for shear strain. Wall particles count as
neighbours of the bulk but get no psi6 of their own. Particles with no neighbour get psi6 = 0.

    from analysis.measures.hexatic import psi6_frame, psi6_summary
    per_particle = psi6_frame(frame)          # complex array over the bulk particles
    psi6_summary(frame) -> {"local": ..., "global": ..., "n": ..., "r_cut": ...}
"""
import numpy as np
from scipy.spatial import cKDTree

from ..io.atom_types import BULK_TYPES
from .core import frame_extent, lattice_spacing


def neighbour_pairs(x, y, length, r_cut):
    """(i, j, dx, dy) for all ordered pairs within r_cut (0 < |r_ij| < r_cut), x minimum image over length, in
    (i, j) order; dx, dy = r_j - r_i. A k-d tree (x periodic) proposes the candidates within a slightly larger
    radius; the test itself is the direct one on dx = x_j - x_i - length*rint((x_j - x_i)/length), so the
    pairs and their order are those of the all-pairs search."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    if len(x) == 0:
        empty = np.zeros(0, int)
        return empty, empty, np.zeros(0), np.zeros(0)
    xs = np.mod(x - x.min(), length)
    xs[xs >= length] = 0.0                      # (mod can round up to length itself)
    ys = y - y.min()
    # y is not periodic: a box taller than the crystal by more than two search radii never wraps a pair
    reach = r_cut * (1.0 + 1e-6)
    tree = cKDTree(np.column_stack([xs, ys]), boxsize=[length, float(ys.max()) + 3.0 * reach])
    pairs = tree.query_pairs(reach, output_type="ndarray")
    i = np.concatenate([pairs[:, 0], pairs[:, 1]])
    j = np.concatenate([pairs[:, 1], pairs[:, 0]])
    dx = x[j] - x[i]
    dx -= length * np.rint(dx / length)
    dy = y[j] - y[i]
    r2 = dx * dx + dy * dy
    keep = (r2 < r_cut * r_cut) & (r2 > 0.0)
    i, j, dx, dy = i[keep], j[keep], dx[keep], dy[keep]
    order = np.lexsort((j, i))
    return i[order], j[order], dx[order], dy[order]


def psi6_frame(frame, r_cut=None, bulk_types=BULK_TYPES, spacing=None):
    """psi6_i (complex) of every bulk particle of a frame, in the frame's row order of those particles."""
    c = frame["columns"]
    _, length, a = frame_extent(frame, spacing)
    r_cut = 1.2 * a if r_cut is None else float(r_cut)
    x = np.asarray(c["x"], float)
    y = np.asarray(c["y"], float)
    bulk = np.isin(c["type"], bulk_types)
    i, j, dx, dy = neighbour_pairs(x, y, length, r_cut)
    keep = bulk[i]
    i, dx, dy = i[keep], dx[keep], dy[keep]
    phase = np.exp(6j * np.arctan2(dy, dx))
    total = np.zeros(len(x), complex)
    np.add.at(total, i, phase)
    count = np.bincount(i, minlength=len(x))
    psi = np.where(count > 0, total / np.maximum(count, 1), 0.0)
    return psi[bulk]


def psi6_summary(frame, r_cut=None, **kw):
    """{'local': mean |psi6_i|, 'global': |mean psi6_i|, 'n': bulk particles, 'r_cut': used} of a frame."""
    a = kw.get("spacing") or lattice_spacing(frame)
    r = 1.2 * a if r_cut is None else float(r_cut)
    psi = psi6_frame(frame, r_cut=r, **kw)
    if len(psi) == 0:
        return {"local": None, "global": None, "n": 0, "r_cut": r}
    return {"local": float(np.mean(np.abs(psi))), "global": float(np.abs(np.mean(psi))), "n": int(len(psi)),
            "r_cut": r}
