import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


@pytest.fixture(scope="session")
def cli():
    """The flocksim CLI of the same build (ctest sets FLOCKSIM_CLI)."""
    path = os.environ.get("FLOCKSIM_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("FLOCKSIM_CLI is not set (run through ctest)")
    return path


@pytest.fixture(scope="session")
def scenarios_dir():
    return os.path.join(ROOT, "scenarios")
