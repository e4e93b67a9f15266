"""Diagnostics: free-surface heights, probes, energy, density error, wave height, periods.

Surface height is measured as the *water column height*: the particle volume ``m/rho`` in a
column of the tank divided by the column's plan area. It equals the free-surface height for a
single-valued surface, ignores isolated spray in proportion to its volume, and needs no
surface detection. Probes use a hat weight of half-width 2 dx along x, which reproduces a
uniform lattice exactly.
"""
import math

import numpy as np


def _volumes(sim):
    return sim.mass / sim._rho


def surface_heights(sim, x_edges):
    """Column height (m) above the floor in each bin [x_edges[k], x_edges[k+1]): the particle
    volume under a hat weight centred on the bin, of half-width max(bin width, 2 dx), divided
    by the hat's area between the walls. The hat keeps a particle crossing a bin edge from
    jumping the height by a particle's volume (at dx = d/10 that jump is ~8 % of the depth for
    bins ~dx wide)."""
    e = np.asarray(x_edges, dtype=float)
    if e.ndim != 1 or len(e) < 2 or not np.all(np.diff(e) > 0):
        raise ValueError("x_edges must be an increasing 1-D sequence of at least 2 values")
    centres = 0.5 * (e[1:] + e[:-1])
    b = np.maximum(np.diff(e), 2.0 * sim.scene.dx)
    xs = sim._x[:, 0]
    vol = _volumes(sim)
    lo, hi = wall_extent(sim)
    out = np.empty(len(centres))
    # chunk over bins to bound memory (N x bins weights)
    for k0 in range(0, len(centres), 64):
        c = centres[k0:k0 + 64, None]
        bb = b[k0:k0 + 64, None]
        w = np.clip(1.0 - np.abs(xs[None, :] - c) / bb, 0.0, None) / bb
        frac = np.array([_hat_mass(hi - ci, bi) - _hat_mass(lo - ci, bi)
                         for ci, bi in zip(c[:, 0], bb[:, 0])])
        out[k0:k0 + 64] = (w @ vol) / (sim.scene.width * np.maximum(frac, 1e-9))
    return out + sim.scene.tank_lo[-1]


def probe(sim, x, half_width=None):
    """Column height (m) above the floor at x, hat-weighted over +-half_width (default 2 dx)."""
    b = 2.0 * sim.scene.dx if half_width is None else float(half_width)
    if not b > 0:
        raise ValueError(f"half_width must be > 0 m, got {half_width!r}")
    xs = sim._x[:, 0]
    u = np.abs(xs - float(x))
    w = np.clip(1.0 - u / b, 0.0, None) / b
    # a hat cut by a wall: normalise by the part of it between the walls
    lo, hi = wall_extent(sim)
    frac = _hat_mass(hi - x, b) - _hat_mass(lo - x, b)
    if frac <= 1e-9:
        raise ValueError(f"probe x={x} lies outside the fluid ({lo:.4g}..{hi:.4g} m)")
    return float(np.sum(w * _volumes(sim)) / (sim.scene.width * frac)) + sim.scene.tank_lo[-1]


def wall_extent(sim, z=None):
    """(x_lo, x_hi): where the end walls (planes facing +x / -x) cut the height z (default the
    still-water depth, else mid-tank), at the current time."""
    sc = sim.scene
    dim = sim.dim
    if z is None:
        z = sc.depth if sc.depth is not None else 0.5 * (sc.tank_lo[-1] + sc.tank_hi[-1])
    lo, hi = sc.tank_lo[0], sc.tank_hi[0]
    for k in range(sim._planes.shape[0]):
        P = sim._planes[k, 0:dim]
        n = sim._planes[k, 3:3 + dim]
        if abs(n[0]) < 0.5:
            continue
        xw = P[0] - (z - P[dim - 1]) * n[dim - 1] / n[0]
        if n[0] > 0:
            lo = max(lo, xw)
        else:
            hi = min(hi, xw)
    return lo, hi


def _hat_mass(u, b):
    """Integral of the unit hat of half-width b from -inf to u."""
    u = min(max(u, -b), b)
    if u <= 0:
        return 0.5 * (1 + u / b) ** 2
    return 1 - 0.5 * (1 - u / b) ** 2


def energy(sim):
    g = sim.scene.physics.g
    v2 = np.sum(sim._v ** 2)
    ke = 0.5 * sim.mass * v2
    pe = sim.mass * g * np.sum(sim._x[:, -1])
    return {"kinetic": float(ke), "potential": float(pe), "total": float(ke + pe)}


def wave_height(t, eta, period, t_start, t_end=None):
    """Height H (crest to trough) of the first harmonic at ``period`` in the window
    [t_start, t_end], trimmed to a whole number of periods: a least-squares fit of
    a + b cos(wt) + c sin(wt), H = 2 sqrt(b^2 + c^2)."""
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    t_end = t[-1] if t_end is None else t_end
    n_per = math.floor((t_end - t_start) / period + 1e-9)
    if n_per < 1:
        raise ValueError(f"the window [{t_start}, {t_end}] s holds no whole period of {period} s")
    m = (t >= t_start) & (t <= t_start + n_per * period)
    w = 2 * math.pi / period
    A = np.stack([np.ones(m.sum()), np.cos(w * t[m]), np.sin(w * t[m])], axis=1)
    coef, *_ = np.linalg.lstsq(A, eta[m], rcond=None)
    return 2.0 * math.hypot(coef[1], coef[2])


def dominant_period(t, eta):
    """Mean period from upward zero crossings of eta - mean(eta) (linear interpolation)."""
    t = np.asarray(t, float)
    y = np.asarray(eta, float) - np.mean(eta)
    idx = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
    if len(idx) < 2:
        raise ValueError("fewer than two upward zero crossings: no period can be measured")
    tc = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    return float(np.mean(np.diff(tc)))


def front_position(sim, layer=None):
    """Dam-break surge front: the largest x of particles within ``layer`` (default 2 dx)
    of the floor, plus dx/2 (the particle's half-width)."""
    layer = 2.0 * sim.scene.dx if layer is None else layer
    z = sim._x[:, -1] - sim.scene.tank_lo[-1]
    m = z < layer
    return float(np.max(sim._x[m, 0]) + 0.5 * sim.scene.dx) if m.any() else float("nan")


def martin_moyce(a_in=None):
    """Martin & Moyce (1952) surge-front data (n^2 = 2): arrays (T, Z) with T = t sqrt(2 g / a),
    Z = x / a; ``a_in`` selects the 2.25 or 1.125 inch column (default both)."""
    import csv
    import os
    path = os.path.join(os.path.dirname(__file__), "data", "dam_break_martin_moyce_1952.csv")
    rows = []
    with open(path) as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            if a_in is None or float(row["a_in"]) == float(a_in):
                rows.append((float(row["T"]), float(row["Z"])))
    rows.sort()
    T, Z = (np.array(c) for c in zip(*rows))
    return T, Z
