"""Solver presets for the environments, chosen from the speed-against-error runs in
docs/results.md ("A new fast preset").

``fast``: what the environments use by default -- coarse enough for RL (d/10: about a hundred
env steps per second on one core). Its dissipation (artificial viscosity alpha = 0.01,
density diffusion delta = 0.07) was picked from a documented grid around the old preset
(alpha = 0.05, delta = 0.1) as the lowest that keeps a still d/10 tank within 1 % of sqrt(g d)
(the still-tank bound): regular waves (kd 1.37) lose ~2 % of their height per wavelength
instead of ~9 %, and sloshing modes 1-3 damp with zeta 0.004 / 0.006 / 0.010 instead of
0.011-0.021 (12-period averages), at the same cost (figures since the delta term's local
hydrostatic correction: docs/results.md, "Still water that stays still").
``accurate``: for validation runs (d/30, c0 = 10 sqrt(g d); about 30x the cost).

Each preset is the particle spacing over the depth and the scheme's settings (a dict for
``solver.schemes.scheme_from``)."""
PRESETS = {
    "fast": {"dx_over_depth": 1 / 10, "scheme": {"c0_factor": 5.0, "cfl": 0.4, "alpha": 0.01,
                                                  "delta": 0.07}},
    "accurate": {"dx_over_depth": 1 / 30, "scheme": {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.02}},
}
