import os

import numba
import pytest

# Numba threads per test process (SPH_TEST_THREADS, default 2: the CI machine's cores; use 1
# when another process shares them, see solver/__init__.py).
numba.set_num_threads(int(os.environ.get("SPH_TEST_THREADS", "2")))


@pytest.fixture(scope="session")
def g():
    return 9.81
