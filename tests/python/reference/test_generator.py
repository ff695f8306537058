"""analysis.reference.generator (ase, stock LAMMPS read_data) against fix dislocation/lattice (the plugin).

1. Configuration: both are dumped with `modify sort id format float %.17g`; ids, types, radius and mass
   must be identical, positions equal to 1e-15 m (they agree to an ulp or so: the two build the sites with
   different floating-point steps), the box identical.
2. Dynamics: the deck's relaxation (its own include files, in the deck's order, with the deck's default
   variables read from inputs/in.dislocation.lmp) runs on both configurations; the plugin is loaded in
   the data-file run as well, for the deck's computes (stress/wall, coord/mean), but the configuration
   comes from the generator only. Wall stresses, Zbar and kinetic energy, printed with %.17g, must agree
   to 1e-9 of each column's largest magnitude (seen: ~2e-11 for sigma_xy, ~6e-15 for sigma_yy and ke,
   Zbar identical, after 5000 steps); final positions to 1e-12 m (seen ~1e-16 m), velocities to 1e-9
   of the relaxation's velocity scale (seen ~2e-13 of it).
"""
import os
import re
import sys

import numpy as np
import pytest

from analysis.io.files import ROOT  # noqa: E402

from analysis.io.dump import read_dump  # noqa: E402
from analysis.reference.generator import (box_bounds, build_atoms, data_density, lammps_mass, release_convention,  # noqa: E402
                                target_mass, write_data)
from analysis.run.lammps_run import DECK, run_script  # noqa: E402


D, RHO = 1.0e-3, 1000.0
CONFIG_DUMP = ("write_dump all custom ${outdir}/config.dump id type x y z radius mass vx vy omegaz "
               "modify sort id format float %.17g\n")
HIPREC = ('fix hiprec all print ${out_every} "$(step) $(v_sxy_top:%.17g) $(v_syy_top:%.17g) $(v_sxy_bot:%.17g) '
          '$(v_syy_bot:%.17g) $(v_Zbar:%.17g) $(v_ke:%.17g)" file ${outdir}/hiprec.txt screen no\n')
HIPREC_COLUMNS = ("step", "sxy_top", "syy_top", "sxy_bot", "syy_bot", "Zbar", "ke")


def deck_defaults():
    """The deck's index variables and their defaults (so new deck variables need no change here)."""
    out = {}
    for line in DECK.read_text().splitlines():
        if m := re.match(r"^variable\s+(\S+)\s+index\s+(\S+)", line):
            out[m[1]] = m[2]
    out.pop("plugin", None)   # run_script passes the plugin path
    return out


def deck_includes():
    return [m[1] for line in DECK.read_text().splitlines() if (m := re.match(r"^include\s+(\S+)", line))]


def variables(outdir, **over):
    v = deck_defaults()
    v.update(resume="no", outdir=str(outdir))
    v.update({k: str(val) for k, val in over.items()})
    return "".join(f"variable {k} index {val}\n" for k, val in v.items())


def geometry_from_data(data_file):
    """Stock replacement of geometry.lmp: the same box settings, read_data instead of the fix."""
    return f"""shell mkdir -p ${{outdir}}
log ${{outdir}}/log.lammps append
plugin load ${{plugin}}
units si
dimension 2
atom_style sphere
boundary p f p
newton on
comm_modify vel yes
read_data {data_file}
group bulk type 1
group bottom type 2
group top type 3
"""


def relaxation():
    """The deck's includes after geometry.lmp up to and including relax.lmp, plus a %.17g series; not
    params.lmp, which writes params.json from geometry.lmp's variables (the stock replacement has none)."""
    inc = deck_includes()
    i_geo = next(i for i, f in enumerate(inc) if f.endswith("geometry.lmp"))
    i_relax = next(i for i, f in enumerate(inc) if f.endswith("relax.lmp"))
    text = "".join(f"include {ROOT / f}\n" for f in inc[i_geo + 1:i_relax] if not f.endswith("params.lmp"))
    text += HIPREC + f"include {ROOT / inc[i_relax]}\n"
    text += ("write_dump all custom ${outdir}/final.dump id type x y vx vy omegaz "
             "modify sort id format float %.17g\n")
    return text


def run_pair(tmp, nx, ny, alpha, dislocation=True, relax_steps=None, out_every=100):
    """Plugin-built and generator-built runs; returns their directories."""
    over = dict(Nx=nx, Ny=ny, alpha=alpha, d="1.0e-3", rho="1000.0", dislocation="yes" if dislocation else "no")
    steps = relax_steps or 0
    over.update(relax_steps=steps, out_every=out_every)
    tail = relaxation() if relax_steps else ""
    pdir, ddir = tmp / "plugin", tmp / "data"
    run_script(variables(pdir, **over) + "plugin load ${plugin}\n"     # the deck loads it before geometry.lmp
               + f"include {ROOT / 'inputs/include/geometry.lmp'}\n" + CONFIG_DUMP + tail,
               pdir, timeout=300)
    ddir.mkdir(parents=True, exist_ok=True)
    write_data(ddir / "conf.data", nx, ny, alpha, D, RHO, dislocation,
               convention=release_convention(os.environ.get("LAMMPS_RELEASE")))
    run_script(variables(ddir, **over) + geometry_from_data(ddir / "conf.data") + CONFIG_DUMP + tail, ddir,
               timeout=300)
    return pdir, ddir


# ---- unit checks of the generator --------------------------------------------------------------------------

def test_density_gives_the_exact_mass():
    m = target_mass(D, RHO)
    for convention in ("volume", "volume-computed", "area"):
        dens = data_density(D, RHO, convention)
        assert lammps_mass(dens, D, convention) == m, convention
        assert float(repr(dens)) == dens
    # why the search is needed: with 29 Sep 2021's factor the plain density is one ulp off
    assert lammps_mass(RHO, D, "volume-computed") != m
    assert lammps_mass(1.0, D, "volume") != lammps_mass(1.0, D, "volume-computed")
    assert release_convention("2021") == release_convention("2025") == "volume-computed"
    assert release_convention("2026") == "volume"


@pytest.mark.parametrize("nx,ny,dislocation", [(20, 10, True), (7, 6, True), (7, 6, False), (2, 4, True)])
def test_sites_match_the_spec(nx, ny, dislocation):
    """The fix's header comment, evaluated directly: x = (c + 1/4 + (r%2)/2)*spacing, rows as specified."""
    alpha = 0.93
    atoms = build_atoms(nx, ny, alpha, D, dislocation)
    a, h = alpha * D, np.sqrt(3) / 2 * alpha * D
    s = nx / (nx + 1) if dislocation else 1.0
    expect = []
    for r in range(ny):
        upper = r >= ny // 2
        for c in range(nx + 1 if (upper and dislocation) else nx):
            sp = a * s if upper else a
            y = ny * h - (ny - 1 - r) * h * s if upper else (r + 1) * h
            expect.append(((c + 0.25 + 0.5 * (r % 2)) * sp, y))
    expect = np.array(expect)
    assert len(atoms) == (2 * nx + dislocation) * ny // 2 == len(expect)
    assert np.max(np.abs(atoms.positions[:, :2] - expect)) < 1e-15
    assert np.all(atoms.positions[:, 2] == 0.0)
    rows = atoms.get_array("row")
    assert list(atoms.get_array("type")) == [2 if r == 0 else 3 if r == ny - 1 else 1 for r in rows]
    L = box_bounds(nx, ny, alpha, D)[0][1]
    assert np.all((atoms.positions[:, 0] >= 0) & (atoms.positions[:, 0] < L))


# ---- against the plugin ------------------------------------------------------------------------------------

@pytest.mark.parametrize("nx,ny,alpha,dislocation", [(20, 10, 0.93, True), (7, 6, 0.99, True),
                                                     (12, 8, 0.91, False), (5, 4, 0.8, True)])
@pytest.mark.lammps
def test_configuration_identical_to_plugin(tmp_path, nx, ny, alpha, dislocation):
    pdir, ddir = run_pair(tmp_path, nx, ny, alpha, dislocation)
    p, g = read_dump(pdir / "config.dump")[0], read_dump(ddir / "config.dump")[0]
    assert p["natoms"] == g["natoms"] == (2 * nx + dislocation) * ny // 2
    assert np.array_equal(p["box"], g["box"])
    pc, gc = p["columns"], g["columns"]
    for name in ("id", "type", "radius", "mass", "z", "vx", "vy", "omegaz"):
        assert np.array_equal(pc[name], gc[name]), name
    assert np.all(pc["mass"] == target_mass(D, RHO))
    for name in ("x", "y"):
        assert np.max(np.abs(pc[name] - gc[name])) <= 1e-15, name


@pytest.fixture(scope="module")
def relaxed_pair(tmp_path_factory):
    return run_pair(tmp_path_factory.mktemp("relax"), 20, 10, 0.93, True, relax_steps=5000, out_every=100)


def last_row_per_step(rows):
    """The deck evaluates the relaxed state once more after writing relaxed.restart (run 0): a fix print of
    the caller's repeats that step; readers keep the last row of a step, as for the deck's own CSVs."""
    steps = rows[:, 0]
    keep = np.append(steps[1:] != steps[:-1], True)
    return rows[keep]


@pytest.mark.lammps
def test_relaxation_series_agree(relaxed_pair):
    pdir, ddir = relaxed_pair
    a, b = last_row_per_step(np.loadtxt(pdir / "hiprec.txt")), last_row_per_step(np.loadtxt(ddir / "hiprec.txt"))
    assert a.shape == b.shape and a.shape[0] == 51
    assert np.array_equal(a[:, 0], b[:, 0])
    worst = {}
    for j, name in enumerate(HIPREC_COLUMNS[1:], start=1):
        scale = np.max(np.abs(a[:, j]))
        assert scale > 0, name
        worst[name] = np.max(np.abs(a[:, j] - b[:, j])) / scale
    print("largest difference / column scale:", {k: f"{v:.1e}" for k, v in worst.items()})
    assert all(v <= 1e-9 for v in worst.values()), worst
    # the relaxation did something: the normal stress settled, the shear stress decayed
    assert abs(a[-1, 1]) < 1e-3 * abs(a[-1, 2])


@pytest.mark.lammps
def test_relaxed_states_agree(relaxed_pair):
    pdir, ddir = relaxed_pair
    p, g = read_dump(pdir / "final.dump")[0], read_dump(ddir / "final.dump")[0]
    assert np.array_equal(p["columns"]["id"], g["columns"]["id"])
    for name in ("x", "y"):
        assert np.max(np.abs(p["columns"][name] - g["columns"][name])) <= 1e-12, name
    # velocities: against the velocity scale of the relaxation, sqrt(2 max(ke) / total mass) (~0.3 m/s);
    # the residual velocities at the end are ~1e-5 m/s and differ by ~1e-14 m/s
    ke = np.loadtxt(pdir / "hiprec.txt")[:, HIPREC_COLUMNS.index("ke")]
    vscale = np.sqrt(2 * ke.max() / (len(p["columns"]["id"]) * target_mass(D, RHO)))
    for name in ("vx", "vy"):
        assert np.max(np.abs(p["columns"][name] - g["columns"][name])) <= 1e-9 * vscale, name
    # the deck's own relaxed.dump (default precision) is identical text for the coordination column
    rp, rg = read_dump(pdir / "relaxed.dump")[0], read_dump(ddir / "relaxed.dump")[0]
    assert np.array_equal(rp["columns"]["c_coord"], rg["columns"]["c_coord"])


def test_cli_writes_the_same_file(tmp_path):
    import subprocess
    out = tmp_path / "conf.data"
    proc = subprocess.run([sys.executable, "-m", "analysis", "generator", "--Nx", "20", "--Ny", "10", "--alpha", "0.93",
                           "-o", str(out)], cwd=str(ROOT), capture_output=True, text=True, timeout=60,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 0, proc.stderr
    write_data(tmp_path / "lib.data", 20, 10, 0.93)
    assert out.read_text() == (tmp_path / "lib.data").read_text()
    assert "205 atoms" in out.read_text()
