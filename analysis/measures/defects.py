"""Lattice defects of a dump frame counted by topology, not by distortion: dislocations (with their Burgers
vectors), point defects and disordered clusters, from a Delaunay triangulation of the particle centres.

The rule, per frame (x periodic, y bounded by the wall rows):

1. Triangulate every particle centre (bulk and walls), with ghost images of the particles within `margin`
   (4 lattice spacings) of either x end; each triangle and each edge with a corner in the box is kept once
   (by its corners' particle indices: its copy across the seam is the same one).
2. z_i, the Delaunay coordination of each bulk particle: 6 in a hexagonal lattice, also after any affine
   simple shear |gamma| < 1/sqrt(3) = 0.577 (the lattice's Delaunay edges stay the shortest diagonals) and any
   uniform compression. Elastic strain does not change it; a missing or extra lattice site does.
3. Burgers content: each edge i -> j is mapped to the ideal bond q(r_j - r_i), the one of the six unit lattice
   directions (0, 60, ..., 300 degrees: both crystals are aligned with x) with the largest projection on it.
   A triangle's circulation b_T = q(e1) + q(e2) + q(e3) (counter-clockwise) is 0 wherever the bonds turn by
   less than 30 degrees, and a lattice vector where the lattice is cut. By Stokes the b_T of the triangles
   inside a circuit add up to its closure failure: the Burgers vector it encloses.
4. Defect sites: bulk particles with z != 6, and the bulk vertices of triangles with b_T != 0. A defect is a
   connected group of sites (Delaunay edges between sites, or sites closer than `join` = 2 spacings: a core's
   5-7 pair and the triangles that carry its Burgers vector are one defect).
5. Each defect gets its net Burgers vector b = sum of its triangles' b_T, in lattice units (n1, n2) of
   a1 = (a, 0), a2 = (a/2, sqrt(3) a/2), and its unit count max(|n1|, |n2|, |n1 + n2|) (the fewest unit
   lattice vectors that sum to b). Its kind:
     'disordered'  more than `disorder_sites` sites (12: a dislocation core or a point defect involves
                   the first neighbour shell, at most 10 sites on every constructed and relaxed crystal of
                   tests/python/measures/test_defects.py), whatever its b: a molten patch, a broken band;
     'dislocation' b != 0: it counts as `units` dislocations (one for a unit Burgers vector);
     'point'       b = 0: a vacancy, an interstitial, a bound dipole.
   Its position is the mean of its sites (x on the circle of circumference L), and its distance from the
   glide plane is (y - y_int)/h in row pitches h = sqrt(3)/2 a, y_int the interface line (analysis.measures.core).

The lattice spacing is a = L / (number of bottom-wall particles), as in analysis.measures.core and analysis.measures.hexatic.

    from analysis.measures.defects import find_defects
    d = find_defects(frame)        # a FrameDefects; d.n_dislocations, d.defects[k].kind, .burgers, ...
"""
from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import Delaunay, cKDTree

from ..io.atom_types import BULK_TYPES
from .core import frame_extent, interface_y

MARGIN = 4.0           # ghost images within this many spacings of either x end
JOIN = 2.0             # defect sites closer than this many spacings belong to one defect
DISORDER_SITES = 12    # a defect with more sites than this is a disordered cluster
# the six unit bond directions, in lattice units of a1, a2 (n1, n2) and in Cartesian units of a (direction
# k + 3 = -direction k)
_S = np.sqrt(3.0) / 2.0
DIRECTIONS_XY = np.array([[1.0, 0.0], [0.5, _S], [-0.5, _S], [-1.0, 0.0], [-0.5, -_S], [0.5, -_S]])
DIRECTIONS_N = np.array([[1, 0], [0, 1], [-1, 1], [-1, 0], [0, -1], [1, -1]])


@dataclass
class Defect:
    kind: str              # 'dislocation', 'point' or 'disordered'
    x: float               # mean position of the sites (x in [xlo, xhi))
    y: float
    rows_from_glide_plane: float   # (y - y_int) / h
    burgers: tuple         # net Burgers vector (n1, n2) in lattice units of a1, a2
    units: int             # max(|n1|, |n2|, |n1 + n2|)
    sites: int             # defect sites (bulk particles)
    n5: int                # sites with z < 6
    n7: int                # sites with z > 6
    extent_x: float        # arc spanned by the sites along x, in spacings a
    extent_y: float        # span in y, in row pitches h

    def as_dict(self):
        d = dict(self.__dict__)
        d["burgers"] = list(self.burgers)
        return d


@dataclass
class FrameDefects:
    defects: list = field(default_factory=list)
    coordination: np.ndarray = None     # z of every bulk particle, in the frame's order of those particles
    burgers_total: tuple = (0, 0)       # sum of every triangle's b_T: the crystal's net Burgers vector
    spacing: float = 0.0
    y_int: float = 0.0

    @property
    def n_dislocations(self):
        return int(sum(d.units for d in self.defects if d.kind == "dislocation"))

    @property
    def n_point(self):
        return int(sum(1 for d in self.defects if d.kind == "point"))

    @property
    def n_disordered(self):
        return int(sum(1 for d in self.defects if d.kind == "disordered"))

    @property
    def disordered_sites(self):
        return int(sum(d.sites for d in self.defects if d.kind == "disordered"))

    def counts(self):
        """{'n_dislocations', 'n_point', 'n_disordered', 'disordered_sites', 'defect_sites'} of the frame."""
        return dict(n_dislocations=self.n_dislocations, n_point=self.n_point, n_disordered=self.n_disordered,
                    disordered_sites=self.disordered_sites, defect_sites=int(sum(d.sites for d in self.defects)))


def _periodic_points(x, y, xlo, length, margin):
    """The points with ghost images of those within margin of either x end: (px, py, original index)."""
    left = np.nonzero(x - xlo < margin)[0]
    right = np.nonzero(xlo + length - x < margin)[0]
    px = np.concatenate([x, x[left] + length, x[right] - length])
    py = np.concatenate([y, y[left], y[right]])
    return px, py, np.concatenate([np.arange(len(x)), left, right])


def triangulate(x, y, xlo, length, spacing):
    """Delaunay triangles and edges of the points (x in [xlo, xlo + length)), periodic in x, each once:
    (tri, edges) as indices of the points, and tri_xy (ntri, 3, 2) the triangles' corner coordinates
    (one periodic copy, so that edge vectors are direct differences), corners counter-clockwise."""
    px, py, orig = _periodic_points(x, y, xlo, length, MARGIN * spacing)
    full = Delaunay(np.column_stack([px, py])).simplices
    n = len(x)
    # every edge and triangle with an original corner is right (the ghosts reach margin beyond the box);
    # each is kept once, by the original indices of its corners (a copy across the seam has the same ones)
    e = np.concatenate([full[:, [0, 1]], full[:, [1, 2]], full[:, [2, 0]]])
    e = e[(e[:, 0] < n) | (e[:, 1] < n)]
    edges = np.unique(np.sort(orig[e], axis=1), axis=0)
    full = full[np.any(full < n, axis=1)]
    _, first = np.unique(np.sort(orig[full], axis=1), axis=0, return_index=True)
    simplices = full[np.sort(first)]
    # counter-clockwise corners
    p = np.stack([px[simplices], py[simplices]], axis=-1)
    area2 = ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
             - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
    flip = area2 < 0
    simplices[flip] = simplices[flip][:, [0, 2, 1]]
    p[flip] = p[flip][:, [0, 2, 1]]
    return orig[simplices], edges, p


def bond_direction(vx, vy):
    """Index 0..5 of the unit lattice direction with the largest projection on each vector (vx, vy). A tie
    (a bond at 30 degrees to two directions) is broken on the vector's canonical half (vy > 0, or vy = 0 and
    vx > 0) and mirrored for the other, so that q(-v) = -q(v) also there and circuits close exactly."""
    vx, vy = np.asarray(vx, float), np.asarray(vy, float)
    upper = (vy > 0) | ((vy == 0) & (vx > 0))
    sx, sy = np.where(upper, vx, -vx), np.where(upper, vy, -vy)
    proj = sx[..., None] * DIRECTIONS_XY[:, 0] + sy[..., None] * DIRECTIONS_XY[:, 1]
    k = np.argmax(proj, axis=-1)
    return np.where(upper, k, (k + 3) % 6)


def circulation(tri_xy):
    """b_T (ntri, 2) in lattice units: the sum of the ideal bonds around each counter-clockwise triangle."""
    b = np.zeros((len(tri_xy), 2), int)
    for k in range(3):
        d = tri_xy[:, (k + 1) % 3] - tri_xy[:, k]
        b += DIRECTIONS_N[bond_direction(d[:, 0], d[:, 1])]
    return b


def burgers_units(n1, n2):
    """The fewest unit lattice vectors that sum to n1 a1 + n2 a2."""
    return int(max(abs(n1), abs(n2), abs(n1 + n2)))


def _site_pairs(xs, ys, length, reach):
    """Pairs (i, j) of sites closer than reach, x periodic."""
    if len(xs) < 2:
        return np.zeros((0, 2), int)
    u = np.mod(xs, length)
    u[u >= length] = 0.0
    v = ys - ys.min()
    tree = cKDTree(np.column_stack([u, v]), boxsize=[length, float(v.max()) + 3.0 * reach])
    return tree.query_pairs(reach, output_type="ndarray")


def find_defects(frame, bulk_types=BULK_TYPES, spacing=None, join=JOIN, disorder_sites=DISORDER_SITES):
    """The defects of one dump frame (rule in the module docstring): a FrameDefects."""
    c = frame["columns"]
    xlo, length, a = frame_extent(frame, spacing)
    xhi = xlo + length
    h = np.sqrt(3.0) / 2.0 * a
    y_int = interface_y(frame)
    x = xlo + np.mod(np.asarray(c["x"], float) - xlo, length)
    x[x >= xhi] = xlo
    y = np.asarray(c["y"], float)
    n = len(x)
    bulk = np.isin(c["type"], bulk_types)
    if n < 3:
        raise ValueError(f"a frame of {n} particles cannot be triangulated")
    tri, edges, tri_xy = triangulate(x, y, xlo, length, a)
    z = np.bincount(edges.ravel(), minlength=n)
    bT = circulation(tri_xy)
    cut = np.any(bT != 0, axis=1)
    site = bulk & (z != 6)
    site[np.unique(tri[cut].ravel())] |= bulk[np.unique(tri[cut].ravel())]
    out = FrameDefects(coordination=z[bulk], burgers_total=tuple(int(v) for v in bT.sum(axis=0)), spacing=a,
                       y_int=y_int)
    idx = np.nonzero(site)[0]
    if len(idx) == 0:
        return out
    # connect sites: Delaunay edges between two sites, and sites within join spacings
    local = -np.ones(n, int)
    local[idx] = np.arange(len(idx))
    both = site[edges[:, 0]] & site[edges[:, 1]]
    pairs = [local[edges[both]], _site_pairs(x[idx], y[idx], length, join * a)]
    pairs = np.concatenate([p.reshape(-1, 2) for p in pairs])
    m = len(idx)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(m, m))
    ncomp, label = connected_components(graph, directed=False)
    # each cut triangle's b_T goes to the defect of its (first) bulk corner
    tri_label = np.full(len(tri), -1)
    tcut = np.nonzero(cut)[0]
    for k in range(3):
        corner = tri[tcut, k]
        free = (tri_label[tcut] < 0) & site[corner]
        tri_label[tcut[free]] = label[local[corner[free]]]
    zs = z[idx]
    for comp in range(ncomp):
        members = np.nonzero(label == comp)[0]
        b = bT[tri_label == comp].sum(axis=0) if np.any(tri_label == comp) else np.zeros(2, int)
        n1, n2 = int(b[0]), int(b[1])
        units = burgers_units(n1, n2)
        sites = len(members)
        kind = "disordered" if sites > disorder_sites else ("dislocation" if units else "point")
        # mean x on the circle, measured as an arc from the member that opens the largest gap
        xs = np.sort(np.mod(x[idx[members]] - xlo, length))
        gaps = np.diff(np.append(xs, xs[0] + length))
        start = (int(np.argmax(gaps)) + 1) % len(xs)
        arc = np.mod(xs - xs[start], length)
        xc = xlo + np.mod(xs[start] + arc.mean(), length)
        ym = y[idx[members]]
        out.defects.append(Defect(kind=kind, x=float(xc), y=float(ym.mean()),
                                  rows_from_glide_plane=float((ym.mean() - y_int) / h), burgers=(n1, n2),
                                  units=units, sites=sites, n5=int(np.sum(zs[members] < 6)),
                                  n7=int(np.sum(zs[members] > 6)), extent_x=float(arc.max() / a),
                                  extent_y=float(np.ptp(ym) / h)))
    out.defects.sort(key=lambda d: (d.kind, d.x))
    return out
