sph_gym/WaveMachine-v0:
  n_envs: 2
  policy: MlpPolicy
  normalize: false
  learning_rate: 7.3e-4
  buffer_size: 100000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.98
  tau: 0.02
  train_freq: 8
  gradient_steps: 8
  policy_kwargs: "dict(net_arch=[256, 256])"
sph_gym/WaveAbsorb-v0:
  n_envs: 2
  policy: MlpPolicy
  normalize: false
  learning_rate: 7.3e-4
  buffer_size: 100000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.98
  tau: 0.02
  train_freq: 8
  gradient_steps: 8
  policy_kwargs: "dict(net_arch=[256, 256])"
