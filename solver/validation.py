"""Validation cases against docs/physics.md, as functions that run a scene and return the error
with its cost. Used by benchmarks/speed_vs_error.py (and usable from tests or a notebook).

Each returns a dict: ``error`` (relative, dimensionless), ``value`` and ``reference`` (what was
compared), ``n`` particles, ``steps``, ``sim_s``, ``wall_s`` (excluding the first call),
``psteps`` (particle-steps per wall second), ``wall_per_sim_s``.
"""
import math
import time

import numpy as np

from . import scenes, theory, wavemakers
from .checks import check_choice, check_int, check_range
from .diagnostics import dominant_period, front_position, harmonic_fit, martin_moyce, wave_height
from .eos import SPRAY_DEFICIT
from .simulation import Simulation


def _cost(sim, t0, n0):
    wall = time.perf_counter() - t0
    steps = sim.n_steps - n0
    return {"n": sim.n, "steps": steps, "sim_s": sim.time, "wall_s": wall,
            "psteps": sim.n * steps / max(wall, 1e-9), "wall_per_sim_s": wall / max(sim.time, 1e-9)}


def _start(scene):
    sim = Simulation(scene)
    sim.advance(sim.stable_dt())       # compile (or load) the step kernels
    return sim, time.perf_counter(), sim.n_steps


def biesel(paddle="piston", period=1.0, depth=0.3, dx=None, dim=2, physics=None, scheme=None,
           height_over_depth=0.08, probe_depths=3.0, n_periods=7, absorber=True, long_tank=False):
    """Wave height at a probe ``probe_depths`` depths from the paddle against Biesel.

    The flume is ``probe + 1.5 wavelengths`` long with an absorbing zone over the last one;
    ``absorber=False`` drops the zone (the far wall then reflects), and ``long_tank=True``
    makes the tank long enough that the reflection reaches the probe only after the run,
    the alternative an absorbing zone saves."""
    dx = depth / 20 if dx is None else dx
    S = theory.stroke_for_height(paddle, height_over_depth * depth, period, depth)
    lam = theory.wavelength(period, depth)
    xp = probe_depths * depth
    length = xp + 1.5 * lam
    if long_tank:     # front to the far wall and back to the probe after n_periods periods
        length = max(length, 0.5 * (theory.group_velocity(period, depth) * n_periods * period + xp)
                     + 0.5 * lam)
    sc = scenes.wave_machine(dim=dim, dx=dx, depth=depth, length=length, paddle=paddle,
                             period=period, stroke=S, absorber=absorber,
                             absorber_length=lam if absorber else None, probes=(xp,),
                             physics=physics, scheme=scheme,
                             width=max(6 * dx, 0.05) if dim == 3 else None)
    sim, t0, n0 = _start(sc)
    t, eta = [], []
    while sim.time < n_periods * period:
        sim.advance(period / 40)
        t.append(sim.time)
        eta.append(sim.probe(xp) - depth)
    t_start = xp / theory.group_velocity(period, depth) + 2 * period
    H = wave_height(t, eta, period, t_start, t_start + 3 * period)
    Hb = sc.meta["biesel_height"]
    return {"error": abs(H / Hb - 1), "value": H, "reference": Hb, **_cost(sim, t0, n0)}


def standing_wave(depth=0.5, length=1.0, amplitude=0.02, dx=None, dim=2, physics=None,
                  scheme=None, start="settled", settle=1.0, n_periods=3.2, width=None):
    """Mode-1 sloshing period against the dispersion relation.

    ``start="settled"`` (default): the still tank settles for ``settle`` s, then the mode's
    linear velocity field is imposed (``theory.standing_mode_velocity``; the surface is flat
    and rises to ``amplitude``). ``start="surface"``: the cosine surface of the scene builder
    on the initial, unsettled lattice -- at coarse resolution its amplitude is a fraction of
    dx, and the lattice's own settling then swamps the mode (37 % period error at d/10 with
    a = 0.4 dx). ``width``: the 3-D tank's width (default 4 dx, at least 5 cm)."""
    if start not in ("settled", "surface"):
        raise ValueError(f"start must be 'settled' or 'surface', got {start!r}")
    width = max(4 * (dx or depth / 20), 0.05) if width is None else width    # 3-D only
    T = theory.standing_wave_period(length, depth)
    if start == "surface":
        sc = scenes.standing_wave(dim=dim, dx=dx, depth=depth, length=length,
                                  amplitude=amplitude, physics=physics, scheme=scheme,
                                  width=width)
        sim, t0, n0 = _start(sc)
    else:
        sc = scenes.hydrostatic_tank(dim=dim, dx=dx if dx is not None else depth / 20,
                                     depth=depth, length=length, width=width, physics=physics,
                                     scheme=scheme)
        sim = Simulation(sc)
        sim.advance(settle)
        x = sim.state.x
        u, w = theory.standing_mode_velocity(x[:, 0], x[:, -1], 1, amplitude, length, depth,
                                             sc.physics.g)
        v = np.zeros_like(x)
        v[:, 0], v[:, -1] = u, w
        sim.set_velocity(v)
        t0, n0 = time.perf_counter(), sim.n_steps
    level = sim.probe(0.0)
    t_start = sim.time
    t, eta = [], []
    while sim.time < t_start + n_periods * T:
        sim.advance(T / 50)
        t.append(sim.time)
        eta.append(sim.probe(0.0) - level)
    Tm = dominant_period(t, eta)
    return {"error": abs(Tm / T - 1), "value": Tm, "reference": T, "a_over_dx": amplitude / sc.dx,
            **_cost(sim, t0, n0)}


def sloshing_damping(mode=1, length=1.2, depth=0.3, dx=None, amplitude=None, physics=None,
                     scheme=None, settle=1.0, n_periods=8.0, n_bins=32, nu_reference=None):
    """Damping ratio of sloshing mode ``mode`` in a closed 2-D tank (default: the
    WaveAbsorb-v0 tank, 1.2 m x 0.3 m) against the laminar boundary layers
    (``theory.sloshing_damping_ratio``) of water (``nu_reference``, default
    ``theory.NU_WATER``: what a real tank of this size would show, whatever the scene's nu).

    The still tank settles for ``settle`` s, the mode's linear velocity field is imposed
    (amplitude ``amplitude``, default 0.05 d), and the mode's amplitude -- the surface
    heights of ``n_bins`` bins projected on cos(k x) -- is fitted one period at a time
    (windows every half period) for ``n_periods`` periods; the decay rate gamma comes from a
    least-squares fit of log amplitude against time, zeta = gamma / omega. Returns ``zeta``,
    ``reference`` (laminar), ``ratio`` (zeta over the reference), ``e_folding_s`` (1 / gamma),
    ``period`` (measured, s), ``zeta_halves`` (the same fit over the first and the second half
    of the record: an SPH mode's decay is often not exponential, so ``zeta`` depends on
    ``n_periods``) and the amplitude series ``t`` / ``amp`` (m)."""
    check_int("mode", mode, 1)
    check_range("n_periods", n_periods, 2.0, 1000.0)
    check_int("n_bins", n_bins, 4, 1024)
    check_range("settle", settle, 0.0, 60.0)
    a = 0.05 * depth if amplitude is None else amplitude
    sc = scenes.hydrostatic_tank(dim=2, dx=dx if dx is not None else depth / 10, depth=depth,
                                 length=length, physics=physics, scheme=scheme)
    sim = Simulation(sc)
    sim.advance(settle)
    x = sim.state.x
    g = sc.physics.g
    u, w = theory.standing_mode_velocity(x[:, 0], x[:, -1], mode, a, length, depth, g)
    v = np.zeros_like(x)
    v[:, 0], v[:, -1] = u, w
    sim.set_velocity(v)
    t0, n0 = time.perf_counter(), sim.n_steps
    T = theory.standing_wave_period(length, depth, mode, g)
    k = mode * math.pi / length
    edges = np.linspace(0.0, length, n_bins + 1)
    cos_k = np.cos(k * 0.5 * (edges[1:] + edges[:-1]))
    t_start = sim.time
    ts, cs = [], []
    while sim.time < t_start + n_periods * T - 1e-9:
        sim.advance(T / 24)
        ts.append(sim.time - t_start)
        cs.append(2.0 * float(np.mean(sim.surface_heights(edges) * cos_k)))
    ts, cs = np.array(ts), np.array(cs)
    Tm = dominant_period(ts, cs)
    tw, amp = [], []
    for k0 in range(0, len(ts) - 24 + 1, 12):
        sl = slice(k0, k0 + 24)
        H, _ = harmonic_fit(ts[sl], cs[sl], Tm)
        tw.append(float(np.mean(ts[sl])))
        amp.append(H / 2)
    tw, amp = np.array(tw), np.array(amp)
    gamma = -np.polyfit(tw, np.log(amp), 1)[0]
    zeta = gamma * Tm / (2 * math.pi)
    # the same over each half of the record: an SPH mode's decay need not be exponential
    # (energy spreads to other modes as the particles disorder), so zeta is a window average
    half = len(tw) // 2
    zeta_halves = tuple(float(-np.polyfit(tw[sl], np.log(amp[sl]), 1)[0] * Tm / (2 * math.pi))
                        for sl in (slice(0, half + 1), slice(half, None)))
    ref = theory.sloshing_damping_ratio(mode, length, depth, theory.NU_WATER if nu_reference
                                        is None else nu_reference, g)
    return {"zeta": float(zeta), "zeta_halves": zeta_halves, "reference": ref,
            "ratio": float(zeta / ref),
            "error": float(zeta / ref - 1), "e_folding_s": float(1 / gamma) if gamma > 0 else math.inf,
            "period": Tm, "period_reference": T, "t": tw, "amp": amp, **_cost(sim, t0, n0)}


def dam_break(dx=None, dim=2, physics=None, scheme=None, shift=0.175):
    """Surge front against Martin & Moyce (1952): RMS of the relative error of Z over the
    table, simulated T shifted by ``shift`` (the gate opening time). Also returns the front
    series ``T`` (t sqrt(2g/a)) and ``Z`` (x/a), and the column's ``a`` and ``b`` (m)."""
    a = scenes.MARTIN_MOYCE_A
    # 3-D: a full-width column in a channel 2a wide (frictionless side walls: the flow stays
    # 2-D, which tests the side walls and the floor-wall edges)
    kw = {} if dim == 2 else {"column_width": a, "column_height": 2 * a, "tank_length": 16 * a,
                              "tank_height": 4 * a, "width": 2 * a, "column_depth": 2 * a}
    sc = scenes.dam_break(dim=dim, dx=dx if dx is not None else a / 20, physics=physics,
                          scheme=scheme, **kw)
    Tr, Zr = martin_moyce()
    ts = math.sqrt(2 * sc.physics.g / a)
    t_end = (Tr.max() + 0.1) / ts
    sim, t0, n0 = _start(sc)
    T, Z = [0.0], [front_position(sim) / a]
    while sim.time < t_end:
        sim.advance(t_end / 150)
        T.append(sim.time * ts)
        Z.append(front_position(sim) / a)
    Zs = np.interp(Tr - shift, T, Z)
    rms = float(np.sqrt(np.mean(((Zs - Zr) / Zr) ** 2)))
    return {"error": rms, "value": float(Z[-1]), "reference": float(Zr.max()),
            "T": np.array(T), "Z": np.array(Z), "a": a, "b": sc.meta["column_height"],
            **_cost(sim, t0, n0)}


def hydrostatic(depth=0.3, length=0.6, dx=None, dim=2, physics=None, scheme=None, settle=2.0,
                measure=2.0):
    """Settled floor pressure (time-averaged linear fit of p(z)) against rho0 g d."""
    sc = scenes.hydrostatic_tank(dim=dim, dx=dx, depth=depth, length=length,
                                 width=max(4 * (dx or depth / 30), 0.05), physics=physics,
                                 scheme=scheme)
    sim, t0, n0 = _start(sc)
    sim.advance(settle)
    fits = []
    while sim.time < settle + measure:
        sim.advance(0.1)
        st = sim.state
        m = st.x[:, -1] < 0.8 * depth
        fits.append(np.polyfit(st.x[m, -1], st.p[m], 1))
    p_floor = float(np.mean(fits, axis=0)[1])
    ref = sc.physics.rho0 * sc.physics.g * depth
    return {"error": abs(p_floor / ref - 1), "value": p_floor, "reference": ref, **_cost(sim, t0, n0)}


def still_tank(depth=0.3, length=0.6, dx=None, physics=None, scheme=None, settle=1.0,
               until=4.0, sample=0.25):
    """A 2-D still tank from ``settle`` to ``until`` s, sampled every ``sample`` s: does it stay
    still and hydrostatic? Returns ``speed_ratio`` (the largest particle speed over sqrt(g d)),
    ``p_floor`` and ``slope`` (the time-averaged linear fit p(z) over the lower 80 % of the
    depth: floor pressure, Pa, and dp/dz, Pa/m), ``level_drift_dx`` (the mean particle
    height's change from the start, in dx), ``collisions`` (the walls' safety-net catches)
    and the cost."""
    check_range("until", until, settle, None, lo_open=True)
    sc = scenes.hydrostatic_tank(dim=2, dx=depth / 10 if dx is None else dx, depth=depth,
                                 length=length, physics=physics, scheme=scheme)
    sim = Simulation(sc)
    t0, n0 = time.perf_counter(), sim.n_steps
    z0 = sim.state.x[:, 1].mean()
    sim.advance(settle)
    vmax, fits = 0.0, []
    while sim.time < until - 1e-9:
        sim.advance(sample)
        st = sim.state
        vmax = max(vmax, float(np.sqrt((st.v ** 2).sum(axis=1)).max()))
        m = st.x[:, 1] < 0.8 * depth
        fits.append(np.polyfit(st.x[m, 1], st.p[m], 1))
    slope, p_floor = np.mean(fits, axis=0)
    return {"speed_ratio": vmax / math.sqrt(sc.physics.g * depth), "p_floor": float(p_floor),
            "slope": float(slope),
            "level_drift_dx": float((sim.state.x[:, 1].mean() - z0) / sc.dx),
            "collisions": sim.collisions, **_cost(sim, t0, n0)}


def moving_wall(speed=0.1, ramp=0.05, depth=0.2, length=1.0, duration=0.5, dim=2,
                physics=None, scheme=None):
    """A wall pushing still water at ``speed`` (m/s, ramped over ``ramp`` s) for ``duration``
    s (``scenes.moving_wall``): does the fluid in front of it move with it, and does the
    wall's work become the fluid's energy (docs/physics.md, "Walls")? Returns
    ``speed_ratio`` (the mean x-velocity of the particles within 3 dx of the wall over
    ``speed``), ``energy_ratio`` (the change of the fluid's mechanical energy over the wall's
    work), ``behind_wall`` (particles at or behind the wall's face: 0 when the walls hold)
    and the cost."""
    check_range("duration", duration, ramp, None, lo_open=True)
    sim = Simulation(scenes.moving_wall(dim=dim, speed=speed, ramp=ramp, depth=depth,
                                        length=length, physics=physics, scheme=scheme))
    t0, n0 = time.perf_counter(), sim.n_steps
    E0 = sim.energy()["total"]
    sim.advance(duration)
    st = sim.state
    xw = sim.planes[sim.plane_index("piston")].point[0]
    near = st.x[:, 0] < xw + 3 * sim.scene.dx
    return {"speed_ratio": float(st.v[near, 0].mean() / speed),
            "energy_ratio": float((sim.energy()["total"] - E0) / sim.wall_work),
            "behind_wall": int(np.count_nonzero(st.x[:, 0] <= xw)), **_cost(sim, t0, n0)}


def wave_decay(paddle="piston", period=1.0, depth=0.3, dx=None, physics=None, scheme=None,
               height_over_depth=0.1, n_wavelengths=8.0, x0_depths=3.0, probe_half_width=None,
               motion="sine"):
    """Regular waves down a long flume: the height at probes every half wavelength from
    ``x0_depths`` depths out to ``n_wavelengths`` wavelengths beyond, against its value at the
    first probe and against Biesel.

    ``motion``: "sine" (first-order generation, default) or "second_order" (the paddle adds
    the superharmonic that suppresses the free second harmonic, ``wavegen.SecondOrder``; a
    first-order paddle's free second harmonic beats with the bound one and exchanges energy
    with the first harmonic along the flume, which is physics, not numerical loss).

    The flume is the probe span plus one wavelength of absorbing zone; each probe's height is
    the first harmonic over three periods once the wave train has arrived there (front at the
    group velocity, plus two periods). Returns ``error`` (the height lost per wavelength, a
    fraction, from a least-squares fit of log H against x / L), ``decay_per_wavelength``,
    ``loss_over`` (1 - H at the last probe / H at the first), ``first_vs_biesel`` (H at the
    first probe over Biesel's, minus 1), the probe positions ``x`` (m) and heights ``H`` (m),
    and the cost (``_cost``)."""
    dx = depth / 10 if dx is None else dx
    lam = theory.wavelength(period, depth)
    cg = theory.group_velocity(period, depth)
    S = theory.stroke_for_height(paddle, height_over_depth * depth, period, depth)
    check_choice("motion", motion, ("sine", "second_order"))
    x0 = x0_depths * depth
    xs = x0 + 0.5 * lam * np.arange(int(round(2 * n_wavelengths)) + 1)
    length = xs[-1] + 0.5 * lam + lam
    sc = scenes.wave_machine(dim=2, dx=dx, depth=depth, length=length, paddle=paddle,
                             period=period, stroke=S, absorber=True, absorber_length=lam,
                             probes=tuple(xs), physics=physics, scheme=scheme, motion=motion)
    sim, t0, n0 = _start(sc)
    ramp = next(p for p in sc.planes if p.name == "paddle").motion.ramp
    t_on = xs / cg + 2 * period + ramp          # each probe's window start
    t_end = float(t_on[-1] + 3 * period)
    ts, etas = [], []
    while sim.time < t_end:
        sim.advance(period / 20)
        ts.append(sim.time)
        etas.append([sim.probe(x, probe_half_width) for x in xs])
    etas = np.array(etas)
    H = np.array([wave_height(ts, etas[:, k], period, t_on[k], t_on[k] + 3 * period)
                  for k in range(len(xs))])
    slope = np.polyfit((xs - xs[0]) / lam, np.log(H / H[0]), 1)[0]
    decay = 1.0 - math.exp(slope)
    return {"error": decay, "decay_per_wavelength": decay, "loss_over": 1.0 - H[-1] / H[0],
            "first_vs_biesel": H[0] / sc.meta["biesel_height"] - 1.0, "x": xs, "H": H,
            "wavelength": lam, "kd": sc.meta["kd"], "value": H[-1], "reference": H[0],
            **_cost(sim, t0, n0)}


def wave_height_over_time(period=1.0, height=0.024, depth=0.3, dx=None, physics=None,
                          scheme=None, length=20.0, duration=28.0, gauges=(0.3, 1.5, 3.0),
                          window=6.0, start=4.0, schedule_offset=0.0):
    """Whether a flume keeps its wave height as a run goes on: a piston's regular wave in a
    flume long enough that its far wall returns nothing to the gauges within ``duration``
    (no absorbing zone; 20 m returns the reflection to 3 m after ~40 s), the first-harmonic
    height at each gauge over consecutive ``window`` s from ``start`` s. ``wave_decay``
    measures the first wave train only; this shows whether the loss grows with time. Returns
    ``windows`` (start times), ``H`` (m, windows x gauges), ``late_over_early`` per gauge (the
    last window's height over the first's), ``x`` and the cost.

    ``schedule_offset`` (s, in [0, 0.05]) is simulated before the first record: the same
    physics on a shifted sub-step schedule. The late windows are sensitive to such a shift
    (particle disorder), so an ensemble over offsets measures what a single run cannot."""
    from .diagnostics import GaugeArray, harmonic_amplitudes
    dx = depth / 10 if dx is None else dx
    check_range("duration", duration, start + window, None)
    check_range("schedule_offset", schedule_offset, 0.0, 0.05)
    sc = scenes.wave_machine(dx=dx, depth=depth, length=length, absorber=False, probes=(),
                             physics=physics, scheme=scheme, motion="sine", period=period,
                             height=height)
    sim, t0, n0 = _start(sc)
    if schedule_offset > 0:
        sim.advance(schedule_offset)
    g = GaugeArray(list(gauges))
    t, eta = _record(sim, g, duration, period / 40)
    starts = np.arange(start, duration - window + 1e-9, window)
    H = []
    for w0 in starts:
        m = (t >= w0) & (t <= w0 + window)
        H.append(2 * np.abs(harmonic_amplitudes(t[m], eta[m], period, 1)[0]))
    H = np.array(H)
    return {"windows": starts, "H": H, "late_over_early": H[-1] / H[0], "x": np.array(gauges),
            "error": 1.0 - H[-1, -1] / H[0, -1], **_cost(sim, t0, n0)}


def _packet_energies(sim, x_span, cell):
    """(kinetic energy of the 2-``cell`` cells' mean velocities, surface heights every dx)
    over ``x_span`` (m): what ``wave_packet`` records."""
    pt = sim.particles
    sel = (pt.x[:, 0] > x_span[0]) & (pt.x[:, 0] < x_span[1])
    key = (np.floor(pt.x[sel, 0] / cell).astype(np.int64) * 100000
           + np.floor(pt.x[sel, -1] / cell).astype(np.int64))
    _, inv, cnt = np.unique(key, return_inverse=True, return_counts=True)
    mv2 = sum(np.bincount(inv, pt.v[sel, q]) ** 2 for q in range(sim.dim))
    edges = np.arange(x_span[0], x_span[1] + 1e-9, sim.scene.dx)
    return 0.5 * sim.mass * float(np.sum(mv2 / cnt)), sim.surface_heights(edges), edges


def wave_packet(period=1.0, amplitude=0.015, depth=0.3, dx=None, sigma=2.0, x0=7.0,
                length=20.0, duration=8.0, settle=2.0, physics=None, scheme=None):
    """How fast a free wave loses its energy, without a paddle and without reading a gauge's
    height: a Gaussian packet of linear progressive waves, eta = a exp(-((x - x0)/sigma)^2)
    cos k x at t = 0 (the particles moved by linear theory's displacement, given its velocity
    and the pressure of the raised surface), travelling toward +x in a flume still along its
    whole length (the wall at x = 0 does not move; an absorbing zone over the last
    wavelength, which the packet's 2 sigma does not reach within ``duration`` at the group
    velocity: x0 in [2 sigma, length - L - 2 sigma - c_g duration]). A control run without the
    packet (same scene, same settle) is subtracted energy from energy: E(t) = KE + PE of the
    packet run less the control's, over linear theory's E = rho g a^2 sigma sqrt(pi/2) / 2 per
    metre of span; KE from the 2 dx cells' mean velocities (particle-scale motion left out), PE
    = rho g / 2 int (eta - eta_settled)^2 from the surface heights every dx, eta_settled the
    surface before the packet (the same in both runs). In linear theory E is constant and
    KE = PE.

    Returns ``t`` (s since the packet started), ``energy`` (E(t) / E_lin), ``pe_over_ke``,
    ``control_energy`` (the control run's KE + PE over E_lin: the noise subtracted),
    ``decay_per_wavelength`` (the height lost per wavelength travelled at the group velocity:
    1 - exp(s / 2), s the least-squares slope of log E against c_g t / L, one-period running
    means centred at t >= 1 period; ``error`` the same), ``energy_at_start`` (E at t = 0),
    ``initial_energy`` (E over the first period), and the cost."""
    dx = depth / 10 if dx is None else dx
    check_range("amplitude", amplitude, 0, 0.1 * depth, lo_open=True)
    lam = theory.wavelength(period, depth)
    check_range("sigma", sigma, lam, None)      # k sigma >= 2 pi: the modulated wave is near
    check_range("duration", duration, 2 * period, None)   # a linear solution (~1 % off)
    cg = theory.group_velocity(period, depth)
    check_range("x0", x0, 2 * sigma, length - lam - 2 * sigma - cg * duration)
    k = 2 * math.pi / lam
    w = 2 * math.pi / period
    span = (0.5 * depth, length - lam - 0.2 * depth)
    records = []
    cost = None
    for a in (0.0, amplitude):
        sc = scenes.wave_machine(dim=2, dx=dx, depth=depth, length=length, motion="commanded",
                                 period=period, absorber=True, absorber_length=lam, probes=(),
                                 physics=physics, scheme=scheme)
        sim, t0, n0 = _start(sc)
        sim.advance(settle)
        if a > 0:
            st = sim.state
            xs, zb = st.x[:, 0], st.x[:, -1] - sc.tank_lo[-1]
            A = a * np.exp(-((xs - x0) / sigma) ** 2)
            sh = math.sinh(k * depth)
            c_, s_ = np.cos(k * xs), np.sin(k * xs)
            zeta = A * np.sinh(k * zb) / sh * c_
            x = st.x.copy()
            x[:, 0] -= A * np.cosh(k * zb) / sh * s_
            x[:, -1] += zeta
            rho0, g = sc.physics.rho0, sc.physics.g
            p = st.p - rho0 * g * zeta + rho0 * g * A * c_ * np.cosh(k * zb) / math.cosh(k * depth)
            sim.set_fluid(x, p)
            v = np.zeros_like(st.v)
            v[:, 0] = A * w * np.cosh(k * zb) / sh * c_
            v[:, -1] = A * w * np.sinh(k * zb) / sh * s_
            sim.set_velocity(v)
        if a == 0.0:
            settled = sim.surface_heights(np.arange(span[0], span[1] + 1e-9, dx))
        rec = []
        n_samples = int(round(duration / (period / 20)))
        for i in range(n_samples + 1):
            ke, heights, edges = _packet_energies(sim, span, 2 * dx)
            rec.append((i * period / 20, ke, heights))
            if i < n_samples:
                sim.advance(period / 20)
        records.append(rec)
        cost = _cost(sim, t0, n0)
    (ctrl, pack) = records
    t = np.array([r[0] for r in pack])
    ph = sc.physics

    def pe_of(rec):
        eta = np.array([r[2] for r in rec]) - settled
        return 0.5 * ph.rho0 * ph.g * np.sum(eta * eta, axis=1) * dx * sc.width
    ke_c, pe_c = np.array([r[1] for r in ctrl]), pe_of(ctrl)
    ke = np.array([r[1] for r in pack]) - ke_c
    pe = pe_of(pack) - pe_c
    e_lin = 0.5 * ph.rho0 * ph.g * amplitude ** 2 * sigma * math.sqrt(math.pi / 2) * sc.width
    energy = (ke + pe) / e_lin
    # one-period running means (KE and PE trade at twice the wave frequency where the packet
    # is not a pure progressive wave)
    n = 20
    kern = np.ones(n) / n
    e_s = np.convolve(energy, kern, mode="valid")
    t_s = np.convolve(t, kern, mode="valid")
    keep = t_s >= period
    slope = np.polyfit(cg * t_s[keep] / lam, np.log(e_s[keep]), 1)[0]
    decay = 1.0 - math.exp(0.5 * slope)
    return {"t": t, "energy": energy, "pe_over_ke": pe / np.maximum(ke, 1e-30),
            "control_energy": (ke_c + pe_c) / e_lin, "energy_at_start": float(energy[0]),
            "decay_per_wavelength": decay, "error": decay, "initial_energy": float(e_s[0]),
            "value": float(e_s[-1]), "reference": 1.0, "travelled_wavelengths":
            float(cg * duration / lam), **cost}


CASES = {"piston": lambda **k: biesel("piston", **k), "flap": lambda **k: biesel("flap", **k),
         "standing_wave": standing_wave, "dam_break": dam_break, "hydrostatic": hydrostatic}


def stability(sim, duration, chunks=20, command=None):
    """Run ``sim`` for ``duration`` s in ``chunks`` and watch the hard-case invariants after
    each: finite state, every particle inside the tank, the density error, and mechanical
    energy gained beyond the walls' work (energy may only leave: viscosity, absorber, impacts).
    ``command(sim, k)`` may set a commanded wall before chunk k. A divergence raises
    ``SimulationError`` (with time, step and particle) as usual.

    Returns a dict: ``max_density_error`` (max |rho/rho0 - 1| over the chunks),
    ``bulk_density_error`` (the same without spray: the compressibility error),
    ``energy_gain`` (largest E(t) - E(0) - W_walls(t), over the energy scale
    ``m N g H_tank``), ``spray_fraction`` (most particles at once more than 5 % below rho0:
    detached spray, ``Simulation.spray_fraction``), ``outside`` (most particles found outside the tank at once),
    ``finite`` (bool), ``max_speed`` (m/s), ``sim_s``, ``wall_s``, ``steps``, ``n``."""
    t0 = time.perf_counter()
    n0 = sim.n_steps
    e0 = sim.energy()["total"]
    lo = np.array(sim.scene.tank_lo)
    hi = np.array(sim.scene.tank_hi)
    scale = sim.mass * sim.n * sim.scene.physics.g * (hi[-1] - lo[-1])
    worst_rho = worst_bulk = worst_gain = vmax = spray = 0.0
    outside = 0
    finite = True
    for k in range(chunks):
        if command is not None:
            command(sim, k)
        sim.advance(duration / chunks)
        st = sim.state
        finite = finite and bool(np.isfinite(st.x).all() and np.isfinite(st.v).all())
        inside = ((st.x[:, :-1] >= lo[:-1] - 1e-9) & (st.x[:, :-1] <= hi[:-1] + 1e-9)).all(axis=1)
        inside &= st.x[:, -1] >= lo[-1] - 1e-9
        outside = max(outside, int(np.count_nonzero(~inside)))
        worst_rho = max(worst_rho, sim.density_error())
        dev = st.rho / sim.scene.physics.rho0 - 1.0
        bulk = dev >= -SPRAY_DEFICIT
        if bulk.any():
            worst_bulk = max(worst_bulk, float(np.max(np.abs(dev[bulk]))))
        spray = max(spray, sim.spray_fraction())
        gain = (sim.energy()["total"] - e0 - sim.wall_work) / scale
        worst_gain = max(worst_gain, gain)
        vmax = max(vmax, float(np.max(np.linalg.norm(st.v, axis=1))))
    return {"max_density_error": worst_rho, "bulk_density_error": worst_bulk,
            "spray_fraction": spray, "energy_gain": worst_gain,
            "outside": outside,
            "finite": finite, "max_speed": vmax, "sim_s": duration, "steps": sim.n_steps - n0,
            "wall_s": time.perf_counter() - t0, "n": sim.n}


# ---------------------------------------------------------------- hard cases (stability)
# each builder takes the scheme settings to run with (None: the scene's default) and returns
# (simulation, command or None)
def _bang_bang(scheme=None):
    sc = scenes.wave_machine(dim=2, dx=0.3 / 10, length=2.0, motion="commanded",
                             stroke=0.1, max_speed=0.3, max_accel=3.0, scheme=scheme)
    rng = np.random.default_rng(0)
    return Simulation(sc), lambda s, k: s.command_wall(float(rng.choice([-1, 1])) * 0.3, 0.05)


def _instant_start(scheme=None):
    """A velocity step: the piston jumps from rest to 0.3 m/s."""
    from dataclasses import replace

    from .motion import Prescribed
    sc = scenes.wave_machine(dim=2, dx=0.3 / 10, length=2.0, scheme=scheme)
    mot = Prescribed(lambda t: 0.3 * max(t, 0.0), velocity=lambda t: 0.3 if t > 0 else 0.0,
                     speed_bound=0.3, offset_bound=0.3)
    planes = tuple(replace(p, motion=mot) if p.name == "paddle" else p for p in sc.planes)
    return Simulation(replace(sc, planes=planes, tank_lo=(-0.05, 0.0))), None


def _flap_large_angle(scheme=None):
    sc = scenes.wave_machine(dim=2, dx=0.3 / 10, length=2.0, paddle="flap", stroke=0.3,
                             period=1.5, scheme=scheme)   # +-26.6 degrees at the still-water level
    return Simulation(sc), None


def _steep_waves(scheme=None):
    T, d = 1.0, 0.3
    S = theory.stroke_for_height("piston", 0.8 * theory.breaking_height(T, d), T, d)
    return Simulation(scenes.wave_machine(dim=2, dx=d / 12, length=3.0, period=T, stroke=S,
                                          scheme=scheme)), None


def _still_tank(scheme=None, dx=None):
    """A still 0.6 m x 0.3 m tank settled 2 s from its start lattice (default dx = d/30); the
    run measures the drift."""
    sim = Simulation(scenes.hydrostatic_tank(dim=2, dx=dx, depth=0.3, length=0.6, scheme=scheme))
    sim.advance(2.0)
    return sim, None


def _dam_break_3d_corner(scheme=None):
    a = scenes.MARTIN_MOYCE_A
    sc = scenes.dam_break(dim=3, dx=a / 6, column_width=a, column_height=2 * a,
                          tank_length=8 * a, tank_height=4 * a, width=4 * a, scheme=scheme)
    return Simulation(sc), None


def _scene_only(builder, **kw):
    return lambda scheme=None: (Simulation(builder(scheme=scheme, **kw)), None)


HARD_CASES = {
    # name: (build(scheme) -> (sim, command or None), short s (tests), long s (benchmarks),
    #        control/chunk interval s, density-error bound, speed bound (m/s) or None)
    "bang_bang_wall": (_bang_bang, 3.0, 60.0, 0.05, 0.05, None),
    "wall_starts_instantly": (_instant_start, 0.8, 1.0, 0.05, 0.05, None),
    "flap_large_angle": (_flap_large_angle, 3.0, 30.0, 0.15, 0.05, None),
    "steep_waves": (_steep_waves, 4.0, 30.0, 0.2, 0.05, None),
    "dam_break_far_wall": (_scene_only(scenes.dam_break, dim=2, dx=scenes.MARTIN_MOYCE_A / 12),
                           1.0, 5.0, 0.05, 0.10, None),
    "double_dam_break": (_scene_only(scenes.double_dam_break, dim=2, dx=0.2 / 10),
                         1.0, 5.0, 0.05, 0.10, None),
    "very_coarse_flume": (_scene_only(scenes.wave_machine, dim=2, dx=0.3 / 8, length=2.0),
                          3.0, 60.0, 0.15, 0.05, None),
    "dam_break_3d": (_scene_only(scenes.dam_break, dim=3, dx=0.04, column_width=0.2,
                                 column_height=0.4, tank_length=0.6, tank_height=0.5, width=0.3),
                     0.4, 3.0, 0.05, 0.10, None),
    # diverged at t = 0.32 s at a/dx = 10 before wall tension was bounded (eos.tension_floor);
    # long: 8 s, past the 3.07 s at which a film particle's density passed zero before the
    # density floor (wcsph.RHO_FLOOR)
    "dam_break_3d_corner_impact": (_dam_break_3d_corner, 0.5, 8.0, 0.05, 0.10, None),
    # 1 % of sqrt(g d): the hydrostatic acceptance bound, held for a minute
    "still_tank": (_still_tank, 1.0, 60.0, 1.0, 0.01, 0.01 * math.sqrt(9.81 * 0.3)),
    # the same at the environments' d/10, sampled every 0.1 s
    "still_tank_coarse": (lambda scheme=None: _still_tank(scheme, dx=0.03), 1.0, 60.0, 0.1, 0.01,
                          0.01 * math.sqrt(9.81 * 0.3)),
}


def hard_case(name, long=False, scheme=None):
    """Run one of ``HARD_CASES`` (short or long) through ``stability``, with the scene's
    scheme settings overridden by ``scheme`` (a dict or settings, as the builders take);
    adds the bounds."""
    if name not in HARD_CASES:
        raise ValueError(f"hard case must be one of {sorted(HARD_CASES)}, got {name!r}")
    build, short_s, long_s, chunk_s, rho_bound, speed_bound = HARD_CASES[name]
    duration = long_s if long else short_s
    sim, command = build(scheme)
    r = stability(sim, duration, chunks=max(1, int(round(duration / chunk_s))), command=command)
    r["rho_bound"], r["speed_bound"] = rho_bound, speed_bound
    return r


# ------------------------------------------------------------------ wave generation
def _record(sim, gauges, t_end, sample_dt):
    """Advance ``sim`` to ``t_end`` s, recording the ``GaugeArray`` every ``sample_dt`` s."""
    gauges.record(sim)
    while sim.time < t_end - 1e-9:
        sim.advance(sample_dt)
        gauges.record(sim)
    return gauges.t, gauges.eta


def second_order_generation(paddle="piston", second_order=True, method="full",
                            kd=0.8, steepness=0.03, depth=0.3, dx=None, scheme=None,
                            n_periods=6, gauge_spacing=0.1):
    """The free second harmonic a regular wave train carries (docs/physics.md, "Second-order
    generation"): a gauge array over one beat length 2 pi / (k2 - 2k) from 3 depths out,
    the second harmonic's complex amplitude at each gauge (``harmonic_amplitudes`` over
    ``n_periods`` periods once the free harmonic, slower than the wave, has passed the last
    gauge), split into its bound part (wavenumber 2k) and free part (k2, dispersion at 2w)
    by ``free_second_harmonic``. ``second_order=False`` generates with the first-order sine;
    ``method`` is the theory the correction is sized by (``theory.second_order_paddle``: "full"
    with the first-order evanescent modes, or Madsen's "progressive" / "depth_mean").

    Returns ``free`` and ``bound`` (measured amplitudes, m), ``free_theory`` (the free
    harmonic that first-order generation radiates, ``theory.free_second_harmonic_amplitude``)
    and ``bound_theory`` (Stokes), ``first`` (the first harmonic's mean amplitude over the
    array), the period and height, and the cost."""
    from .diagnostics import GaugeArray, free_second_harmonic, harmonic_amplitudes
    check_range("kd", kd, 0.3, 3.0)
    check_range("steepness", steepness, 0, 0.1, lo_open=True)
    dx = depth / 10 if dx is None else dx
    k = kd / depth
    period = theory.period_from_k(k, depth)
    lam = 2 * math.pi / k
    H = steepness * lam
    k2 = theory.wavenumber(period / 2, depth)
    beat = 2 * math.pi / abs(k2 - 2 * k)
    x0 = 3 * depth
    xs = np.arange(x0, x0 + beat + 1e-9, gauge_spacing)
    length = xs[-1] + 0.5 * lam + lam
    kw = dict(motion="second_order", method=method) if second_order else dict(motion="sine")
    sc = scenes.wave_machine(dim=2, dx=dx, depth=depth, length=length, paddle=paddle,
                             period=period, height=H, absorber_length=lam, probes=(),
                             scheme=scheme, **kw)
    sim, t0, n0 = _start(sc)
    cg2 = theory.group_velocity(period / 2, depth)
    t_on = period + xs[-1] / cg2 + period          # ramp, the free harmonic's front, a period
    gauges = GaugeArray(xs)
    t, eta = _record(sim, gauges, t_on + n_periods * period, period / 40)
    m = t >= t_on - 1e-9
    A = harmonic_amplitudes(t[m], eta[m], period, 2)
    A1, A2 = A[0], A[1]
    B, F, resid = free_second_harmonic(xs, A2, 2 * k, k2)
    mo = sc.planes[1].motion
    a2_paddle = complex(mo.x2, mo.x2c) if second_order else 0.0
    # theory's free harmonics with the forcing the correction was sized by (the evanescent
    # modes' for "full"), so that the first-order row is the one the correction cancels
    return {"free": abs(F), "bound": abs(B), "residual": resid, "free_complex": F,
            "bound_complex": B, "a2_paddle": a2_paddle,
            "free_theory": abs(theory.free_second_harmonic_amplitude(paddle, H, period, depth,
                                                                      a2_paddle, method=method)),
            "free_theory_first_order": abs(theory.free_second_harmonic_amplitude(
                paddle, H, period, depth, method=method)),
            "bound_theory": theory.stokes2_bound_amplitude(0.5 * H, period, depth),
            "first": float(np.mean(np.abs(A1))), "height": H, "period": period, "x": xs,
            "A2": A2, "A1": A1, "error": abs(F) / theory.stokes2_bound_amplitude(0.5 * H, period, depth),
            "value": abs(F), "reference": abs(B), **_cost(sim, t0, n0)}


def second_order_bichromatic(paddle="piston", second_order=True, f1=0.6, f2=0.75,
                             amplitude=0.015, depth=0.3, dx=None, scheme=None, n_groups=2,
                             gauge_spacing=0.1, method="full", kind="sum", amplitude2=None,
                             span_beats=1.0):
    """The free sum-frequency wave a bichromatic train carries (docs/physics.md, "Second-order
    generation"): two components of ``amplitude`` m each at ``f1`` and ``f2`` Hz (f2 / f1 =
    5 / 4 by default, so one group period 1 / (f2 - f1) holds whole periods of both and of
    every second-order frequency), generated by ``wavegen.Spectral`` to first order or, with
    ``second_order``, with its superharmonic correction (``second_order="sum"``, ``method``
    as ``theory.second_order_transfer``). A gauge array over one beat length 2 pi / |k_W -
    (k1 + k2)| from 3 depths out; at each gauge the complex amplitude at f1 + f2 (a harmonic
    of the group period, ``harmonic_amplitudes`` over ``n_groups`` group periods once the
    free wave, slower than the group, has passed the last gauge), split into its bound part
    (wavenumber k1 + k2) and free part (k_W, dispersion at f1 + f2) by
    ``free_second_harmonic``.

    ``kind="difference"`` measures the wave at f2 - f1 instead (bound wavenumber k2 - k1; the
    correction then includes the subharmonics, ``second_order="both"``), over
    ``span_beats`` of its beat length (its beat is long: from 1/4). ``amplitude2``: the second
    component's amplitude (default ``amplitude``).

    Returns ``free`` and ``bound`` (measured amplitudes, m, and ``*_complex``), ``free_theory``
    (the free wave first-order generation radiates, ``theory.second_order_transfer``'s F) and
    ``bound_theory`` (``theory.second_order_bound_elevation``), ``first`` (the two components'
    mean measured amplitudes over the array), and the cost."""
    from . import wavegen
    from .diagnostics import GaugeArray, free_second_harmonic, harmonic_amplitudes
    check_range("f1", f1, 0.05, 5.0, lo_open=True)
    check_range("f2", f2, f1, 5.0, lo_open=True)
    check_range("amplitude", amplitude, 0, 0.1 * depth, lo_open=True)
    check_int("n_groups", n_groups, 1, 20)
    check_choice("kind", kind, theory.SECOND_ORDER_KINDS)
    check_range("span_beats", span_beats, 0.25, 2.0)
    a2 = amplitude if amplitude2 is None else amplitude2
    check_range("amplitude2", a2, 0, 0.1 * depth, lo_open=True)
    ratio = f2 / (f2 - f1), f1 / (f2 - f1)
    if any(abs(r - round(r)) > 1e-6 for r in ratio):
        raise ValueError(f"f1 / (f2 - f1) and f2 / (f2 - f1) must be whole numbers (the group "
                         f"period must hold whole periods), got {ratio[1]:.6g} and {ratio[0]:.6g}")
    n1, n2 = int(round(ratio[1])), int(round(ratio[0]))
    dx = depth / 10 if dx is None else dx
    fr = np.array([f1, f2])
    diff = kind == "difference"
    spec = wavegen.Spectral(fr, np.array([amplitude, a2]), np.zeros(2), paddle, depth,
                            ramp=1.0 / f1, order=2 if second_order else 1,
                            second_order=("both" if diff else "sum") if second_order else None,
                            method=method if second_order else "full")
    t_group = 1.0 / (f2 - f1)
    k = np.array([theory.wavenumber(1.0 / f, depth) for f in fr])
    f_pair = f2 - f1 if diff else f1 + f2
    kw = theory.wavenumber(1.0 / f_pair, depth)
    k_bound = k[1] - k[0] if diff else k.sum()
    beat = 2 * math.pi / abs(kw - k_bound)
    x0 = 3 * depth
    xs = np.arange(x0, x0 + span_beats * beat + 1e-9, gauge_spacing)
    lam1 = 2 * math.pi / k[0]
    # the absorbing zone as long as the longest wave it must take out
    lam_abs = 2 * math.pi / kw if diff else lam1
    length = xs[-1] + 0.5 * lam1 + lam_abs
    xmax = float(np.max(np.abs(spec.swl_many(np.arange(0.0, 4 * t_group, 0.01 / f2))[0])))
    sc = scenes.wave_machine(dim=2, dx=dx, depth=depth, length=length, paddle=paddle,
                             period=1.0 / f1, stroke=2.2 * xmax, absorber_length=lam_abs,
                             probes=(), scheme=scheme, motion="sine")
    import dataclasses
    sc = dataclasses.replace(sc, planes=tuple(dataclasses.replace(pl, motion=spec)
                                              if pl.name == "paddle" else pl for pl in sc.planes),
                             meta={**sc.meta, "motion": "bichromatic", "signal": spec})
    sim, t0, n0 = _start(sc)
    # the fit starts once the slower of the free wave and the group has passed the last gauge
    cg = min(theory.group_velocity(1.0 / f_pair, depth), 2 * math.pi * (f2 - f1) / (k[1] - k[0]))
    t_on = spec.ramp + xs[-1] / cg + 1.0 / f1
    t_on = math.ceil(t_on / t_group) * t_group       # the fit's window starts on a group
    gauges = GaugeArray(xs)
    t, eta = _record(sim, gauges, t_on + n_groups * t_group, 1.0 / (8 * (f1 + f2)))
    m = t >= t_on - 1e-9
    A = harmonic_amplitudes(t[m], eta[m], t_group, n1 + n2)
    A1, A2 = A[n1 - 1], A[n2 - 1]
    As = A[0] if diff else A[n1 + n2 - 1]            # f2 - f1 is the group period's first
    B, F, resid = free_second_harmonic(xs, As, k_bound, kw)
    xh = -1j * spec.x_amp * np.exp(1j * spec.phases)
    _, Ff = theory.second_order_transfer(paddle, fr, depth, kind, method)
    L = theory.second_order_bound_elevation(fr, depth, kind)
    # the pair's term: (a, b) = (0, 1) for the sum, (1, 0) with conj(xh_0) for the difference
    F_th = Ff[1, 0] * xh[1] * np.conj(xh[0]) if diff else Ff[0, 1] * xh[0] * xh[1]
    B_th = float(abs(L[1, 0] if diff else L[0, 1]) * amplitude * a2)
    return {"free": abs(F), "bound": abs(B), "residual": resid, "free_complex": F,
            "bound_complex": B, "free_theory": abs(F_th), "free_theory_complex": complex(F_th),
            "bound_theory": B_th,
            "first": (float(np.mean(np.abs(A1))), float(np.mean(np.abs(A2)))),
            "amplitude": amplitude, "amplitude2": a2, "frequencies": (f1, f2), "kind": kind,
            "x": xs, "A_sum": As, "error": abs(F) / B_th, "value": abs(F),
            "reference": abs(B), **_cost(sim, t0, n0)}


# the bands (units of the peak frequency) over which irregular_generation splits the energy
IRREGULAR_BANDS = (0.5, 0.7, 1.0, 1.3, 1.6, 2.0, 3.0)


def irregular_window(signal, xg, tp, depth):
    """(t_on, dt) of ``irregular_generation``'s record at a gauge ``xg`` m out: it starts when
    the slowest component has arrived (the ramp, its group's travel at the highest frequency,
    and one peak period) and samples at 8 times the highest frequency."""
    f_hi = float(signal.frequencies[-1])
    return signal.ramp + xg / theory.group_velocity(1.0 / f_hi, depth) + tp, 1.0 / (8 * f_hi)


def irregular_generation(spectrum="jonswap", hs=0.04, tp=1.0, gamma=3.3, paddle="piston",
                         depth=0.3, dx=None, scheme=None, n_peak_periods=100, gauge_depths=3.0,
                         n_components=200, seed=0, f_range=None, order=1):
    """An irregular sea from ``spectrum`` at a gauge ``gauge_depths`` depths from the paddle
    over ``n_peak_periods`` peak periods (docs/physics.md, "Irregular and focused waves"),
    its components over ``f_range`` Hz (default ``wavegen.irregular``'s 0.5-3 fp), generated
    to first or (``order=2``) second order (``wavegen.Spectral``, sub- and superharmonics):
    Hm0 and Tp (``spectral_stats``, Tp the S^4-weighted peak) against the targets, and the
    measured spectrum against the target sea's: the components' linear elevation at the gauge
    put through the same Welch estimate, so both spectra carry the same smoothing.

    Returns ``hm0``, ``tp`` (measured), ``hm0_error``, ``tp_error`` (relative to Hs and Tp),
    ``hm0_gauge_error``, ``tp_gauge_error`` (relative to the target sea's record at the
    gauge through the same estimate: a 100 Tp record of one realisation of a JONSWAP sea
    reads Hs within about +-5 % (sd 2.3 % over 30 seeds) and Tp ~1.6 % low by itself, so
    these are the generation's own errors),
    ``shape_error`` (the L1 distance of S and S_target, each normalised to unit energy over
    0.7-1.6 fp: 0 for the same shape, 2 for disjoint ones), ``band_edges`` (in units of fp,
    ``IRREGULAR_BANDS``) and ``band_ratios`` (the measured energy over the target's in each
    band, ``band_energy_ratios``: where the sea loses its height),
    ``f``, ``S``, ``S_target``, the target and the cost; ``error`` is ``hm0_error``."""
    from .diagnostics import (GaugeArray, band_energy_ratios, spectral_stats,
                              spectrum as welch_spectrum)
    check_range("n_peak_periods", n_peak_periods, 10, 2000)
    dx = depth / 10 if dx is None else dx
    lam_p = theory.wavelength(tp, depth)
    xg = gauge_depths * depth
    length = xg + 2.0 * lam_p
    extra = {"gamma": gamma} if spectrum == "jonswap" else {}
    sc = scenes.wave_machine(dim=2, dx=dx, depth=depth, length=length, paddle=paddle,
                             motion=spectrum, hs=hs, tp=tp, n_components=n_components,
                             seed=seed, absorber_length=lam_p, probes=(), scheme=scheme,
                             f_range=f_range, order=order, **extra)
    signal = sc.meta["signal"]
    sim, t0, n0 = _start(sc)
    t_on, dt_s = irregular_window(signal, xg, tp, depth)
    gauges = GaugeArray([xg])
    t, eta = _record(sim, gauges, t_on + n_peak_periods * tp, dt_s)
    m = t >= t_on - 1e-9
    t, eta = t[m], eta[m, 0]
    f, S = welch_spectrum(t, eta)
    _, S_t = welch_spectrum(t, signal.eta(xg, t))
    st = spectral_stats(f, S)
    band = (f >= 0.7 / tp) & (f <= 1.6 / tp)
    # the shape: the L1 distance of the two spectra, each normalised to unit energy over
    # the band (0 for the same shape, 2 for disjoint ones)
    shape = float(np.sum(np.abs(S[band] / np.sum(S[band]) - S_t[band] / np.sum(S_t[band]))))
    hm0_err = st["hm0"] / hs - 1.0
    st_t = spectral_stats(f, S_t)
    bands = band_energy_ratios(f, S, S_t, np.asarray(IRREGULAR_BANDS) / tp)
    return {"hm0": st["hm0"], "tp": st["tp_weighted"], "hm0_error": hm0_err,
            "tp_error": st["tp_weighted"] / tp - 1.0,
            "hm0_gauge_error": st["hm0"] / st_t["hm0"] - 1.0,
            "tp_gauge_error": st["tp_weighted"] / st_t["tp_weighted"] - 1.0, "shape_error": shape,
            "band_edges": IRREGULAR_BANDS, "band_ratios": bands, "f": f, "S": S,
            "S_target": S_t, "hs": hs, "tp_target": tp, "hm0_components": signal.hm0,
            "hm0_target_at_gauge": st_t["hm0"], "error": hm0_err,
            "value": st["hm0"], "reference": hs, "t": t, "eta": eta, **_cost(sim, t0, n0)}


def focused_generation(amplitude=0.02, tp=1.0, focus_x=1.5, focus_t=10.0, paddle="piston",
                       depth=0.3, dx=None, scheme=None, gauge_spacing=0.05, n_components=100,
                       span_wavelengths=0.75):
    """A focused (NewWave) group against linear theory (docs/physics.md, "Irregular and
    focused waves"): gauges every ``gauge_spacing`` m over focus_x +- ``span_wavelengths``
    peak wavelengths, sampled every tp / 50 s around the focus; the focus time (the crest's peak at
    the gauge at focus_x) and place (the crest's position at focus_t), each refined by a
    parabola, against (focus_t, focus_x), and the largest elevation against the linear
    crest ``amplitude``.

    Returns ``x_focus``, ``t_focus``, ``crest`` (measured), ``dx_error`` (m), ``dt_error``
    (s), ``crest_error`` (relative), ``linear_crest`` (the components' sum at the focus),
    the gauge records and the cost; ``error`` is ``crest_error``."""
    from .diagnostics import GaugeArray
    dx = depth / 10 if dx is None else dx
    lam_p = theory.wavelength(tp, depth)
    check_range("span_wavelengths", span_wavelengths, 0.1, 5.0)
    xs = np.arange(focus_x - span_wavelengths * lam_p, focus_x + span_wavelengths * lam_p + 1e-9,
                   gauge_spacing)
    length = xs[-1] + 0.5 * lam_p + lam_p
    sc = scenes.wave_machine(dim=2, dx=dx, depth=depth, length=length, paddle=paddle,
                             motion="focused", focus_amplitude=amplitude, tp=tp,
                             focus_x=focus_x, focus_t=focus_t, n_components=n_components,
                             absorber_length=lam_p, probes=(), scheme=scheme)
    signal = sc.meta["signal"]
    sim, t0, n0 = _start(sc)
    gauges = GaugeArray(xs)
    gauges.record(sim)                      # the still level, before the group arrives
    sim.advance(max(focus_t - 2.0 * tp - sim.time, 0.0))
    t, eta = _record(sim, gauges, focus_t + 2.0 * tp, tp / 50)
    t, eta = t[1:], eta[1:]
    def vertex(y, k, step):
        if 0 < k < len(y) - 1:
            den = y[k - 1] - 2 * y[k] + y[k + 1]
            if den < 0:
                return 0.5 * (y[k - 1] - y[k + 1]) / den * step
        return 0.0
    # the focus: when the crest peaks at the gauge nearest focus_x, and where it stands at
    # the sample nearest focus_t (each a 1-D peak; the global maximum of eta(x, t) drifts
    # upstream as the group loses height on its way)
    jf = int(np.argmin(np.abs(xs - focus_x)))
    it = int(np.argmin(np.abs(t - focus_t)))
    i = int(np.argmax(eta[:, jf]))
    t_f = t[i] + vertex(eta[:, jf], i, tp / 50)
    j = int(np.argmax(eta[it, :]))
    x_f = xs[j] + vertex(eta[it, :], j, gauge_spacing)
    crest = float(np.max(eta))
    lin = float(signal.eta(focus_x, focus_t))
    return {"x_focus": x_f, "t_focus": t_f, "crest": crest, "dx_error": x_f - focus_x,
            "dt_error": t_f - focus_t, "crest_error": crest / amplitude - 1.0,
            "linear_crest": lin, "wavelength": lam_p, "x": xs, "t": t, "eta": eta,
            "error": crest / amplitude - 1.0, "value": crest, "reference": amplitude,
            **_cost(sim, t0, n0)}


def awas_reflection(absorb=True, period=1.2, height=0.025, depth=0.3, dx=None, scheme=None,
                    length=6.0, n_periods=5, absorption=None, paddle="piston"):
    """The reflection coefficient of the paddle at x = 0 (docs/physics.md, "Active
    absorption"): a sine piston in place of the far wall sends regular waves toward it; with
    ``absorb`` the paddle (``paddle``, "piston" or "flap") is an active absorber
    (``motion="absorb"``), else it stays still (a wall). Three gauges a wavelength and more
    in front of it (Mansard & Funke spacing: x12 = L/10, x13 = L/4) separate the wave coming in from the one going out, over
    ``n_periods`` periods once the reflection has formed and before the far paddle's
    re-reflection returns.

    Returns ``kr`` (reflected over incident height), ``incident`` and ``reflected``
    (``hm0``, m; sqrt(2) H for a regular wave), the paddle's record (``paddle_t``, ``paddle_x``) and the cost; ``error``
    is ``kr``."""
    from .diagnostics import GaugeArray, reflection_three_gauge
    dx = depth / 10 if dx is None else dx
    lam = theory.wavelength(period, depth)
    cg = theory.group_velocity(period, depth)
    S = theory.stroke_for_height("piston", height, period, depth)
    x1 = max(0.6 * lam, 4 * depth)
    xs = np.array([x1, x1 + lam / 10, x1 + lam / 4])
    if absorb:
        kw = dict(motion="absorb", absorption=absorption or True, stroke=4 * S, period=period)
    else:
        kw = dict(motion="commanded", stroke=S, period=period)
    sc = scenes.wave_machine(dim=2, dx=dx, depth=depth, length=length, absorber=False,
                             far_paddle=(S, period, 0.0), probes=(), scheme=scheme,
                             paddle=paddle, **kw)
    sim, t0, n0 = _start(sc)
    ramp = period
    t_back = ramp + length / cg + x1 / cg         # the wall's reflection at the gauges
    t_on = t_back + 2 * period
    t_end = t_on + n_periods * period
    t_rr = ramp + (3 * length - x1) / cg          # the far paddle's re-reflection there
    if t_end > t_rr:
        raise ValueError(f"the flume is too short for {n_periods} clean periods: lengthen it")
    gauges = GaugeArray(xs)
    gauges.record(sim)                      # the still level, before the waves arrive
    px = []

    def rec_paddle():
        px.append((sim.time, sim.wall_state("paddle")[0]))
    sim.advance(max(t_on - 2 * period - sim.time, 0.0))
    gauges.record(sim)
    while sim.time < t_end - 1e-9:
        sim.advance(period / 40)
        gauges.record(sim)
        rec_paddle()
    t, eta = gauges.t, gauges.eta
    m = t >= t_on - 1e-9
    t, eta = t[m], eta[m]
    n_keep = int(round(n_periods * 40)) + 1
    t, eta = t[:n_keep], eta[:n_keep]
    r = reflection_three_gauge(t[:-1], eta[:-1], xs, depth, f_range=(0.8 / period, 1.2 / period))
    # incident here travels toward +x: the wave *from* the paddle; the far paddle's wave comes in
    inc, out = r["hm0_reflected"], r["hm0_incident"]
    pt = np.array(px)
    return {"kr": out / inc, "incident": inc, "reflected": out, "paddle_t": pt[:, 0],
            "paddle_x": pt[:, 1], "error": out / inc, "value": out, "reference": inc,
            "x": xs, **_cost(sim, t0, n0)}


def awas_generation(absorb=True, period=1.2, height=0.025, depth=0.3, dx=None, scheme=None,
                    length=6.0, duration=60.0, absorption=None, window_periods=5,
                    paddle="piston"):
    """Regular waves made in a closed flume (a reflecting far wall) by a paddle with or
    without active absorption (docs/physics.md, "Active absorption"; ``paddle`` "piston" or
    "flap", its position and stroke S at the still-water level): the paddle's drift
    (its mean position over ``window_periods`` periods, the largest over the run after the
    first window, over the first-order stroke S) and the waves it leaves in front of it
    (three gauges, Mansard & Funke: the outgoing and incoming heights over the last window,
    against the target height). Without absorption the wave reflected at the far wall is
    reflected again by the paddle and the tank fills with a standing wave.

    Returns ``drift`` (the paddle's mean position after the first window over S),
    ``drift_last_half`` (the same over the run's second half), ``excursion`` (the largest
    ``window_periods``-period mean over S: the slow strokes with which the absorber follows
    the tank's long waves and the surface's noise), ``paddle_t``, ``paddle_x`` (m),
    ``outgoing`` and ``incoming`` (Hm0 of the separated waves, m; sqrt(2) H for a regular
    wave), ``height`` and the cost; ``error`` is ``outgoing / (sqrt(2) height) - 1``."""
    from .diagnostics import GaugeArray, reflection_three_gauge
    dx = depth / 10 if dx is None else dx
    lam = theory.wavelength(period, depth)
    S = theory.stroke_for_height(paddle, height, period, depth)
    x1 = max(0.6 * lam, 4 * depth)
    xs = np.array([x1, x1 + lam / 10, x1 + lam / 4])
    kw = dict(absorption=absorption or True) if absorb else {}
    sc = scenes.wave_machine(dim=2, dx=dx, depth=depth, length=length, absorber=False,
                             motion="sine", period=period, height=height, probes=(),
                             scheme=scheme, paddle=paddle, **kw)
    sim, t0, n0 = _start(sc)
    gauges = GaugeArray(xs)
    px, pt = [], []
    spp = 40
    wm = wavemakers.get(paddle)
    gauges.record(sim)
    while sim.time < duration - 1e-9:
        sim.advance(period / spp)
        gauges.record(sim)
        pt.append(sim.time)
        off, vel = sim.wall_state("paddle")[:2]
        px.append(wm.to_swl(off, vel, depth)[0])          # at the still-water level (m)
    pt, px = np.array(pt), np.array(px)
    w = window_periods * spp
    means = np.convolve(px, np.ones(w) / w, mode="valid")[w:]
    after = pt > window_periods * period
    t, eta = gauges.t, gauges.eta
    n_keep = window_periods * spp
    r = reflection_three_gauge(t[-n_keep - 1:-1], eta[-n_keep - 1:-1], xs, depth,
                               f_range=(0.8 / period, 1.2 / period))
    return {"drift": abs(float(np.mean(px[after]))) / S,
            "drift_last_half": abs(float(np.mean(px[pt > 0.5 * duration]))) / S,
            "excursion": float(np.max(np.abs(means))) / S, "paddle_t": pt, "paddle_x": px,
            "stroke": S, "outgoing": r["hm0_incident"], "incoming": r["hm0_reflected"],
            "height": height, "error": r["hm0_incident"] / (math.sqrt(2) * height) - 1.0,
            "value": r["hm0_incident"], "reference": height, **_cost(sim, t0, n0)}
