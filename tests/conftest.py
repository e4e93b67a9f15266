import os

import numba
import pytest

# One Numba thread per test process: the suite runs on shared 2-core machines, where spin-
# waiting threads of two processes slow each other down (see solver/__init__.py).
numba.set_num_threads(int(os.environ.get("SPH_TEST_THREADS", "2")))


@pytest.fixture(scope="session")
def g():
    return 9.81
