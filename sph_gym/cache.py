"""The settled-state cache: a still tank is simulated to rest once per configuration and kept
in memory (per process) and on disk (``cache_dir``, default ``$SPH_GYM_CACHE`` or
``~/.cache/sph_gym``).

The key is a hash of everything the settled state depends on: the scene's full description
(its ``repr``: geometry, fluid, walls and their motions, physics and scheme settings), the
settling time, and a hash of the solver's source code -- so editing a preset, a scene builder
or any solver module invalidates the cache by itself, with no version number to bump. A
scene whose description is not reproducible across processes (a lambda or another object
printed with its address) is cached in memory only."""
import functools
import hashlib
import json
import os
import re

import numpy as np

import solver

_memory = {}


def default_cache_dir():
    return os.environ.get("SPH_GYM_CACHE", os.path.join(os.path.expanduser("~"), ".cache", "sph_gym"))


@functools.lru_cache(maxsize=1)
def solver_source_hash():
    """SHA-256 of the solver package's Python sources (names and contents, sorted)."""
    root = os.path.dirname(os.path.abspath(solver.__file__))
    h = hashlib.sha256()
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = sorted(d for d in dirnames if d != "__pycache__")
        for fn in sorted(filenames):
            if fn.endswith(".py"):
                path = os.path.join(dirpath, fn)
                h.update(os.path.relpath(path, root).encode())
                with open(path, "rb") as f:
                    h.update(f.read())
    return h.hexdigest()


def settled_key(scene, seconds):
    """(key, portable): the cache key of ``scene`` settled for ``seconds``, and whether the
    scene's description is reproducible across processes (no object addresses in it)."""
    desc = repr(scene)
    portable = re.search(r" at 0x[0-9a-fA-F]+", desc) is None
    blob = json.dumps({"scene": desc, "settle_seconds": float(seconds),
                       "solver": solver_source_hash()}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:24], portable


def settle(sim, seconds, cache_dir=None):
    """Bring ``sim`` (a freshly built still tank) to its settled state: from memory, from the
    disk cache, or by simulating ``seconds`` and storing the result in both. Returns the
    snapshot (``Simulation.snapshot``) and leaves ``sim`` restored to it."""
    key, portable = settled_key(sim.scene, seconds)
    snap = _memory.get(key)
    path = os.path.join(default_cache_dir() if cache_dir is None else cache_dir,
                        f"settled_{key}.npz")
    if snap is None and portable and os.path.exists(path):
        snap = _read(path)
    if snap is None:
        sim.advance(seconds)
        snap = sim.snapshot()
        if portable:
            _write(path, snap)
    _memory[key] = snap
    sim.restore(snap)
    return snap


def _read(path):
    try:
        with np.load(path, allow_pickle=False) as f:
            snap = {k: f[k].copy() for k in f.files if k != "meta"}
            meta = json.loads(str(f["meta"]))
        snap.update(meta["scalars"])
        snap["motions"] = meta["motions"]
        return snap
    except (OSError, ValueError, KeyError):
        return None        # a partial or foreign file: recompute


def _write(path, snap):
    try:
        os.makedirs(os.path.dirname(path), exist_ok=True)
        arrays = {k: v for k, v in snap.items() if isinstance(v, np.ndarray)}
        meta = {"scalars": {k: v for k, v in snap.items() if not isinstance(v, (np.ndarray, list))},
                "motions": snap["motions"]}
        tmp = path + f".{os.getpid()}.tmp.npz"
        np.savez(tmp, meta=json.dumps(meta), **arrays)
        os.replace(tmp, path)
    except OSError:
        pass               # a read-only cache directory only costs the settling
