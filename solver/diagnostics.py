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
* at an inclined end wall (a flap) each particle is folded at the face at its own height
  (mirror x' = 2 x_face(z) - x), so every row of a lattice that follows the face reads
  exactly as at a vertical wall. Folding at the vertical through the still-water line instead
  read the wedge between that vertical and the face as surface elevation, ~X d / b in phase
  with the flap (X its still-water displacement; 36 mm in the first bin of a still tank at
  X = 9 mm, twice the true near-field elevation of a 10 mm stroke: docs/results.md, "The
  surface at a flap").
"""
import math

import numpy as np
from numba import njit

from .walls import HINGE, N0, OMEGA, P0, V0


def _hat(u, b):
    """Unit-area hat of half-width b at offsets u."""
    return np.clip(1.0 - np.abs(u) / b, 0.0, None) / b


@njit(cache=True)
def _hat_sums(xs, lo, hi, vol, centres, order, b):
    """sum_i vol_i [hat(x_i - c) + hat(2 lo_i - x_i - c) + hat(2 hi_i - x_i - c)] for each
    centre c: each particle and its two mirror images visit only the centres within b of
    them (``order`` sorts ``centres``), so the cost is O(N log C), not O(N C)."""
    sc = centres[order]
    out = np.zeros(len(centres))
    inv_b = 1.0 / b
    for i in range(xs.shape[0]):
        for img in range(3):
            u = xs[i] if img == 0 else (2.0 * lo[i] - xs[i] if img == 1 else 2.0 * hi[i] - xs[i])
            k = np.searchsorted(sc, u - b)
            while k < len(sc) and sc[k] < u + b:
                w = 1.0 - abs(u - sc[k]) * inv_b
                if w > 0.0:
                    out[order[k]] += vol[i] * w * inv_b
                k += 1
    return out


def column_heights(sim, centres, half_width):
    """Water column height (m, above the tank floor) at each of ``centres`` (m), hat-weighted
    with half-width ``half_width`` (m), folded at the end walls (at an inclined wall, at its
    face at each particle's height)."""
    pt = sim.particles
    xs = np.ascontiguousarray(pt.x[:, 0])
    vol = sim.mass / pt.rho
    lo, hi = wall_extent(sim, pt.x[:, -1])     # each particle's fold lines, at its height
    c = np.ascontiguousarray(centres, dtype=float).reshape(-1)
    out = _hat_sums(xs, lo, hi, vol, c, np.argsort(c, kind="stable"), float(half_width))
    return out / sim.scene.width + sim.scene.tank_lo[-1]


def surface_rates(sim, x_edges, eps=1e-6):
    """The rate of ``surface_heights`` (m/s) at the current state, from the particles'
    velocities: the hat sums with every particle moved by +-eps seconds of its velocity,
    differenced. The sums are piecewise linear in the positions, so a small eps gives the
    discrete sum's instantaneous rate -- which jumps where a particle crosses a hat's kink, and
    where the lattice's columns sit on the kinks (bins 5 dx wide centred on columns, as at
    d/20 in the 2.4 m tank) a bin's instantaneous rate is off by a column's whole share
    (measured: -0.002 against the interval's 0.028 m/s). A larger eps (an environment passes
    half its control interval) averages the crossings over the particles' drift, as a finite
    difference over that interval does. The end walls' fold lines drift with the walls (each
    face's x at a particle's height moved by +-eps of its rate, ``wall_extent_rate``; exact
    to first order in eps, so a piston moving at constant speed is followed exactly) and the
    particles' volumes m/rho are held as they are (the density's own rate is left out)."""
    if not eps > 0:
        raise ValueError(f"eps must be > 0 s, got {eps!r}")
    centres, b = _bins(sim, x_edges)
    pt = sim.particles
    vol = sim.mass / pt.rho
    z = pt.x[:, -1]
    (lo, hi), (ulo, uhi) = _wall_cuts(sim, z)     # the fold lines and their rates, at once
    order = np.argsort(centres, kind="stable")
    sums = [_hat_sums(np.ascontiguousarray(pt.x[:, 0] + sign * eps * pt.v[:, 0]),
                      lo + sign * eps * ulo, hi + sign * eps * uhi, vol, centres, order, float(b))
            for sign in (1.0, -1.0)]
    return (sums[0] - sums[1]) / (2.0 * eps) / sim.scene.width


def bin_half_width(sim, bin_width):
    """The hat half-width for bins ``bin_width`` m wide: the bin width or 2 dx, whichever is
    larger, rounded up to a whole number of dx."""
    dx = sim.scene.dx
    return dx * math.ceil(max(bin_width, 2.0 * dx) / dx - 1e-9)


def surface_heights(sim, x_edges):
    """Column height (m) above the floor in each bin [x_edges[k], x_edges[k+1]): the particle
    volume under a hat centred on the bin (``bin_half_width`` of the largest bin), over the
    hat's area."""
    return column_heights(sim, *_bins(sim, x_edges))


def _bins(sim, x_edges):
    """(centres, hat half-width) of the bins [x_edges[k], x_edges[k+1]), checked."""
    e = np.asarray(x_edges, dtype=float)
    if e.ndim != 1 or len(e) < 2 or not np.all(np.diff(e) > 0):
        raise ValueError("x_edges must be an increasing 1-D sequence of at least 2 values")
    return (np.ascontiguousarray(0.5 * (e[1:] + e[:-1])),
            bin_half_width(sim, float(np.max(np.diff(e)))))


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
    still-water depth, else mid-tank), at the current time. ``z`` may be an array (then so
    are x_lo and x_hi: an inclined wall's face at each height)."""
    return _wall_cuts(sim, z)[0]


def wall_extent_rate(sim, z=None):
    """(dx_lo/dt, dx_hi/dt) (m/s): the rates of ``wall_extent`` at height z, from each wall's
    velocity at its face there (the face's x at fixed height moves at v.n / n_x, rotation
    included: exact to first order in time)."""
    return _wall_cuts(sim, z)[1]


def _wall_cuts(sim, z):
    sc = sim.scene
    dim = sim.dim
    if z is None:
        z = sc.depth if sc.depth is not None else 0.5 * (sc.tank_lo[-1] + sc.tank_hi[-1])
    scalar = np.ndim(z) == 0
    z = np.asarray(z, dtype=float)
    lo, hi = np.full(z.shape, sc.tank_lo[0]), np.full(z.shape, sc.tank_hi[0])
    ulo, uhi = np.zeros(z.shape), np.zeros(z.shape)
    table = sim.walls.planes
    for k in range(table.shape[0]):
        P = table[k, P0:P0 + dim]
        n = table[k, N0:N0 + dim]
        if abs(n[0]) < 0.5:
            continue
        xw = P[0] - (z - P[dim - 1]) * n[dim - 1] / n[0]
        # the face's velocity at (xw, z): V + omega e_y x (r - hinge), its normal part over n_x
        om = table[k, OMEGA]
        vx = table[k, V0] + om * (z - table[k, HINGE + dim - 1])
        vz = table[k, V0 + dim - 1] - om * (xw - table[k, HINGE])
        uw = (vx * n[0] + vz * n[dim - 1]) / n[0]
        if n[0] > 0:
            take = xw > lo
            lo, ulo = np.where(take, xw, lo), np.where(take, uw, ulo)
        else:
            take = xw < hi
            hi, uhi = np.where(take, xw, hi), np.where(take, uw, uhi)
    if scalar:
        return (float(lo), float(hi)), (float(ulo), float(uhi))
    return (lo, hi), (ulo, uhi)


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


# ---- gauges and wave analysis (Goda & Suzuki 1976; Mansard & Funke 1980)
#
# Complex amplitudes follow one convention throughout: eta(t) = Re(A exp(i w t)), so a
# progressive wave eta = a cos(w t - k x + phi) has A = a exp(i (phi - k x)) at x, and a wave
# travelling toward -x, a cos(w t + k x + phi), has A = a exp(i (phi + k x)).
from .theory import G, wavenumber  # noqa: E402

def _finite_1d(name, value, min_len=1):
    """``value`` as a finite 1-D float array of at least ``min_len`` entries."""
    a = np.asarray(value, dtype=float)
    if a.ndim != 1 or len(a) < min_len or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be a finite 1-D sequence of at least {min_len} values, "
                         f"got shape {a.shape}")
    return a


def _positive(name, value):
    """``value`` as a float > 0 (finite; bools refused)."""
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    if not (ok and math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def _records(t, eta, min_len=2):
    """(t, eta) with t finite 1-D and eta finite (n,) or (n, m) with n = len(t)."""
    t = _finite_1d("t", t, min_len)
    eta = np.asarray(eta, dtype=float)
    if eta.ndim not in (1, 2) or eta.shape[0] != len(t) or not np.all(np.isfinite(eta)):
        raise ValueError(f"eta must be finite with shape ({len(t)},) or ({len(t)}, n_gauges) "
                         f"to match t, got shape {eta.shape}")
    return t, eta


def _sample_step(t):
    """The sampling interval dt (s) of a uniformly sampled, increasing t (relative tolerance
    1e-6 on every step)."""
    dt = np.diff(t)
    step = float(np.mean(dt))
    if not (step > 0 and np.all(np.abs(dt - step) <= 1e-6 * step)):
        raise ValueError("t must be uniformly sampled and increasing (every step within 1e-6 "
                         f"of the mean step), got steps {dt.min():.9g}..{dt.max():.9g} s")
    return step


def _band(f, f_range):
    """Boolean mask of frequencies f (Hz) kept: f > 0 and, with ``f_range`` = (f_lo, f_hi),
    f_lo <= f <= f_hi, 0 <= f_lo < f_hi."""
    keep = f > 0
    if f_range is not None:
        try:
            lo, hi = (float(v) for v in f_range)
        except (TypeError, ValueError):
            raise ValueError(f"f_range must be a pair (f_lo, f_hi) in Hz, got {f_range!r}") \
                from None
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
            raise ValueError(f"f_range must be finite with 0 <= f_lo < f_hi (Hz), got {f_range!r}")
        keep &= (f >= lo) & (f <= hi)
    return keep


class GaugeArray:
    """Wave gauges at fixed x: records the free-surface elevation eta = h - level (m) at
    positions ``xs`` (m) from the column heights h (``column_heights``, hat half-width
    ``half_width`` m, default 2 dx). ``level`` (m, in the frame of ``column_heights``) is the
    still-water height; by default the heights at the first record, which must then be of a
    still tank. The positions must lie between the end walls (``wall_extent``) at the first
    record."""

    def __init__(self, xs, half_width=None, level=None):
        self.xs = _finite_1d("xs", xs, 1)
        self.half_width = None if half_width is None else _positive("half_width", half_width)
        if level is not None:
            ok = (isinstance(level, (int, float, np.integer, np.floating))
                  and not isinstance(level, bool))
            if not (ok and math.isfinite(level)):
                raise ValueError(f"level must be a finite number (m), got {level!r}")
            level = float(level) + np.zeros(len(self.xs))
        self.level = level
        self._t = []
        self._h = []

    def record(self, sim):
        """Append sim.time (s) and the column heights (m) at the gauges."""
        time = float(sim.time)
        if not self._t:
            lo, hi = wall_extent(sim)
            for x in self.xs:
                if not lo <= x <= hi:
                    raise ValueError(f"gauge at xs={x:g} m lies outside the fluid "
                                     f"({lo:.4g}..{hi:.4g} m)")
        elif not time > self._t[-1]:
            raise ValueError(f"sim.time must increase between records, got {time} s after "
                             f"{self._t[-1]} s")
        b = 2.0 * sim.scene.dx if self.half_width is None else self.half_width
        h = column_heights(sim, self.xs, b)
        if self.level is None:
            self.level = h.copy()
        self._t.append(time)
        self._h.append(h)

    @property
    def t(self):
        """Record times (s), shape (n,)."""
        return np.array(self._t, dtype=float)

    @property
    def eta(self):
        """Surface elevation above ``level`` (m), shape (n, n_gauges)."""
        if not self._h:
            return np.zeros((0, len(self.xs)))
        return np.array(self._h) - self.level

    def to_csv(self, path):
        """Write t and eta as CSV with the header ``t,x=0.5m,...``."""
        header = ",".join(["t"] + [f"x={x:g}m" for x in self.xs])
        data = np.column_stack([self.t, self.eta]) if self._t else np.zeros((0, len(self.xs) + 1))
        np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.10g")


def spectrum(t, eta, nperseg=None):
    """One-sided variance density S(f) (m^2/Hz) of eta (m; shape (n,) or (n, n_gauges)) by
    Welch's method (``scipy.signal.welch``: Hann window, 50 % overlap, each segment's mean
    removed), so that the integral of S over f > 0 is the variance of eta. ``t`` (s) must be
    uniformly sampled; ``nperseg`` (samples, 2..n) defaults to n // 8, at least 64 and at most
    n. Returns (f in Hz, S) with S of shape (n_f,) or (n_f, n_gauges)."""
    from scipy.signal import welch
    t, eta = _records(t, eta, 8)
    dt = _sample_step(t)
    n = len(t)
    if nperseg is None:
        nperseg = min(max(64, n // 8), n)
    elif not (isinstance(nperseg, (int, np.integer)) and not isinstance(nperseg, bool)
              and 2 <= nperseg <= n):
        raise ValueError(f"nperseg must be an integer with 2 <= nperseg <= {n} (the record "
                         f"length), got {nperseg!r}")
    nperseg = int(nperseg)
    return welch(eta, fs=1.0 / dt, window="hann", nperseg=nperseg, noverlap=nperseg // 2,
                 detrend="constant", return_onesided=True, scaling="density", axis=0)


def spectral_stats(f, S, f_range=None):
    """Wave statistics of a variance density S(f) (m^2/Hz at f in Hz, 1-D), from the moments
    m_n = integral f^n S df (trapezoid rule over f > 0 within ``f_range`` = (f_lo, f_hi) Hz):
    dict with ``m0`` (m^2), ``hm0`` = 4 sqrt(m0) (m), ``tp`` = 1 / (f at the largest S) (s),
    ``tp_weighted`` = 1 / fp with fp = int f S^4 df / int S^4 df (Young 1995: robust to a
    noisy or flat-topped peak) (s), ``tm01`` = m0 / m1 and ``tm02`` = sqrt(m0 / m2) (s)."""
    f = _finite_1d("f", f, 2)
    S = np.asarray(S, dtype=float)
    if S.shape != f.shape or not np.all(np.isfinite(S)) or np.any(S < 0):
        raise ValueError(f"S must be finite, >= 0 and of f's shape {f.shape}, got shape {S.shape}")
    if not np.all(np.diff(f) > 0):
        raise ValueError("f must be increasing")
    keep = _band(f, f_range)
    if np.count_nonzero(keep) < 2:
        raise ValueError(f"f_range must hold at least 2 frequencies of f > 0, got {f_range!r}")
    f, S = f[keep], S[keep]
    m0, m1, m2 = (float(np.trapezoid(f ** n * S, f)) for n in (0, 1, 2))
    if not m0 > 0:
        raise ValueError("S must be > 0 somewhere in f_range (no variance to analyse)")
    s4 = (S / S.max()) ** 4
    fp = np.trapezoid(f * s4, f) / np.trapezoid(s4, f)
    return {"m0": m0, "hm0": 4.0 * math.sqrt(m0), "tp": float(1.0 / f[np.argmax(S)]),
            "tp_weighted": float(1.0 / fp), "tm01": m0 / m1, "tm02": math.sqrt(m0 / m2)}


def band_energy_ratios(f, S, S_ref, edges):
    """The measured over the reference variance in each frequency band: for consecutive
    ``edges`` (Hz, increasing, >= 2 of them), sum S / sum S_ref over f_lo <= f < f_hi -- a
    transfer function per band (1 where a sea arrives with its target energy; its square
    root is the amplitude's ratio). S and S_ref are variance densities on the same f (e.g.
    ``spectrum`` of a gauge and of the target sea's linear elevation there, so both carry the
    same smoothing). Returns an array of len(edges) - 1 ratios; NaN where S_ref holds no
    variance in the band (none of f in it)."""
    f = _finite_1d("f", f, 2)
    S = np.asarray(S, dtype=float)
    S_ref = np.asarray(S_ref, dtype=float)
    for name, arr in (("S", S), ("S_ref", S_ref)):
        if arr.shape != f.shape or not np.all(np.isfinite(arr)) or np.any(arr < 0):
            raise ValueError(f"{name} must be finite, >= 0 and of f's shape {f.shape}, got "
                             f"shape {arr.shape}")
    edges = _finite_1d("edges", edges, 2)
    if not np.all(np.diff(edges) > 0):
        raise ValueError(f"edges must be increasing (Hz), got {edges.tolist()}")
    out = np.full(len(edges) - 1, np.nan)
    for k in range(len(edges) - 1):
        b = (f >= edges[k]) & (f < edges[k + 1])
        ref = float(np.sum(S_ref[b]))
        if ref > 0:
            out[k] = float(np.sum(S[b])) / ref
    return out


def harmonic_amplitudes(t, eta, period, n_harmonics=2):
    """Complex amplitudes A_n (m) of the harmonics of ``period`` (s): least-squares fit of
    eta(t) = c + sum_{n=1..N} Re(A_n exp(i n w t)), w = 2 pi / period, over a record (any
    sampling) at least one period long. Returns A of shape (N,) for eta of shape (n,), or
    (N, n_gauges) for (n, n_gauges); A[0] is the first harmonic, |A_n| its amplitude."""
    t, eta = _records(t, eta, 2)
    period = _positive("period", period)
    if not (isinstance(n_harmonics, (int, np.integer)) and not isinstance(n_harmonics, bool)
            and n_harmonics >= 1):
        raise ValueError(f"n_harmonics must be an integer >= 1, got {n_harmonics!r}")
    if len(t) < 2 * n_harmonics + 1:
        raise ValueError(f"t must hold at least 2 n_harmonics + 1 = {2 * n_harmonics + 1} "
                         f"samples, got {len(t)}")
    if t.max() - t.min() < period * (1 - 1e-9):
        raise ValueError(f"t must span at least one period ({period} s), got "
                         f"{t.max() - t.min():.6g} s")
    wt = 2 * math.pi / period * (t - t[0])
    n = np.arange(1, n_harmonics + 1)
    # Re(A e^{i n w t}) = Re(A) cos(n w t) - Im(A) sin(n w t); time measured from t[0] for
    # conditioning, the phase shifted back to t = 0 below
    M = np.column_stack([np.ones_like(t), np.cos(np.outer(wt, n)), -np.sin(np.outer(wt, n))])
    coef, _, rank, _ = np.linalg.lstsq(M, eta, rcond=None)
    if rank < M.shape[1]:
        raise ValueError(f"t does not resolve {n_harmonics} harmonics of period {period} s "
                         "(sampling at or below twice the highest harmonic's frequency)")
    A = coef[1:1 + n_harmonics] + 1j * coef[1 + n_harmonics:]
    shift = np.exp(-1j * n * 2 * math.pi / period * t[0])
    return A * (shift[:, None] if A.ndim == 2 else shift)


def free_second_harmonic(xs, A2, k_bound, k_free):
    """Split the second harmonic along a gauge array into its bound and free waves: complex
    amplitudes A2(x) (m) at gauges xs (m) fitted by least squares with
    A2(x) = B exp(-i k_bound x) + F exp(-i k_free x), k_bound = 2 k (1/m; the bound wave
    travels with the first harmonic) and k_free from the dispersion relation at 2 w
    (``theory.wavenumber(period / 2, depth)``), both for waves travelling toward +x. Needs
    >= 3 gauges spanning at least a quarter of the beat length 2 pi / |k_free - k_bound|.
    Returns (B, F, residual_rms) with B, F complex at x = 0 (m) and the rms misfit (m)."""
    xs = _finite_1d("xs", xs, 1)
    if len(xs) < 3:
        raise ValueError(f"xs must hold at least 3 gauges, got {len(xs)}")
    A2 = np.asarray(A2, dtype=complex)
    if A2.shape != xs.shape or not np.all(np.isfinite(A2)):
        raise ValueError(f"A2 must be finite with the shape of xs {xs.shape}, got {A2.shape}")
    k_bound = _positive("k_bound", k_bound)
    k_free = _positive("k_free", k_free)
    if k_free == k_bound:
        raise ValueError("k_free must differ from k_bound (the two waves are then inseparable)")
    beat = 2 * math.pi / abs(k_free - k_bound)
    span = float(xs.max() - xs.min())
    if span < 0.25 * beat:
        raise ValueError(f"xs must span at least a quarter of the beat length 2 pi/|k_free - "
                         f"k_bound| = {beat:.4g} m, i.e. >= {0.25 * beat:.4g} m, got {span:.4g} m")
    M = np.column_stack([np.exp(-1j * k_bound * xs), np.exp(-1j * k_free * xs)])
    (B, F), *_ = np.linalg.lstsq(M, A2, rcond=None)
    resid = A2 - M @ np.array([B, F])
    return complex(B), complex(F), float(np.sqrt(np.mean(np.abs(resid) ** 2)))


def _fourier_amplitudes(t, etas):
    """Frequencies f (Hz, 0 < f < fs/2) and complex amplitudes Z (n_f, n_gauges) (m) of
    uniformly sampled records: eta = sum_f Re(Z exp(i 2 pi f t)), by numpy's rfft."""
    dt = _sample_step(t)
    n = len(t)
    X = np.fft.rfft(etas, axis=0)
    f = np.fft.rfftfreq(n, dt)
    inner = (f > 0) & (f < 0.5 / dt * (1 - 1e-12))   # drop the mean and the Nyquist bin
    f = f[inner]
    # X_m = (n / 2) Z e^{i w t[0]} for eta = Re(Z e^{i w t}) sampled from t[0]
    Z = 2.0 / n * X[inner] * np.exp(-2j * np.pi * f * t[0])[:, None]
    return f, Z


def _wavenumbers(f, depth, g):
    return np.array([wavenumber(1.0 / fi, depth, g) for fi in f])


def _reflection_result(f, a_i, a_r):
    """The dict of ``reflection_two_gauge`` from kept f and complex amplitudes (m)."""
    if len(f) == 0:
        raise ValueError("no frequency is left to analyse: widen f_range or change the gauge "
                         "spacing (frequencies with a near-singular gauge geometry are dropped)")
    e_i = float(np.sum(np.abs(a_i) ** 2) / 2)
    e_r = float(np.sum(np.abs(a_r) ** 2) / 2)
    return {"f": f, "a_incident": a_i, "a_reflected": a_r,
            "hm0_incident": 4.0 * math.sqrt(e_i), "hm0_reflected": 4.0 * math.sqrt(e_r),
            "kr": math.sqrt(e_r / e_i) if e_i > 0 else float("nan")}


def reflection_two_gauge(t, eta1, eta2, spacing, depth, f_range=None, g=G):
    """Incident and reflected waves from two gauges (Goda & Suzuki 1976): gauges at x1 and
    x1 + ``spacing`` (m) in water ``depth`` (m), the incident wave travelling toward +x. Per
    Fourier frequency (rfft of the whole records, uniformly sampled at t in s, 0 < f < fs/2)
    with k from the dispersion relation, Z1 = A_I + A_R and Z2 = A_I e^{-ik s} + A_R e^{ik s}:
    A_I = (Z1 e^{ik s} - Z2) / (2i sin k s), A_R = (Z2 - Z1 e^{-ik s}) / (2i sin k s).
    Frequencies with |sin k s| < 0.1 (s near n L / 2) or outside ``f_range`` (Hz) are dropped.
    Returns dict: ``f`` (Hz), ``a_incident``, ``a_reflected`` (complex, m, at x1),
    ``hm0_incident``, ``hm0_reflected`` = 4 sqrt(sum |A|^2 / 2) (m) and ``kr`` = sqrt(E_R/E_I)."""
    t, eta1 = _records(t, eta1, 8)
    _, eta2 = _records(t, eta2, 8)
    if eta1.ndim != 1 or eta2.ndim != 1:
        raise ValueError("eta1 and eta2 must be 1-D records of one gauge each")
    spacing = _positive("spacing", spacing)
    depth = _positive("depth", depth)
    g = _positive("g", g)
    f, Z = _fourier_amplitudes(t, np.column_stack([eta1, eta2]))
    keep = _band(f, f_range)
    f, Z = f[keep], Z[keep]
    ks = _wavenumbers(f, depth, g) * spacing
    ok = np.abs(np.sin(ks)) >= 0.1
    f, Z, ks = f[ok], Z[ok], ks[ok]
    den = 2j * np.sin(ks)
    a_i = (Z[:, 0] * np.exp(1j * ks) - Z[:, 1]) / den
    a_r = (Z[:, 1] - Z[:, 0] * np.exp(-1j * ks)) / den
    return _reflection_result(f, a_i, a_r)


def regular_wave_separation(t, etas, xs, period, depth, toward="+x", harmonics=1, g=G):
    """Incident and reflected regular waves of one ``period`` (s) from two or more gauges at
    ``xs`` (m; etas of shape (n, n_gauges), m, sampled at t in s, not necessarily uniformly or
    over whole periods): the Mansard & Funke (1980) least squares at that frequency and its
    first ``harmonics`` multiples, done in the time domain,
    eta_p(t) = c_p + sum_n Re[(A_I,n E_pn + A_R,n conj(E_pn)) e^(i n w t)] with
    E_pn = e^(-i k_n (x_p - x_1)) for an incident wave travelling ``toward`` "+x" (e^(+i k_n
    ...) for "-x"), k_n the free wavenumber at period / n, a mean c_p per gauge. A window of a
    period resolves the harmonics; the gauge geometry must not be singular at any k_n
    (sqrt(1 - |sum_p E_pn^2|^2 / P^2) >= 0.1: for two gauges |sin k s| >= 0.1, the criterion
    of ``reflection_two_gauge``). A bound (locked) harmonic travels at n k, not k_n, so part
    of it reads as reflected. Returns dict: ``a_incident``, ``a_reflected`` (complex, m, at
    x_1, the first harmonic), ``incident_harmonics``, ``reflected_harmonics`` (complex arrays
    over n = 1..harmonics), ``kr`` (first harmonic's |A_R| / |A_I|) and ``rms_residual`` (m)."""
    t, etas = _records(t, etas, 4)
    xs = _finite_1d("xs", xs, 2)
    if etas.ndim != 2 or etas.shape[1] != len(xs):
        raise ValueError(f"etas must have shape ({len(t)}, {len(xs)}) (one column per gauge in "
                         f"xs), got {etas.shape}")
    period = _positive("period", period)
    depth = _positive("depth", depth)
    if toward not in ("+x", "-x"):
        raise ValueError(f"toward must be '+x' or '-x', got {toward!r}")
    if not (isinstance(harmonics, (int, np.integer)) and 1 <= harmonics <= 10):
        raise ValueError(f"harmonics must be an integer in [1, 10], got {harmonics!r}")
    if len(t) < 2 * harmonics + 1:
        raise ValueError(f"t must hold at least 2 harmonics + 1 = {2 * harmonics + 1} samples "
                         f"(a cosine and a sine per harmonic and a mean), got {len(t)}")
    P = len(xs)
    sign = -1.0 if toward == "+x" else 1.0
    cols = []
    w = 2 * math.pi / period
    for n in range(1, harmonics + 1):
        k = wavenumber(period / n, depth, g)
        E = np.exp(1j * sign * k * (xs - xs[0]))
        if math.sqrt(max(1.0 - abs(np.sum(E ** 2)) ** 2 / P ** 2, 0.0)) < 0.1:
            raise ValueError(f"the gauges at {xs.tolist()} m cannot separate waves of period "
                             f"{period / n:.4g} s (harmonic {n}, wavelength "
                             f"{2 * math.pi / k:.3g} m): spacings near whole half-wavelengths")
        c, s_ = np.cos(n * w * t), np.sin(n * w * t)
        # Re(Z e^{inwt}) = Re Z cos - Im Z sin, Z = (a + ib) E + (c + id) conj(E), per gauge
        cols += [np.concatenate([E[p].real * c - E[p].imag * s_ for p in range(P)]),
                 np.concatenate([-E[p].imag * c - E[p].real * s_ for p in range(P)]),
                 np.concatenate([E[p].real * c + E[p].imag * s_ for p in range(P)]),
                 np.concatenate([E[p].imag * c - E[p].real * s_ for p in range(P)])]
    means = np.kron(np.eye(P), np.ones((len(t), 1)))
    A = np.column_stack(cols + [means])
    b = np.concatenate([etas[:, p] for p in range(P)])
    sol, *_ = np.linalg.lstsq(A, b, rcond=None)
    a_i = sol[0:4 * harmonics:4] + 1j * sol[1:4 * harmonics:4]
    a_r = sol[2:4 * harmonics:4] + 1j * sol[3:4 * harmonics:4]
    resid = b - A @ sol
    return {"a_incident": complex(a_i[0]), "a_reflected": complex(a_r[0]),
            "incident_harmonics": a_i, "reflected_harmonics": a_r,
            "kr": abs(a_r[0]) / abs(a_i[0]) if abs(a_i[0]) > 0 else float("nan"),
            "rms_residual": float(np.sqrt(np.mean(resid ** 2)))}


def reflection_three_gauge(t, etas, xs, depth, f_range=None, g=G):
    """Incident and reflected waves from three or more gauges (Mansard & Funke 1980): per
    Fourier frequency, least squares for A_I, A_R in Z_p = A_I e^{-ik (x_p - x_1)} +
    A_R e^{ik (x_p - x_1)} over the gauges p at ``xs`` (m; etas of shape (n, n_gauges), m,
    like ``GaugeArray.eta``), the incident wave travelling toward +x. A frequency is dropped
    where the normal matrix is near singular, sqrt(1 - |sum_p e^{2ik x_p}|^2 / P^2) < 0.1 (for
    two gauges exactly |sin k s| < 0.1), or outside ``f_range`` (Hz). Same dict as
    ``reflection_two_gauge``, amplitudes at x_1 = xs[0]."""
    t, etas = _records(t, etas, 8)
    xs = _finite_1d("xs", xs, 1)
    if len(xs) < 3:
        raise ValueError(f"xs must hold at least 3 gauges, got {len(xs)}")
    if etas.ndim != 2 or etas.shape[1] != len(xs):
        raise ValueError(f"etas must have shape ({len(t)}, {len(xs)}) (one column per gauge in "
                         f"xs), got {etas.shape}")
    depth = _positive("depth", depth)
    g = _positive("g", g)
    f, Z = _fourier_amplitudes(t, etas)
    keep = _band(f, f_range)
    f, Z = f[keep], Z[keep]
    k = _wavenumbers(f, depth, g)
    E = np.exp(-1j * np.outer(k, xs - xs[0]))          # incident wave's phase at each gauge
    P = len(xs)
    s = np.sum(E ** 2, axis=1)
    ok = np.sqrt(np.clip(1.0 - np.abs(s) ** 2 / P ** 2, 0.0, None)) >= 0.1
    f, Z, E, s = f[ok], Z[ok], E[ok], s[ok]
    # normal equations of Z = A_I E + A_R conj(E): [[P, conj(s)], [s, P]] (A_I, A_R) = (b1, b2)
    b1 = np.sum(np.conj(E) * Z, axis=1)
    b2 = np.sum(E * Z, axis=1)
    det = P ** 2 - np.abs(s) ** 2
    a_i = (P * b1 - np.conj(s) * b2) / det
    a_r = (P * b2 - s * b1) / det
    return _reflection_result(f, a_i, a_r)
