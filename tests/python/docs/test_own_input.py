"""docs/own-input.md's complete deck, as the page prints it, runs on 1 and 2 ranks and does what the page says:
the relaxed core sits at the centre, and under shear sigma_xy rises and the core glides in +x."""
import re

import pytest

from analysis.io.files import ROOT

from analysis.run.lammps_run import run_lammps

pytestmark = pytest.mark.lammps

PAGE = ROOT / "docs" / "own-input.md"


def page_deck():
    blocks = re.findall(r"^```lmp\n(.*?)^```", PAGE.read_text(encoding="utf-8"), re.M | re.S)
    assert len(blocks) == 1, f"{PAGE}: expected one ```lmp block, found {len(blocks)}"
    return blocks[0]


def thermo_blocks(out):
    """The thermo rows of each run: lists of (step, sxy_top, syy_top, Zbar, core_x, core_n)."""
    runs = []
    for block in re.findall(r"^\s*Step .*?\n(.*?)^Loop time", out, re.M | re.S):   # 2021: no indent
        runs.append([tuple(float(v) for v in line.split()) for line in block.strip().splitlines()])
    return runs


@pytest.mark.parametrize("nprocs", [1, 2])
def test_the_pages_deck_relaxes_and_glides(tmp_path, nprocs):
    deck = tmp_path / "own.lmp"
    deck.write_text(page_deck())
    out = run_lammps(deck, nprocs=nprocs, cwd=tmp_path, extra_args=("-log", "none")).stdout
    relax, shear = thermo_blocks(out)
    L = 40 * 0.93e-3
    _, _, _, zbar, core_x, core_n = relax[-1]
    assert 0.4 < core_x / L < 0.6 and core_n > 0 and 5.9 < zbar < 6.0, relax[-1]
    sxy = [row[1] for row in shear]
    assert max(sxy) > 1.5e-3, sxy                      # the shear loads the crystal (sigma_xy/E)
    glided = shear[-1][4] - shear[0][4]
    assert glided > 2 * 0.93e-3, f"the core moved {glided} m, less than two lattice spacings"
