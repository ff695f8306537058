"""fix dislocation/lattice: the lattice it builds, the particles' properties, rank independence, per-atom
bookkeeping through migration and restart, and its input checks.

The reference lattice is written here from the header comment of lammps_plugin/fix_dislocation_lattice.cpp
(lmp_helpers.lattice_sites), not taken from the plugin.
"""
import math

import numpy as np
import pytest

from lmp_helpers import (box_script, expect_error, lattice_script, lattice_sites, model_script, read_dump,
                         run_script)

pytestmark = pytest.mark.lammps

D = 1.0e-3
RHO = 1000.0
COLS = "id type x y radius mass f_lattice[1] f_lattice[2] f_lattice[3] f_lattice[4] f_lattice[5]"
DUMP_MODIFY = "modify sort id format float %.17g"


def dump_lattice(script, workdir, nprocs=1, name="lattice.dump", cols=COLS):
    run_script(script + f"write_dump all custom {name} {cols} {DUMP_MODIFY}\n", workdir, nprocs=nprocs,
               timeout=120)
    return read_dump(workdir / name)[0]


def expected_types(sites, ny, types=(1, 2, 3)):
    rows = sites[:, 1]
    return np.where(rows == 0, types[1], np.where(rows == ny - 1, types[2], types[0]))


# ---- geometry, types, bookkeeping columns ------------------------------------------------------------------

@pytest.mark.parametrize("nx,ny,alpha,d,dislocation,xlo,ylo", [
    (7, 6, 0.93, D, True, 0.0, 0.0),
    (7, 6, 0.93, D, False, 0.0, 0.0),
    (2, 4, 0.8, D, True, 0.0, 0.0),
    (5, 8, 1.0, 2.5e-3, True, 0.0, 0.0),
    (6, 4, 0.87, D, True, -0.003, 0.0125),   # shifted box: sites are relative to boxlo
])
def test_lattice_sites(tmp_path, nx, ny, alpha, d, dislocation, xlo, ylo):
    args = "" if dislocation else "dislocation no"
    snap = dump_lattice(lattice_script(nx, ny, alpha, d, RHO, fix_args=args, xlo=repr(xlo), ylo=repr(ylo)),
                        tmp_path)
    n_expected = (2 * nx + 1) * ny // 2 if dislocation else nx * ny
    assert snap["natoms"] == n_expected
    data = snap["data"]
    ids = data["id"].astype(int)
    assert np.array_equal(ids, np.arange(1, n_expected + 1))

    box = snap["box"]
    assert box[0, 0] == xlo and box[1, 0] == ylo
    sites = lattice_sites(nx, ny, alpha, d, dislocation, xlo=box[0, 0], ylo=box[1, 0])
    assert len(sites) == n_expected

    # types: row 0 bottom wall (2), row Ny-1 top wall (3), the rest bulk (1)
    assert np.array_equal(data["type"].astype(int), expected_types(sites, ny))
    # positions against the independent formula, to 1e-15 m
    assert np.max(np.abs(data["x"] - sites[:, 3])) <= 1e-15
    assert np.max(np.abs(data["y"] - sites[:, 4])) <= 1e-15
    # the per-atom array: crystal, row, column exactly; x0, y0 equal the created positions bit for bit
    for k in range(3):
        assert np.array_equal(data[f"f_lattice[{k + 1}]"], sites[:, k])
    assert np.array_equal(data["f_lattice[4]"], data["x"])
    assert np.array_equal(data["f_lattice[5]"], data["y"])

    # all sites inside the box, per-row counts Nx below and Nx+1 (or Nx) above
    assert np.all(data["x"] >= box[0, 0]) and np.all(data["x"] < box[0, 1])
    assert np.all(data["y"] > box[1, 0]) and np.all(data["y"] < box[1, 1])
    rows = data["f_lattice[2]"].astype(int)
    for r in range(ny):
        assert np.count_nonzero(rows == r) == (nx + 1 if (r >= ny // 2 and dislocation) else nx)
    # the lower crystal's nearest-neighbour spacing is a = alpha*d, the upper one's a*Nx/(Nx+1)
    a = alpha * d
    lower = data["f_lattice[1]"] == 0
    row1 = np.sort(data["x"][rows == 1])
    assert np.allclose(np.diff(row1), a, rtol=1e-12, atol=0)
    rtop = np.sort(data["x"][rows == ny - 1])
    assert np.allclose(np.diff(rtop), a * (nx / (nx + 1) if dislocation else 1.0), rtol=1e-12, atol=0)
    assert np.count_nonzero(lower) == nx * ny // 2


def test_custom_types(tmp_path):
    nx, ny = 4, 6
    snap = dump_lattice(lattice_script(nx, ny, fix_args="types 5 4 2", ntypes=5), tmp_path)
    sites = lattice_sites(nx, ny, 0.93, D)
    assert np.array_equal(snap["data"]["type"].astype(int), expected_types(sites, ny, (5, 4, 2)))


# ---- mass, radius, moment of inertia -----------------------------------------------------------------------

@pytest.mark.parametrize("d,rho", [(1.0e-3, 1000.0), (3.0e-3, 2500.0)])
def test_mass_and_radius(tmp_path, d, rho):
    snap = dump_lattice(lattice_script(3, 4, 0.93, d, rho), tmp_path)
    m = rho * math.pi * d ** 3 / 6.0
    assert np.allclose(snap["data"]["mass"], m, rtol=1e-14, atol=0)
    assert np.allclose(snap["data"]["radius"], d / 2, rtol=1e-15, atol=0)


def test_moment_of_inertia(tmp_path):
    """One bulk particle is given a velocity; its contacts exert tangential (damping/friction) forces, hence
    torques on it and its neighbours. Over one velocity-Verlet step of fix nve/sphere (omega starts at 0)
        omega_z(1) = dt/2 * (tq_z(0) + tq_z(1)) / I,
    so I_measured = dt/2 * (tq0 + tq1) / omega1 from the dumped torques and spins. It must be the solid sphere's
    m d^2/10 (the paper's I; the fix sets radius d/2 and mass rho*pi*d^3/6), which differs by 25% from a disc's
    m d^2/8. Measured agreement is ~1e-15 relative; tolerance 1e-9."""
    nx, ny, dt = 4, 6, 8.9e-6
    script = lattice_script(nx, ny) + model_script(dt=dt) + """
velocity all set 0.0 0.0 0.0
set atom 10 vx 0.02 vy 0.01
fix integrate all nve/sphere
fix plane all enforce2d
dump d all custom 1 spin.dump id radius mass omegaz tqz
dump_modify d sort id format float %.17g
run 1
"""
    run_script(script, tmp_path, timeout=120)
    s0, s1 = read_dump(tmp_path / "spin.dump")
    assert s0["step"] == 0 and s1["step"] == 1
    assert np.all(s0["data"]["omegaz"] == 0.0)
    tq0, tq1, w1 = s0["data"]["tqz"], s1["data"]["tqz"], s1["data"]["omegaz"]
    spinning = np.abs(w1) > 1e-6 * np.max(np.abs(w1))
    assert np.count_nonzero(spinning) >= 3          # the kicked particle and several neighbours
    i_measured = 0.5 * dt * (tq0 + tq1)[spinning] / w1[spinning]
    m, r = s1["data"]["mass"][spinning], s1["data"]["radius"][spinning]
    d = 2 * r
    assert np.allclose(i_measured, m * d ** 2 / 10, rtol=1e-9, atol=0)
    assert not np.allclose(i_measured, m * d ** 2 / 8, rtol=0.1, atol=0)


# ---- rank independence -------------------------------------------------------------------------------------

@pytest.mark.parametrize("grid", ["2 1 1", "1 2 1"])
def test_same_atoms_on_1_and_2_ranks(tmp_path, grid):
    nx, ny = 12, 8
    serial = tmp_path / "np1"
    parallel = tmp_path / "np2"
    cols = COLS + " proc"
    s1 = dump_lattice(lattice_script(nx, ny), serial, nprocs=1, cols=cols)
    s2 = dump_lattice(f"processors {grid}\n" + lattice_script(nx, ny), parallel, nprocs=2, cols=cols)
    # both ranks own atoms, so the decomposition matters
    procs = s2["data"]["proc"].astype(int)
    assert set(procs) == {0, 1}
    strip = lambda lines: [line.rsplit(" ", 1)[0] for line in lines]   # drop the proc column
    assert strip(s1["lines"]) == strip(s2["lines"])
    assert np.array_equal(s1["box"], s2["box"])


# ---- bookkeeping through migration and restart -------------------------------------------------------------

NX_M, NY_M = 10, 8


def site_table(nx=NX_M, ny=NY_M, alpha=0.93, d=D):
    return lattice_sites(nx, ny, alpha, d)


def check_columns(snap, sites, ny=NY_M):
    """The per-atom array of each atom must still describe the site its id was created on."""
    data = snap["data"]
    idx = data["id"].astype(int) - 1
    for k in range(3):
        assert np.array_equal(data[f"f_lattice[{k + 1}]"], sites[idx, k]), f"column {k + 1}"
    assert np.max(np.abs(data["f_lattice[4]"] - sites[idx, 3])) <= 1e-15
    assert np.max(np.abs(data["f_lattice[5]"] - sites[idx, 4])) <= 1e-15
    assert np.array_equal(data["type"].astype(int), expected_types(sites[idx], ny))


@pytest.fixture(scope="module")
def migrated(tmp_path_factory):
    """Relax a 84-atom case on 2 ranks (x split) for 3000 steps while the whole crystal drifts at 0.5 m/s in x:
    it travels ~1.4 L, so every atom crosses sub-domain and periodic boundaries. Walls are held in y and rigid in
    x (setforce/aveforce), the bulk integrates the deck's contact model."""
    work = tmp_path_factory.mktemp("migrate")
    cols = COLS + " proc ix"
    script = "processors 2 1 1\n" + lattice_script(NX_M, NY_M) + model_script() + f"""
thermo_modify lost error
velocity all set 0.5 0.0 0.0
fix move_bulk bulk nve/sphere
fix move_walls bottom nve
fix move_walls2 top nve
fix rigid_bottom bottom aveforce 0.0 NULL NULL
fix rigid_top top aveforce 0.0 NULL NULL
fix hold_bottom bottom setforce NULL 0.0 NULL
fix hold_top top setforce NULL 0.0 NULL
fix plane all enforce2d
write_dump all custom start.dump {cols} {DUMP_MODIFY}
run 3000
run 0 post no
write_dump all custom end.dump {cols} {DUMP_MODIFY}
write_restart state.restart
"""
    run_script(script, work, nprocs=2, timeout=120)
    return work


def test_bookkeeping_survives_migration(migrated):
    start = read_dump(migrated / "start.dump")[0]
    end = read_dump(migrated / "end.dump")[0]
    assert end["natoms"] == start["natoms"] == (2 * NX_M + 1) * NY_M // 2
    moved_rank = start["data"]["proc"] != end["data"]["proc"]
    assert np.count_nonzero(moved_rank) > start["natoms"] // 4
    assert np.all(end["data"]["ix"] != 0)          # every atom went through the periodic x boundary
    assert np.all(end["data"]["x"] != start["data"]["x"])
    check_columns(end, site_table())


@pytest.mark.parametrize("nprocs", [1, 2])
def test_bookkeeping_survives_restart(migrated, tmp_path, nprocs):
    end = read_dump(migrated / "end.dump")[0]
    script = f"""plugin load ${{plugin}}
read_restart {migrated / 'state.restart'}
comm_modify vel yes
fix lattice all dislocation/lattice {NX_M} {NY_M} 0.93 {D} {RHO}
run 0
write_dump all custom restarted.dump {COLS} {DUMP_MODIFY}
"""
    out = run_script(script, tmp_path, nprocs=nprocs, timeout=120).stdout
    assert "Fix dislocation/lattice created" not in out      # it attached; it did not build a lattice
    assert "Resetting peratom fix info from restart file" in out
    snap = read_dump(tmp_path / "restarted.dump")[0]
    assert snap["natoms"] == end["natoms"]
    check_columns(snap, site_table())
    # the atoms are those of the run that wrote the restart file (end.dump follows a `run 0`, which wrapped
    # them into the box as write_restart does)
    assert np.array_equal(snap["data"]["x"], end["data"]["x"])
    assert np.array_equal(snap["data"]["y"], end["data"]["y"])


@pytest.mark.parametrize("fix_line,messages", [
    # a different alpha changes L: the box check refuses it before the restart record is compared
    (f"fix lattice all dislocation/lattice {NX_M} {NY_M} 0.9 {D} {RHO}", ["box width"]),
    # same alpha*d (same box), different alpha: the restart record refuses it
    (f"fix lattice all dislocation/lattice {NX_M} {NY_M} 0.9 {0.93 * D / 0.9!r} {RHO}",
     ["alpha = 0.9 differs from 0.93 in the restart file"]),
    (f"fix lattice all dislocation/lattice {NX_M} {NY_M} 0.93 {D} 2000.0", ["rho = 2000 differs from 1000"]),
    (f"fix lattice all dislocation/lattice {NX_M} {NY_M} 0.93 {D} {RHO} types 1 3 2", ["bottom type = 3 differs"]),
    (f"fix other all dislocation/lattice {NX_M} {NY_M} 0.93 {D} {RHO}",
     ["no per-atom data of this fix ID and style"]),
])
def test_restart_mismatch_errors(migrated, tmp_path, fix_line, messages):
    script = f"""plugin load ${{plugin}}
read_restart {migrated / 'state.restart'}
comm_modify vel yes
{fix_line}
run 0
"""
    expect_error(script, tmp_path, messages)


# ---- input checks ------------------------------------------------------------------------------------------

FIX = "fix lattice all dislocation/lattice"
GOOD = f"{FIX} 6 4 0.93 {D} {RHO}"


def lattice_box(**kw):
    """Box for a 6 x 4 lattice (no fix yet)."""
    args = dict(nx=6, ny=4, alpha=0.93, d=D)
    args.update(kw)
    return box_script(**args)


BAD_INPUTS = {
    "Nx<2": (lattice_box(nx=1), f"{FIX} 1 4 0.93 {D} {RHO}", ["Nx = 1 must be an integer >= 2"]),
    "odd Ny": (lattice_box(ny=5), f"{FIX} 6 5 0.93 {D} {RHO}", ["Ny = 5 must be an even integer >= 4"]),
    "Ny<4": (lattice_box(ny=2), f"{FIX} 6 2 0.93 {D} {RHO}", ["Ny = 2 must be an even integer >= 4"]),
    "alpha 0": (lattice_box(), f"{FIX} 6 4 0 {D} {RHO}", ["alpha = 0 must lie in [0.8, 1.0]"]),
    "alpha negative": (lattice_box(), f"{FIX} 6 4 -0.93 {D} {RHO}", ["alpha = -0.93 must lie in [0.8, 1.0]"]),
    "alpha 1.5": (lattice_box(alpha=1.5), f"{FIX} 6 4 1.5 {D} {RHO}", ["alpha = 1.5 must lie in [0.8, 1.0]"]),
    "d 0": (lattice_box(), f"{FIX} 6 4 0.93 0 {RHO}", ["diameter d = 0 must be > 0"]),
    "rho negative": (lattice_box(), f"{FIX} 6 4 0.93 {D} -5", ["density rho = -5 must be > 0"]),
    "Nx not integer": (lattice_box(), f"{FIX} six 4 0.93 {D} {RHO}", ["Expected integer parameter", "six"]),
    "too few args": (lattice_box(), f"{FIX} 6 4 0.93 {D}", ["Illegal fix dislocation/lattice command"]),
    "dimension 3": (lattice_box(dimension=3), GOOD, ["requires dimension 2"]),
    "atom_style atomic": (lattice_box(atom_style="atomic"), GOOD, ["requires atom style sphere"]),
    "x non-periodic": (lattice_box(boundary="f f p"), GOOD, ["requires a periodic x boundary"]),
    "y periodic": (lattice_box(boundary="p p p"), GOOD, ["requires a non-periodic y boundary"]),
    "box too wide": (lattice_box(width_factor=1.01), GOOD, ["box width", "differs from L = Nx*alpha*d"]),
    "box too tall": (lattice_box(height_factor=0.99), GOOD, ["box height", "differs from H"]),
    "atoms present": (lattice_box() + "create_atoms 1 single 0.001 0.001 0.0\n", GOOD,
                      ["the box already holds 1 atoms"]),
    "defined twice (other ID)": (lattice_box(), GOOD + f"\nfix lattice2 all dislocation/lattice 6 4 0.93 {D} {RHO}",
                                 ["is already defined (ID lattice)"]),
    "defined twice (same ID)": (lattice_box(), GOOD + "\n" + GOOD, ["is already defined (ID lattice)"]),
    "group not all": (lattice_box() + "group none empty\n",
                      f"fix lattice none dislocation/lattice 6 4 0.93 {D} {RHO}", ["must use group all"]),
    "unknown keyword": (lattice_box(), GOOD + " wobble 3", ["unknown keyword 'wobble'"]),
    "dislocation maybe": (lattice_box(), GOOD + " dislocation maybe", ["'dislocation maybe' must be yes or no"]),
    "dislocation no value": (lattice_box(), GOOD + " dislocation", ["'dislocation' needs yes or no"]),
    "types out of range": (lattice_box(), GOOD + " types 1 2 4", ["atom type 4 outside 1..3"]),
    "types equal": (lattice_box(), GOOD + " types 1 2 2", ["bulk, bottom and top types must differ"]),
    "types too few": (lattice_box(), GOOD + " types 1 2", ["keyword 'types' needs 3 atom types"]),
}


@pytest.mark.parametrize("case", list(BAD_INPUTS), ids=list(BAD_INPUTS))
def test_bad_input(tmp_path, case):
    header, fix_line, messages = BAD_INPUTS[case]
    expect_error(header + fix_line + "\n", tmp_path, messages)


def test_bad_input_on_2_ranks(tmp_path):
    """An error raised on every rank ends both cleanly (status 1, no MPI abort)."""
    expect_error(lattice_box() + GOOD + " dislocation maybe\n", tmp_path, ["must be yes or no"], nprocs=2)
