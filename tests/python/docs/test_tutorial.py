"""docs/tutorial.md's commands run as the page writes them, on a 100-particle crystal, so the tutorial cannot
drift from the code. Every ```sh block of the page runs, in order, in one bash with `set -euo pipefail`, from
the repository root, with these substitutions and no others:

- `lmp=...` and `plugin=...` name the binary and plugin under test (the release CTest selects);
- `runs/tutorial` is a temporary directory;
- the fast deck gets `-var Nx 12 -var Ny 8 -var relax_min 1000` (100 particles; the deck's rate rule then
  keeps the dislocation speed of the paper-size case);
- `--preset paper-stepped` is `--preset tiny-stepped`, the same two passes at the tiny size.

The demo (`scripts/demo`, step 1) is in a plain block and not run here: it is the README's quick start."""
import json
import re
import subprocess

import pytest

from analysis.run.lammps_run import ROOT, lmp_binary, lmp_env, plugin_path

pytestmark = pytest.mark.lammps

PAGE = ROOT / "docs" / "tutorial.md"
TINY_DECK = "-in inputs/in.fast.lmp -var Nx 12 -var Ny 8 -var relax_min 1000"


def tutorial_script(out):
    blocks = re.findall(r"^```sh\n(.*?)^```", PAGE.read_text(encoding="utf-8"), re.M | re.S)
    assert blocks, f"{PAGE}: no ```sh block"
    text = "\n".join(blocks)
    subs = [(r"^lmp=\S+", f"lmp={lmp_binary()}"), (r"^plugin=\S+", f"plugin={plugin_path()}"),
            (r"runs/tutorial", str(out)), (r"-in inputs/in\.fast\.lmp", TINY_DECK),
            (r"--preset paper-stepped", "--preset tiny-stepped")]
    for pattern, replacement in subs:
        text, n = re.subn(pattern, replacement, text, flags=re.M)
        assert n, f"{PAGE}: the tutorial no longer has {pattern!r}; update tests/python/docs/test_tutorial.py with it"
    return "set -euo pipefail\n" + text


def test_the_tutorial_runs(tmp_path):
    out = tmp_path / "tutorial"
    proc = subprocess.run(["bash", "-c", tutorial_script(out)], cwd=ROOT, env=lmp_env(), capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    case = out / "a0.93_mu0.1"
    summary = json.loads((case / "summary.json").read_text())
    assert summary["done"]["status"] == "complete" and summary["parameters"]["Nx"] == 12
    for picture in ("series.png", "relaxed.png", "shear_last.png"):
        assert (case / picture).stat().st_size > 0, picture
    assert [p for p in case.glob("shear.*") if p.suffix in (".mp4", ".gif")], "no movie written"
    assert '"glide_peak"' in proc.stdout                 # the yield report printed
    rows = (out / "sweep" / "results.csv").read_text().splitlines()
    assert len(rows) == 2 and rows[1].startswith("a0.93_mu0.1,"), rows
