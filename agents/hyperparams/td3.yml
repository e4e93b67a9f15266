sph_gym/WaveMachine-v0:
  n_envs: 2
  policy: MlpPolicy
  normalize: false
  learning_rate: 1.0e-3
  buffer_size: 100000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.98
  train_freq: 8
  gradient_steps: 8
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[400, 300])"
sph_gym/WaveAbsorb-v0:
  n_envs: 2
  policy: MlpPolicy
  normalize: false
  learning_rate: 1.0e-3
  buffer_size: 100000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.98
  train_freq: 8
  gradient_steps: 8
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[400, 300])"
