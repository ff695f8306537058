"""pair granular/hmt is not built against every LAMMPS release yet (CMakeLists.txt: WITH_GRANULAR_HMT, passed
to the tests by CTest): where it is left out, its tests (test_pair_granular_hmt.py and those marked
granular_hmt) are skipped with the reason, not failed."""
import os

import pytest


def pytest_configure(config):
    config.addinivalue_line("markers", "granular_hmt: the test runs pair granular/hmt")


def pytest_collection_modifyitems(config, items):
    if os.environ.get("WITH_GRANULAR_HMT", "1") == "1":
        return
    skip = pytest.mark.skip(reason="pair granular/hmt is not built against LAMMPS "
                            f"{os.environ.get('LAMMPS_RELEASE', '?')} yet (its port is pending, issue #12)")
    for item in items:
        if item.path.name == "test_pair_granular_hmt.py" or item.get_closest_marker("granular_hmt"):
            item.add_marker(skip)
