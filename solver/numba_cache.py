"""Numba's disk cache, keyed on the whole package's source.

Numba stamps a cached function with a hash of *its own* source file. The solver's passes
inline helpers from other modules (``walls``, ``eos``, ``kernels``: ``inline="always"`` and
plain calls alike are compiled into the caller's machine code), so an edit to
``walls.tangential_gradient_terms`` left ``schemes/wcsph.py``'s stamp unchanged and the next
run loaded the old code from the cache without a word -- for a developer and for a user who
upgrades the package in place alike. Here every cached function of a package is stamped with
the hash of all the package's ``.py`` files instead: an edit anywhere recompiles everything
once, and a cache is never read against other sources than it was built from.

``install(root)`` puts three locators in front of Numba's own (the same places Numba uses --
``NUMBA_CACHE_DIR`` if set, else the module's ``__pycache__``, else the user-wide cache -- with
the package stamp); functions outside ``root`` keep Numba's behaviour. ``solver/__init__.py``
installs it for the solver before any compiled module is imported. A user's
``NUMBA_CACHE_LOCATOR_CLASSES`` overrides Numba's list and so this one too. A compiled
function outside the package that calls into it (a test's helper) keeps Numba's per-file
stamp: such a function should not be cached.
"""
import functools
import hashlib
import os
import warnings

PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))


def _sources(root):
    out = []
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = sorted(d for d in dirnames if d != "__pycache__")
        out.extend(os.path.join(dirpath, f) for f in sorted(filenames) if f.endswith(".py"))
    return out


@functools.lru_cache(maxsize=64)
def _hash(root, listing):
    h = hashlib.sha256()
    for path, _, _ in listing:
        h.update(os.path.relpath(path, root).encode())
        h.update(b"\0")
        with open(path, "rb") as f:
            h.update(f.read())
        h.update(b"\0")
    return h.digest()


def package_stamp(root=PACKAGE_DIR):
    """sha256 over the relative paths and contents of every ``.py`` file under ``root``
    (re-hashed when a file's size or modification time changes, or a file comes or goes)."""
    root = os.path.abspath(root)
    listing = []
    for path in _sources(root):
        st = os.stat(path)
        listing.append((path, st.st_mtime_ns, st.st_size))
    return _hash(root, tuple(listing))


def _within(path, root):
    path = os.path.abspath(path)
    return os.path.commonpath([path, root]) == root


def _locators(root):
    from numba.core import caching

    class _PackageStamp:
        """Numba's locator of the same name, stamped with the package's hash."""
        package_root = root

        def get_source_stamp(self):
            if not _sources(self.package_root):      # a frozen app: Numba's own stamp
                return super().get_source_stamp()
            return package_stamp(self.package_root)

        @classmethod
        def from_function(cls, py_func, py_file):
            if not _within(py_file, cls.package_root):
                return None
            return super().from_function(py_func, py_file)

    return [type(name, (_PackageStamp, _numba(caching, name)), {"__module__": __name__})
            for name in ("UserProvidedCacheLocator", "InTreeCacheLocator",
                         "UserWideCacheLocator")]


def _numba(caching, name):
    """Numba's class ``name`` (``_name`` in older Numba)."""
    return getattr(caching, name, None) or getattr(caching, "_" + name)


def install(root=PACKAGE_DIR):
    """Stamp the cache of every Numba function defined under ``root`` with
    ``package_stamp(root)``; idempotent. Warns (and leaves Numba's per-file stamps) where
    this Numba has no such locators."""
    root = os.path.abspath(root)
    try:
        from numba.core import caching
        impl = _numba(caching, "CacheImpl")
        if any(getattr(c, "package_root", None) == root for c in impl._locator_classes):
            return
        impl._locator_classes = _locators(root) + list(impl._locator_classes)
    except (ImportError, AttributeError) as e:
        warnings.warn(f"sph-gym could not key Numba's cache on its package's source ({e}): "
                      f"after editing a module, delete the __pycache__/*.nbi and *.nbc files "
                      f"under {root}, or an edit to an inlined helper may load old machine code",
                      RuntimeWarning, stacklevel=2)
