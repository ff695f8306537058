"""Faults in a sweep's case directories that prepare_case repairs before a launch (docs/reliability.md, "Faults of
a long sweep"): a newest checkpoint cut short by a kill, and an unfinished case of other variables in the way."""
import json

import pytest

from analysis.run.lammps_run import run_case
from analysis.run.cases import MOVED_ASIDE, case_dirs, prepare_case, restart_step

TINY = dict(Nx=12, Ny=8, alpha=0.93, mu=0.3, relax_steps=3000, relax_stop="converged", relax_min=1000, rate=0.5,
            strain=0.06, out_every=250, restart_every=2000)


def case_of(out, variables):
    return {"name": "a0.93_mu0.3", "dir": str(out / "a0.93_mu0.3"), "preset": "tiny",
            "deck": "inputs/in.dislocation.lmp", "variables": {k: str(v) for k, v in variables.items()}}


@pytest.mark.lammps
def test_a_checkpoint_cut_short_is_deleted_and_the_next_older_one_used(tmp_path):
    case = case_of(tmp_path, TINY)
    cdir = tmp_path / "a0.93_mu0.3"
    run_case(cdir, **TINY)
    (cdir / "done.json").unlink()
    (cdir / "case.json").write_text(json.dumps({k: case[k] for k in ("name", "preset", "deck", "variables")}))
    newest, older = sorted(cdir.glob("shear.*.restart"), key=restart_step)[-1:-3:-1]
    newest.write_bytes(newest.read_bytes()[: newest.stat().st_size // 2])       # a kill while it was written
    messages = []
    variables = prepare_case(case, log=messages.append)
    assert variables["resume"] == "yes" and variables["restart_file"] == str(older)
    assert not newest.exists()
    assert messages == [f"sweep: a0.93_mu0.3: restart file {newest.name} is not readable; deleting it",
                        f"sweep: a0.93_mu0.3: resuming from {older.name}"]


def test_an_unfinished_case_of_other_variables_is_moved_aside(tmp_path):
    cdir = tmp_path / "a0.93_mu0.3"
    cdir.mkdir()
    other = dict(TINY, rate=0.1)
    (cdir / "case.json").write_text(json.dumps(dict(case_of(tmp_path, other), dir=None)))
    (cdir / "relax.csv").write_text("step\n")
    messages = []
    prepare_case(case_of(tmp_path, TINY), log=messages.append)
    moved = list((tmp_path / MOVED_ASIDE).iterdir())
    assert len(moved) == 1 and moved[0].name.startswith("a0.93_mu0.3.") and (moved[0] / "relax.csv").exists()
    assert "moved aside to" in messages[0] and "'rate': '0.1'" in messages[0]
    assert json.loads((cdir / "case.json").read_text())["variables"]["rate"] == "0.5"   # the case anew
    assert case_dirs(tmp_path) == [cdir]                                                # the old one is not a case
