"""pytest setup shared by tests/python: the import path and the `lammps` marker.

The folders mirror the code: plugin/ (the styles of lammps_plugin/), decks/ (inputs/), io/, reference/,
measures/, run/, results/, studies/, figures/ and cli/ (the layers of analysis/), docs/ (the pages that are
tested), project/ (the import graph, single sources, release files, benchmarks). CTest registers every
test_*.py below this directory as py_<file name>.

Import path: the repository root (for `import analysis`) and this directory (for `import lmp_helpers`) are put
on sys.path once, here, so the tests import the same way from any working directory (CTest runs them from the
build directory, tests/check_sanitizers.sh and people from the repository root).

The `lammps` marker: a test file that runs LAMMPS (directly, through analysis.run.lammps_run / lmp_helpers, or
through the sweep runner) says so with a module-level `pytestmark = pytest.mark.lammps`; every other file is
pure Python and needs no build. `/usr/bin/python3 -m pytest -m "not lammps" tests/python` runs the pure-Python
tests alone, in seconds.

What a lammps test needs is what analysis.run.lammps_run runs: lmp_binary() (LMP_BINARY, else the bootstrap's
.deps/<release>/prefix/bin/lmp) and plugin_path() (DISLOCATION_PLUGIN, else <plugin build>/dislocationplugin.so),
<release> being LAMMPS_RELEASE or the first of scripts/lammps-releases. When one of them is missing:

- skip, with a reason naming the missing path, when the paths are the bootstrap's defaults: neither
  LMP_BINARY nor DISLOCATION_PLUGIN is in the environment and CI is unset or empty (a plain `pytest` in a
  checkout that has not been bootstrapped, or whose build is gone);
- fail (an error at setup, naming the missing path) when LMP_BINARY or DISLOCATION_PLUGIN is in the
  environment, even empty, or CI is non-empty. tests/CMakeLists.txt sets both variables for every registered
  test (TEST_ENV) and tests/check_sanitizers.sh keeps them (scripts/test and .ci/run go through CTest), and CI
  systems set CI (the README's `CI=true scripts/test`), so under CTest and CI a broken build is a failure,
  never a skip that would hide it; a person who names a binary or plugin gets the same.

The check runs in pytest_runtest_setup, before the test's fixtures (so a module fixture that would run LAMMPS
is never started), and only for tests that are selected: `-m "not lammps"` deselects them unchecked.
"""
import os
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
for _path in (str(HERE), str(ROOT)):
    if _path not in sys.path:
        sys.path.insert(0, _path)

from analysis.run import lammps_run  # noqa: E402

STRICT_VARIABLES = ("LMP_BINARY", "DISLOCATION_PLUGIN", "CI")


def strict():
    """The names of the variables that make a missing lmp or plugin a failure (empty: skip instead)."""
    return [name for name in STRICT_VARIABLES if name in os.environ and (name != "CI" or os.environ[name])]


def missing_lammps():
    """What a lammps test would lack: a list of 'what path' strings, empty when lmp and the plugin exist."""
    try:
        lmp, plugin = lammps_run.lmp_binary(), lammps_run.plugin_path()
    except (OSError, ValueError) as err:            # scripts/lammps-releases unreadable, unknown LAMMPS_RELEASE
        return [f"the lmp and plugin paths ({err})"]
    missing = []
    if not (os.path.isfile(lmp) and os.access(lmp, os.X_OK)):
        missing.append(f"lmp binary {lmp}")
    if not os.path.isfile(plugin):
        missing.append(f"plugin {plugin}")
    return missing


def pytest_configure(config):
    config.addinivalue_line("markers", "lammps: needs the lmp binary and the built plugin")


def pytest_report_header(config):
    names = strict()
    mode = f"fail if missing ({', '.join(names)} set)" if names else "skip if missing"
    missing = missing_lammps()
    return f"lammps tests: {'missing ' + ', '.join(missing) if missing else 'lmp and plugin found'}; {mode}"


_MISSING = None


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item):
    """Before any fixture of a lammps test runs: skip it, or fail it, when lmp or the plugin is missing."""
    global _MISSING
    if item.get_closest_marker("lammps") is None:
        return
    if _MISSING is None:
        _MISSING = missing_lammps()
    if not _MISSING:
        return
    what = ", ".join(_MISSING)
    names = strict()
    if names:
        pytest.fail(f"missing {what}, with {', '.join(names)} set (CTest/CI or an explicit path): a lammps test "
                    "fails rather than skips here; build the plugin (scripts/bootstrap) or fix the path",
                    pytrace=False)
    pytest.skip(f"missing {what} (run scripts/bootstrap, or set LMP_BINARY / DISLOCATION_PLUGIN)")
