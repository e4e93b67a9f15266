"""The registries: a new wavemaker type is one class and one line, env ids and baselines
come from one list each, and the scheme registry refuses what it does not know."""
import math

import pytest

from solver import Simulation, scenes, schemes, theory, wavemakers


class _DeepPiston(wavemakers.Piston):
    """A test wavemaker: a piston whose stroke is doubled by a linkage (lever 2)."""
    name = "test_double_piston"

    def amplitude(self, stroke, depth):
        return 0.25 * stroke

    def lever(self, depth):
        return 2.0


def test_new_wavemaker_is_one_class_and_one_line():
    wavemakers.register(_DeepPiston())
    try:
        sc = scenes.wave_machine(dim=2, dx=0.05, length=1.5, paddle="test_double_piston",
                                 stroke=0.04)
        assert sc.planes[1].motion.amplitude == pytest.approx(0.01)
        assert sc.meta["biesel_height"] == pytest.approx(
            theory.biesel_ratio("test_double_piston", 1.0, 0.3) * 0.04)
        Simulation(sc).advance(0.02)
    finally:
        del wavemakers.WAVEMAKERS["test_double_piston"]
    with pytest.raises(ValueError, match="paddle"):
        scenes.wave_machine(paddle="test_double_piston")


def test_flap_and_piston_registered():
    assert set(wavemakers.WAVEMAKERS) >= {"piston", "flap"}
    f = wavemakers.get("flap")
    assert f.amplitude(0.04, 0.3) == pytest.approx(math.atan(0.02 / 0.3))
    assert f.lever(0.3) == 0.3 and wavemakers.get("piston").lever(0.3) == 1.0


def test_env_ids_and_baselines_from_one_list():
    import gymnasium as gym

    import sph_gym
    from agents.baselines import BASELINES
    from agents.registry import ALGOS, ENV_BASELINES, baseline_names
    assert set(sph_gym.ENV_IDS) == set(sph_gym.ENVS) and all(i in gym.registry for i in sph_gym.ENVS)
    assert set(ENV_BASELINES) == set(sph_gym.ENVS)
    for env_id in sph_gym.ENVS:
        assert all(b in BASELINES for b in baseline_names(env_id))
        assert baseline_names(f"sph_gym:{env_id}") == baseline_names(env_id)
    assert set(ALGOS) == {"ppo", "sac", "td3"}
    # a tuned baseline an env lists has its tuned settings
    from agents.registry import TUNED_BASELINES
    for env_id, names in ENV_BASELINES.items():
        for name in names:
            if name.startswith("tuned_"):
                assert name in TUNED_BASELINES.get(env_id, {}), (env_id, name)
    with pytest.raises(ValueError, match="no baselines"):
        baseline_names("sph_gym/Nope-v0")


def test_scheme_registry():
    assert schemes.SCHEMES == {"wcsph": schemes.WCSPH, "iisph": schemes.IISPH}
    s = schemes.scheme_from({"name": "wcsph", "alpha": 0.07}, alpha=0.02, delta=0.2)
    assert s.alpha == 0.07 and s.delta == 0.2
    # a scene's defaults reach another scheme only where it has the field
    s = schemes.scheme_from({"name": "iisph"}, alpha=0.05, delta=0.1)
    assert isinstance(s, schemes.IISPH) and s.alpha == 0.05 and not hasattr(s, "delta")
    assert schemes.scheme_from(None, alpha=0.05).alpha == 0.05
    with pytest.raises(ValueError, match="scheme name"):
        schemes.scheme_from({"name": "dfsph"})
    with pytest.raises(ValueError, match="'speed'"):
        schemes.scheme_from({"speed": 3})


def test_observation_only_versions_share_their_predecessors_entries():
    """A version that differs from an older one in its first observation only
    (sph_gym.SAME_TASK_AS) gets the older one's baselines, tuned settings and hyperparameters
    (its own entry wins); each task's newest version is registered, and unknown ids are
    refused by name."""
    import gymnasium as gym
    import sph_gym
    from agents import registry
    from agents.train import load_hyperparams
    for new, old in sph_gym.SAME_TASK_AS.items():
        assert new in gym.registry and old in gym.registry
        assert sph_gym.ENV_KWARGS[new].get("reset_rate") == "velocity"
        assert registry.baseline_names(new) == registry.baseline_names(old)
        assert registry.TUNED_BASELINES[new] == registry.TUNED_BASELINES[old]
    assert set(sph_gym.LATEST.values()) <= set(sph_gym.ENV_IDS)
    hp = load_hyperparams("ppo", "sph_gym/StrokeLimitedAbsorb-v1")
    assert hp == load_hyperparams("ppo", "sph_gym/StrokeLimitedAbsorb-v0")
    assert registry.table_entry({"sph_gym/StrokeLimitedAbsorb-v1": 1,
                                 "sph_gym/StrokeLimitedAbsorb-v0": 0},
                                "sph_gym/StrokeLimitedAbsorb-v1") == 1
    with pytest.raises(SystemExit, match="no entry for 'sph_gym/Nothing-v0'"):
        load_hyperparams("ppo", "sph_gym/Nothing-v0")


def test_reward_only_versions_share_hyperparameters_not_tuned_settings():
    """A version that differs from an older one in its reward only (sph_gym.SAME_DYNAMICS_AS)
    has the older one's dynamics and observation layout, its training hyperparameters (back
    through every version: StrokeLimitedAbsorb-v2 -> v1 -> v0), and its own tuned baselines."""
    import gymnasium as gym
    import sph_gym
    from agents import registry
    from agents.train import load_hyperparams
    for new, old in sph_gym.SAME_DYNAMICS_AS.items():
        kn, ko = sph_gym.ENV_KWARGS[new], sph_gym.ENV_KWARGS.get(old, {})
        assert kn["reward"] == "wave_energy" and {k: v for k, v in kn.items() if k != "reward"} == {
            k: v for k, v in ko.items() if k != "reward"}
        assert gym.spec(new).entry_point == gym.spec(old).entry_point
        assert registry.baseline_names(new) == registry.baseline_names(old)
        assert "tuned_absorber" in registry.TUNED_BASELINES[new]
    assert load_hyperparams("ppo", "sph_gym/StrokeLimitedAbsorb-v2") == load_hyperparams(
        "ppo", "sph_gym/StrokeLimitedAbsorb-v0")
    assert registry.table_entry({"a": 1}, "sph_gym/StrokeLimitedAbsorb-v2") is None
