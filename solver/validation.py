"""Validation cases against physics.md, as functions that run a scene and return the error
with its cost. Used by benchmarks/speed_vs_error.py (and usable from tests or a notebook).

Each returns a dict: ``error`` (relative, dimensionless), ``value`` and ``reference`` (what was
compared), ``n`` particles, ``steps``, ``sim_s``, ``wall_s`` (excluding the first call),
``psteps`` (particle-steps per wall second), ``wall_per_sim_s``.
"""
import math
import time

import numpy as np

from . import scenes, theory
from .diagnostics import dominant_period, front_position, martin_moyce, wave_height
from .simulation import Simulation


def _cost(sim, t0, n0):
    wall = time.perf_counter() - t0
    steps = sim.n_steps - n0
    return {"n": sim.n, "steps": steps, "sim_s": sim.time, "wall_s": wall,
            "psteps": sim.n * steps / max(wall, 1e-9), "wall_per_sim_s": wall / max(sim.time, 1e-9)}


def _start(scene):
    sim = Simulation(scene)
    sim.advance(sim.h / sim.c0)
    return sim, time.perf_counter(), sim.n_steps


def biesel(paddle="piston", period=1.0, depth=0.3, dx=None, dim=2, physics=None,
           height_over_depth=0.08, probe_depths=3.0, n_periods=7):
    """Wave height at a probe ``probe_depths`` depths from the paddle against Biesel."""
    dx = depth / 20 if dx is None else dx
    S = theory.stroke_for_height(paddle, height_over_depth * depth, period, depth)
    lam = theory.wavelength(period, depth)
    xp = probe_depths * depth
    sc = scenes.wave_machine(dim=dim, dx=dx, depth=depth, length=xp + 1.5 * lam, paddle=paddle,
                             period=period, stroke=S, absorber_length=lam, probes=(xp,),
                             physics=physics, width=max(6 * dx, 0.05) if dim == 3 else None)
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


def standing_wave(depth=0.5, length=1.0, amplitude=0.02, dx=None, dim=2, physics=None):
    """Mode-1 sloshing period against the dispersion relation."""
    sc = scenes.standing_wave(dim=dim, dx=dx, depth=depth, length=length, amplitude=amplitude,
                              physics=physics, width=max(4 * (dx or depth / 20), 0.05))
    T = theory.standing_wave_period(length, depth)
    sim, t0, n0 = _start(sc)
    t, eta = [], []
    while sim.time < 3.2 * T:
        sim.advance(T / 50)
        t.append(sim.time)
        eta.append(sim.probe(0.0) - depth)
    Tm = dominant_period(t, eta)
    return {"error": abs(Tm / T - 1), "value": Tm, "reference": T, **_cost(sim, t0, n0)}


def dam_break(dx=None, dim=2, physics=None, shift=0.175):
    """Surge front against Martin & Moyce (1952): RMS of the relative error of Z over the
    table, simulated T shifted by ``shift`` (the gate opening time). Also returns the front
    series ``T`` (t sqrt(2g/a)) and ``Z`` (x/a), and the column's ``a`` and ``b`` (m)."""
    a = scenes.MARTIN_MOYCE_A
    kw = {} if dim == 2 else {"column_width": a, "column_height": 2 * a,
                              "tank_length": 16 * a, "tank_height": 4 * a, "width": 4 * a}
    sc = scenes.dam_break(dim=dim, dx=dx if dx is not None else a / 20, physics=physics, **kw)
    Tr, Zr = martin_moyce()
    ts = math.sqrt(2 * 9.81 / a)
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


def hydrostatic(depth=0.3, length=0.6, dx=None, dim=2, physics=None, settle=2.0, measure=2.0):
    """Settled floor pressure (time-averaged linear fit of p(z)) against rho0 g d."""
    sc = scenes.hydrostatic_tank(dim=dim, dx=dx, depth=depth, length=length,
                                 width=max(4 * (dx or depth / 30), 0.05), physics=physics)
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


CASES = {"piston": lambda **k: biesel("piston", **k), "flap": lambda **k: biesel("flap", **k),
         "standing_wave": standing_wave, "dam_break": dam_break, "hydrostatic": hydrostatic}
