"""Solver presets for the environments, chosen from the speed-against-error runs in
docs/results.md ("A new fast preset").

``fast``: what the environments use by default -- coarse enough for RL (d/10: WaveMachine-v0
runs about 150 env steps per second on one core, docs/results.md "The fast path's pairs within
H and packed rows"). Its dissipation (artificial viscosity
alpha = 0.005,
density diffusion delta = 0.05) was picked from a documented grid around the old preset
(alpha = 0.05, delta = 0.1; then 0.01 / 0.07) as the lowest that keeps a still d/10 tank
within 1 % of sqrt(g d) (the still-tank bound) and the hard cases stable: with the
energy-consistent walls regular waves (kd 1.37) lose 1.5 % of their height per wavelength
(~9 % with the old preset), arrive 3-4 % under Biesel three depths out, and sloshing mode 1
damps with zeta 0.0018 (12 periods; docs/results.md, "Energy-consistent walls").
Its time step is twice the solver's default (Courant number 0.8 instead of 0.4, session 19):
at d/10 and c0 = 5 sqrt(g d) the doubled step changed the linear absorber's WaveAbsorb-v0
return by 0.2 %, the sloshing modes' damping and periods by the measurement's noise and the
waves' loss from 1.53 to 1.75 % per wavelength, for 1.7-1.8x the env steps per second, and
every hard case at this preset holds at 0.8 (docs/results.md, "The fast preset's time step";
the scenes' own settings, c0 = 10 v_ref with impacts, do not: they keep 0.4).
Its sound speed is c0 = 7 sqrt(g d) (5 before session 20): at d/10 the low sound speed was a
large part of the paddles' near-field deficit (H three depths out now within 4 % of Biesel for
piston and flap at kd 0.8 and 1.37: -3.1 ... -1.5 % against -4.8 ... -2.7 %), of mode 1's
period error (+1.40 -> +0.56 %) and of the still tank's currents and surface ripple (halved),
for 1.29x the solver steps. The linear absorber's WaveAbsorb-v0 return moved toward d/30's
(-19.8 -> -12.0 %), its WaveAbsorb-v1 return did not (-7.9 -> -8.9 %; v1's reward leaves out
the mean level, where most of v0's sensitivity was) (docs/results.md, "The absorber's d/10 gap
split, and the sound speed").
``accurate``: for validation runs (d/30, c0 = 10 sqrt(g d), and since session 28 the walls'
renormalised pressure gradient, ``wall_pressure_gradient="renormalised"``; without the option
about 80x the fast preset's 0.18 wall s per simulated second on the wave-decay flume, session
27, and the option costs 1.01-1.07x that). The option brings the narrow 3-D channel's
standing-wave period within 2.5 % (+2.48 % against +6.70 % without) and the wave three depths
out within 3 % of Biesel (-2.3 % against -3.1 %, one gauge, which scatters by +-1.5 %),
damps sloshing the same within the measurement's scatter and loses 2.00 % of a regular wave's
height per wavelength (1.93 % without); it passes every long hard case since the
continuation is off where a flap meets the floor off square (``walls.hinge_weight``: the
flap hinge at +-27 degrees compressed 5.87 % over 30 s with it, bound 5 %; 4.12 % now)
(docs/results.md, "The flap hinge"; "A film particle's density"). The fast preset's alpha 0.005 and delta 0.05 at d/30 would take the
waves' loss to 1.23 %, but then a 3-D dam break and a dam break into the far wall compress
beyond their hard-case bounds, so it keeps alpha 0.02 and delta 0.1 (docs/results.md, "The
accurate preset's decay, split"); the waves preset's dissipation and shifting at d/20 would
keep the waves (6 % lost over 8 wavelengths, at 0.38x the cost) but fail hard cases
(docs/results.md, "An accurate preset with shifting, tried").
``waves``: the fast preset with particle shifting (``shifting=1``, set in smoothly within H
of a wall, ``shifting_walls="taper"``), for waves that must travel many wavelengths at d/10 (a
long flume, a far-field gauge): regular waves lose 0.60 / 0.46 % of their height per
wavelength at kd 1.37 (piston / flap; the fast preset 1.74 / 1.61 %) and 1.79 / 1.96 % at kd
0.8 (2.38 / 2.49 %), and arrive at the first gauge three depths out within 4 % of Biesel
(-3.9 / -3.9, -2.9 / -1.2 %; one gauge scatters by +-1.5 %, and WaveMachine-v0's probe reads
-5.3 % against the fast preset's -4.1 %; a fit over 13 gauges puts it at -2.7 / -2.5, -2.1 /
-1.1 % against the fast preset's -3.1 / -3.7, -1.5 / -1.7 %); at d/20 the piston at kd 1.37 loses 0.49 %. Sloshing modes 2-3 damp less (zeta
0.0035 / 0.0044 against 0.0042 / 0.0061), mode 1 a little more (0.0024 against 0.0019; the
12-period figure scatters by ~0.001); a still tank's currents over its first seconds are twice
the fast preset's (0.36 % of sqrt(g d), bound 1 %); every fast-preset hard case holds (the flap
hinge 10.0 % against its bound 10.2 %). It costs 0.81x the fast preset's particle-steps per
second on one thread (WaveMachine-v0 59 against 71 env steps/s), measured before the 2-D fast
path; since it (session 25) WaveMachine-v0 runs 79 against 88 env steps/s on one thread
(0.90x), 142 against 168 on two. Measured with the bands unshifted (``"none"``, the preset's first form): it does not
bring the WaveAbsorb-v0 returns nearer d/30's (the linear absorber's d/10 return -12.3 % from
its d/30 value, -12.0 % at the fast preset; the zero policy's +11.7 % against +3.4 %), so the
environments keep ``fast`` by default; without the pairs' artificial viscosity (alpha 0) it
looked better at d/10 but lost twice as much at d/20, so it keeps alpha 0.005
(docs/results.md, "Shifting without the walls' bands").

Each preset is the particle spacing over the depth and the scheme's settings (a dict for
``solver.schemes.scheme_from``)."""
PRESETS = {
    "fast": {"dx_over_depth": 1 / 10, "scheme": {"c0_factor": 7.0, "cfl": 0.8, "alpha": 0.005,
                                                  "delta": 0.05}},
    "waves": {"dx_over_depth": 1 / 10, "scheme": {"c0_factor": 7.0, "cfl": 0.8, "alpha": 0.005,
                                                   "delta": 0.05, "shifting": 1.0,
                                                   "shifting_walls": "taper"}},
    "accurate": {"dx_over_depth": 1 / 30, "scheme": {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.02,
                                                      "wall_pressure_gradient": "renormalised"}},
}
