"""Numba's disk cache keyed on the whole package's source (solver/numba_cache.py): an edit to
a helper in another module recompiles the functions that inline it."""
import os
import subprocess
import sys

from solver import numba_cache
from solver.schemes import wcsph

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

HELPER = """from numba import njit


@njit(cache=True, inline="always")
def value():
    return {value}
"""
CALLER = """from numba import njit

from .helper import value


@njit(cache=True)
def f():
    return value() + 10
"""


def _run(tmp_path, pkg):
    script = (f"import sys; sys.path.insert(0, {str(tmp_path)!r})\n"
              f"from solver import numba_cache\n"
              f"numba_cache.install({str(pkg)!r})\n"
              f"from pkg.caller import f\n"
              f"print(f())\n")
    env = dict(os.environ, PYTHONPATH=ROOT)
    env.pop("NUMBA_CACHE_DIR", None)
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                         text=True, check=True)
    return int(out.stdout.split()[-1])


def test_an_edit_to_an_inlined_helper_recompiles_its_caller(tmp_path):
    """Numba alone stamps ``f`` with caller.py's hash and would load f() = 11 again after
    helper.py changed; with the package stamp the second process recompiles (12)."""
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "caller.py").write_text(CALLER)
    (pkg / "helper.py").write_text(HELPER.format(value=1))
    assert _run(tmp_path, pkg) == 11
    cached = [f for f in os.listdir(pkg / "__pycache__") if f.startswith("caller.f-")]
    assert any(f.endswith(".nbi") for f in cached), cached      # it was cached
    (pkg / "helper.py").write_text(HELPER.format(value=2))
    assert _run(tmp_path, pkg) == 12
    assert _run(tmp_path, pkg) == 12                              # and cached again


def test_package_stamp_covers_every_source_file(tmp_path):
    (tmp_path / "a.py").write_text("x = 1\n")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "b.py").write_text("y = 1\n")
    s0 = numba_cache.package_stamp(tmp_path)
    assert numba_cache.package_stamp(tmp_path) == s0
    (tmp_path / "sub" / "b.py").write_text("y = 2\n")
    s1 = numba_cache.package_stamp(tmp_path)
    (tmp_path / "sub" / "c.py").write_text("")
    s2 = numba_cache.package_stamp(tmp_path)
    (tmp_path / "notes.txt").write_text("not source")
    assert len({s0, s1, s2}) == 3 and numba_cache.package_stamp(tmp_path) == s2


def test_the_solver_passes_carry_the_package_stamp():
    loc = wcsph.force_pass_fast._cache._impl.locator
    assert getattr(loc, "package_root", None) == numba_cache.PACKAGE_DIR
    assert loc.get_source_stamp() == numba_cache.package_stamp()
