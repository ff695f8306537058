"""compute coord/mean: per-atom contact counts and their mean over the group.

References: stock `compute contact/atom` on group all (so contacts with the walls count) reduced over the bulk with
`compute reduce ave`; a direct numpy count from the dumped positions (contact: |r_ij| <= r_i + r_j, periodic in
x only); and MDAnalysis.lib.distances.self_capped_distance on the same positions.
"""
import numpy as np
import pytest
from MDAnalysis.lib.distances import self_capped_distance

from lmp_helpers import (expect_error, lattice_script, model_script, read_dump, run_case, run_script,
                         thermo_rows)

pytestmark = pytest.mark.lammps

NX, NY = 12, 10            # 125 particles
CASE = dict(Nx=NX, Ny=NY, relax_steps=3000, out_every=500)


@pytest.fixture(scope="module")
def configs(tmp_path_factory):
    """final.restart of two short deck runs: 'relaxed' (3000 relaxation steps, then a single shear step) and
    'sheared' (the same relaxation, then strain 0.3 at rate 20/s: 1686 steps, the crystal flows)."""
    base = tmp_path_factory.mktemp("cases")
    run_case(base / "relaxed", rate=1.0e-3, strain=1.0e-9, **CASE)
    run_case(base / "sheared", nprocs=2, rate=20.0, strain=0.3, snap_strain=0.3, **CASE)
    return {name: base / name / "final.restart" for name in ("relaxed", "sheared")}


# The contact model is defined again after read_restart: LAMMPS 29Sep2021's pair granular does not restore its
# global cutoff from a restart file (the pair cutoff comes back as 0: no ghosts, contacts across sub-domain and
# periodic boundaries go missing). That is the deck's model.lmp with the deck's default parameters.
CHECK = """plugin load ${{plugin}}
read_restart {restart}
reset_timestep 0
comm_modify vel yes
{model}
compute coord bulk coord/mean
compute ca all contact/atom
compute caave bulk reduce ave c_ca
thermo_style custom step c_coord c_caave
thermo_modify format float %.17g
thermo {every}
dump d all custom {every} coord.dump id type x y radius c_coord c_ca
dump_modify d sort id format float %.17g
run 0
# keep going: bulk integrated, walls frozen (atoms migrate on 2 ranks, neighbour lists get rebuilt)
fix integrate bulk nve/sphere
fix plane all enforce2d
run {steps}
"""


def run_check(restart, workdir, nprocs, steps=600, every=200):
    script = CHECK.format(restart=restart, steps=steps, every=every, model=model_script())
    out = run_script(script, workdir, nprocs=nprocs, timeout=120).stdout
    return thermo_rows(out), read_dump(workdir / "coord.dump")


def numpy_pairs(snap):
    """rsq and radsum^2 of every pair by brute force, periodic in x only (walls are particles), with the
    arithmetic of a LAMMPS pair loop: the image of j is x_j + k*L (as a ghost atom holds it), then
    delx = x_i - x_j', rsq = delx^2 + dely^2 compared with (r_i + r_j)^2."""
    x, y, r = snap["data"]["x"], snap["data"]["y"], snap["data"]["radius"]
    length = snap["box"][0, 1] - snap["box"][0, 0]
    images = np.stack([x[:, None] - (x[None, :] + k * length) for k in (-1.0, 0.0, 1.0)])
    pick = np.argmin(np.abs(images), axis=0)
    delx = np.take_along_axis(images, pick[None], axis=0)[0]
    dely = y[:, None] - y[None, :]
    rsq = delx * delx + dely * dely
    radsum = r[:, None] + r[None, :]
    np.fill_diagonal(rsq, np.inf)
    return rsq, radsum * radsum


def numpy_contacts(snap):
    rsq, radsumsq = numpy_pairs(snap)
    return (rsq <= radsumsq).sum(axis=1)


def mdanalysis_contacts(snap):
    """Same count with MDAnalysis: box periodic in x, y made effectively non-periodic by a box height of
    100x the system's, and particles shifted into it."""
    x, y, r = snap["data"]["x"], snap["data"]["y"], snap["data"]["radius"]
    box = snap["box"]
    length = box[0, 1] - box[0, 0]
    big = 100.0 * (box[1, 1] - box[1, 0])
    pos = np.zeros((len(x), 3))
    pos[:, 0] = x - box[0, 0]
    pos[:, 1] = y - box[1, 0] + 0.25 * big
    pos[:, 2] = 0.5 * big
    pairs, dist = self_capped_distance(pos, max_cutoff=2.0 * r.max() * 1.001,
                                       box=np.array([length, big, big, 90.0, 90.0, 90.0]))
    radsum = r[pairs[:, 0]] + r[pairs[:, 1]]
    touching = dist <= radsum
    # its distances are computed differently from LAMMPS': no pair may be so close to contact that rounding
    # could decide it (the relaxed and sheared states have margins of 1e-2 and 3e-3 of r_i + r_j)
    assert np.min(np.abs(dist - radsum) / radsum) > 1e-9
    counts = np.zeros(len(x), dtype=int)
    np.add.at(counts, pairs[touching, 0], 1)
    np.add.at(counts, pairs[touching, 1], 1)
    return counts


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("state", ["relaxed", "sheared"])
def test_matches_contact_atom(configs, tmp_path, state, nprocs):
    rows, snaps = run_check(configs[state], tmp_path, nprocs)
    by_step = {row["Step"]: row for row in rows}       # step 0 is printed by both runs' setup
    assert [snap["step"] for snap in snaps] == [0, 200, 400, 600]
    for snap in snaps:
        row = by_step[snap["step"]]
        # scalar: exactly the stock per-atom count averaged over the bulk
        assert row["c_coord"] == row["c_caave"]
        data = snap["data"]
        bulk = data["type"] == 1
        # per atom: equal to contact/atom on the bulk, zero outside the group
        assert np.array_equal(data["c_coord"][bulk], data["c_ca"][bulk])
        assert np.all(data["c_coord"][~bulk] == 0.0)
        assert np.mean(data["c_coord"][bulk]) == pytest.approx(row["c_coord"], rel=1e-15)
        # and the count is a real one: walls touch the bulk, a compressed crystal has about 6 contacts
        assert 4.0 < row["c_coord"] <= 6.0
        assert np.any(data["c_ca"][~bulk] > 0)


@pytest.mark.parametrize("state", ["relaxed", "sheared"])
def test_independent_counts(configs, tmp_path, state):
    rows, snaps = run_check(configs[state], tmp_path, nprocs=2, steps=0, every=1)
    snap = snaps[0]
    bulk = snap["data"]["type"] == 1
    z_numpy = numpy_contacts(snap)
    z_mda = mdanalysis_contacts(snap)
    assert np.array_equal(z_numpy[bulk], snap["data"]["c_coord"][bulk])
    assert np.array_equal(z_mda, z_numpy)
    assert rows[0]["c_coord"] == pytest.approx(z_numpy[bulk].mean(), rel=1e-15)
    assert rows[0]["c_coord"] == pytest.approx(z_mda[bulk].mean(), rel=1e-15)


@pytest.mark.parametrize("nprocs", [1, 2])
def test_exact_contact_counts(tmp_path, nprocs):
    """Unit lattice (alpha = 1, d = 1 m): neighbours in a row of the lower crystal sit exactly one diameter apart
    (positions are multiples of 1/4, so delx = 1 and rsq = radsum^2 = 1 bit for bit). Contacts are pairs with
    |r_ij| <= r_i + r_j, so these count: the compute must agree with contact/atom and with the numpy count that
    uses the same arithmetic, and the lower bulk rows must have their 2 in-row contacts."""
    nx, ny = 6, 8
    script = lattice_script(nx, ny, alpha=1.0, d=1.0, rho=1.0) + model_script(d=1.0) + """compute coord bulk coord/mean
compute ca all contact/atom
compute caave bulk reduce ave c_ca
thermo_style custom step c_coord c_caave
thermo_modify format float %.17g
dump d all custom 1 coord.dump id type x y radius c_coord c_ca
dump_modify d sort id format float %.17g
run 0
"""
    rows = thermo_rows(run_script(script, tmp_path, nprocs=nprocs, timeout=120).stdout)
    snap = read_dump(tmp_path / "coord.dump")[0]
    data = snap["data"]
    bulk = data["type"] == 1
    rsq, radsumsq = numpy_pairs(snap)
    exact = rsq == radsumsq
    assert np.count_nonzero(exact) >= 2 * nx * (ny // 2 - 1)          # the in-row pairs below, both ways
    z = (rsq <= radsumsq).sum(axis=1)
    assert np.array_equal(data["c_coord"][bulk], z[bulk])
    assert np.array_equal(data["c_ca"][bulk], z[bulk])
    assert rows[0]["c_coord"] == rows[0]["c_caave"] == pytest.approx(z[bulk].mean(), rel=1e-15)
    assert np.all(exact.sum(axis=1)[bulk & (data["y"] < ny / 2 * np.sqrt(3) / 2)] >= 2)


def test_sheared_differs_from_relaxed(configs, tmp_path):
    """Sanity check that the two configurations are different states (the comparison is not run twice on the
    same contact network)."""
    z = {}
    for state in configs:
        _, snaps = run_check(configs[state], tmp_path / state, 1, steps=0, every=1)
        z[state] = snaps[0]["data"]["c_coord"]
    assert not np.array_equal(z["relaxed"], z["sheared"])


RIGID = """plugin load ${{plugin}}
read_restart {restart}
reset_timestep 0
comm_modify vel yes
{model}
compute coord bulk coord/mean
thermo_style custom step c_coord
thermo_modify format float %.17g
thermo 100
# a rigid translation keeps every contact while atoms cross the periodic boundary and migrate between ranks
fix translate all move linear 1.0 0.0 0.0
run 300
run 0
run 200
"""


@pytest.mark.parametrize("nprocs", [1, 2])
def test_counts_stay_valid_across_runs(configs, tmp_path, nprocs):
    """Regression: a neighbour list built at the end of one run must not be reused, in the old atom order, at
    the setup of the next (stock contact/atom, on an occasional list, reports 4.3 and 3.4 instead of 5.6
    there on this configuration)."""
    out = run_script(RIGID.format(restart=configs["sheared"], model=model_script()), tmp_path, nprocs=nprocs,
                     timeout=120).stdout
    values = [row["c_coord"] for row in thermo_rows(out)]
    assert len(values) >= 8
    assert all(v == values[0] for v in values), values


# ---- errors ------------------------------------------------------------------------------------------------

def test_error_no_pair_style(tmp_path):
    script = lattice_script(4, 4) + """compute coord bulk coord/mean
thermo_style custom step c_coord
run 0
"""
    expect_error(script, tmp_path, ["Compute coord/mean requires a pair style"])


def test_error_pair_without_radius_sized_list(tmp_path):
    script = lattice_script(4, 4) + """pair_style soft 1.0e-3
pair_coeff * * 1.0
compute coord bulk coord/mean
thermo_style custom step c_coord
run 0
"""
    expect_error(script, tmp_path, ["Compute coord/mean requires a pair style with a radius-sized neighbor list"])


@pytest.mark.parametrize("nprocs", [1, 2])
def test_error_empty_group(tmp_path, nprocs):
    script = lattice_script(4, 4) + model_script() + """group nobody empty
compute coord nobody coord/mean
thermo_style custom step c_coord
run 0
"""
    expect_error(script, tmp_path, ["Compute coord/mean: group nobody has no atoms"], nprocs=nprocs)


def test_error_arguments(tmp_path):
    expect_error(lattice_script(4, 4) + "compute coord bulk coord/mean 1.0\n", tmp_path,
                 ["Illegal compute coord/mean command: it takes no arguments"])


def test_error_atom_style(tmp_path):
    script = """units si
dimension 2
atom_style atomic
boundary p f p
region box block 0 1 0 1 -0.1 0.1
create_box 1 box
plugin load ${plugin}
compute coord all coord/mean
"""
    expect_error(script, tmp_path, ["Compute coord/mean requires per-atom radius"])


HALT = """plugin load ${{plugin}}
read_restart {restart}
reset_timestep 0
comm_modify vel yes
{model}
compute coord bulk coord/mean
fix integrate bulk nve/sphere
fix plane all enforce2d
# the deck's stop rules: fix halt ... error continue ends a run mid-way; the next run starts on the same step
variable stop equal step>=37
fix stop all halt 1 v_stop > 0.5 error continue
dump d all custom 1 coord.dump id type x y radius c_coord
dump_modify d sort id format float %.17g
run 400
unfix stop
run 80 upto
"""


@pytest.mark.parametrize("nprocs", [1, 2])
def test_counts_valid_after_a_mid_run_halt(configs, tmp_path, nprocs):
    """Regression (docs/notebook/2026-12-14-sweeps-log.md: Zbar wrong after a halt, with an occasional list): in
    a flowing crystal, every frame before and after a fix halt ... error continue equals the brute-force count
    from its positions and radii."""
    run_script(HALT.format(restart=configs["sheared"], model=model_script()), tmp_path, nprocs=nprocs, timeout=600)
    snaps = read_dump(tmp_path / "coord.dump")
    steps = [s["step"] for s in snaps]
    # the halted run ends on step 37 (LAMMPS does not dump that step again at the next setup); the frames
    # after it come from the run that follows the halt (the first ones before any re-neighbouring)
    assert steps == list(range(0, 81)), steps
    for snap in snaps:
        bulk = snap["data"]["type"] == 1
        assert np.array_equal(snap["data"]["c_coord"][bulk], numpy_contacts(snap)[bulk]), snap["step"]
