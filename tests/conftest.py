import os
from pathlib import Path

import numba
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


def pytest_configure(config):
    """Under pytest-xdist (``make test`` runs one worker per core) each worker runs its
    kernels on one thread, so that the workers do not oversubscribe the cores. A test that
    asks for more threads (a solver's ``threads``, ``numba.set_num_threads``) still gets them,
    up to NUMBA_NUM_THREADS."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        numba.set_num_threads(1)
