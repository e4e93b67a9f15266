# RLlib SAC (new API stack) for `python -m agents.rllib --algo sac`, keyed by env id; sections
# as in rllib_ppo.yml. Settings follow sac.yml (learning rate, gamma, tau, batch 256, 1,000
# random steps first, a 256x256 MLP) except the replay buffer: RLlib's prioritized episode
# buffer (its default for SAC), where SB3 samples uniformly. Each iteration samples at least
# 200 steps.
sph_gym/WaveMachine-v0: &sac
  env_runners: {rollout_fragment_length: 8}
  training:
    actor_lr: 7.3e-4
    critic_lr: 7.3e-4
    alpha_lr: 7.3e-4
    gamma: 0.98
    tau: 0.02
    train_batch_size_per_learner: 256
    num_steps_sampled_before_learning_starts: 1000
    replay_buffer_config: {type: PrioritizedEpisodeReplayBuffer, capacity: 100000}
  rl_module:
    model_config: {fcnet_hiddens: [256, 256]}
  reporting: {min_sample_timesteps_per_iteration: 200}
sph_gym/WaveAbsorb-v0: *sac
