"""Independent generator of the dislocated bicrystal, stock tools only (ase + a LAMMPS data file).

It builds the configuration that `fix dislocation/lattice` creates (lammps_plugin/fix_dislocation_lattice.cpp,
docs/fix_dislocation_lattice.md) with ase lattices instead of the plugin's loops, so that a read_data run
of stock LAMMPS can check the plugin:

  a = alpha*d, h = sqrt(3)/2*a; rows 0..Ny/2-1 form the lower crystal (Nx per row, spacing a, pitch h, row r
  at y = (r+1)h), rows Ny/2..Ny-1 the upper crystal (Nx+1 per row, spacing and pitch scaled by Nx/(Nx+1),
  hanging from the top wall row at y = Ny*h); column c of row r at x = (c + 1/4 + (r mod 2)/2)*spacing.
  Row 0 = bottom wall (type 2), row Ny-1 = top wall (type 3), the rest bulk (type 1); ids run row by row,
  column by column from 1, as the plugin numbers them. Control crystal (dislocation=False): Nx per row,
  unscaled, everywhere.

Each crystal is an ase.Atoms with a rectangular two-row cell (a, 2h) and basis (1/4, 0), (3/4, 1/2) (in
fractional coordinates), repeated with Atoms.repeat; the upper crystal is built the same way downwards
from the top wall row. Positions therefore agree with the plugin's to rounding (a few ulp), not bitwise.

Box: the deck's geometry.lmp region, 0..L, 0..H, -d..d, with L = Nx*alpha*d and H = sqrt(3)*(Ny+1)*alpha*d/2
rounded to 15 significant digits, because LAMMPS substitutes ${L} and ${H} (equal-style variables) with
"%.15g"; that reproduces the deck's box exactly.

Mass: the plugin sets m = rho*pi*d^3/6 directly. read_data (atom_style sphere) instead takes a density
and computes the mass, rmass = density * (c * r*r*r) with r = diameter/2, the sphere volume also in 2d
(src/atom_vec_sphere.cpp, data_atom_post; only `set density/disc` uses the disc area pi*r^2). Its factor c
is 4*pi/3 computed as 4.0*MY_PI/3.0 in LAMMPS 29 Sep 2021 and 4 Feb 2025 ('volume-computed') and the
constant MY_4PI3 in 4 Jul 2026 ('volume'): one ulp apart. data_density() finds the data-file density, to the last bit, whose
LAMMPS mass equals m exactly for the chosen convention ('volume', 'volume-computed' or 'area';
release_convention() names the one of a release of scripts/lammps-releases).

CLI:  /usr/bin/python3 -m analysis generator --Nx 20 --Ny 10 --alpha 0.93 -o conf.data
"""
import math
from pathlib import Path

import numpy as np
from ase import Atoms

from ..io.atom_types import BOTTOM, BULK, TOP

TYPES = (BULK, BOTTOM, TOP)


def _check(nx, ny, alpha, d, rho):
    if nx < 2:
        raise ValueError(f"Nx = {nx} must be >= 2")
    if ny < 4 or ny % 2:
        raise ValueError(f"Ny = {ny} must be even and >= 4")
    if not 0.8 <= alpha <= 1.0:
        raise ValueError(f"alpha = {alpha} outside [0.8, 1.0]")
    if not (d > 0 and rho > 0):
        raise ValueError("d and rho must be > 0")


def _crystal(nrows, ncols, spacing, pitch, d, offset0=0.25):
    """ase.Atoms of nrows rows (pitch apart) of ncols sites (spacing apart): row k at y = k*pitch with the
    sites at x = (c + offset_k)*spacing, offset_k = offset0 for even k and offset0 +- 1/2 for odd k. A
    rectangular two-row cell (spacing, 2*pitch) with a two-site basis, repeated with Atoms.repeat.
    Arrays 'row' (k) and 'col' (c) are set."""
    offset1 = offset0 + 0.5 if offset0 < 0.5 else offset0 - 0.5
    cell = [[spacing, 0.0, 0.0], [0.0, 2.0 * pitch, 0.0], [0.0, 0.0, 2.0 * d]]
    unit = Atoms("X2", scaled_positions=[[offset0, 0.0, 0.0], [offset1, 0.5, 0.0]], cell=cell,
                 pbc=(True, False, True))
    unit.set_array("parity", np.array([0, 1]))
    atoms = unit.repeat((ncols, (nrows + 1) // 2, 1))
    parity = atoms.get_array("parity")
    rows = 2 * np.rint(atoms.positions[:, 1] / (2.0 * pitch) - 0.5 * parity).astype(int) + parity
    atoms = atoms[rows < nrows]          # a two-row cell adds one row too many for odd nrows
    rows = rows[rows < nrows]
    offsets = np.where(rows % 2 == 0, offset0, offset1)
    atoms.set_array("row", rows)
    atoms.set_array("col", np.rint(atoms.positions[:, 0] / spacing - offsets).astype(int))
    del atoms.arrays["parity"]
    return atoms


def build_atoms(Nx, Ny, alpha, d=1.0e-3, dislocation=True, types=TYPES):
    """ase.Atoms of the bicrystal, ordered by id (row-major, as the plugin numbers them); arrays 'row'
    (global row 0..Ny-1), 'col', 'crystal' (0 lower, 1 upper), 'type' and 'id'."""
    _check(Nx, Ny, alpha, d, 1.0)
    a = alpha * d
    h = math.sqrt(3.0) / 2.0 * a
    half = Ny // 2
    # lower crystal: global row r = k at y = (k + 1) h, offset 1/4 on even rows
    lower = _crystal(half, Nx, a, h, d, offset0=0.25)
    lower.positions[:, 1] += h
    lower.set_array("grow", lower.get_array("row"))
    # upper crystal, built downwards from the top wall row: k rows below it is global row Ny-1-k at
    # y = Ny h - k h'; Ny-1-k is odd for even k (Ny is even), so even k carry the offset 3/4
    nu = Nx + 1 if dislocation else Nx
    scale = Nx / (Nx + 1) if dislocation else 1.0
    upper = _crystal(half, nu, a * scale, h * scale, d, offset0=0.75)
    upper.positions[:, 1] = Ny * h - upper.positions[:, 1]
    upper.set_array("grow", Ny - 1 - upper.get_array("row"))
    lower.set_array("crystal", np.zeros(len(lower), int))
    upper.set_array("crystal", np.ones(len(upper), int))
    atoms = lower + upper
    atoms.set_cell([[Nx * a, 0, 0], [0, (Ny + 1) * h, 0], [0, 0, 2 * d]])
    atoms.pbc = (True, False, True)
    atoms = atoms[np.lexsort((atoms.get_array("col"), atoms.get_array("grow")))]
    grow = atoms.get_array("grow")
    atoms.set_array("row", grow)
    del atoms.arrays["grow"]
    tbulk, tbot, ttop = types
    atoms.set_array("type", np.where(grow == 0, tbot, np.where(grow == Ny - 1, ttop, tbulk)))
    atoms.set_array("id", np.arange(1, len(atoms) + 1))
    expected = (2 * Nx + (1 if dislocation else 0)) * Ny // 2
    if len(atoms) != expected:
        raise RuntimeError(f"built {len(atoms)} sites instead of {expected}")
    return atoms


def box_bounds(Nx, Ny, alpha, d=1.0e-3):
    """((xlo, xhi), (ylo, yhi), (zlo, zhi)) as inputs/include/geometry.lmp makes them (%.15g substitution)."""
    L = float("%.15g" % (Nx * alpha * d))
    H = float("%.15g" % (math.sqrt(3.0) * (Ny + 1) * alpha * d / 2.0))
    return (0.0, L), (0.0, H), (-d, d)


def target_mass(d, rho):
    """m = rho*pi*d^3/6, evaluated as the plugin does (left to right)."""
    return rho * math.pi * d * d * d / 6.0


# 4*pi/3 as read_data's sphere mass evaluates it, per convention
SPHERE_FACTOR = {"volume": 4.18879020478639098461, "volume-computed": 4.0 * math.pi / 3.0}
CONVENTIONS = (*SPHERE_FACTOR, "area")


def release_convention(release):
    """The mass convention of the read_data of a LAMMPS release of scripts/lammps-releases."""
    return "volume-computed" if release in ("2021", "2025") else "volume"


def lammps_mass(density, diameter, convention="volume"):
    """The mass LAMMPS's read_data gives a sphere-style atom (same floating-point steps):
    volume, volume-computed: density * (c * r*r*r) with c = SPHERE_FACTOR[convention]; area: density * (pi * r*r);
    r = 0.5*diameter."""
    r = 0.5 * diameter
    if convention in SPHERE_FACTOR:
        return density * (SPHERE_FACTOR[convention] * r * r * r)
    if convention == "area":
        return density * (math.pi * r * r)
    raise ValueError(f"convention must be one of {', '.join(CONVENTIONS)}, not {convention!r}")


def data_density(d, rho, convention="volume", max_ulps=64):
    """The data-file density whose read_data mass is bit-identical to target_mass(d, rho)."""
    m = target_mass(d, rho)
    guess = m / lammps_mass(1.0, d, convention)
    cands = [guess]
    up = down = guess
    for _ in range(max_ulps):
        up, down = math.nextafter(up, math.inf), math.nextafter(down, -math.inf)
        cands += [up, down]
    for c in cands:
        if lammps_mass(c, d, convention) == m:
            return c
    raise RuntimeError(f"no density within {max_ulps} ulp of {guess} reproduces m = {m!r}")


def write_data(path, Nx, Ny, alpha, d=1.0e-3, rho=1000.0, dislocation=True, types=TYPES,
               convention="volume", ntypes=3):
    """Write the bicrystal as a LAMMPS data file (atom_style sphere: id type diameter density x y z).
    Values are written with repr() (17 significant digits): they read back to the same doubles."""
    _check(Nx, Ny, alpha, d, rho)
    atoms = build_atoms(Nx, Ny, alpha, d, dislocation, types)
    (xlo, xhi), (ylo, yhi), (zlo, zhi) = box_bounds(Nx, Ny, alpha, d)
    dens = data_density(d, rho, convention)
    ids, typ, pos = atoms.get_array("id"), atoms.get_array("type"), atoms.positions
    lines = [f"LAMMPS data file: dislocated bicrystal from analysis.reference.generator (ase), Nx {Nx} Ny {Ny} alpha {alpha!r} "
             f"d {d!r} rho {rho!r} dislocation {'yes' if dislocation else 'no'} mass convention {convention}",
             "", f"{len(atoms)} atoms", f"{ntypes} atom types", "",
             f"{xlo!r} {xhi!r} xlo xhi", f"{ylo!r} {yhi!r} ylo yhi", f"{zlo!r} {zhi!r} zlo zhi", "",
             "Atoms # sphere", ""]
    for i in range(len(atoms)):
        lines.append(f"{ids[i]} {typ[i]} {float(d)!r} {dens!r} {float(pos[i, 0])!r} {float(pos[i, 1])!r} 0.0")
    Path(path).write_text("\n".join(lines) + "\n")
    return atoms
