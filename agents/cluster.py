"""Ray for sph-gym: starting or joining a cluster, Numba inside Ray workers, env registration.

Used by ``agents.tune`` (Ray Tune sweeps of ``agents.train``) and ``agents.rllib`` (RLlib
training); needs the ``ray`` extra: ``pip install -e ".[ray]"``.

Numba in a Ray worker, and why each setting:

* **Threads from the CPUs Ray gives the worker.** Ray starts workers with every core visible,
  and Numba's pool defaults to all of them (it ignores ``OMP_NUM_THREADS``), so two env runners
  on two cores would each spin two threads: several times slower than one each on a busy
  machine. :func:`worker_threads` reads the worker's CPU share from Ray and every environment
  built through :func:`make_env` gets ``threads`` = that share.
* **A per-node compile cache.** Numba's on-disk cache (``NUMBA_CACHE_DIR``) must be on each
  node's own disk: one cache directory written by many processes at once (a shared file system)
  can corrupt it. :func:`init` passes ``NUMBA_CACHE_DIR`` = a node-local path (default
  ``<tmp>/sph_gym_numba_cache``, the same string on every node) to every worker through the
  job's ``runtime_env``; ``NUMBA_CACHE_DIR`` set on the driver is used instead if given.
* **Compile once per worker, one writer per node.** A worker builds its environment once and
  keeps it across episodes (the compiled solver stays in the process). The first build on a
  node compiles and writes the cache; :func:`make_env` holds a file lock in the cache folder
  while it builds, so the node's other workers wait and then load the cache (seconds) instead
  of compiling alongside and racing on its files. The settled-state cache of the environments
  (``sph_gym.cache``) is built under the same lock.
"""
import json
import os
import sys
import tempfile

NUMBA_CACHE_ENV = "NUMBA_CACHE_DIR"
LOCK_NAME = ".sph_gym_build.lock"


def require_ray():
    """Import ray (Tune and RLlib), or exit with the install hint."""
    try:
        import ray  # noqa: F401
        import ray.tune  # noqa: F401
    except ImportError as e:
        raise SystemExit("this script needs Ray, the optional 'ray' extra: pip install -e "
                         "\".[ray]\" (CPU torch: pip install torch==2.13.0 first). "
                         f"Missing: {e.name}") from None


def default_numba_cache():
    """The driver's ``NUMBA_CACHE_DIR`` if set, else ``<tmp>/sph_gym_numba_cache``."""
    return os.environ.get(NUMBA_CACHE_ENV) or os.path.join(tempfile.gettempdir(),
                                                           "sph_gym_numba_cache")


def parse_runtime_env(text):
    """A ``--runtime-env`` JSON dict (Ray's runtime_env: working_dir, pip, env_vars, ...)."""
    try:
        env = json.loads(text) if text else {}
    except json.JSONDecodeError as e:
        raise ValueError(f"runtime_env must be a JSON dict, got {text!r}: {e}") from None
    if not isinstance(env, dict):
        raise ValueError(f"runtime_env must be a JSON dict, got {text!r}")
    return env


def parse_env_kwargs(text):
    """An ``--env-kwargs`` JSON dict for environments built in Ray workers: without ``threads``,
    which the worker's CPU share sets (``make_env``)."""
    try:
        kw = json.loads(text) if text else {}
    except json.JSONDecodeError as e:
        raise ValueError(f"env_kwargs must be a JSON dict, got {text!r}: {e}") from None
    if not isinstance(kw, dict) or "threads" in kw:
        raise ValueError(f"env_kwargs must be a JSON dict without 'threads' (a Ray worker's CPU "
                         f"share sets it), got {text!r}")
    return kw


def init(address=None, num_cpus=None, numba_cache=None, runtime_env=None):
    """Start a local Ray instance (``address=None``: the embedded default, ``num_cpus`` cores,
    on the loopback address only) or join a running cluster (``"auto"`` or ``"HOST:PORT"``,
    from ``ray start --head``). Every worker of the job gets ``NUMBA_CACHE_DIR=numba_cache`` (node-local; see the module
    docstring); ``runtime_env`` is Ray's (e.g. ``{"working_dir": ".", "pip": [...]}`` for a
    cluster whose nodes lack sph-gym). Returns the cluster's CPU count."""
    if num_cpus is not None and (not isinstance(num_cpus, int) or num_cpus < 1):
        raise ValueError(f"num_cpus must be an integer >= 1, got {num_cpus!r}")
    if address is not None and num_cpus is not None:
        raise ValueError("num_cpus applies to a local Ray instance only: a cluster joined with "
                         "address has the CPUs its nodes were started with")
    env = dict(runtime_env or {})
    env_vars = dict(env.get("env_vars", {}))
    given = env_vars.get(NUMBA_CACHE_ENV)
    if numba_cache and given and given != numba_cache:
        raise ValueError(f"numba_cache ({numba_cache}) and runtime_env's env_vars "
                         f"{NUMBA_CACHE_ENV} ({given}) disagree: give one")
    env_vars.setdefault(NUMBA_CACHE_ENV, numba_cache or default_numba_cache())
    env["env_vars"] = env_vars
    _loopback_only(address is None)
    import ray
    if ray.is_initialized():
        ray.shutdown()
    try:
        ray.init(address=address, num_cpus=num_cpus, runtime_env=env, include_dashboard=False,
                 configure_logging=True, logging_level="WARNING")
    except ConnectionError as e:
        if address is None:
            raise
        raise ConnectionError(
            f"could not join the Ray cluster at address={address!r} ({e}). Is it running "
            f"(`ray status` on its head)? A cluster with token authentication (Ray's default "
            f"for `ray start --head`) needs RAY_AUTH_MODE=token here and its token in "
            f"~/.ray/auth_token or RAY_AUTH_TOKEN.") from None
    return int(ray.cluster_resources().get("CPU", 0))


LOOPBACK_ENV = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"


def _loopback_only(local):
    """A local Ray instance listens on 127.0.0.1 only; a driver joining a cluster uses the
    address the environment gives it. On Linux Ray binds even a one-machine instance to the
    machine's network address; with multi-node support off (Ray's ``ENABLE_RAY_CLUSTER``, read
    from RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER: the only switch Ray has for it) it uses the
    loopback address. The variable is inherited by the processes Ray starts; the constant is
    set too in case ray was imported before."""
    global _saved_loopback
    if local:
        if _saved_loopback is _UNSET:
            _saved_loopback = os.environ.get(LOOPBACK_ENV)
        os.environ[LOOPBACK_ENV] = "0"
    elif _saved_loopback is not _UNSET:         # undo a local init of this process
        if _saved_loopback is None:
            os.environ.pop(LOOPBACK_ENV, None)
        else:
            os.environ[LOOPBACK_ENV] = _saved_loopback
        _saved_loopback = _UNSET
    if "ray" in sys.modules:
        from ray._private import ray_constants
        ray_constants.ENABLE_RAY_CLUSTER = os.environ.get(LOOPBACK_ENV, "1").lower() not in (
            "0", "false")


_UNSET = object()
_saved_loopback = _UNSET


def worker_threads():
    """The whole CPUs Ray assigned to the calling worker (>= 1); 1 outside a Ray worker that
    was given none (a fractional CPU share counts as one thread)."""
    try:
        import ray
        cpus = ray.get_runtime_context().get_assigned_resources().get("CPU", 0.0)
    except Exception:                # not in a Ray worker (e.g. a plain process)
        cpus = 0.0
    return max(1, int(cpus))


def worker_settings():
    """What Numba sees in this worker: threads, cache folder and the assigned CPUs (a dict:
    for the tests and for a user checking a cluster)."""
    import numba
    import ray
    return {"assigned_cpus": ray.get_runtime_context().get_assigned_resources().get("CPU", 0.0),
            "worker_threads": worker_threads(), "numba_threads": numba.get_num_threads(),
            "numba_cache_dir": numba.config.CACHE_DIR, "pid": os.getpid(),
            "node_id": ray.get_runtime_context().get_node_id()}


class _BuildLock:
    """An exclusive lock on the node's cache folder while an environment is built (compile
    and settling); a no-op where the folder cannot be written."""

    def __init__(self):
        import numba
        self.folder = numba.config.CACHE_DIR or default_numba_cache()
        self.lock = None

    def __enter__(self):
        from filelock import FileLock            # a Ray dependency
        try:
            os.makedirs(self.folder, exist_ok=True)
            self.lock = FileLock(os.path.join(self.folder, LOCK_NAME))
            self.lock.acquire()
        except OSError:
            self.lock = None
        return self

    def __exit__(self, *exc):
        if self.lock is not None:
            self.lock.release()
        return False


def make_env(env_id, env_kwargs=None, env_wrapper=None, threads=None):
    """Build ``env_id`` in this worker: ``threads`` Numba threads (default: the worker's CPU
    share), under the node's build lock, wrapped by ``env_wrapper`` (an ``agents.wrappers``
    spec) if given. ``env_kwargs`` may not set ``threads`` itself (pass it here)."""
    import gymnasium as gym
    import numpy as np

    import sph_gym  # noqa: F401  (registration, in a fresh worker)
    kw = dict(env_kwargs or {})
    if "threads" in kw:
        raise ValueError("env_kwargs may not set 'threads' in a Ray worker: the worker's CPU "
                         "share sets it (pass threads= to make_env instead)")
    if kw.get("backend", "sph") == "sph":      # the linear backend runs no Numba kernels
        kw["threads"] = worker_threads() if threads is None else threads
    with _BuildLock():
        env = gym.make(env_id, **kw)
        env.reset(seed=0)        # settles (or loads the settled state) under the lock too
        env.step(np.zeros(env.action_space.shape, env.action_space.dtype))   # and the step's kernels
        env.reset(seed=0)
    if env_wrapper is not None:
        from agents.wrappers import apply
        env = apply(env, env_wrapper)
    return env


def env_creator(env_config):
    """RLlib's env creator: ``env_config`` = {"env_id", "env_kwargs", "env_wrapper"}."""
    return make_env(env_config["env_id"], env_config.get("env_kwargs"),
                    env_config.get("env_wrapper"))


def register_env(env_id):
    """Register ``env_id`` with Ray's registry under its own name: the Gymnasium registry is
    per process and does not reach Ray workers, which call :func:`env_creator` instead."""
    from ray.tune.registry import register_env as ray_register
    ray_register(env_id, env_creator)
    return env_id
