"""Solver presets for the environments, chosen from benchmarks/speed_vs_error.py.

``fast``: what the environments use by default -- coarse enough for RL (about a hundred env
steps per second on one core), with the wave-height errors stated in docs/results.md.
``accurate``: for validation runs (3-5 % wave-height error, about 30x the cost).

Each preset is the particle spacing over the depth and the scheme's settings (a dict for
``solver.schemes.scheme_from``)."""
PRESETS = {
    "fast": {"dx_over_depth": 1 / 10, "scheme": {"c0_factor": 5.0, "cfl": 0.4, "alpha": 0.05}},
    "accurate": {"dx_over_depth": 1 / 30, "scheme": {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.02}},
}
