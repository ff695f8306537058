"""analysis.io.files.code_digest: a summary is stale once code it depends on changed, and stays current after
edits elsewhere (a resumed sweep then re-summarises only what it must: issue 29)."""
import shutil
import subprocess
import sys

import pytest

from analysis.io.files import PACKAGE


def _digest(root):
    return subprocess.run([sys.executable, "-c", "from analysis.io.files import code_digest\n"
                           "print(code_digest('analysis.results'))"], cwd=str(root), capture_output=True,
                          text=True, check=True, env={"PYTHONPATH": str(root)}).stdout.strip()


@pytest.mark.parametrize("edited, changes", [
    ("measures/classify.py", True),       # the classifier a summary runs
    ("io/series.py", True),               # a reader it calls
    ("measures/__init__.py", True),       # a package __init__ on the way
    ("results/claims.py", True),          # the results layer itself, whole
    ("run/cases.py", True),               # missing_data, imported by the summary
    ("run/runner.py", False),             # the sweep's launches
    ("figures/style.py", False),
    ("cli/sweep.py", False),
    ("studies/second_pass.py", False),
])
def test_the_digest_follows_what_a_summary_imports(tmp_path, edited, changes):
    shutil.copytree(PACKAGE, tmp_path / "analysis", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(PACKAGE.parent / "VERSION", tmp_path)
    before = _digest(tmp_path)
    with open(tmp_path / "analysis" / edited, "a") as fh:
        fh.write("\n# edited\n")
    assert (_digest(tmp_path) != before) is changes
