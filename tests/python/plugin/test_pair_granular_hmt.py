"""pair granular/hmt (plugin) against stock pair granular with the deck's model
(hertz/material E e nu tangential mindlin NULL 1.0 mu damping tsuji), docs/pair_granular_hmt.md.

Configurations: final.restart of three short deck runs (inputs/in.dislocation.lmp, stock pair, Nx = 30,
Ny = 12: 366 particles, 6000 relaxation steps, shear rate 0.1/s):
  relaxed  alpha 0.93, mu 0.1, one shear step after the relaxation (no contact at the Coulomb limit)
  glide    alpha 0.93, mu 0.1, strain 0.055, past the stress maximum (gamma ~ 0.041): 11 % of the
           contacts at the Coulomb limit
  broken   alpha 0.99, mu 0.8, strain 0.04, past the stress peak, contacts lost (Z from 5.81 to 5.60),
           2 % of the contacts at the limit
  frictionless  alpha 0.93, mu 0, strain 0.005, past the first drops: granular/hmt's normal-force-only
           variant (no tangential force or torque; stock's are +-0 there), every column equal to stock's
Each check reads such a restart (with its contact history: granular/hmt keeps its history under stock's
fix ID with stock's layout, so it takes stock's history over), sets the pair style and continues the shear
protocol. Forces and torques are compared per atom relative to the largest magnitude, positions relative
to d. Asserted: the issue's 1e-12; observed when written (GCC 12, x86-64, AVX2 and generic kernels):
every comparison bitwise identical, on 1 and 2 ranks, after 2000 steps and across write/read_restart.
The "native" checks at the end build their crystal with stock commands only; every check runs against the lmp and plugin the test tree is configured
with (29 Sep 2021 or 4 Jul 2026: the style reproduces the arithmetic of the version it is compiled for).
"""
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from analysis.run.lammps_run import run_case, run_script

pytestmark = pytest.mark.lammps

NX, NY, D, RATE = 30, 12, 1.0e-3, 0.1
MATERIAL = dict(E=1.0e6, e=0.6, nu=0.45)
CASES = {
    "relaxed": dict(alpha=0.93, mu=0.1, strain=1.0e-9),
    "glide": dict(alpha=0.93, mu=0.1, strain=0.055),
    "broken": dict(alpha=0.99, mu=0.8, strain=0.04),
    "frictionless": dict(alpha=0.93, mu=0.0, strain=0.005),
}
DECK = dict(Nx=NX, Ny=NY, relax_steps=6000, rate=RATE, out_every=1000, snap_strain=1.0, **MATERIAL)

PAIR_LINES = {
    "granular": "pair_style granular\n"
                "pair_coeff * * hertz/material ${E} ${e} ${nu} tangential mindlin NULL 1.0 ${mu} damping tsuji",
    "granular/hmt": "pair_style granular/hmt{style_args}\npair_coeff * * ${E} ${e} ${nu} ${mu}",
}


def pair_lines(pair, style_args=""):
    return PAIR_LINES[pair].replace("{style_args}", style_args)
DUMP = "write_dump all custom {name} id x y vx vy omegaz fx fy tqz modify format float %.17g sort id"

# Continue the deck's shear stage from a restart: same fix IDs as inputs/include/shear.lmp, so fix move
# takes its origin back from the restart. The pair style is set again: stock pair granular does not
# restore its global cutoff from a restart (it comes back as 0, no ghost atoms), and for granular/hmt
# this is the switch from the stock pair the restart holds.
CONTINUE = """plugin load ${{plugin}}
read_restart {restart}
comm_modify vel yes
{newton}
{pair}
{before}
timestep 8.9e-6
neighbor 1.0e-4 bin
neigh_modify delay 0 every 1 check yes
fix move_bulk bulk nve/sphere
fix shear_top top move linear ${{vw}} 0.0 0.0
fix plane all enforce2d
thermo 1000
run 0
{dump0}
run 1
{dump1}
run {steps}
{dump2}
"""


def both(*calls):
    """Run the callables (independent LAMMPS runs) two at a time; their results in order."""
    with ThreadPoolExecutor(max_workers=2) as pool:
        return [f.result() for f in [pool.submit(c) for c in calls]]


def wall_velocity(alpha):
    return RATE * math.sqrt(3.0) * (NY + 1) * alpha * D / 2.0


def read_atoms(path):
    """write_dump output -> dict column -> array, rows sorted by id."""
    lines = path.read_text().splitlines()
    n = int(lines[3])
    cols = lines[8].split()[2:]
    data = np.array([[float(v) for v in ln.split()] for ln in lines[9:9 + n]])
    return {c: data[:, k] for k, c in enumerate(cols)}


def continue_run(restart, case, pair, workdir, nprocs=1, steps=2000, newton="", before="", style_args=""):
    """Forces after setup (run 0), after 1 step and after 1 + steps steps, from one LAMMPS run."""
    script = CONTINUE.format(restart=restart, pair=pair_lines(pair, style_args), newton=newton, before=before,
                             steps=steps, dump0=DUMP.format(name="f0.dump"), dump1=DUMP.format(name="f1.dump"),
                             dump2=DUMP.format(name="f2.dump"))
    run_script(script, workdir, nprocs=nprocs, timeout=300,
               variables=dict(vw=wall_velocity(CASES[case]["alpha"]), mu=CASES[case]["mu"], **MATERIAL))
    return [read_atoms(workdir / f"f{k}.dump") for k in range(3)]


def max_rel(a, b, keys):
    """max over atoms of |a - b| / max over atoms of |a| for the vector made of `keys` (|a - b| itself where
    a is zero everywhere: the torques at mu = 0)."""
    va = np.stack([a[k] for k in keys], axis=1)
    vb = np.stack([b[k] for k in keys], axis=1)
    diff, scale = np.max(np.linalg.norm(va - vb, axis=1)), np.max(np.linalg.norm(va, axis=1))
    return float(diff / scale if scale > 0 else diff)


def assert_same_state(a, b, tol=1e-12, what=""):
    """Forces, torques (relative to their largest magnitude), positions (relative to d) agree."""
    assert np.array_equal(a["id"], b["id"])
    df = max_rel(a, b, ("fx", "fy"))
    dt = max_rel(a, b, ("tqz",))
    dx = float(np.max(np.abs(np.stack([a["x"] - b["x"], a["y"] - b["y"]])))) / D
    assert df <= tol and dt <= tol and dx <= tol, (what, df, dt, dx)
    return df, dt, dx


@pytest.fixture(scope="module")
def configs(tmp_path_factory):
    base = tmp_path_factory.mktemp("hmt_cases")
    both(*[lambda name=name, kw=kw: run_case(base / name, pair="granular", **DECK, **kw)
           for name, kw in CASES.items()])
    return base


# ---- forces, torques and short trajectories on the three configurations, 1 and 2 ranks ------------------

@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("case", list(CASES))
def test_forces_and_trajectory_equal_stock(configs, case, nprocs, tmp_path):
    restart = configs / case / "final.restart"
    stock, hmt = both(lambda: continue_run(restart, case, "granular", tmp_path / "stock", nprocs),
                      lambda: continue_run(restart, case, "granular/hmt", tmp_path / "hmt", nprocs))
    # setup forces (history read from the restart, not advanced), first step (history advanced), 2001 steps
    for k, what in enumerate(("setup", "1 step", "2001 steps")):
        assert_same_state(stock[k], hmt[k], 1e-12, f"{case} np={nprocs} {what}")
    # observed: the same bits (the arithmetic is stock's, in stock's order)
    for k in range(3):
        for col in stock[k]:
            assert np.array_equal(stock[k][col], hmt[k][col]), (case, nprocs, k, col)
    # the comparison is not vacuous: the configuration is loaded and moves
    assert np.max(np.hypot(stock[0]["fx"], stock[0]["fy"])) > 0.0
    assert np.max(np.abs(stock[2]["x"] - stock[0]["x"])) > 1e-6 * D


# ---- code paths the deck does not take --------------------------------------------------------------------

VARIANTS = {
    # unequal radii and masses (the general R*, m* path): 40 bulk particles 0.3 % larger
    "polydisperse": dict(nprocs=1, newton="", before="group grown id 60:140:2\n"
                         "set group grown diameter 1.003e-3\nset group grown mass 5.3e-7"),
    # newton off: pairs across the sub-domain boundary computed on both ranks
    "newton_off": dict(nprocs=2, newton="newton off on", before=""),
    # the generic (SSE2 / non-x86) contact kernel instead of the widest one
    "generic_kernel": dict(nprocs=1, newton="", before="", style_args=" kernel generic"),
    # the general R*, m* path through the AVX2 kernel (auto takes AVX-512 where the CPU has it)
    "polydisperse_avx2": dict(nprocs=1, newton="", style_args=" kernel avx2",
                              before="group grown id 60:140:2\nset group grown diameter 1.003e-3\n"
                                     "set group grown mass 5.3e-7"),
}

KERNEL_LOG_NAMES = {" kernel generic": "generic", " kernel avx2": "AVX2", " kernel avx512": "AVX-512"}


def skip_without_kernel(style_args):
    flags = {" kernel avx2": "avx2", " kernel avx512": "avx512f"}
    flag = flags.get(style_args)
    if flag and flag not in open("/proc/cpuinfo").read().split():
        pytest.skip(f"this CPU has no {flag}")


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_other_code_paths_equal_stock(configs, variant, tmp_path):
    v = dict(VARIANTS[variant])
    hmt_args = v.pop("style_args", "")
    skip_without_kernel(hmt_args)
    restart = configs / "glide" / "final.restart"
    stock, hmt = both(lambda: continue_run(restart, "glide", "granular", tmp_path / "stock", steps=500, **v),
                      lambda: continue_run(restart, "glide", "granular/hmt", tmp_path / "hmt", steps=500,
                                           style_args=hmt_args, **v))
    for k in range(3):
        assert_same_state(stock[k], hmt[k], 1e-12, f"{variant} {k}")
    if hmt_args:
        log = (tmp_path / "hmt" / "log.lammps").read_text()
        assert f"Pair granular/hmt: {KERNEL_LOG_NAMES[hmt_args]} contact kernel" in log


# Particles rattling in cages: a crystal at alpha = 1 with the bulk shrunk to 0.97 d and random
# velocities, a skin of half a diameter. Contacts open and close again between neighbor-list builds, with
# tangential history each time (mu = 0.5): the reset of the history on opening is exercised (the deck
# configurations above do not exercise it: a pair style that keeps the history of an opened contact
# passes them).
RATTLE = """plugin load ${{plugin}}
units si
dimension 2
atom_style sphere
boundary p f p
comm_modify vel yes
newton on
region box block 0.0 $(16*1e-3:%.17g) 0.0 $(sqrt(3.0)*13*1e-3/2.0:%.17g) -1e-3 1e-3
create_box 3 box
fix lattice all dislocation/lattice 16 12 1.0 1e-3 1000.0 dislocation no types 1 2 3
group bulk type 1
set group bulk diameter 0.97e-3
{pair}
timestep 8.9e-6
neighbor 5e-4 bin
neigh_modify delay 0 every 1 check yes
velocity bulk create 1e15 4928459 dist gaussian
fix move_bulk bulk nve/sphere
fix plane all enforce2d
run 3000
""" + DUMP.format(name="end.dump")


@pytest.mark.parametrize("nprocs", [1, 2])
def test_contacts_that_open_and_close_equal_stock(nprocs, tmp_path):
    variables = dict(mu=0.5, **MATERIAL)
    stock, hmt = both(*[lambda pair=pair: run_script(RATTLE.format(pair=pair_lines(pair)),
                                                     tmp_path / pair.replace("/", "_"), nprocs=nprocs,
                                                     variables=variables, timeout=300)
                        for pair in ("granular", "granular/hmt")])
    a, b = (read_atoms(tmp_path / tag / "end.dump") for tag in ("granular", "granular_hmt"))
    assert_same_state(a, b, 1e-12, f"rattle np={nprocs}")
    assert np.max(np.hypot(a["fx"], a["fy"])) > 0.0


# ---- the deck with -var pair granular/hmt: the shear series and the yield stress -------------------------

def test_deck_yield_stress_equals_stock(configs, tmp_path):
    run_case(tmp_path / "hmt", pair="granular/hmt", **DECK, **CASES["glide"])
    stock = np.genfromtxt(configs / "glide" / "shear.csv", delimiter=",", names=True)
    hmt = np.genfromtxt(tmp_path / "hmt" / "shear.csv", delimiter=",", names=True)
    assert len(stock) == len(hmt) > 50
    s_stock = 0.5 * (stock["sxy_top"] + stock["sxy_bot"])
    s_hmt = 0.5 * (hmt["sxy_top"] + hmt["sxy_bot"])
    # sigma*_xy proxy: the maximum of the mean wall shear stress (this case passes its stress maximum at
    # gamma ~ 0.04 and then glides down slowly); the issue asks for 0.1 %
    peak = int(np.argmax(s_stock))
    assert 0 < peak < len(s_stock) - 5
    assert abs(s_hmt.max() - s_stock.max()) <= 1e-3 * s_stock.max()
    try:
        from analysis.measures.yield_point import find_yield
    except ImportError:
        find_yield = None
    if find_yield is not None:
        y_stock = find_yield(stock["gamma"], s_stock)
        y_hmt = find_yield(hmt["gamma"], s_hmt)
        assert (y_stock is None) == (y_hmt is None)
        if y_stock is not None:
            assert abs(y_hmt.sxy - y_stock.sxy) <= 1e-3 * abs(y_stock.sxy)
    # observed: the series (printed with 10 digits) are identical
    for col in ("sxy_top", "syy_top", "sxy_bot", "syy_bot", "Zbar", "ke"):
        np.testing.assert_array_equal(hmt[col], stock[col])


# ---- restart: a run split by write_restart/read_restart ---------------------------------------------------

# the deck's shear, in both halves (a .format template: braces doubled)
SPLIT_MOTION = """timestep 8.9e-6
neighbor 1.0e-4 bin
neigh_modify delay 0 every 1 check yes
fix move_bulk bulk nve/sphere
fix shear_top top move linear ${{vw}} 0.0 0.0
fix plane all enforce2d
"""
SPLIT_FIRST = """plugin load ${{plugin}}
read_restart {restart}
comm_modify vel yes
{pair}
""" + SPLIT_MOTION + """run {n1}
write_restart mid.restart
write_data mid.data nocoeff
{rest}
"""
# second half in a new process; {pair} empty: the pair style and its coefficients come from the restart
SPLIT_SECOND = """plugin load ${{plugin}}
{read}
comm_modify vel yes
{pair}
""" + SPLIT_MOTION + """run 0
{dump0}
run {n2}
{dump1}
"""
READ_DATA = """units si
dimension 2
atom_style sphere
boundary p f p
newton on
read_data {data}
group bulk type 1
group top type 3"""


def test_restart_continues_like_unbroken_run(configs, tmp_path):
    restart = configs / "glide" / "final.restart"
    n1, n2, nprocs = 600, 600, 2
    variables = dict(vw=wall_velocity(0.93), mu=0.1, **MATERIAL)
    final = {}

    def chain(pair):
        tag = pair.replace("/", "_")
        unbroken = tmp_path / f"{tag}_unbroken"
        run_script(SPLIT_FIRST.format(restart=restart, pair=pair_lines(pair), n1=n1,
                                      rest=f"run {n2}\n" + DUMP.format(name="end.dump")),
                   unbroken, nprocs=nprocs, variables=variables, timeout=300)
        first = tmp_path / f"{tag}_first"
        run_script(SPLIT_FIRST.format(restart=restart, pair=pair_lines(pair), n1=n1, rest=""), first,
                   nprocs=nprocs, variables=variables, timeout=300)
        # stock: the pair style must be set again (its cutoff is not in the restart); granular/hmt: both ways
        seconds = {"set": pair_lines(pair)}
        if pair == "granular/hmt":
            seconds["from_restart"] = ""
        for how, lines in seconds.items():
            second = tmp_path / f"{tag}_second_{how}"
            run_script(SPLIT_SECOND.format(read=f"read_restart {first / 'mid.restart'}", pair=lines, n2=n2,
                                           dump0=DUMP.format(name="f0.dump"), dump1=DUMP.format(name="end.dump")),
                       second, nprocs=nprocs, variables=variables, timeout=300)
            final[(pair, how)] = [read_atoms(second / "f0.dump"), read_atoms(second / "end.dump")]
            log = (second / "log.lammps").read_text()
            assert "fix style: NEIGH_HISTORY, fix ID: NEIGH_HISTORY_GRANULAR" in log    # history read back
        final[(pair, "unbroken")] = read_atoms(unbroken / "end.dump")

    both(lambda: chain("granular"), lambda: chain("granular/hmt"))

    stock_split = final[("granular", "set")]
    for how in ("set", "from_restart"):
        hmt_split = final[("granular/hmt", how)]
        # the resumed run is stock's resumed run: setup forces (with the restored history) and the end state
        assert_same_state(stock_split[0], hmt_split[0], 1e-12, f"resume {how} setup")
        assert_same_state(stock_split[1], hmt_split[1], 1e-12, f"resume {how} end")
    # split vs unbroken: the restarted run's setup evaluates forces with full-step velocities (and rebuilds
    # the neighbor list), so a split run is not bitwise the unbroken one, for stock as well; the deviation
    # of granular/hmt is stock's own (observed: identical), and small
    def deviation(a, b):    # largest displacement difference, in diameters
        return float(np.max(np.hypot(a["x"] - b["x"], a["y"] - b["y"]))) / D

    dev_stock = deviation(final[("granular", "unbroken")], stock_split[1])
    dev_hmt = deviation(final[("granular/hmt", "unbroken")], final[("granular/hmt", "from_restart")][1])
    assert dev_hmt <= dev_stock * (1 + 1e-9) + 1e-16, (dev_hmt, dev_stock)
    assert dev_stock < 1e-10    # observed 2.4e-14 d after 600 + 600 steps on 2 ranks

    # the history matters here: restarting from a data file (no contact history) changes the setup forces
    nohist = tmp_path / "hmt_no_history"
    run_script(SPLIT_SECOND.format(read=READ_DATA.format(data=tmp_path / "granular_hmt_first" / "mid.data"),
                                   pair=pair_lines("granular/hmt"), n2=1, dump0=DUMP.format(name="f0.dump"),
                                   dump1=""), nohist, nprocs=1, variables=variables, timeout=300)
    lost = max_rel(stock_split[0], read_atoms(nohist / "f0.dump"), ("fx", "fy"))
    assert lost > 1e-2, lost    # observed 0.16


# ---- what granular/hmt refuses -----------------------------------------------------------------------------

# a small hexagonal crystal from stock commands only (the refusals do not need the plugin's fixes)
LATTICE = """plugin load ${{plugin}}
units si
dimension 2
atom_style {atom_style}
boundary p p p
comm_modify vel {vel}
newton on
lattice hex 0.93e-3
region box block 0 8 0 6 -0.5 0.5
create_box 3 box
create_atoms 1 box
set type 1 diameter 1.0e-3
set type 1 density 1000.0
"""
RUN = """fix nve all nve/sphere
fix plane all enforce2d
run 0
"""
GOOD_PAIR = "pair_style granular/hmt\npair_coeff * * 1e6 0.6 0.45 0.1\n"
REFUSED = {
    "per_type_coeff": ("pair_style granular/hmt\npair_coeff 1 1 1e6 0.6 0.45 0.1\n", "one material"),
    "stock_syntax": ("pair_style granular/hmt\npair_coeff * * hertz/material 1e6 0.6 0.45 tangential mindlin "
                     "NULL 1.0 0.1 damping tsuji\n", "expected 'pair_coeff * * E e nu mu'"),
    "style_args": ("pair_style granular/hmt 0.002\n", "the only keyword is 'kernel auto|avx512|avx2|generic'"),
    "kernel_value": ("pair_style granular/hmt kernel sse\n",
                     "kernel value 'sse': must be auto, avx512, avx2 or generic"),
    "kernel_missing": ("pair_style granular/hmt kernel\n", "kernel: missing value"),
    # the ranges of inputs/parameters.txt (lammps_plugin/parameter_ranges.h)
    "bad_E": ("pair_style granular/hmt\npair_coeff * * 0 0.6 0.45 0.1\n", "Young's modulus E = 0 must be > 0"),
    "bad_e": ("pair_style granular/hmt\npair_coeff * * 1e6 1.5 0.45 0.1\n",
              "restitution coefficient e = 1.5 must lie in (0, 1]"),
    "bad_nu": ("pair_style granular/hmt\npair_coeff * * 1e6 0.6 0.6 0.1\n", "Poisson's ratio nu = 0.6 must lie in (-1, 0.5]"),
    "bad_mu": ("pair_style granular/hmt\npair_coeff * * 1e6 0.6 0.45 -0.1\n", "friction coefficient mu = -0.1 must be >= 0"),
    "no_ghost_velocity": (GOOD_PAIR + "comm_modify vel no\n", "comm_modify vel yes"),
    "hybrid": ("pair_style hybrid granular/hmt\npair_coeff * * granular/hmt 1e6 0.6 0.45 0.1\n", "pair hybrid"),
    "freeze": (GOOD_PAIR + "group bottom type 2\nfix frozen bottom freeze\n", "fix freeze"),
    # checked at every run's setup, before fix enforce2d would zero it
    "out_of_plane": (GOOD_PAIR + "set atom 10 omega 1.0 0.0 0.0\n", "planar"),
}


def expect_lmp_error(script, workdir, message):
    proc = run_script(script, workdir, check=False, timeout=120)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1 and "ERROR" in out and message in out, out[-2500:]


@pytest.mark.parametrize("name", list(REFUSED))
def test_refuses_what_it_does_not_model(name, tmp_path):
    lines, message = REFUSED[name]
    expect_lmp_error(LATTICE.format(atom_style="sphere", vel="yes") + lines + RUN, tmp_path, message)


def test_refuses_3d_and_atoms_without_radius(tmp_path):
    three_d = """plugin load ${plugin}
units si
dimension 3
atom_style sphere
comm_modify vel yes
region box block 0 0.01 0 0.01 0 0.01
create_box 1 box
create_atoms 1 single 0.005 0.005 0.005
""" + GOOD_PAIR + "fix nve all nve/sphere\nrun 0\n"
    expect_lmp_error(three_d, tmp_path / "3d", "requires dimension 2")
    atomic = """plugin load ${plugin}
units si
dimension 2
atom_style atomic
comm_modify vel yes
region box block 0 0.01 0 0.01 -0.001 0.001
create_box 1 box
create_atoms 1 single 0.005 0.005 0.0
mass 1 1e-6
""" + GOOD_PAIR + "fix nve all nve\nrun 0\n"
    expect_lmp_error(atomic, tmp_path / "atomic", "requires atom attributes radius")


def test_refuses_restart_history_of_another_stock_model(tmp_path):
    # stock mindlin_rescale keeps 4 values per contact: taking it over would misplace every value
    write = LATTICE.format(atom_style="sphere", vel="yes") + """pair_style granular
pair_coeff * * hertz/material 1e6 0.6 0.45 tangential mindlin_rescale NULL 1.0 0.1 damping tsuji
timestep 8.9e-6
group bulk type 1
fix nve bulk nve/sphere
fix plane all enforce2d
run 50
write_restart other.restart
"""
    read = """plugin load ${{plugin}}
read_restart {restart}
comm_modify vel yes
""" + GOOD_PAIR + RUN
    run_script(write, tmp_path / "rescale", timeout=120)
    expect_lmp_error(read.format(restart=tmp_path / "rescale" / "other.restart"), tmp_path / "read",
                     "does not hold 3 values per contact")
    # the same with the deck's model (3 values per contact) is taken over
    run_script(write.replace("mindlin_rescale", "mindlin"), tmp_path / "mindlin", timeout=120)
    out = run_script(read.format(restart=tmp_path / "mindlin" / "other.restart"), tmp_path / "ok",
                     timeout=120).stdout
    assert "fix style: NEIGH_HISTORY, fix ID: NEIGH_HISTORY_GRANULAR" in out


# ---- the same checks on a crystal made by stock commands only ---------------------------------------------
# These need nothing of the plugin but the pair style: its checks without the deck's fixes and walls (a
# crystal of other radii and masses among them). A periodic hexagonal crystal, spacing 0.998 d,
# shaken (random velocities) by stock pair granular for 2000 steps: contacts open, close and slide
# (mu = 0.1); its restart (with stock's contact history) is continued by both pair styles.

NATIVE_SETUP = """units si
dimension 2
atom_style sphere
boundary p p p
comm_modify vel yes
newton on
lattice hex 0.998e-3
region box block 0 16 0 9 -0.5 0.5
create_box 2 box
create_atoms 1 box
set group all diameter 1.0e-3
set group all density 2500
velocity all create 1e15 4928459 dist gaussian
"""
NATIVE_MOTION = """timestep 8.9e-6
neighbor 1.0e-4 bin
neigh_modify delay 0 every 1 check yes
fix nve all nve/sphere
fix plane all enforce2d
"""
NATIVE_GENERATE = NATIVE_SETUP + PAIR_LINES["granular"] + "\n" + NATIVE_MOTION + """run 2000
write_restart native.restart
"""
NATIVE_CONTINUE = """plugin load ${{plugin}}
read_restart {restart}
comm_modify vel yes
{newton}
{pair}
{before}
""" + NATIVE_MOTION + """run 0
{dump0}
run 1
{dump1}
run {steps}
{dump2}
"""
NATIVE_VARIABLES = dict(mu=0.1, **MATERIAL)


@pytest.fixture(scope="module")
def native_restart(tmp_path_factory):
    base = tmp_path_factory.mktemp("hmt_native")
    run_script(NATIVE_GENERATE, base, variables=NATIVE_VARIABLES, timeout=300)
    return base / "native.restart"


def native_run(restart, pair, workdir, nprocs=1, steps=1000, newton="", before="", style_args="", mu=None):
    script = NATIVE_CONTINUE.format(restart=restart, pair=pair_lines(pair, style_args), newton=newton,
                                    before=before, steps=steps, dump0=DUMP.format(name="f0.dump"),
                                    dump1=DUMP.format(name="f1.dump"), dump2=DUMP.format(name="f2.dump"))
    variables = dict(NATIVE_VARIABLES)
    if mu is not None:
        variables["mu"] = mu
    run_script(script, workdir, nprocs=nprocs, timeout=300, variables=variables)
    return [read_atoms(workdir / f"f{k}.dump") for k in range(3)]


NATIVE_VARIANTS = {
    "np1": dict(nprocs=1),
    "np2": dict(nprocs=2),
    "generic_kernel_np2": dict(nprocs=2, style_args=" kernel generic"),
    "avx2_kernel": dict(nprocs=1, style_args=" kernel avx2"),
    "avx512_kernel_np2": dict(nprocs=2, style_args=" kernel avx512"),
    "newton_off_np2": dict(nprocs=2, newton="newton off on"),
    # the grid's small-mu regime: with a limit of 3e-3 |F_n| in the shaken crystal, sliding and sticking
    # contacts mix within every batch (the kernel selects stock's Coulomb branch per contact)
    "small_mu_np2": dict(nprocs=2, mu=0.003),
    # unequal radii and masses (the general R*, m* path): every 7th particle 0.4 % larger, heavier
    "polydisperse": dict(nprocs=1, before="group grown id 1:288:7\nset group grown diameter 1.004e-3\n"
                         "set group grown mass 1.4e-6"),
}


@pytest.mark.parametrize("variant", list(NATIVE_VARIANTS))
def test_native_crystal_equals_stock(native_restart, variant, tmp_path):
    v = dict(NATIVE_VARIANTS[variant])
    hmt_args = v.pop("style_args", "")
    skip_without_kernel(hmt_args)
    stock, hmt = both(lambda: native_run(native_restart, "granular", tmp_path / "stock", **v),
                      lambda: native_run(native_restart, "granular/hmt", tmp_path / "hmt", style_args=hmt_args,
                                         **v))
    for k, what in enumerate(("setup", "1 step", "1001 steps")):
        assert_same_state(stock[k], hmt[k], 1e-12, f"native {variant} {what}")
    # observed: the same bits (the arithmetic is stock's, in the order of the version compiled against)
    for k in range(3):
        for col in stock[k]:
            assert np.array_equal(stock[k][col], hmt[k][col]), (variant, k, col)
    assert np.max(np.hypot(stock[0]["fx"], stock[0]["fy"])) > 0.0
    assert np.max(np.abs(stock[2]["x"] - stock[0]["x"])) > 1e-6 * D
    log = (tmp_path / "hmt" / "log.lammps").read_text()
    assert "fix style: NEIGH_HISTORY, fix ID: NEIGH_HISTORY_GRANULAR" in log    # stock's history taken over
    if hmt_args:
        assert f"Pair granular/hmt: {KERNEL_LOG_NAMES[hmt_args]} contact kernel" in log


NATIVE_SPLIT_FIRST = """plugin load ${{plugin}}
read_restart {restart}
comm_modify vel yes
{pair}
""" + NATIVE_MOTION + """run 500
write_restart mid.restart
"""
NATIVE_SPLIT_SECOND = """plugin load ${{plugin}}
read_restart {restart}
comm_modify vel yes
{pair}
""" + NATIVE_MOTION + """run 0
{dump0}
run 500
{dump1}
"""


def test_native_restart_round_trip(native_restart, tmp_path):
    """write_restart / read_restart in a new process (2 ranks): the resumed granular/hmt run, with the
    pair style from the restart file or set again, is stock's resumed run."""
    final = {}

    def chain(pair):
        tag = pair.replace("/", "_")
        first = tmp_path / f"{tag}_first"
        run_script(NATIVE_SPLIT_FIRST.format(restart=native_restart, pair=pair_lines(pair)), first, nprocs=2,
                   variables=NATIVE_VARIABLES, timeout=300)
        # stock: its pair style set again (its cutoff is not restored from a restart); granular/hmt both ways
        hows = {"set": pair_lines(pair)}
        if pair == "granular/hmt":
            hows["from_restart"] = ""
        for how, lines in hows.items():
            second = tmp_path / f"{tag}_second_{how}"
            run_script(NATIVE_SPLIT_SECOND.format(restart=first / "mid.restart", pair=lines,
                                                  dump0=DUMP.format(name="f0.dump"),
                                                  dump1=DUMP.format(name="f1.dump")),
                       second, nprocs=2, variables=NATIVE_VARIABLES, timeout=300)
            log = (second / "log.lammps").read_text()
            assert "fix style: NEIGH_HISTORY, fix ID: NEIGH_HISTORY_GRANULAR" in log    # history read back
            final[(pair, how)] = [read_atoms(second / f"f{k}.dump") for k in range(2)]

    both(lambda: chain("granular"), lambda: chain("granular/hmt"))
    stock = final[("granular", "set")]
    for how in ("set", "from_restart"):
        hmt = final[("granular/hmt", how)]
        for k, what in enumerate(("setup", "500 steps")):
            assert_same_state(stock[k], hmt[k], 1e-12, f"native resume {how} {what}")
            for col in stock[k]:
                assert np.array_equal(stock[k][col], hmt[k][col]), (how, k, col)
