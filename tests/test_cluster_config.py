"""The Ray scripts' configuration, checked without Ray: search-space files, the --set values
a sweep prints, RLlib settings sections, command-line bounds (tests/test_ray.py runs them)."""
import re

import pytest
import yaml

from agents import cluster, rllib, tune

ENV = "sph_gym/WaveMachine-v0"


@pytest.mark.parametrize("algo", ["ppo", "sac", "td3"])
@pytest.mark.parametrize("env_id", ["sph_gym/WaveMachine-v0", "sph_gym/WaveAbsorb-v0"])
def test_shipped_search_spaces_load_and_name_known_hyperparameters(algo, env_id):
    from agents.train import load_hyperparams
    space = tune.load_space(tune.space_path(algo), env_id)
    hp = load_hyperparams(algo, env_id)
    assert space and set(space) <= set(hp) | {"ent_coef", "clip_range", "n_epochs", "gae_lambda",
                                              "tau"}
    for dist, args in space.values():
        if dist == "choice":
            assert len(args) >= 2
        else:
            assert args[0] < args[1]


@pytest.mark.parametrize("text, match", [
    ("{ENV}: {{lr: {{normal: [0, 1]}}}}", "distribution must be one of"),
    ("{ENV}: {{lr: {{loguniform: [0, 1]}}}}", "lo > 0"),
    ("{ENV}: {{lr: {{uniform: [1, 0]}}}}", "lo < hi"),
    ("{ENV}: {{lr: {{uniform: [1]}}}}", "takes 2 numbers"),
    ("{ENV}: {{lr: {{choice: []}}}}", "takes a list"),
    ("{ENV}: {{lr: 0.1}}", "one {{distribution"),
    ("other/Env-v0: {{lr: {{uniform: [0, 1]}}}}", "no search space for"),
    ("{ENV}: {{}}", "empty"),
    ("{ENV}: {{n: {{quniform: [0, 10, 0]}}}}", "step q must be in"),
    ("{ENV}: {{n: {{randint: [1.5, 10]}}}}", "randint takes integers"),
])
def test_bad_search_space_is_named(tmp_path, text, match):
    p = tmp_path / "space.yml"
    p.write_text(text.format(ENV=ENV))
    with pytest.raises(ValueError, match=match.replace("{{", "{")):
        tune.load_space(str(p), ENV)


def test_missing_search_space_file(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        tune.load_space(str(tmp_path / "nope.yml"), ENV)


@pytest.mark.parametrize("v", [1e-05, 3.0e-4, 0.95, 2.5e12, 1e16, 5.030416925289527e-05,
                               -1e-300, 128, True, None, "lin_0.001", "true", "3", "a: b",
                               float("inf"), -float("inf"), [64, 64], 1.0])
def test_set_values_read_back_as_the_same_value(v):
    back = yaml.safe_load(tune.yaml_value(v))
    assert back == v and type(back) is type(v)        # exactly: a trial trains on what it shows


@pytest.mark.parametrize("v", [[1e-05], {"log_std_init": -1e-05, "net_arch": [64, 64]},
                               [float("inf"), "true", None], {"a: b": "c, d"}, (1, 2.5e-7)])
def test_set_collections_read_back_item_by_item(v):
    back = yaml.safe_load(tune.yaml_value(v))
    assert back == (list(v) if isinstance(v, tuple) else v)


def test_set_values_nan_and_numpy():
    import math

    import numpy as np
    assert math.isnan(yaml.safe_load(tune.yaml_value(float("nan"))))
    assert yaml.safe_load(tune.yaml_value(np.float64(2.5e-4))) == 2.5e-4
    assert yaml.safe_load(tune.yaml_value(np.int64(7))) == 7
    assert yaml.safe_load(tune.yaml_value([np.float32(1.0), np.int64(2)])) == [1.0, 2]


@pytest.mark.parametrize("argv, match", [
    (["--samples", "0"], "--samples must be >= 1"),
    (["--timesteps", "100", "--eval-freq", "200"], "--eval-freq .200. must be <= --timesteps"),
    (["--address", "auto", "--num-cpus", "2"], "not with --address"),
    (["--cpus-per-trial", "0"], "--cpus-per-trial must be >= 1"),
    (["--scheduler", "fifo", "--grace-steps", "100"], "applies to --scheduler asha only"),
    (["--timesteps", "100", "--eval-freq", "50", "--grace-steps", "200"],
     "--grace-steps .200. must be <= --timesteps"),
])
def test_tune_command_line_bounds(argv, match, capsys):
    with pytest.raises(SystemExit):
        tune.parse(["--algo", "ppo"] + argv)
    assert re.search(match, capsys.readouterr().err)


def test_rllib_settings_sections_and_overrides():
    s = rllib.load_settings("ppo", ENV, ["training.lr=1.0e-4", "env_runners.rollout_fragment_length=50"])
    assert s["training"]["lr"] == 1e-4 and s["env_runners"]["rollout_fragment_length"] == 50
    assert s["training"]["gamma"] == 0.98            # the rest as the file has it
    assert "ResidualAction" in str(s["env_wrapper"])
    for sets, match in [(["lr=1"], "SECTION.KEY=VALUE"), (["optim.lr=1"], "section must be one of"),
                        (["env_runners.num_env_runners=4"], "set by the command line")]:
        with pytest.raises(ValueError, match=match):
            rllib.load_settings("ppo", ENV, sets)
    with pytest.raises(ValueError, match="no entry for"):
        rllib.load_settings("sac", "other/Env-v0")


@pytest.mark.parametrize("argv, match", [
    (["--num-env-runners", "-1"], "--num-env-runners must be >= 0"),
    (["--cpus-per-env-runner", "0"], "--cpus-per-env-runner must be >= 1"),
    (["--timesteps", "0"], "--timesteps must be >= 1"),
    (["--address", "auto", "--num-cpus", "2"], "not with --address"),
    (["--num-env-runners", "0", "--cpus-per-env-runner", "2"], "not with --num-env-runners 0"),
])
def test_rllib_command_line_bounds(argv, match, capsys):
    with pytest.raises(SystemExit):
        rllib.parse(["--algo", "ppo"] + argv)
    assert re.search(match, capsys.readouterr().err)


def test_cluster_arguments_are_checked_before_ray_starts():
    with pytest.raises(ValueError, match="num_cpus must be an integer >= 1"):
        cluster.init(num_cpus=0)
    with pytest.raises(ValueError, match="local Ray instance only"):
        cluster.init(address="auto", num_cpus=2)
    for text in ("[1]", "{bad"):
        with pytest.raises(ValueError, match="runtime_env must be a JSON dict"):
            cluster.parse_runtime_env(text)
    assert cluster.parse_runtime_env(None) == {}
    with pytest.raises(ValueError, match="disagree"):
        cluster.init(numba_cache="/a", runtime_env={"env_vars": {"NUMBA_CACHE_DIR": "/b"}})
    assert cluster.worker_threads() == 1             # outside a Ray worker


def test_rllib_top_level_settings_are_overridable():
    s = rllib.load_settings("ppo", ENV, ["zero_init_action=false", "log_std_init=null"])
    assert s["zero_init_action"] is False and s["log_std_init"] is None
