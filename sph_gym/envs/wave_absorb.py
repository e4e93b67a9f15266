"""WaveAbsorb-v0: take the energy out of a disturbed tank with the wall."""
import math

import numpy as np

from solver import theory
from solver.theory import wavenumber
from solver.checks import check_choice, check_range

from ..presets import PRESETS
from .flume import FlumeEnv

DISTURBANCES = ("slosh", "hump", "paddle")
# what the far paddle of the "paddle" disturbance makes (solver.wavegen)
INCIDENT_MOTIONS = ("sine", "second_order", "jonswap", "pierson_moskowitz")
# "surface": the surface's potential energy (WaveAbsorb-v0); "surface_waves": the same about
# the surface's mean level (the wall's displacement raises the mean level: not a wave), over
# linear theory's E_0
# "modal_energy" (backend="linear" only): the model's exact wave energy, kinetic included
# (``LinearTank.wave_energy``)
# "wave_energy": the wave energy, kinetic included, from the surface the bins measure
# (``solver.modal.SurfaceWaveEnergy``: each resolved mode's amplitude and rate, the wall's own
# flow taken out; the rates from the particles' velocities drifted over +-half a control
# interval), on both backends. Two earlier kinetic measures were dropped: the particles'
# kinetic energy counts the flow the wall drives and the weakly compressible fluid's breathing
# after the wall's jerks (the model's best command sequence scored -100 in SPH with it against
# -29.6 with the surface energy), and a mode-1 fit to the bins' rates swung 0.03-2.6 E_0 with
# the wall parked; the transform over all resolved modes, each weighted by 1 / w_n^2, reads
# the parked tank's energy within a few per cent (docs/results.md, "The wave energy reward")
# "reflected" (disturbance="paddle", regular incident waves): the waves the agent's wall sends
# back, separated from the incident ones at a three-gauge array mid-tank (Mansard & Funke 1980,
# at the incident period and its first REFLECTION_HARMONICS multiples, over the last incident
# period: ``solver.diagnostics.regular_wave_separation``), sum_n |A_R,n|^2 over the incident
# wave's nominal a_i^2 -- Kr^2 when the wall reflects at the incident period only (the
# harmonics count so that a wall making waves at 2w or 3w is not rewarded for it)
REWARDS = ("surface", "surface_waves", "modal_energy", "wave_energy", "reflected")
# the separation's gauges: x_1 = length / 2 - L / 8, then x_1 + L / 10 and x_1 + L / 4
# (L the incident wavelength; the spacings of solver.validation.awas_reflection)
REFLECTION_GAUGE_SPACINGS = (0.0, 0.1, 0.25)
REFLECTION_HARMONICS = 3
# the reflected waves' window: "period" (v0 of the reward): one incident period, harmonics 1-3;
# "two_periods": two incident periods, so the separation has the half harmonics too (w/2, w,
# 3w/2, ..., 3w: REFLECTION_HARMONICS * 2 columns, each read back through the gauges' hat),
# and the residual the fit leaves (waves at any other frequency, at the four gauges) counts
# as reflected energy as well, 2 rms^2, as the hat reads it (above 3 w it attenuates: a 4 w
# wave counts at 5 % of its energy at d/10, T 1 s)
REFLECTION_WINDOWS = ("period", "two_periods")
# "two_periods" reads four gauges at these offsets from the first, in depths (0.06, 0.42,
# 0.66 m at 0.3 m), the array centred mid-tank: the spacings that best condition the separation of all six columns over periods
# 1.0-1.4 s at 0.3 m (a grid search; the worst column's sqrt(1 - |sum E^2|^2 / P^2) is 0.66,
# where the three-gauge array of "period" falls to 0.006 at 3 w near T = 1.01 s)
REFLECTION_GAUGE_DEPTHS_2T = (0.0, 0.2, 1.4, 2.2)
HUMP_MODES = 8            # sloshing modes the "hump" is decomposed on
HUMP_CENTRE = (0.3, 0.9)  # range of the hump's centre, fractions of the tank length
# "rising": flat, each mode's velocity field (v0: the modes peak at different times, so the
# hump never forms as such); "raised": the surface starts as the hump, at rest
HUMP_STARTS = ("rising", "raised")


def _range_or_value(name, value, lo, hi):
    """(nominal value, (lo, hi) or None) of a setting given as a number or a (lo, hi) pair:
    the nominal value of a range is its upper end (what sizes the tank and the far paddle)."""
    if np.ndim(value) == 0:
        check_range(name, value, lo, hi, lo_open=True)
        return float(value), None
    try:
        a, b = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or a (lo, hi) pair, got {value!r}") from None
    check_range(f"{name} (lower end)", a, lo, hi, lo_open=True)
    check_range(f"{name} (upper end)", b, a, hi)
    return b, (a, b)


def _reflection_window(kind, period):
    """(window s, harmonics) of the reflected waves' separation: one period and harmonics
    1..REFLECTION_HARMONICS, or two periods and twice as many (the half harmonics)."""
    if kind == "two_periods":
        return 2.0 * period, 2 * REFLECTION_HARMONICS
    return period, REFLECTION_HARMONICS


class WaveAbsorbEnv(FlumeEnv):
    """
    ## Description
    A closed 2-D SPH tank (depth ``depth``, length ``length``, no absorbing zone) whose wall
    at x = 0 is an active absorber driven by the agent. Each episode starts disturbed and the
    agent must take the wave energy out through the wall. Doing nothing leaves the waves
    sloshing (SPH's numerical viscosity damps them only slowly); the classic linear absorber,
    wall velocity ``U = -sqrt(g/d) eta_wall`` (moving with the shallow-water particle velocity
    of a wave arriving at the wall; ``agents.baselines.LinearAbsorber``), removes most of it.

    ## Action Space
    As WaveMachine-v0: ``Box(-1, 1, (1,), float32)``, the wall velocity command as a fraction
    of ``max_speed``, ramped over the control interval, within ``max_accel`` and
    +-``max_stroke``; clipped; NaN/inf or a wrong shape raise ValueError.

    ## Observation Space
    ``Box(float32)`` of ``n_bins + 3`` values: the ``n_bins`` surface elevations eta/d (in
    [-1, 3]), wall position / max_stroke and velocity / max_speed (in [-1, 1]), and the energy
    the reward counts over the initial disturbance energy (in [0, 4]).

    ## Rewards
    ``r = -E_s / E_0``: the surface (potential) energy ``E_s = rho g / 2 * sum(eta^2 dx) * width``
    of the height field, over the energy ``E_0`` put in by the disturbance. A standing wave
    trades E_s against kinetic energy, so undisturbed sloshing averages about -1/2 per step and
    a calm tank 0. Clipped to [-4, 0].

    ``reward="wave_energy"`` (v3): E = the wave energy above the still tank, kinetic part
    included, from the surface the bins measure (``solver.modal.SurfaceWaveEnergy``): each
    mode the bins resolve, n = 1..n_bins-1, from the bins' cosine transform of the elevations
    and of their rates (SPH: the particles' velocities drifted +-dt/2), rho g L / 4 (A_n^2 +
    (A_n' - t_n c_n U)^2 / w_n^2), the wall's own flow (its velocity U, the mode's coupling
    c_n, the bins' transfer t_n) taken out. An untouched mode scores about -1 at every step
    (not -1/2 on average with a sin^2 swing), a calm tank 0; with the wall parked the SPH
    estimate scatters 2-3 % of E_0 about its smooth decay at d/10 (docs/results.md, "The wave
    energy reward"). ``info["kinetic_energy"]`` is its kinetic part. Not with "paddle".

    ``reward="reflected"`` (disturbance "paddle" with regular incident waves only): the waves
    the agent's wall sends back, ``r = -min(sum_n |A_R,n|^2 / a_i^2, 4)``, a_i the incident
    wave's nominal amplitude and A_R,n the reflected amplitudes at the incident period and its
    second and third harmonics, separated from the incident waves at three gauges mid-tank
    (x_1 = length/2 - L/8, x_1 + L/10, x_1 + L/4; ``REFLECTION_GAUGE_SPACINGS``) over the last
    incident period (Mansard & Funke 1980 in the time domain,
    ``solver.diagnostics.regular_wave_separation``); 0 until a period has been recorded. A
    perfect absorber scores 0 (linear theory: a piston can cancel a regular wave's reflection
    exactly), a still wall about -1 per step once the reflection is back (the tank between it
    and the generating paddle resonates: more). The task value of the observation is this
    ratio; ``info`` adds ``reflection_coefficient`` (first harmonic, measured |A_R|/|A_I|),
    ``reflected_amplitude``, ``incident_amplitude`` (m; None until a period has been
    recorded) and ``reflected_energy_ratio``. On the
    default incident wave the classic absorbers already reach Kr 0.06-0.07 (return -2.2 / -2.4
    over 10 s against the still wall's -89, d/10): no headroom there; with ``max_stroke`` 5 mm
    they reach Kr 0.35-0.37 (docs/results.md). A measure of the reflection more than a training
    reward yet: waves the wall makes at other frequencies than the incident period's first
    three harmonics are mostly not counted over a one-period window (of a wave at 0.25 / 0.5 /
    1.5 / 2.5 w about 6 / 31 / 71 / 9 % of its energy is), so an agent could make a seiche for
    free; score a learned policy on the surface reward too.

    ## Starting State
    The settled still tank (cached), then a disturbance drawn from ``self.np_random`` and
    imposed as the linear-theory velocity field (the surface is flat at t = 0 and rises), or
    incident waves:
    * ``"slosh"``: one sloshing mode n ~ U{1, 2, 3} of amplitude ~ U(amplitude_range) x depth;
    * ``"hump"``: a Gaussian hump of random amplitude and centre (in [0.3, 0.9] length, width
      ~ depth), decomposed on the first 8 sloshing modes. ``hump_start="rising"`` (v0): each
      mode started flat with the velocity field that raises it to its share of the hump (the
      modes peak at different times, so the hump itself never forms); ``"raised"`` (v1): the
      surface starts as the hump, at rest (SPH: the particles moved by linear theory's
      displacement of each mode at its crest, with its pressure), and E_0 is its potential
      energy.
    * ``"paddle"``: a Biesel sine piston replaces the far wall and sends regular waves of
      ``incident_height`` (default 0.06 d) and ``incident_period`` (default 1.2 s at 0.3 m)
      toward the agent's wall; E_0 is then the energy of that wave filling the tank,
      ``rho g H^2 / 8 * length``, so a perfect absorber scores about -1/2 per step (the incident
      wave stays) and a fixed wall about -1 (a standing wave of twice the height).
      ``incident_motion`` picks the far paddle's motion: "sine" (default), "second_order"
      (second-order regular waves), or an irregular sea, "jonswap" / "pierson_moskowitz",
      with Hm0 = ``incident_height`` and Tp = ``incident_period``, its phases drawn from
      ``self.np_random`` at every reset (E_0 = rho g Hm0^2 / 16 * length); with
      ``incident_order=2`` that sea is generated to second order (``wavegen.Spectral``: the
      pairs' sub- and superharmonic paddle motion, recomputed for each draw of phases).
    ``reset(options={"mode": n, "amplitude": a, "centre": x})`` fixes the draw: ``amplitude``
    in metres, or ``relative_amplitude`` as a fraction of the depth (the units of
    ``amplitude_range``), at most 0.15 depth; ``centre`` in metres.

    ## Episode End
    ``truncated`` after ``episode_seconds`` (default 10 s); never ``terminated``. Solver failures
    raise ``solver.SimulationError``.

    ## Versions
    * v3: v2 with ``reward="wave_energy"`` (E the wave energy, kinetic part included, from the
      bins: see Rewards); the last observation value is E / E_0.
    * v2: v1 with ``reset_rate="velocity"``: the first observation's rates are the surface's
      rates from the particles' velocities (v1's are 0, so a "slosh" that starts flat and rising reads as still
      water at reset, whatever its mode and amplitude).
    * v1: ``hump_start="raised"`` (the "hump" disturbance starts as the hump, at rest),
      ``reward="surface_waves"`` (E = the surface's potential energy about its mean level:
      the mean level's rise by the wall's displacement is not a wave; E_0 linear theory's,
      the same for both backends; an untouched mode averages -1/2 per step), ``observe_rate=True`` (the bins' rates over the
      last interval follow the elevations) and ``time_feature=True`` (time / episode_seconds
      before the task's value): 2 n_bins + 4 values.
    * v0: the defaults above (the surface's potential energy; E_0 from the SPH particles'
      kinetic energy at reset).

    ## Arguments
    The flume base's (``dim``, ``dx``, ``depth`` (0.3 m), ``length`` (default 4 x depth),
    ``control_dt``, ``episode_seconds``, ``n_bins``, ``preset``, ``max_stroke`` (0.05 m),
    ``max_speed`` (0.3 m/s), ``max_accel`` (3 m/s^2), ``cache_dir``, ``threads``), plus
    ``disturbance`` ("slosh", "hump" or "paddle"), ``amplitude_range`` (fraction of depth,
    default (0.03, 0.08), at most 0.15), ``modes`` (the sloshing modes "slosh" draws from,
    default (1, 2, 3)), ``reward`` ("surface", "surface_waves", "wave_energy", "modal_energy": the
    linear model's exact wave energy, kinetic included, for training on ``backend="linear"``,
    or "reflected": see Rewards), ``observe_rate`` and
    ``time_feature`` (see Versions), ``reset_rate`` ("zero", the default, or "velocity": the
    first observation's rates, for which there is no interval yet, are the surface's
    rate from the particles' velocities, drifted over +-dt/2 (the modes' on the linear backend), so a
    mode that starts flat and rising is seen at reset; with "zero" every "slosh" start gives
    the same first observation; needs ``observe_rate``), ``hump_start`` ("rising" or "raised"; how the "hump"
    disturbance starts, see Starting State), ``backend`` ("sph" or "linear": the modal model of
    ``solver.modal``, with ``linear_modes`` (32), ``linear_zeta`` (0) and ``linear_substep``
    (0.01 s); "slosh" and "hump" only), and for "paddle" ``incident_height`` (m, below half
    the breaking height), ``incident_period`` (s) and ``incident_motion``;
    ``incident_absorption`` (False: the far paddle only generates, so what the agent's wall
    sends back is re-reflected; True: it generates with active absorption,
    ``solver.wavegen.Absorbing``, and the default length is rounded up to whole d/10), with
    which ``incident_period`` and ``incident_height`` may be (lo, hi) ranges drawn at every
    reset (regular waves); and ``reflection_window`` ("period", or "two_periods": the
    reflected reward over two periods with the half harmonics, the fit's residual and four
    gauges, as ``ReflectAbsorbEnv``).

    ``info``: ``sim_time``, ``wall_position``, ``wall_velocity``, ``surface_energy`` (J per m
    of span in 2-D), ``initial_energy``, ``substeps``, ``max_density_error``.
    """

    def __init__(self, render_mode=None, *, disturbance="slosh", amplitude_range=(0.03, 0.08),
                 depth=0.3, length=None, incident_height=None, incident_period=None,
                 incident_motion="sine", reward="surface", modes=(1, 2, 3), hump_start="rising",
                 incident_absorption=False, reflection_window="period", incident_order=1,
                 **kwargs):
        # what made this env, so that its linear twin (sph_gym.bound) can be built alike
        self.init_kwargs = dict(render_mode=render_mode, disturbance=disturbance,
                                amplitude_range=amplitude_range, depth=depth, length=length,
                                incident_height=incident_height, incident_period=incident_period,
                                incident_motion=incident_motion, reward=reward, modes=modes,
                                hump_start=hump_start, incident_absorption=incident_absorption,
                                reflection_window=reflection_window,
                                incident_order=incident_order, **kwargs)
        check_choice("reflection_window", reflection_window, REFLECTION_WINDOWS)
        check_choice("incident_order", incident_order, (1, 2))
        if incident_order == 2 and not (disturbance == "paddle" and incident_motion in
                                        ("jonswap", "pierson_moskowitz")):
            raise ValueError("incident_order=2 applies to an irregular incident sea "
                             "(disturbance='paddle', incident_motion 'jonswap' or "
                             f"'pierson_moskowitz'), got disturbance={disturbance!r}, "
                             f"incident_motion={incident_motion!r} (regular second-order "
                             "waves: incident_motion='second_order')")
        if not isinstance(incident_absorption, bool):
            raise ValueError(f"incident_absorption must be True or False, got {incident_absorption!r}")
        if (incident_absorption or reflection_window != "period") and disturbance != "paddle":
            raise ValueError("incident_absorption and reflection_window apply to "
                             "disturbance='paddle' only")
        if reflection_window != "period" and reward != "reflected":
            raise ValueError("reflection_window applies to reward='reflected' only")
        self.reflection_window = reflection_window
        self.incident_absorption = incident_absorption
        check_choice("disturbance", disturbance, DISTURBANCES)
        check_choice("reward", reward, REWARDS)
        if reward == "modal_energy" and kwargs.get("backend", "sph") != "linear":
            raise ValueError("reward='modal_energy' is the linear model's exact energy: it needs "
                             "backend='linear' (in SPH use 'wave_energy', its reading from the surface)")
        if reward == "reflected" and (disturbance != "paddle"
                                      or incident_motion not in ("sine", "second_order")):
            raise ValueError("reward='reflected' separates regular incident waves from their "
                             "reflection: it needs disturbance='paddle' with incident_motion "
                             f"'sine' or 'second_order', got disturbance={disturbance!r}, "
                             f"incident_motion={incident_motion!r}")
        if reward == "wave_energy" and disturbance == "paddle":
            raise ValueError("reward='wave_energy' takes out the agent's wall's own flow, not a "
                             "far paddle's: it needs disturbance 'slosh' or 'hump', got "
                             "disturbance='paddle' (use reward='reflected' or 'surface_waves')")
        self.reward_kind = reward
        # how the "hump" disturbance starts (v1 registers "raised"; "slosh" and "paddle" do
        # not read it)
        check_choice("hump_start", hump_start, HUMP_STARTS)
        self.hump_start = hump_start
        ar = tuple(float(a) for a in amplitude_range)
        if len(ar) != 2 or not (0 < ar[0] <= ar[1] <= 0.15):
            raise ValueError(f"amplitude_range must be (a_min, a_max) with 0 < a_min <= a_max <= 0.15 "
                             f"(fractions of depth), got {amplitude_range!r}")
        try:
            modes = tuple(int(n) for n in modes)
        except (TypeError, ValueError):
            modes = ()
        if not modes or min(modes) < 1 or max(modes) > 32:
            raise ValueError(f"modes must be a non-empty sequence of sloshing modes in [1, 32] "
                             f"(the 'slosh' disturbance draws one), got {self.init_kwargs['modes']!r}")
        if disturbance != "slosh" and modes != (1, 2, 3):
            raise ValueError("modes applies to disturbance='slosh' only")
        self.modes = modes
        check_range("depth", depth, 0.02, 5.0)
        if disturbance == "paddle" and kwargs.get("backend", "sph") == "linear":
            raise ValueError("disturbance='paddle' needs the far paddle, which backend='linear' "
                             "does not model; use 'slosh' or 'hump' with the linear backend")
        length = 4.0 * depth if length is None else length
        self.disturbance, self.amplitude_range = disturbance, ar
        far = None
        self.incident_period_range = self.incident_height_range = None
        if disturbance == "paddle":
            Ti = math.sqrt(depth / 0.3) * 1.2 if incident_period is None else incident_period
            Hi = 0.06 * depth if incident_height is None else incident_height
            check_choice("incident_motion", incident_motion, INCIDENT_MOTIONS)
            # a (lo, hi) pair: drawn at every reset (regular waves from an absorbing far paddle
            # only: its target is swapped, and what it sends back is absorbed)
            Ti, self.incident_period_range = _range_or_value("incident_period", Ti, 0.1, 60)
            Hi, self.incident_height_range = _range_or_value(
                "incident_height", Hi, 0, 0.5 * theory.breaking_height(
                    self.incident_period_range[0] if self.incident_period_range else Ti, depth))
            if ((self.incident_period_range or self.incident_height_range)
                    and not (incident_absorption and incident_motion == "sine")):
                raise ValueError("incident_period and incident_height ranges need "
                                 "incident_motion='sine' and incident_absorption=True")
            self.incident_height, self.incident_period = float(Hi), float(Ti)
            self.incident_motion = incident_motion
            if incident_absorption:
                # the far paddle generates with active absorption (wavegen.Absorbing): the waves
                # the agent's wall sends back are taken out instead of re-reflected, so the
                # tank does not resonate. Built for the longest period and the largest height
                # of the ranges (its stroke and speed bounds); the episode's target at reset
                key = "hs" if incident_motion in ("jonswap", "pierson_moskowitz") else "height"
                tkey = "tp" if key == "hs" else "period"
                far = {"motion": incident_motion, key: Hi, tkey: Ti, "absorption": True}
                if incident_order == 2:
                    far["order"] = 2
            elif incident_motion == "sine":
                far = (theory.stroke_for_height("piston", Hi, Ti, depth), Ti)
            elif incident_motion == "second_order":
                far = {"motion": "second_order", "height": Hi, "period": Ti}
            else:          # Hs and Tp; the phases are drawn again at every reset
                far = {"motion": incident_motion, "hs": Hi, "tp": Ti}
                if incident_order == 2:
                    far["order"] = 2
            l_min = 1.5 * theory.wavelength(Ti, depth)
            if incident_absorption:
                # a whole number of dx: the start lattice then fills the tank up to the far
                # paddle's face; a gap there settles as a wave that an absorbing paddle chases
                # to the end of its stroke (at d/12, 129.6 dx, it reached it before the first
                # wave). The default, 1.5 of the longest wavelength rounded up, is the same
                # 3.24 m at d/10, d/20 and d/30 at 0.3 m
                q = kwargs.get("dx") or depth * PRESETS[kwargs.get("preset", "fast")]["dx_over_depth"]
                if self.init_kwargs["length"] is None:
                    length = math.ceil(l_min / q - 1e-9) * q
                else:
                    n_dx = length / q
                    if length < l_min - 1e-9 or abs(n_dx - round(n_dx)) > 1e-6:
                        raise ValueError(f"length with incident_absorption must be at least 1.5 "
                                         f"incident wavelengths ({l_min:.4g} m) and a whole number "
                                         f"of dx ({q:.4g} m), got {length!r} ({n_dx:.4g} dx)")
            length = max(length, l_min)
        elif incident_height is not None or incident_period is not None or incident_motion != "sine":
            raise ValueError("incident_height, incident_period and incident_motion apply to "
                             "disturbance='paddle' only")
        super().__init__(render_mode, depth=depth, length=length, absorber=False,
                         reference_period=2.0 * length / math.sqrt(theory.G * depth), far_paddle=far,
                         **kwargs)

        self.e0 = 1.0
        self._e_s = 0.0
        self._e_kinetic = None
        if reward == "wave_energy":
            from solver.diagnostics import bin_half_width
            from solver.modal import SurfaceWaveEnergy
            k = np.arange(1, self.n_bins) * math.pi / self.length
            w_bin = self.length / self.n_bins
            if self.backend == "linear":        # bin means: sinc(k w / 2)
                transfer = np.sinc(k * w_bin / (2 * math.pi))
            else:                               # the SPH hat of half-width b: sinc^2(k b / 2)
                b = bin_half_width(self.sim, w_bin)
                transfer = np.sinc(k * b / (2 * math.pi)) ** 2
            ph = self.scene.physics
            self._wave_energy = SurfaceWaveEnergy(self.length, self.depth, self.paddle,
                                                  self.n_bins, transfer, g=ph.g, rho=ph.rho0,
                                                  width=self.scene.width)
        self._count_from = None       # set at reset (the reflected reward's first counted time)
        # the separation gauges' hat (FlumeEnv.elevation reads sim.probe: +-2 dx); the
        # "two_periods" window corrects its columns for it
        self._gauge_half_width = 2.0 * self.scene.dx if reflection_window == "two_periods" else None
        self._refl = 0.0
        self._sep = None
        if reward == "reflected":
            g = self.scene.physics.g
            rng_T = self.incident_period_range
            # fixed gauges for every episode
            if reflection_window == "two_periods":
                span = REFLECTION_GAUGE_DEPTHS_2T[-1] * self.depth
                self.reflection_gauges = tuple(0.5 * (self.length - span) + f * self.depth
                                               for f in REFLECTION_GAUGE_DEPTHS_2T)
            else:
                lam = theory.wavelength(self.incident_period, self.depth, g)
                x1 = 0.5 * self.length - lam / 8.0
                self.reflection_gauges = tuple(x1 + f * lam for f in REFLECTION_GAUGE_SPACINGS)
            from solver.diagnostics import regular_wave_separation
            # the gauges must separate every harmonic counted, at every period the episodes
            # can have (ValueError naming the one that fails; not for the defaults)
            periods = np.linspace(rng_T[0], rng_T[1], 201) if rng_T else [self.incident_period]
            for T in periods:
                window, harmonics = _reflection_window(reflection_window, T)
                n_check = 2 * harmonics + 1
                regular_wave_separation(np.arange(float(n_check)),
                                        np.zeros((n_check, len(self.reflection_gauges))),
                                        self.reflection_gauges, window, self.depth,
                                        harmonics=harmonics, g=g)

    # ----------------------------------------------------------------- disturbance
    def _mode_velocity(self, x, z, n, amp):
        """Linear standing-wave mode n with eta = amp cos(k x) sin(w t): its velocity at t = 0."""
        return theory.standing_mode_velocity(x, z, n, amp, self.length, self.depth,
                                             self.scene.physics.g)

    def _reset_task(self, options):
        rng = self.np_random
        ph = self.scene.physics
        d, L = self.depth, self.length
        amp = options.get("amplitude")
        rel = options.get("relative_amplitude")
        if amp is not None and rel is not None:
            raise ValueError("give options 'amplitude' (m) or 'relative_amplitude' (fraction of "
                             "depth, the units of amplitude_range), not both")
        if rel is not None:
            amp = float(rel) * d
        if amp is None:
            amp = float(rng.uniform(*self.amplitude_range)) * d
        else:
            amp = float(amp)
            if not (math.isfinite(amp) and 0 < amp <= 0.15 * d):
                raise ValueError(f"options amplitude must be in (0, {0.15 * d:g}] m (0.15 depth; "
                                 f"relative_amplitude in (0, 0.15]), got {amp!r} m")
        if self.disturbance == "paddle":
            given = sorted(set(options) & {"amplitude", "relative_amplitude", "mode", "centre"})
            if given:
                raise ValueError(f"options {given} do not apply to disturbance='paddle' (its "
                                 f"waves are set by incident_height / incident_period)")
            # still tank; the far paddle starts now. E_0: the incident regular wave filling the
            # tank, rho g H^2 / 8 per unit area (its surface energy is half of that)
            if self.incident_absorption:
                self._reset_far_paddle(rng)
            H = self.incident_height
            if self.incident_motion in ("jonswap", "pierson_moskowitz"):
                # a sea of Hm0 = H carries rho g m0 = rho g H^2 / 16 per unit area
                self.e0 = ph.rho0 * ph.g * H * H / 16.0 * self.length * self.scene.width
                far = self.scene.planes[self.sim.plane_index("far paddle")].motion
                # an absorbing far paddle carries the sea as its target
                getattr(far, "target", far).redraw_phases(rng, self.episode_seconds)
            else:
                self.e0 = ph.rho0 * ph.g * H * H / 8.0 * self.length * self.scene.width
            self._disturbance_info = {"incident_height": H, "incident_period": self.incident_period,
                                      "incident_motion": self.incident_motion}
            self._e_s = self._energy()
            if self.reward_kind == "reflected":
                self._gauge_t, self._gauge_eta = [], []
                self._refl, self._sep = 0.0, None
                self._count_from = 0.0
                if self.reflection_window == "two_periods":
                    # counted once the wall's reflection of the incident front (its one-period
                    # ramp's end, at the group velocity: to the wall and back to the farthest
                    # gauge) has filled a whole window: before that every wall scores ~0, and
                    # the steady reference (sph_gym.bound.reflection_reference) would not apply
                    T = self.incident_period
                    cg = theory.group_velocity(T, self.depth, ph.g)
                    window, _ = _reflection_window(self.reflection_window, T)
                    self._count_from = (T + (self.length + max(self.reflection_gauges)) / cg
                                        + window)
                self._record_gauges()
            return
        # the disturbance as sloshing modes {n: amplitude}, each eta_n = a_n cos(k_n x) sin(w_n t)
        if self.disturbance == "slosh":
            n = options.get("mode")
            n = int(self.modes[rng.integers(len(self.modes))]) if n is None else int(n)
            if n < 1:
                raise ValueError(f"options mode must be >= 1, got {n}")
            modes = {n: amp}
            self._disturbance_info = {"mode": n, "amplitude": amp}
        else:
            xc = options.get("centre")
            xc = float(rng.uniform(*HUMP_CENTRE)) * L if xc is None else float(xc)
            xs = np.linspace(0, L, 400)
            hump = amp * np.exp(-((xs - xc) / d) ** 2)
            modes = {n: 2.0 / L * np.trapezoid(hump * np.cos(n * math.pi * xs / L), xs)
                     for n in range(1, HUMP_MODES + 1)}
            self._disturbance_info = {"centre": xc, "amplitude": amp, "hump_start": self.hump_start}
        ph_e0 = 0.25 * ph.rho0 * ph.g * L * self.scene.width * sum(a * a for a in modes.values())
        if self.disturbance == "hump" and self.hump_start == "raised":
            self._raise_surface(modes)
            # linear theory's potential energy of the raised surface (at rest: no kinetic part)
            self.e0 = max(ph_e0, 1e-12)
            self._e_s = self._energy()
            return
        if self.backend == "linear":
            if max(modes) > self.tank.n_modes:
                raise ValueError(f"the disturbance needs mode {max(modes)}; linear_modes must be "
                                 f">= {max(modes)}, got {self.tank.n_modes}")
            for n, a_n in modes.items():
                self.tank.standing_mode(n, a_n)
            # the model's energy is exact: the flat surface's kinetic energy
            self.e0 = max(self.tank.wave_energy() * self.scene.width, 1e-12)
        else:
            x_all = self.sim.state.x
            x, z = x_all[:, 0], x_all[:, -1]
            u = np.zeros_like(x)
            w = np.zeros_like(x)
            for n, a_n in modes.items():
                du, dw = self._mode_velocity(x, z, n, a_n)
                u += du
                w += dw
            v = np.zeros((self.sim.n, self.dim))
            v[:, 0] = u
            v[:, -1] = w
            self.sim.set_velocity(v)
            self.e0 = max(0.5 * self.sim.mass * float(np.sum(u * u + w * w)), 1e-12)
        if self.reward_kind in ("surface_waves", "modal_energy", "wave_energy"):
            # linear theory's energy of the disturbance, the same for both backends (the SPH
            # particles' kinetic energy is 2-9 % below it, a mode-dependent scale)
            self.e0 = max(ph_e0, 1e-12)
        self._e_s = self._energy()

    def _reset_far_paddle(self, rng):
        """The absorbing far paddle's target for this episode: regular waves of a period and
        height drawn from their ranges (if given), starting now over one period; its gain, still
        level and drift correction tuned to that period as the scene builder does."""
        from solver import wavegen
        far = self.scene.planes[self.sim.plane_index("far paddle")].motion
        far.log.clear()          # the updates' log (kept per episode only)
        if self.incident_period_range:
            self.incident_period = float(rng.uniform(*self.incident_period_range))
        if self.incident_height_range:
            self.incident_height = float(rng.uniform(*self.incident_height_range))
        if self.incident_motion != "sine":
            return
        T, H, d, g = self.incident_period, self.incident_height, self.depth, self.scene.physics.g
        far.target = wavegen.regular("piston", d, H, T, ramp=T, start=self.sim.time, g=g)
        far.gain = wavegen.absorption_gain("piston", T, d, g)
        far.level_time, far.drift_time = T, 2.0 * T
        far._next, far._level = self.sim.time, None

    def _raise_surface(self, modes):
        """Start from the surface eta = sum a_n cos(k_n x) at rest: the model's modes at
        elevation a_n; in SPH every particle moved by linear theory's displacement of each mode
        at its crest, zeta = a_n cos(k x) sinh(k z) / sinh(k d) up and
        xi = -a_n sin(k x) cosh(k z) / sinh(k d) along (z above the floor; divergence-free, so
        the particles' volumes -- what the surface measurement sums -- stay and the columns
        under the crest hold more of them), with the pressure of the fluid at rest under that
        surface: the settled one, less rho g zeta, plus rho g a_n cos(k x) cosh(k z) / cosh(k d)
        (zero at the new surface, the standing wave's at its extreme)."""
        L, d = self.length, self.depth
        if self.backend == "linear":
            if max(modes) > self.tank.n_modes:
                raise ValueError(f"the disturbance needs mode {max(modes)}; linear_modes must be "
                                 f">= {max(modes)}, got {self.tank.n_modes}")
            for n, a_n in modes.items():
                self.tank.a[n - 1] += a_n
            return
        ph = self.scene.physics
        st = self.sim.state
        x = st.x.copy()
        z0 = self.scene.tank_lo[-1]
        xs, zb = st.x[:, 0], st.x[:, -1] - z0
        zeta = np.zeros(len(xs))
        p = st.p.copy()
        for n, a_n in modes.items():
            k = n * math.pi / L
            c, sn = np.cos(k * xs), np.sin(k * xs)
            zeta_n = a_n * c * np.sinh(k * zb) / math.sinh(k * d)
            x[:, 0] -= a_n * sn * np.cosh(k * zb) / math.sinh(k * d)
            x[:, -1] += zeta_n
            zeta += zeta_n
            p += ph.rho0 * ph.g * a_n * c * np.cosh(k * zb) / math.cosh(k * d)
        p -= ph.rho0 * ph.g * zeta
        self.sim.set_fluid(x, p)
        self.sim.set_velocity(np.zeros_like(st.v))

    def _surface_energy(self, remove_mean=False):
        eta = self.heights()
        if remove_mean:
            eta = eta - eta.mean()
        dxb = self.length / self.n_bins
        ph = self.scene.physics
        return 0.5 * ph.rho0 * ph.g * float(np.sum(eta * eta)) * dxb * self.scene.width

    def _energy(self):
        """The energy the reward counts (J per m of span in 2-D)."""
        if self.reward_kind == "modal_energy":
            return self.tank.wave_energy() * self.scene.width
        if self.reward_kind == "wave_energy":
            # the rates over an interval centred on now (the particles drifted +-dt/2, as the
            # observation's rates are differences over an interval), the wall's velocity now
            rate = self.sim.surface_rates(self.x_edges, eps=0.5 * self.dt)
            pe, ke = self._wave_energy(self.heights(), rate, self.wall()[1])
            self._e_kinetic = ke
            return pe + ke
        return self._surface_energy(remove_mean=self.reward_kind == "surface_waves")

    def _record_gauges(self):
        """Add the separation gauges' elevations now; keep the last incident period of them,
        and once it is full separate the waves (before that no reflection has been measured:
        reflected energy 0)."""
        kind = getattr(self, "reflection_window", "period")
        T, harmonics = _reflection_window(kind, self.incident_period)
        self._gauge_t.append(self.time)
        self._gauge_eta.append([self.elevation(x) for x in self.reflection_gauges])
        # the shortest window of samples that spans a whole window (T to T + dt, whatever
        # T / dt is)
        while len(self._gauge_t) > 2 and self._gauge_t[-1] - self._gauge_t[1] >= T - 1e-9:
            self._gauge_t.pop(0)
            self._gauge_eta.pop(0)
        if (self._gauge_t[-1] - self._gauge_t[0] < T - 1e-9
                or self.time < (getattr(self, "_count_from", 0.0) or 0.0) - 1e-9):
            return
        from solver.diagnostics import regular_wave_separation
        self._sep = regular_wave_separation(self._gauge_t, self._gauge_eta,
                                            self.reflection_gauges, T, self.depth, toward="-x",
                                            harmonics=harmonics, g=self.scene.physics.g)
        a_i = 0.5 * self.incident_height
        a_r = np.abs(self._sep["reflected_harmonics"])
        b = getattr(self, "_gauge_half_width", None)
        if b:
            # the gauges read the surface through a hat of half-width b, whose transfer at
            # wavenumber k is sinc^2(k b / 2): at d/10 and T 1 s a 3 w wave reads at 0.66 of
            # its amplitude; each column is read back at its own wavenumber
            ks = np.array([wavenumber(T / n, self.depth, self.scene.physics.g)
                           for n in range(1, harmonics + 1)])
            a_r = a_r / np.sinc(ks * b / (2 * math.pi)) ** 2
        e_r = float(np.sum(a_r ** 2))
        if kind == "two_periods":
            # the first harmonic is column 2 of the half-harmonic fit; the residual, in the
            # units of an amplitude squared (a sine of amplitude A has mean square A^2 / 2)
            self._sep = dict(self._sep, a_incident=self._sep["incident_harmonics"][1],
                             a_reflected=self._sep["reflected_harmonics"][1])
            ai1 = abs(self._sep["a_incident"])
            self._sep["kr"] = abs(self._sep["a_reflected"]) / ai1 if ai1 > 0 else float("nan")
            e_r += 2.0 * self._sep["rms_residual"] ** 2
        self._refl = e_r / (a_i * a_i)

    def _after_step(self):
        self._e_s = self._energy()
        if self.reward_kind == "reflected":
            self._record_gauges()

    def _reward(self, a):
        if self.reward_kind == "reflected":
            return -min(self._refl, 4.0)
        return -min(self._e_s / self.e0, 4.0)

    def _task_bounds(self):
        return np.array([0.0]), np.array([4.0])

    def _task_obs(self):
        # the surface's energy (about its mean unless reward="surface"; the reflected energy
        # ratio for reward="reflected"), so a policy sees the same thing on both backends
        if self.reward_kind == "modal_energy":
            return np.array([min(self._surface_energy(remove_mean=True) / self.e0, 4.0)])
        if self.reward_kind == "reflected":
            return np.array([min(self._refl, 4.0)])
        return np.array([min(self._e_s / self.e0, 4.0)])

    def _task_info(self):
        surface = self._e_s if self.reward_kind == "surface" else self._surface_energy()
        out = {"energy": self._e_s, "surface_energy": surface, "initial_energy": self.e0,
               **({"kinetic_energy": self._e_kinetic} if self.reward_kind == "wave_energy" else {}),
               **getattr(self, "_disturbance_info", {})}
        if self.reward_kind == "reflected":
            sep = self._sep
            out.update(reflected_energy_ratio=self._refl,
                       # None until a window has been separated (not NaN: NaN != NaN, and
                       # the same episode's infos must compare equal)
                       reflected_amplitude=abs(sep["a_reflected"]) if sep else None,
                       incident_amplitude=abs(sep["a_incident"]) if sep else None,
                       reflection_coefficient=sep["kr"] if sep else None)
        return out


class StrokeLimitedAbsorbEnv(WaveAbsorbEnv):
    """
    ## Description
    WaveAbsorb with a short stroke: a closed 2-D SPH tank 8 depths long (0.3 m x 2.4 m) sloshing
    in its first mode (a long wave, k d = 0.39, period 2.9 s) of amplitude 5-8 % of the depth,
    and an absorbing wall whose stroke is +-10 mm -- a quarter of what the classic linear absorber
    asks for. The linear absorber saturates at the end of its stroke and stalls there; the
    optimum (``sph_gym.bound``) moves the wall in phase with the wave while keeping it inside
    its stroke, and scores about 20 % better than the best-tuned absorber in linear theory
    (-25.86 against -32.16 on seeds 1000-1029). Here there is room for a learned controller.

    ## Action Space
    ``Box(-1, 1, (1,), float32)``: the wall's velocity command as a fraction of ``max_speed``
    (0.3 m/s), ramped over the control interval within ``max_accel`` (3 m/s^2) and the stroke
    +-``max_stroke`` (0.01 m; the wall brakes to stop at its ends).

    ## Observation Space
    ``Box(float32)`` of ``2 n_bins + 4`` values (n_bins = 32):

    | index | observation | range |
    |---|---|---|
    | 0 ... n_bins-1 | surface elevation eta/d per bin | [-1, 3] |
    | n_bins ... 2 n_bins-1 | surface rate (d eta/dt) / sqrt(g d) over the last interval (at reset 0, or from the particles' velocities with ``reset_rate="velocity"``) | [-3, 3] |
    | 2 n_bins | wall position / max_stroke | [-1, 1] |
    | 2 n_bins + 1 | wall velocity / max_speed | [-1, 1] |
    | 2 n_bins + 2 | time / episode_seconds | [0, 1] |
    | 2 n_bins + 3 | surface energy about the mean / E_0 (v2: the wave energy / E_0) | [0, 4] |

    With the rate the observation carries the modes' phases (a height field alone does not).

    ## Rewards
    ``r = -min(E / E_0, 4)``: E the surface's potential energy about its mean level,
    rho g / 2 sum_b (eta_b - mean eta)^2 dx_b (the wall's displacement raises the mean level:
    not a wave), ``E_0`` the disturbance's energy in linear theory, rho g L a^2 / 4 per metre of
    span: the untouched mode averages -1/2 per step (its energy is potential half the time).
    Measured from the surface on both backends alike.

    v2: ``reward="wave_energy"``, E the whole wave energy above the still tank, kinetic part
    included, from the bins' elevations and rates (see ``WaveAbsorbEnv``, Rewards): the
    untouched mode scores about -1 at every step (the numerical damping aside), a calm tank 0;
    the last observation value is that ratio.

    ## Starting State
    The settled still tank with the velocity field of mode 1 (``modes``), flat and rising,
    amplitude a ~ U(0.05, 0.08) x depth; ``reset(options={"mode": 1, "amplitude": a})``.

    ## Episode End
    ``truncated`` after 10 s (200 steps); never ``terminated``.

    ## Arguments
    Those of ``WaveAbsorbEnv``, with these defaults: ``length`` 8 x depth, ``max_stroke`` 0.01,
    ``modes`` (1,), ``amplitude_range`` (0.05, 0.08), ``reward`` "surface_waves",
    ``observe_rate`` and ``time_feature`` True. ``backend="linear"`` runs the same task on the
    linear modal model (``solver.modal``; thousands of steps per second) for pre-training.

    ## Versions
    * v2: v1 with ``reward="wave_energy"`` (the wave energy, kinetic part included: see
      Rewards); its tuned absorber re-tuned on that reward.
    * v1: ``reset_rate="velocity"``: the first observation's rates are the surface's
      rates from the particles' velocities, so the rising mode is seen at reset.
    * v0: the first observation's rates are 0 (every episode's first observation is the still
      tank's).

    ## Example
        >>> import gymnasium as gym, sph_gym
        >>> from sph_gym.bound import optimal_control_bound
        >>> env = gym.make("sph_gym/StrokeLimitedAbsorb-v1", backend="linear")
        >>> obs, info = env.reset(seed=0)
        >>> optimal_control_bound(env, seed=0).value      # the best return the model allows
    """

    def __init__(self, render_mode=None, *, depth=0.3, length=None, max_stroke=0.01, modes=(1,),
                 amplitude_range=(0.05, 0.08), reward="surface_waves", observe_rate=True,
                 time_feature=True, **kwargs):
        length = 8.0 * depth if length is None else length
        super().__init__(render_mode, depth=depth, length=length, max_stroke=max_stroke,
                         modes=modes, amplitude_range=amplitude_range, reward=reward,
                         observe_rate=observe_rate, time_feature=time_feature, **kwargs)


class ReflectAbsorbEnv(WaveAbsorbEnv):
    """
    ## Description
    Absorb regular waves with a short stroke, scored on the waves the wall sends back. A closed
    2-D SPH tank (0.3 m deep, 1.5 of the longest incident wavelengths long: 3.24 m) whose far
    end is a piston wave generator with active absorption (``solver.wavegen.Absorbing``): it
    sends regular waves toward the agent's wall at x = 0 and takes out what comes back, so the
    tank does not resonate and every wave measured travelling away from the wall was made or
    reflected by it. Each episode draws the incident period from ``incident_period`` (1.0-1.4 s
    at 0.3 m, k d 1.37-0.88) and its height from ``incident_height`` (0.05-0.07 d). The wall's
    stroke is +-5 mm, where cancelling the reflection takes +-6 to +-12 mm (a_i / m, Biesel's
    m = H/S): the classic absorber saturates (Kr 0.21-0.66 in SPH at d/10 over the
    evaluation seeds 1000-1029, at the last step); a still wall reflects the waves whole (Kr
    0.90-0.98). The best steady motion within
    the stroke (``sph_gym.bound.reflection_reference``) is the task's reference.

    ## Action Space
    ``Box(-1, 1, (1,), float32)``: the wall's velocity command as a fraction of ``max_speed``
    (0.3 m/s), ramped over the control interval within ``max_accel`` (3 m/s^2) and the stroke
    +-``max_stroke`` (0.005 m).

    ## Observation Space
    ``Box(float32)`` of ``2 n_bins + 4`` values (n_bins = 32): the bins' elevations eta/d
    ([-1, 3]), their rates (d eta/dt) / sqrt(g d) over the last interval ([-3, 3]), wall
    position / max_stroke and velocity / max_speed ([-1, 1]), time / episode_seconds
    ([0, 1]) and the reflected energy ratio of the reward ([0, 4]).

    ## Rewards
    ``r = -min(E_R / a_i^2, 4)``, a_i the incident wave's nominal amplitude and E_R the
    reflected waves' energy in amplitude-squared units: the waves travelling away from the wall
    at the incident frequency w, its half harmonics and harmonics up to 3 w (w/2, w, 3w/2, ...,
    3w), separated from the incident ones at four gauges mid-tank (0.2, 1.4 and 2.2 depths
    from the first: ``REFLECTION_GAUGE_DEPTHS_2T``, well conditioned for every column over the period
    range) over the last two incident periods (Mansard & Funke 1980 in the time domain,
    ``solver.diagnostics.regular_wave_separation``), each column corrected for the gauges'
    hat (+-2 dx: a 3 w wave reads at 0.66 of its amplitude at d/10 and T 1 s), plus what that fit leaves
    unexplained, 2 rms^2 (waves at any other frequency, through the hat: above 3 w they count
    only in part, a 4 w wave at 5 % of its energy at d/10 and T 1 s). Counted (else 0) from T + (length + x_far) / c_g + 2 T on
    (x_far the farthest gauge): the wall's reflection of the incident front has come back past
    every gauge and filled the window (8.25-8.6 s at 0.3 m: 229-236 counted steps). A still
    wall scores about -1 per counted step, a perfect absorber 0. ``info`` adds
    ``reflection_coefficient`` (w's |A_R| / |A_I|), ``reflected_amplitude``,
    ``incident_amplitude`` (m; these three None before the reward is counted),
    ``reflected_energy_ratio``, ``incident_period`` and ``incident_height``.

    ## Starting State
    The settled still tank; the far paddle starts the episode's wave at reset (ramped over
    one period). ``reset(seed=...)`` draws the period and height from ``self.np_random``.

    ## Episode End
    ``truncated`` after 20 s (400 steps); never ``terminated``.

    ## Arguments
    Those of ``WaveAbsorbEnv``, with these defaults: ``disturbance`` "paddle", ``reward``
    "reflected", ``reflection_window`` "two_periods", ``incident_absorption`` True,
    ``incident_period`` (1.0, 1.4) x sqrt(depth / 0.3) s and ``incident_height`` (0.05, 0.07) x
    depth (a number instead of a pair fixes it), ``max_stroke`` 0.005, ``episode_seconds`` 20,
    ``observe_rate`` and ``time_feature`` True. SPH only (the modal model has no far paddle).
    Every episode starts from the settled still tank, so the first observation's rates are 0
    with either ``reset_rate`` (with "velocity" the still tank's noise): no v1 for them.

    ## Example
        >>> import gymnasium as gym, sph_gym
        >>> from sph_gym.bound import reflection_reference
        >>> env = gym.make("sph_gym/ReflectAbsorb-v0")
        >>> obs, info = env.reset(seed=0)
        >>> reflection_reference(env).ratio     # the best steady reflected energy ratio
    """

    def __init__(self, render_mode=None, *, depth=0.3, incident_period=None, incident_height=None,
                 max_stroke=0.005, episode_seconds=20.0, observe_rate=True, time_feature=True,
                 **kwargs):
        scale = math.sqrt(depth / 0.3)
        Tr = (1.0 * scale, 1.4 * scale) if incident_period is None else incident_period
        Hr = (0.05 * depth, 0.07 * depth) if incident_height is None else incident_height
        for fixed in ("disturbance", "reward", "incident_motion", "incident_absorption",
                      "reflection_window", "amplitude_range", "modes", "hump_start", "backend"):
            if fixed in kwargs:
                raise ValueError(f"ReflectAbsorb fixes {fixed} (regular waves from an absorbing "
                                 f"far paddle, the reflected reward over two periods, SPH); use "
                                 f"WaveAbsorb-v1 with disturbance='paddle' to change it")
        super().__init__(render_mode, depth=depth, disturbance="paddle", reward="reflected",
                         incident_period=Tr, incident_height=Hr, max_stroke=max_stroke,
                         episode_seconds=episode_seconds, observe_rate=observe_rate,
                         time_feature=time_feature, incident_absorption=True,
                         reflection_window="two_periods", **kwargs)
