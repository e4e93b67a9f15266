# Ray Tune search spaces for `python -m agents.tune --algo td3`, keyed by env id like td3.yml
# (rl-zoo3's Optuna space for TD3, narrowed). Distributions as in ppo_space.yml.
sph_gym/WaveMachine-v0: &td3
  learning_rate: {loguniform: [1.0e-5, 1.0e-3]}
  batch_size: {choice: [64, 128, 256]}
  gamma: {choice: [0.95, 0.98, 0.99]}
  tau: {choice: [0.005, 0.01, 0.02]}
  noise_std: {choice: [0.05, 0.1, 0.2]}
sph_gym/WaveAbsorb-v0: *td3
