# Ray Tune search spaces for `python -m agents.tune --algo sac`, keyed by env id like sac.yml
# (rl-zoo3's Optuna space for SAC, narrowed). Distributions as in ppo_space.yml.
sph_gym/WaveMachine-v0: &sac
  learning_rate: {loguniform: [1.0e-5, 1.0e-3]}
  batch_size: {choice: [64, 128, 256]}
  gamma: {choice: [0.95, 0.98, 0.99]}
  tau: {choice: [0.005, 0.01, 0.02]}
  train_freq: {choice: [1, 4, 8]}
  learning_starts: {choice: [200, 1000]}
sph_gym/WaveAbsorb-v0: *sac
