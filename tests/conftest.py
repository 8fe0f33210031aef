import importlib.util
import os
from pathlib import Path

import numba
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def validation_script():
    """Loader of a script of validation/ as a module, by its name (``"face_probes"``)."""
    def load(name: str):
        spec = importlib.util.spec_from_file_location(name, ROOT / "validation" / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module
    return load


def pytest_configure(config):
    """Under pytest-xdist (``make test`` runs one worker per core) each worker runs its
    kernels on one thread, so that the workers do not oversubscribe the cores. A test that
    asks for more threads (a solver's ``threads``, ``numba.set_num_threads``) still gets them,
    up to NUMBA_NUM_THREADS."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        numba.set_num_threads(1)
