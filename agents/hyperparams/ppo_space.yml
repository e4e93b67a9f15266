# Ray Tune search spaces for `python -m agents.tune --algo ppo`, keyed by env id like ppo.yml
# (rl-zoo3's Optuna spaces, narrowed to what a 200-step episode and a residual policy need).
# Each entry samples one hyperparameter of ppo.yml; the others stay as ppo.yml sets them.
# Distributions: {loguniform: [lo, hi]}, {uniform: [lo, hi]}, {quniform: [lo, hi, q]},
# {randint: [lo, hi]} (hi excluded), {choice: [a, b, ...]}.
sph_gym/WaveMachine-v0: &residual_ppo
  learning_rate: {loguniform: [1.0e-5, 1.0e-3]}
  n_steps: {choice: [512, 1024, 2048]}
  batch_size: {choice: [64, 128, 256]}
  gamma: {choice: [0.95, 0.98, 0.99]}
  gae_lambda: {choice: [0.9, 0.95, 0.98]}
  n_epochs: {choice: [5, 10]}
  clip_range: {choice: [0.1, 0.2, 0.3]}
  ent_coef: {loguniform: [1.0e-8, 1.0e-2]}
sph_gym/WaveAbsorb-v0: *residual_ppo
