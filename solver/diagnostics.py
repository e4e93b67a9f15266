"""Diagnostics: free-surface heights, probes, energy, density error, wave height, periods.

Surface height is measured as the *water column height*: the particle volume ``m/rho`` in a
column of the tank divided by the column's plan area. It equals the free-surface height for a
single-valued surface, ignores isolated spray in proportion to its volume, and needs no
surface detection.

Columns are hat-weighted along x (a triangle of half-width b) so that a particle crossing a
bin edge does not jump the height by a particle's volume. Two choices make the weighting
exact on a lattice of spacing dx (docs/physics.md, "Measuring the surface"):

* b is a whole number of dx: the lattice sum of a hat of half-width m dx is its integral for
  any offset (its Fourier transform, sinc^2, vanishes at every lattice frequency k/dx), so a
  still surface reads flat in every bin. (A hat of half-width 2.3 dx rippled by 0.27 dx over
  the 32 bins of a 1.2 m tank at d/30.)
* near an end wall the part of the hat beyond the wall is folded back into the fluid (each
  particle also counts at its mirror image), which is exact for the mirror-symmetric lattice
  a wall sees and matches the wall's no-flux condition (d eta / dx = 0 there).
"""
import math

import numpy as np

from .walls import N0, P0


def _hat(u, b):
    """Unit-area hat of half-width b at offsets u."""
    return np.clip(1.0 - np.abs(u) / b, 0.0, None) / b


def column_heights(sim, centres, half_width):
    """Water column height (m, above the tank floor) at each of ``centres`` (m), hat-weighted
    with half-width ``half_width`` (m), folded at the end walls."""
    pt = sim.particles
    xs = pt.x[:, 0]
    vol = sim.mass / pt.rho
    lo, hi = wall_extent(sim)
    c = np.asarray(centres, dtype=float)
    out = np.empty(len(c))
    # chunk over centres to bound memory (N x centres weights)
    for k0 in range(0, len(c), 64):
        ck = c[k0:k0 + 64, None]
        w = (_hat(xs[None, :] - ck, half_width) + _hat(2 * lo - xs[None, :] - ck, half_width)
             + _hat(2 * hi - xs[None, :] - ck, half_width))
        out[k0:k0 + 64] = w @ vol
    return out / sim.scene.width + sim.scene.tank_lo[-1]


def bin_half_width(sim, bin_width):
    """The hat half-width for bins ``bin_width`` m wide: the bin width or 2 dx, whichever is
    larger, rounded up to a whole number of dx."""
    dx = sim.scene.dx
    return dx * math.ceil(max(bin_width, 2.0 * dx) / dx - 1e-9)


def surface_heights(sim, x_edges):
    """Column height (m) above the floor in each bin [x_edges[k], x_edges[k+1]): the particle
    volume under a hat centred on the bin (``bin_half_width`` of the largest bin), over the
    hat's area."""
    e = np.asarray(x_edges, dtype=float)
    if e.ndim != 1 or len(e) < 2 or not np.all(np.diff(e) > 0):
        raise ValueError("x_edges must be an increasing 1-D sequence of at least 2 values")
    centres = 0.5 * (e[1:] + e[:-1])
    return column_heights(sim, centres, bin_half_width(sim, float(np.max(np.diff(e)))))


def probe(sim, x, half_width=None):
    """Column height (m) above the floor at x, hat-weighted over +-half_width (default 2 dx;
    a whole number of dx reads a still lattice exactly)."""
    b = 2.0 * sim.scene.dx if half_width is None else float(half_width)
    if not b > 0:
        raise ValueError(f"half_width must be > 0 m, got {half_width!r}")
    lo, hi = wall_extent(sim)
    if not (lo <= float(x) <= hi):
        raise ValueError(f"probe x={x} lies outside the fluid ({lo:.4g}..{hi:.4g} m)")
    return float(column_heights(sim, [float(x)], b)[0])


def wall_extent(sim, z=None):
    """(x_lo, x_hi): where the end walls (planes facing +x / -x) cut the height z (default the
    still-water depth, else mid-tank), at the current time."""
    sc = sim.scene
    dim = sim.dim
    if z is None:
        z = sc.depth if sc.depth is not None else 0.5 * (sc.tank_lo[-1] + sc.tank_hi[-1])
    lo, hi = sc.tank_lo[0], sc.tank_hi[0]
    table = sim.walls.planes
    for k in range(table.shape[0]):
        P = table[k, P0:P0 + dim]
        n = table[k, N0:N0 + dim]
        if abs(n[0]) < 0.5:
            continue
        xw = P[0] - (z - P[dim - 1]) * n[dim - 1] / n[0]
        if n[0] > 0:
            lo = max(lo, xw)
        else:
            hi = min(hi, xw)
    return lo, hi


def energy(sim):
    """dict: kinetic, potential (relative to z = 0) and total mechanical energy (J; J/m in 2-D)."""
    g = sim.scene.physics.g
    pt = sim.particles
    ke = 0.5 * sim.mass * np.sum(pt.v ** 2)
    pe = sim.mass * g * np.sum(pt.x[:, -1])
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
    return harmonic_fit(t[m], eta[m], period)[0]


def harmonic_fit(t, eta, period):
    """Least-squares fit of eta(t) by c + a cos(w t) + b sin(w t), w = 2 pi / period: returns
    the first-harmonic height H = 2 sqrt(a^2 + b^2) and the residual eta - fit."""
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    w = 2 * math.pi / period
    A = np.stack([np.ones_like(t), np.cos(w * t), np.sin(w * t)], axis=1)
    coef, *_ = np.linalg.lstsq(A, eta, rcond=None)
    return 2.0 * math.hypot(coef[1], coef[2]), eta - A @ coef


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
    x = sim.particles.x
    z = x[:, -1] - sim.scene.tank_lo[-1]
    m = z < layer
    return float(np.max(x[m, 0]) + 0.5 * sim.scene.dx) if m.any() else float("nan")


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
