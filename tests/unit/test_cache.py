"""The settled-state cache keys on content: the scene's full description (geometry, walls,
physics, scheme), the settling time and the solver's source -- no hand-bumped version."""
from dataclasses import replace

import pytest

import sph_gym.cache as cache
from solver import scenes


def _scene(**kw):
    return scenes.wave_machine(dim=2, dx=0.03, length=1.5, motion="commanded", **kw)


def test_key_follows_every_input(monkeypatch):
    base, portable = cache.settled_key(_scene(), 1.0)
    assert portable
    assert cache.settled_key(_scene(), 1.0)[0] == base            # reproducible
    changed = {
        "physics value": _scene(physics={"rho0": 1025.0}),
        "scheme setting": _scene(scheme={"alpha": 0.03}),
        "preset-like c0": _scene(scheme={"c0_factor": 5.0}),
        "geometry": _scene(depth=0.31),
        "wall limit": _scene(max_speed=0.2),
        "paddle type": _scene(paddle="flap"),
    }
    for what, sc in changed.items():
        assert cache.settled_key(sc, 1.0)[0] != base, what
    assert cache.settled_key(_scene(), 2.0)[0] != base
    monkeypatch.setattr(cache, "solver_source_hash", lambda: "edited")
    assert cache.settled_key(_scene(), 1.0)[0] != base


def test_no_version_constant():
    import sph_gym.envs.flume as flume
    assert not hasattr(flume, "SOLVER_CACHE_VERSION")
    assert len(cache.solver_source_hash()) == 64


def test_unportable_scene_stays_in_memory(tmp_path):
    """A scene described with an object address (a lambda motion) is not written to disk:
    another process could not tell it from a different one."""
    from solver import Simulation
    from solver.motion import Prescribed
    sc = scenes.hydrostatic_tank(dx=0.05)
    sc = replace(sc, planes=tuple(replace(p, motion=Prescribed(lambda t: 0.0)) if p.name == "far wall"
                                  else p for p in sc.planes))
    key, portable = cache.settled_key(sc, 0.01)
    assert not portable
    cache.settle(Simulation(sc), 0.01, cache_dir=str(tmp_path))
    assert key in cache._memory and not any(tmp_path.iterdir())


def test_settle_writes_and_reads_the_same_state(tmp_path):
    from solver import Simulation
    import numpy as np
    sc = scenes.hydrostatic_tank(dx=0.05)
    a = Simulation(sc)
    snap = cache.settle(a, 0.05, cache_dir=str(tmp_path))
    files = list(tmp_path.iterdir())
    assert len(files) == 1 and a.time == pytest.approx(0.05)
    cache._memory.clear()
    b = Simulation(sc)
    cache.settle(b, 0.05, cache_dir=str(tmp_path))      # from disk: no stepping
    assert b.n_steps == snap["n_steps"]
    np.testing.assert_array_equal(a.state.x, b.state.x)
