"""Solver presets chosen from benchmarks/speed_vs_error.py.

``fast``: what the environments use by default -- coarse enough for RL (hundreds of env steps
per second of wall time on 2 cores), accurate enough that the wave heights stay within the
error stated in the README. ``accurate``: for validation runs."""
PRESETS = {
    "fast": {"dx_over_depth": 1 / 10, "physics": {"c0_factor": 5.0, "cfl": 0.4, "alpha": 0.05}},
    "accurate": {"dx_over_depth": 1 / 30, "physics": {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.02}},
}
