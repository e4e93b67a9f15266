"""Scene builders: the source paper's three scenes (its section 7), wave flumes, and validation
scenes. Each returns a validated ``Scene``; every argument is checked (``ValueError`` naming it)
before anything is allocated.

The paper's setup (10,000 particles, 25-45 litres, rho0 = 1000 kg/m^3) is the 3-D default of
``dam_break``, ``double_dam_break`` and ``wave_machine``; 2-D defaults are flumes and tanks of the
validation literature (Martin & Moyce 1952 for the dam break).
"""
import math
from dataclasses import dataclass

from . import wavemakers
from .checks import check_choice, check_dim, check_keys, check_range
from .motion import TRANSLATE, Commanded, Prescribed, Sine, Static
from .scene import Absorber, FluidBlock, Plane, Scene, physics_from
from .schemes import scheme_from
from .theory import G, wavelength

MARTIN_MOYCE_A = 0.05715   # m: the 2.25 in column base of Martin & Moyce (1952)
# a flume's absorbing zone: peak damping rate over the wave's angular frequency (too strong
# a zone reflects like a wall; 2 omega damps a wave within the zone while the quadratic ramp
# keeps the reflection at its start small; 5 omega reflected ~10 %)
ABSORBER_SIGMA_OVER_OMEGA = 2.0
# the wave machine's default Courant number per wavemaker (its scheme's other defaults are the
# scenes' alpha 0.02, delta 0.1, c0 = 10 sqrt(g d)): a piston's waves are as accurate at 0.8
# as at the scheme's 0.4 for half the steps (d/20 Biesel -2.99 against -3.01 %; the paper's
# 3-D machine's density error 1.02 % at both, its wave 31.7 against 31.8 mm; the piston hard
# cases hold at 0.8), while a flap driven to +-27 degrees compresses 6.2 % at 0.8 against its
# 5 % bound at the scene's c0 (docs/results.md, "The fast preset's time step"), so it keeps 0.4
# (as does any wavemaker not listed)
WAVE_MACHINE_CFL = {"piston": 0.8, "flap": 0.4}

_dim = check_dim


def _box_planes(dim, length, width, back=None, back_name="back wall"):
    """Floor, back wall (x = 0, replaced by ``back`` if given), far wall (x = length) and, in
    3-D, side walls at y = 0 and y = width."""
    z = (0.0,) * dim
    up = tuple(1.0 if d == dim - 1 else 0.0 for d in range(dim))
    ex = tuple(1.0 if d == 0 else 0.0 for d in range(dim))
    planes = [Plane(z, up, Static(), "floor"),
              back if back is not None else Plane(z, ex, Static(), back_name),
              Plane(tuple(length if d == 0 else 0.0 for d in range(dim)),
                    tuple(-c for c in ex), Static(), "far wall")]
    if dim == 3:
        planes.append(Plane((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), Static(), "side y=0"))
        planes.append(Plane((0.0, width, 0.0), (0.0, -1.0, 0.0), Static(), "side y=W"))
    return tuple(planes)


def _dx_default(dx, ref, n):
    if dx is None:
        return ref / n
    check_range("dx", dx, 0, lo_open=True)
    return float(dx)


def _box(dim, length, width, height):
    """(length, height) in 2-D, (length, width, height) in 3-D."""
    return (length, height) if dim == 2 else (length, width, height)


def hydrostatic_tank(dim=2, dx=None, depth=0.3, length=0.6, width=0.2, physics=None, scheme=None):
    """Still water of ``depth`` m in a closed tank ``length`` m long (docs/physics.md, "Hydrostatics").
    Default dx = depth/30."""
    _dim(dim)
    check_range("depth", depth, 0, lo_open=True)
    check_range("length", length, 0, lo_open=True)
    check_range("width", width, 0, lo_open=True)
    dx = _dx_default(dx, depth, 30)
    height = 1.5 * depth
    return Scene("hydrostatic_tank", dim, dx, (0.0,) * dim, _box(dim, length, width, height),
                 (FluidBlock((0.0,) * dim, _box(dim, length, width, depth)),),
                 _box_planes(dim, length, width), physics_from(physics), scheme_from(scheme, alpha=0.05, delta=0.1),
                 depth=depth, v_ref=math.sqrt(G * depth),
                 meta=dict(depth=depth, length=length, width=width))


@dataclass(frozen=True)
class CosineSurface:
    """eta(x) = amplitude cos(k x): the initial surface of a standing wave (picklable)."""
    amplitude: float
    k: float

    def __call__(self, x):
        import numpy as np
        return self.amplitude * np.cos(self.k * np.asarray(x))


def standing_wave(dim=2, dx=None, depth=0.5, length=1.0, amplitude=0.02, mode=1, width=0.2,
                  physics=None, scheme=None):
    """Sloshing mode ``mode`` in a closed tank: surface eta = a cos(n pi x / L) at rest at t = 0
    (docs/physics.md, "Sloshing"). Default dx = depth/20; amplitude a in m."""
    _dim(dim)
    check_range("depth", depth, 0, lo_open=True)
    check_range("length", length, 0, lo_open=True)
    check_range("width", width, 0, lo_open=True)
    if not (isinstance(mode, int) and mode >= 1):
        raise ValueError(f"mode must be an integer >= 1, got {mode!r}")
    check_range("amplitude", amplitude, 0, 0.2 * depth, lo_open=True)
    dx = _dx_default(dx, depth, 20)
    k = mode * math.pi / length
    height = 1.5 * depth
    return Scene("standing_wave", dim, dx, (0.0,) * dim, _box(dim, length, width, height),
                 (FluidBlock((0.0,) * dim, _box(dim, length, width, depth),
                             surface=CosineSurface(amplitude, k)),),
                 _box_planes(dim, length, width), physics_from(physics), scheme_from(scheme, alpha=0.02, delta=0.1),
                 depth=depth, v_ref=math.sqrt(G * depth), probes=(0.0, length),
                 meta=dict(depth=depth, length=length, amplitude=amplitude, mode=mode, k=k))


def dam_break(dim=2, dx=None, column_width=None, column_height=None, tank_length=None,
              tank_height=None, width=None, column_depth=None, physics=None, scheme=None):
    """A column of water released at t = 0 against the back wall (the paper's first scene).

    2-D default: Martin & Moyce's (1952) n^2 = 2 column, a = 0.05715 m, 2a high, tank 16 a long
    (dx = a/20). 3-D default: the paper's square container, 0.6 x 0.6 m, with a
    0.25 x 0.25 x 0.5 m column (31 litres) in the corner, 10,000 particles. ``column_depth``
    (3-D, m): the column's extent across the tank (default min(column_width, width), a square
    column in the corner; ``width`` makes a full-width column, Martin & Moyce's channel)."""
    _dim(dim)
    if dim == 2 and width is not None:
        raise ValueError("width applies to dim=3 only (a 2-D tank has unit span)")
    if dim == 2 and column_depth is not None:
        raise ValueError("column_depth applies to dim=3 only (a 2-D column spans the unit span)")
    if dim == 2:
        a = MARTIN_MOYCE_A if column_width is None else column_width
        b = 2 * a if column_height is None else column_height
        L = 16 * MARTIN_MOYCE_A if tank_length is None else tank_length
        Ht = 4 * MARTIN_MOYCE_A if tank_height is None else tank_height
        W = 1.0
    else:
        a = 0.25 if column_width is None else column_width
        b = 0.5 if column_height is None else column_height
        L = 0.6 if tank_length is None else tank_length
        Ht = 0.6 if tank_height is None else tank_height
        W = 0.6 if width is None else width
    for name, val in (("column_width", a), ("column_height", b), ("tank_length", L),
                      ("tank_height", Ht), ("width", W)):
        check_range(name, val, 0, lo_open=True)
    if a >= L:
        raise ValueError(f"column_width must be smaller than tank_length={L}, got {a}")
    if b > Ht:
        raise ValueError(f"column_height must be at most tank_height={Ht}, got {b}")
    if dim == 2:
        dx = _dx_default(dx, a, 20)
        fluid = (FluidBlock((0.0, 0.0), (a, b)),)
        hi = (L, Ht)
    else:
        aw = min(a, W) if column_depth is None else column_depth
        check_range("column_depth", aw, 0, W, lo_open=True)
        dx = _dx_default(dx, (a * aw * b / 10000.0) ** (1 / 3), 1)
        fluid = (FluidBlock((0.0, 0.0, 0.0), (a, aw, b)),)
        hi = (L, W, Ht)
    return Scene("dam_break", dim, dx, (0.0,) * dim, hi, fluid, _box_planes(dim, L, W),
                 physics_from(physics), scheme_from(scheme, alpha=0.05, delta=0.1), depth=None,
                 v_ref=math.sqrt(2 * G * b),
                 meta=dict(column_width=a, column_height=b, tank_length=L, tank_height=Ht))


def double_dam_break(dim=2, dx=None, column_width=None, column_height=None, tank_length=None,
                     tank_height=None, width=None, physics=None, scheme=None):
    """Two columns in opposite corners of a rectangular container, colliding in the middle
    (the paper's second scene). 3-D default: 1.0 x 0.5 m container, two 0.2 x 0.2 x 0.4 m
    columns (32 litres), 10,000 particles; 2-D: 1.0 m long, two 0.2 x 0.4 m columns."""
    _dim(dim)
    a = 0.2 if column_width is None else column_width
    b = 0.4 if column_height is None else column_height
    L = 1.0 if tank_length is None else tank_length
    Ht = 0.6 if tank_height is None else tank_height
    W = (0.5 if width is None else width) if dim == 3 else 1.0
    for name, val in (("column_width", a), ("column_height", b), ("tank_length", L),
                      ("tank_height", Ht), ("width", W)):
        check_range(name, val, 0, lo_open=True)
    if 2 * a >= L:
        raise ValueError(f"column_width must be below tank_length/2={L / 2}, got {a}")
    if b > Ht:
        raise ValueError(f"column_height must be at most tank_height={Ht}, got {b}")
    if dim == 2:
        dx = _dx_default(dx, a, 20)
        fluid = (FluidBlock((0.0, 0.0), (a, b)), FluidBlock((L - a, 0.0), (L, b)))
        hi = (L, Ht)
    else:
        aw = min(a, W / 2)
        dx = _dx_default(dx, (2 * a * aw * b / 10000.0) ** (1 / 3), 1)
        fluid = (FluidBlock((0.0, 0.0, 0.0), (a, aw, b)),
                 FluidBlock((L - a, W - aw, 0.0), (L, W, b)))
        hi = (L, W, Ht)
    return Scene("double_dam_break", dim, dx, (0.0,) * dim, hi, fluid, _box_planes(dim, L, W),
                 physics_from(physics), scheme_from(scheme, alpha=0.05, delta=0.1), v_ref=math.sqrt(2 * G * b),
                 meta=dict(column_width=a, column_height=b, tank_length=L, tank_height=Ht))


def _wave_machine_scheme(scheme, paddle):
    """The wave machine's scheme settings: the scenes' alpha 0.02 and delta 0.1 and, for the
    WCSPH scheme (whose cfl bounds the acoustic step; IISPH's bounds the flow's and keeps its
    own), ``WAVE_MACHINE_CFL``'s Courant number for ``paddle``."""
    defaults = {"alpha": 0.02, "delta": 0.1}
    if scheme is None or (isinstance(scheme, dict) and scheme.get("name", "wcsph") == "wcsph"):
        defaults["cfl"] = WAVE_MACHINE_CFL.get(paddle, 0.4)
    return scheme_from(scheme, **defaults)


# the spectral motions' second-order settings (wavegen.Spectral)
_SPECTRAL_ORDER_KEYS = ("order", "second_order", "method", "n_evanescent")
# wave settings each motion takes (solver.wavegen), beside period / stroke / ramp
_WAVE_KEYS = {
    "sine": ("height",),
    "second_order": ("height", "method"),
    "jonswap": ("hs", "tp", "gamma", "n_components", "f_range", "seed") + _SPECTRAL_ORDER_KEYS,
    "pierson_moskowitz": ("hs", "tp", "n_components", "f_range", "seed") + _SPECTRAL_ORDER_KEYS,
    "focused": ("focus_amplitude", "tp", "focus_x", "focus_t", "gamma", "n_components",
                "f_range", "spectrum") + _SPECTRAL_ORDER_KEYS,
    "commanded": (),
    "absorb": (),
}


def _wave_signal(motion, paddle, depth, period, stroke, ramp, start, wave, g):
    """The ``solver.wavegen`` signal for ``motion`` (None for "sine" / "commanded" /
    "absorb"), from the scene's period (s), first-order stroke (m) and the ``wave`` settings."""
    from . import wavegen
    wm = wavemakers.get(paddle)
    kd = 2 * math.pi / wavelength(period, depth, g) * depth
    if motion == "second_order":
        H = wave.get("height", wm.transfer(kd) * stroke)
        return wavegen.SecondOrder(H, period, paddle, depth, wave.get("method", "full"),
                                   ramp, start, g)
    if motion in ("jonswap", "pierson_moskowitz"):
        kw = {k: wave[k] for k in ("hs", "n_components", "f_range", "seed") + _SPECTRAL_ORDER_KEYS
              if k in wave}
        if motion == "jonswap" and "gamma" in wave:
            kw["gamma"] = wave["gamma"]
        return wavegen.irregular(paddle, depth, tp=wave.get("tp", period), spectrum=motion,
                                 ramp=ramp, start=start, g=g, **kw)
    if motion == "focused":
        kw = {k: wave[k] for k in ("focus_x", "focus_t", "gamma", "n_components", "f_range",
                                   "spectrum") + _SPECTRAL_ORDER_KEYS if k in wave}
        if "focus_amplitude" in wave:
            kw["amplitude"] = wave["focus_amplitude"]
        return wavegen.focused(paddle, depth, tp=wave.get("tp", period), ramp=ramp, start=start,
                               g=g, **kw)
    if motion == "sine":
        H = wave.get("height", wm.transfer(kd) * stroke)
        return wavegen.regular(paddle, depth, H, period, ramp, start, g)
    return None


def wave_machine(dim=2, dx=None, depth=None, length=None, paddle="piston", period=None,
                 stroke=None, absorber=True, absorber_length=None, width=None,
                 motion="sine", max_speed=None, max_accel=None, probes=None, ramp=None,
                 tank_height=None, absorber_sigma=None, far_paddle=None, absorption=None,
                 physics=None, scheme=None, **wave):
    """A wave flume: a wavemaker at x = 0 facing +x, a far wall at x = length, and optionally
    an absorbing zone in front of the far wall.

    paddle: a wavemaker type of ``solver.wavemakers`` ("piston": the wall translates along x;
    "flap": it is hinged on the floor). motion: "sine" (period s, stroke m peak to peak at
    the still-water level, ramped up over ``ramp`` s, default one period) or "commanded" (the
    wall follows velocity commands, ``Simulation.command_wall``, within +-stroke/2,
    ``max_speed`` and ``max_accel``, in the motion's units -- m/s or rad/s; what the
    environments use). absorber_length: default one wavelength (capped at half the flume);
    absorber_sigma: its peak damping rate (1/s), default 2 omega. probes: x positions (m),
    default 2, 3 and 4 depths from the paddle. far_paddle: ``(stroke, period, start)`` puts a
    sine piston (stroke m, period s, at rest until ``start`` s) in place of the far wall,
    sending waves toward x = 0 (requires ``absorber=False``); or a dict ``{"motion":
    "jonswap", "start": s, ...}`` with any wave motion below and its settings, and
    optionally ``"absorption"`` (True or a dict, as ``absorption`` below): the far paddle then
    generates with active absorption (it takes out the waves that come back to it).

    Wave motions (``solver.wavegen``; each takes ``ramp`` and the settings listed, nothing
    else):

    ==================== ================================================================
    ``"sine"``           first-order regular waves; ``height`` (m) instead of ``stroke``
    ``"second_order"``   second-order regular waves (``height`` or ``stroke``, ``method``
                         "full" = with the evanescent modes, Schaffer 1996, default;
                         "progressive" or "depth_mean" = Madsen 1971)
    ``"jonswap"``        irregular waves: ``hs`` m, ``tp`` s (default ``period``), ``gamma``,
                         ``n_components``, ``f_range`` (Hz pair), ``seed``; ``order`` 2
                         for second-order generation (``second_order`` "both" or "sum",
                         ``method``, ``n_evanescent``; ``wavegen.Spectral``)
    ``"pierson_moskowitz"`` the same without ``gamma``
    ``"focused"``        a focused group: ``focus_amplitude`` m (linear crest), ``tp``,
                         ``focus_x`` m from the paddle, ``focus_t`` s, ``spectrum``,
                         ``gamma``, ``n_components``, ``f_range``, ``order`` (as jonswap)
    ``"absorb"``         the paddle only absorbs (needs ``absorption``)
    ==================== ================================================================

    absorption: active absorption at the paddle (``wavegen.Absorbing``): True, or a dict
    with ``gain`` (1/s; default tuned to ``period`` / ``tp``), ``drift_time`` (s, default 2
    periods), ``control_dt`` (s, default 0.02), ``level_time`` (s, the still level's running
    mean, default 1 period), ``gauge_dx`` (the gauge's distance from the paddle's face, in
    dx, default 0) and ``gauge_width_dx`` (its hat's half-width in dx, default 4). The paddle then follows the motion's signal
    within +-``stroke`` (m, default twice the signal's reach) and ``max_speed`` / ``max_accel``.

    2-D default: depth 0.3 m, length 4 m, T = 1 s (kd = 1.37), S = 0.02 m (H = 0.026 m by Biesel),
    dx = depth/20. Scheme defaults: alpha 0.02, delta 0.1 and the Courant number of
    ``WAVE_MACHINE_CFL`` (0.8 for a piston, 0.4 for a flap); ``scheme`` overrides any.
    3-D default: the paper's wave machine -- 0.8 x 0.3 m tank with 0.15 m of
    water (36 litres), 10,000 particles, T = 0.8 s, S = 0.03 m.
    """
    _dim(dim)
    wm = wavemakers.get(paddle)
    check_choice("motion", motion, _WAVE_KEYS)
    allowed = _WAVE_KEYS[motion]
    bad = sorted(set(wave) - set(allowed))
    if bad:
        raise ValueError(f"motion={motion!r} takes no {', '.join(bad)} (its wave settings: "
                         f"{', '.join(allowed) or 'none'})")
    if motion == "absorb" and not absorption:
        raise ValueError("motion='absorb' needs absorption=True (or a dict of its settings)")
    if absorption and motion == "commanded":
        raise ValueError("absorption applies to a wave motion, not to motion='commanded' "
                         "(the caller commands that wall)")
    if "height" in wave and stroke is not None:
        raise ValueError("give height or stroke, not both")
    if "tp" in wave and period is not None:
        raise ValueError("give tp or period, not both (for a spectrum they are the same)")
    spectral = motion in ("jonswap", "pierson_moskowitz", "focused", "absorb")
    if spectral and stroke is not None and not absorption:
        raise ValueError(f"stroke applies to motion={motion!r} only as an absorbing paddle's "
                         f"limit (pass absorption); the spectrum sets the motion")
    phys = physics_from(physics)
    if dim == 2:
        d = 0.3 if depth is None else depth
        L = 4.0 if length is None else length
        T = 1.0 if period is None else period
        S = 0.02 if stroke is None else stroke
        W = 1.0
    else:
        d = 0.15 if depth is None else depth
        L = 0.8 if length is None else length
        T = 0.8 if period is None else period
        S = 0.03 if stroke is None else stroke
        W = 0.3 if width is None else width
    if "tp" in wave:
        check_range("tp", wave["tp"], 0.1, 60)
        T = float(wave["tp"])       # the peak period sizes the absorbing zone
    for name, val in (("depth", d), ("length", L), ("period", T), ("stroke", S), ("width", W)):
        check_range(name, val, 0, lo_open=True)
    if S > 0.25 * L:
        raise ValueError(f"stroke must be at most a quarter of the flume length ({0.25 * L} m), got {S}")
    if S > d:
        raise ValueError(f"stroke must be at most the depth ({d} m), got {S}")
    Ht = 2.0 * d if tank_height is None else tank_height
    check_range("tank_height", Ht, d, lo_open=True)
    if dx is None:
        dx = d / 20 if dim == 2 else (L * W * d / 10000.0) ** (1 / 3)
    check_range("dx", dx, 0, d / 4, lo_open=True)
    lam = wavelength(T, d, phys.g)
    if absorber:
        La = min(lam, 0.5 * L) if absorber_length is None else absorber_length
        check_range("absorber_length", La, 0, 0.75 * L, lo_open=True)
        sig = ABSORBER_SIGMA_OVER_OMEGA * 2 * math.pi / T if absorber_sigma is None else absorber_sigma
        check_range("absorber_sigma", sig, 0)
        ab = Absorber(L - La, L, sigma_max=sig)
    else:
        La, ab = 0.0, None
    probes = (2 * d, 3 * d, 4 * d) if probes is None else tuple(float(p) for p in probes)
    for p in probes:
        check_range("probe x", p, 0, L)
    amp = wm.amplitude(S, d)
    if (max_speed is not None or max_accel is not None) and motion != "commanded" and not absorption:
        raise ValueError(f"max_speed and max_accel limit a commanded or absorbing wall; with "
                         f"motion={motion!r} the wall follows its signal exactly (pass "
                         f"motion='commanded' or absorption)")
    if ramp is not None:
        check_range("ramp", ramp, 0)
    signal = (None if motion == "sine" and not absorption
              else _wave_signal(motion, paddle, d, T, S, ramp, 0.0, wave, phys.g))
    if absorption:
        mot, amp = _absorbing(absorption, signal, wm, paddle, d, T,
                              S if (spectral and stroke is not None) else None, max_speed,
                              max_accel, phys.g)
    elif motion == "sine":
        if "height" in wave:
            check_range("height", wave["height"], 0, lo_open=True)
            amp = wm.amplitude(wave["height"] / wm.transfer(2 * math.pi / lam * d), d)
        mot = Sine(amp, T, kind=wm.kind, ramp=ramp)
    elif signal is not None:
        mot, amp = signal, signal.max_offset()
    else:
        omega = 2 * math.pi / T
        vmax = (omega * amp * 2.0) if max_speed is None else max_speed
        amax = (omega * omega * amp * 4.0) if max_accel is None else max_accel
        check_range("max_speed", vmax, 0, lo_open=True)
        check_range("max_accel", amax, 0, lo_open=True)
        mot = Commanded(amp, vmax, amax, kind=wm.kind)
    reach = wm.reach(amp, Ht)
    ex = tuple(1.0 if k == 0 else 0.0 for k in range(dim))
    planes = list(_box_planes(dim, L, W, back=Plane((0.0,) * dim, ex, mot, "paddle")))
    L_box = L
    if far_paddle is not None:
        if absorber:
            raise ValueError("far_paddle replaces the far wall: pass absorber=False")
        far = _far_paddle(far_paddle, d, phys.g)
        planes = [Plane(pl.point, pl.normal, far, "far paddle") if pl.name == "far wall" else pl
                  for pl in planes]
        L_box = L + far.max_offset() + dx
    lo = (-reach - dx,) + (0.0,) * (dim - 1)
    kd = 2 * math.pi / lam * d
    return Scene(f"wave_machine_{paddle}", dim, dx, lo, _box(dim, L_box, W, Ht),
                 (FluidBlock((0.0,) * dim, _box(dim, L, W, d)),), tuple(planes), phys,
                 _wave_machine_scheme(scheme, wm.name),
                 absorber=ab, depth=d, v_ref=math.sqrt(phys.g * d), probes=probes,
                 meta=dict(depth=d, length=L, paddle=paddle, period=T, stroke=S, width=W,
                           wavelength=lam, kd=kd, absorber_length=La, motion=motion,
                           biesel_height=(wave["height"] if "height" in wave
                                          else wm.transfer(kd) * S),
                           far_paddle=far_paddle, wave=dict(wave), signal=signal,
                           absorption=absorption))


def _absorbing(absorption, signal, wm, paddle, depth, period, stroke, max_speed, max_accel, g):
    """(Absorbing motion, its amplitude bound) for ``absorption`` (True or a dict)."""
    from . import wavegen
    opts = {} if absorption is True else absorption
    if not isinstance(opts, dict):
        raise ValueError(f"absorption must be True or a dict of gain, drift_time, control_dt, "
                         f"got {absorption!r}")
    check_keys("absorption", opts, ("gain", "drift_time", "control_dt", "level_time", "gauge_dx",
                                    "gauge_width_dx"))
    gain = opts.get("gain", wavegen.absorption_gain(paddle, period, depth, g))
    drift = opts.get("drift_time", 2.0 * period)
    cdt = opts.get("control_dt", 0.02)
    level_time = opts.get("level_time", 1.0 * period)
    if stroke is not None:
        amp = wm.amplitude(stroke, depth)
    elif signal is not None:
        amp = 2.0 * signal.max_offset()
    else:
        raise ValueError("motion='absorb' needs the paddle's stroke (m)")
    omega = 2 * math.pi / period
    vmax = max(2.0 * omega * amp, 2.0 * (signal.max_speed() if signal is not None else 0.0)) \
        if max_speed is None else max_speed
    amax = 4.0 * omega * omega * amp if max_accel is None else max_accel
    check_range("max_speed", vmax, 0, lo_open=True)
    check_range("max_accel", amax, 0, lo_open=True)
    mot = wavegen.Absorbing(amp, vmax, amax, kind=wm.kind, target=signal, depth=depth,
                            paddle=paddle, gain=gain, drift_time=drift, control_dt=cdt,
                            level_time=level_time, gauge_dx=opts.get("gauge_dx"),
                            gauge_width_dx=opts.get("gauge_width_dx", 4.0))
    return mot, amp


def _far_paddle(spec, depth, g):
    """The far paddle's motion: a sine from (stroke m, period s, start s), or a wave motion
    from a dict {"motion": name, "start": s, ...settings}."""
    if isinstance(spec, dict):
        spec = dict(spec)
        motion = spec.pop("motion", None)
        check_choice("far_paddle motion", motion, ("sine", "second_order", "jonswap",
                                                   "pierson_moskowitz", "focused"))
        start = spec.pop("start", 0.0)
        check_range("far_paddle start", start, 0)
        period = spec.pop("period", 1.0)
        stroke = spec.pop("stroke", None)
        ramp = spec.pop("ramp", None)
        absorption = spec.pop("absorption", None)
        bad = sorted(set(spec) - set(_WAVE_KEYS[motion]))
        if bad:
            raise ValueError(f"far_paddle motion={motion!r} takes no {', '.join(bad)}")
        if stroke is None and "height" not in spec and motion in ("sine", "second_order"):
            raise ValueError("far_paddle needs a stroke or a height")
        if "tp" in spec:
            period = spec["tp"]
        check_range("far_paddle period", period, 0.1, 60)
        signal = _wave_signal(motion, "piston", depth, period, stroke or 0.0, ramp, start, spec, g)
        if absorption is None or absorption is False:
            return signal
        # an absorbing generator (AWAS, wavegen.Absorbing): it makes the signal's waves and
        # takes out what comes back, so the tank between it and the x = 0 wall does not
        # resonate; it reads the surface in front of its own face. Its stroke: three times the
        # signal's reach -- generating, absorbing a still wall's whole reflection, and a wave
        # as large again that the wall at x = 0 may add (a wall that makes waves of its own
        # saturated a paddle of twice the reach)
        wm = wavemakers.get("piston")
        mot, _ = _absorbing(absorption, signal, wm, "piston", depth, period,
                            2.0 * 3.0 * signal.max_offset(), None, None, g)
        return mot
    try:
        f_stroke, f_period, f_start = (float(c) for c in spec)
    except (TypeError, ValueError):
        raise ValueError(f"far_paddle must be (stroke m, period s, start s) or a dict with a "
                         f"'motion', got {spec!r}") from None
    check_range("far_paddle stroke", f_stroke, 0, 0.5 * depth, lo_open=True)
    check_range("far_paddle period", f_period, 0.1, 60)
    check_range("far_paddle start", f_start, 0)
    return Sine(0.5 * f_stroke, f_period, start=f_start)


def moving_wall(dim=2, dx=None, depth=0.2, length=1.0, speed=0.1, ramp=0.05, width=0.2,
                physics=None, scheme=None):
    """Validation scene for momentum transfer: a piston at x = 0 that accelerates (half-cosine
    ramp over ``ramp`` s) to a constant ``speed`` (m/s) into still water."""
    _dim(dim)
    for name, val in (("depth", depth), ("length", length), ("width", width)):
        check_range(name, val, 0, lo_open=True)
    check_range("speed", speed, 0, 0.5 * math.sqrt(G * depth), lo_open=True)
    check_range("ramp", ramp, 0)
    dx = _dx_default(dx, depth, 20)

    mot = Prescribed(_RampOffset(speed, ramp), TRANSLATE, velocity=_RampVelocity(speed, ramp),
                     speed_bound=speed, offset_bound=0.5 * length)
    ex = tuple(1.0 if k == 0 else 0.0 for k in range(dim))
    planes = _box_planes(dim, length, width, back=Plane((0.0,) * dim, ex, mot, "piston"))
    Ht = 2 * depth
    return Scene("moving_wall", dim, dx, (-dx,) + (0.0,) * (dim - 1), _box(dim, length, width, Ht),
                 (FluidBlock((0.0,) * dim, _box(dim, length, width, depth)),), planes, physics_from(physics), scheme_from(scheme, alpha=0.02, delta=0.1),
                 depth=depth, v_ref=math.sqrt(G * depth),
                 meta=dict(depth=depth, length=length, speed=speed, ramp=ramp))


@dataclass(frozen=True)
class _RampVelocity:
    U: float
    tr: float

    def __call__(self, t):
        if t <= 0:
            return 0.0
        if t < self.tr:
            return self.U * 0.5 * (1 - math.cos(math.pi * t / self.tr))
        return self.U


@dataclass(frozen=True)
class _RampOffset:
    U: float
    tr: float

    def __call__(self, t):
        if t <= 0:
            return 0.0
        if t < self.tr:
            return self.U * (0.5 * t - 0.5 * self.tr / math.pi * math.sin(math.pi * t / self.tr))
        return self.U * (t - 0.5 * self.tr)


SCENES = {
    "dam_break": dam_break,
    "double_dam_break": double_dam_break,
    "wave_machine": wave_machine,
    "hydrostatic_tank": hydrostatic_tank,
    "standing_wave": standing_wave,
    "moving_wall": moving_wall,
}
