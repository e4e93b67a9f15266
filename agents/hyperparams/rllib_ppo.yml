# RLlib PPO (new API stack) for `python -m agents.rllib --algo ppo`, keyed by env id.
# Each section is passed to the AlgorithmConfig method of its name (env_runners, training,
# rl_module, reporting, learners); env_wrapper wraps every env as in ppo.yml. The numbers
# follow ppo.yml's (gamma, GAE lambda, learning rate, epochs, a 64x64 MLP); a train batch of
# 1,000 steps (five 200-step episodes) keeps one iteration under a minute on one core.
# zero_init_action / log_std_init as in ppo.yml: the residual policy starts exactly at its
# base controller and explores with std exp(-3) (RLlib has no gSDE).
# --set SECTION.KEY=VALUE overrides one, e.g. --set training.lr=1.0e-4.
sph_gym/WaveMachine-v0:
  env_wrapper:
    agents.wrappers.ResidualAction: {base: biesel_sine, scale: 0.5, kind: gain}
  zero_init_action: true
  log_std_init: -3
  env_runners: {rollout_fragment_length: auto}
  training:
    lr: 3.0e-4
    gamma: 0.98
    lambda_: 0.95
    clip_param: 0.2
    entropy_coeff: 0.0
    num_epochs: 5
    train_batch_size_per_learner: 1000
    minibatch_size: 200
  rl_module:
    model_config: {fcnet_hiddens: [64, 64]}
sph_gym/WaveAbsorb-v0:
  env_wrapper:
    agents.wrappers.ResidualAction: {base: linear_absorber, scale: 0.5, kind: gain}
  zero_init_action: true
  log_std_init: -3
  env_runners: {rollout_fragment_length: auto}
  training:
    lr: 1.0e-4
    gamma: 0.98
    lambda_: 0.95
    clip_param: 0.2
    entropy_coeff: 0.0
    num_epochs: 5
    train_batch_size_per_learner: 1000
    minibatch_size: 200
  rl_module:
    model_config: {fcnet_hiddens: [64, 64]}
