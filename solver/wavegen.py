"""Wave generation: what a wavemaker's paddle does to make second-order regular waves,
irregular seas and focused groups, and active absorption at the paddle (AWAS).

Each motion is a displacement signal X(t) of the paddle at the still-water level (SWL),
driven through its wavemaker type (``solver.wavemakers``: a piston moves by X, a flap turns
to atan(X / d)), so one signal serves both types. ``MOTIONS`` names them for the scene
builder (``scenes.wave_machine(motion=...)``, ``python -m solver run wave_machine --set
motion=jonswap``); the first-order regular sine stays ``solver.motion.Sine``
("sine"), the agent-driven wall ``solver.motion.Commanded`` ("commanded").

* ``SecondOrder`` (docs/physics.md, "Second-order generation"): the first-order sine plus
  the second-harmonic paddle motion that cancels the spurious free second harmonic
  (``theory.second_order_paddle``: the paddle condition with the first-order evanescent
  modes, Schaffer 1996, projected on the free mode; Madsen's 1971 forms as options).
* ``Spectral``: a sum of linear components, each generated through Biesel's transfer
  function H/S(k_i d) (docs/physics.md, "Irregular and focused waves"); ``irregular`` draws
  them from a JONSWAP or Pierson-Moskowitz spectrum with seeded random phases, ``focused``
  phases them to meet at (x_f, t_f) with NewWave amplitudes (Tromans et al. 1991).
* ``Absorbing``: active wave absorption (docs/physics.md, "Active absorption"): the paddle
  follows a target signal and adds u = G (eta_target - eta_measured), the elevation
  measured at its face, with a drift correction that pulls it back to the target
  displacement; a ``Commanded`` wall (speed, acceleration and stroke limits) updated every
  ``control_dt`` by the simulation (``Simulation`` calls ``observe``).

Every motion ramps in over ``ramp`` s (half-cosine, the second-order part with the ramp
squared, as its amplitude goes with the first order's squared) and rests until ``start`` s.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from . import theory, wavemakers
from .checks import check_choice, check_int, check_range
from .motion import Commanded, Motion, smooth_ramp


def _swl_bounds(signal, t_span, dt):
    """(max |X|, max |V|) of a SWL signal over [0, t_span] sampled every dt (bounds for the
    domain size and the time step)."""
    ts = np.arange(0.0, t_span + dt, dt)
    xs, vs = signal.swl_many(ts)
    return float(np.max(np.abs(xs))), float(np.max(np.abs(vs)))


class PaddleSignal(Motion):
    """Base: a displacement signal X(t) at the still-water level, driving ``paddle``
    (a wavemaker name) in water ``depth`` m deep. Subclasses implement ``swl_many(t)`` ->
    (X, V) arrays and ``swl(t)`` -> (X, V, A), and ``eta_target(t)``, the linear far-field
    elevation the signal makes at the paddle (what the absorber compares the measurement with)."""

    def _setup(self, paddle, depth, ramp, start, span):
        self.wavemaker = wavemakers.get(paddle)
        self.kind = self.wavemaker.kind
        check_range("depth", depth, 0, lo_open=True)
        check_range("ramp", ramp, 0)
        check_range("start", start, 0)
        self.depth, self.ramp, self.start = float(depth), float(ramp), float(start)
        xmax, vmax = _swl_bounds(self, span, self._sample_dt())
        if xmax >= 0.5 * depth:
            raise ValueError(f"the paddle's displacement reaches {xmax:.4g} m, more than half the "
                             f"depth ({0.5 * depth} m): lower the wave height")
        # bounds in the motion's units, with 5 % headroom for the sampling
        self._max_offset = 1.05 * abs(self.wavemaker.from_swl(xmax, 0.0, 0.0, depth)[0])
        self._max_speed = 1.05 * vmax / self.wavemaker.lever(depth)

    def _ramp(self, t):
        return smooth_ramp(t, self.ramp)

    def at(self, t):
        x, v, a = self.swl(t)
        return self.wavemaker.from_swl(x, v, a, self.depth)

    def max_speed(self):
        return self._max_speed

    def max_offset(self):
        return self._max_offset

    def state(self):
        return {}          # a function of time only: nothing evolves

    def set_state(self, state):
        pass


SPECTRAL_ORDERS = (1, 2)
SECOND_ORDER_PARTS = ("sum", "both")


@dataclass
class Spectral(PaddleSignal):
    """A sum of linear wave components: elevation eta_i = a_i cos(w_i t + phi_i) at the paddle
    (the far-field wave, x = 0), made by the displacement X_i = (a_i / m_i) sin(w_i t + phi_i),
    m_i = H/S of the wavemaker at k_i d (Biesel). ``frequencies`` Hz, ``amplitudes`` m (wave
    amplitudes, not strokes), ``phases`` rad. Build it with ``irregular`` or ``focused``.

    ``order=2`` adds the second-order paddle motion of every pair of components
    (``theory.second_order_transfer``; Schaffer 1996, with ``n_evanescent`` first-order
    evanescent modes for ``method="full"``): the superharmonic (w_a + w_b) part that cancels
    the spurious free waves at the sum frequencies and, with ``second_order="both"`` (the
    default), the subharmonic (w_a - w_b) part that cancels the spurious free long waves
    (``"sum"``: the superharmonics only). It ramps in with the ramp squared. ``eta_target``
    (what an absorber compares the face's elevation with) then adds the bound waves of the
    corrected pairs (``theory.second_order_bound_elevation``), as ``SecondOrder``'s adds the
    bound harmonic; ``eta`` (the target sea along the flume) stays linear."""
    frequencies: np.ndarray
    amplitudes: np.ndarray
    phases: np.ndarray
    paddle: str = "piston"
    depth: float = 0.3
    ramp: float = 1.0
    start: float = 0.0
    g: float = theory.G
    meta: dict = field(default_factory=dict, repr=False)
    order: int = 1
    second_order: str = None
    method: str = "full"
    n_evanescent: int = 30

    def __post_init__(self):
        f = np.asarray(self.frequencies, float)
        a = np.asarray(self.amplitudes, float)
        ph = np.asarray(self.phases, float)
        if not (f.ndim == 1 and len(f) >= 1 and f.shape == a.shape == ph.shape):
            raise ValueError("frequencies, amplitudes and phases must be 1-D arrays of one length >= 1")
        if not (np.all(np.isfinite(f)) and np.all(f > 0)):
            raise ValueError("frequencies must be finite and > 0 Hz")
        if not (np.all(np.isfinite(a)) and np.all(a >= 0) and np.all(np.isfinite(ph))):
            raise ValueError("amplitudes must be finite and >= 0 m, phases finite")
        check_choice("order", self.order, SPECTRAL_ORDERS)
        if self.order == 1:
            for name, val, default in (("second_order", self.second_order, None),
                                       ("method", self.method, "full"),
                                       ("n_evanescent", self.n_evanescent, 30)):
                if val != default:
                    raise ValueError(f"{name}={val!r} needs order=2 (got order=1: first-order "
                                     "generation has no second-order part)")
        else:
            self.second_order = "both" if self.second_order is None else self.second_order
            check_choice("second_order", self.second_order, SECOND_ORDER_PARTS)
            check_choice("method", self.method, theory.SECOND_ORDER_METHODS)
            check_int("n_evanescent", self.n_evanescent, 1, 400)
        wm = wavemakers.get(self.paddle)
        self.frequencies, self.amplitudes, self.phases = f, a, ph
        self.omega = 2 * math.pi * f
        kd = np.array([theory.wavenumber(1.0 / fi, self.depth, self.g) * self.depth for fi in f])
        self.k = kd / self.depth
        self.x_amp = a / np.array([wm.transfer(q) for q in kd])
        self._transfer = self._bound = None
        self.omega2, self.x2, self.eta2 = np.zeros(0), np.zeros(0, complex), np.zeros(0, complex)
        if self.order == 2:
            kinds = ("sum", "difference") if self.second_order == "both" else ("sum",)
            self._transfer = {kind: theory.second_order_transfer(
                self.paddle, f, self.depth, kind, self.method, self.n_evanescent, self.g)[0]
                for kind in kinds}
            self._bound = {kind: theory.second_order_bound_elevation(f, self.depth, kind, self.g)
                           for kind in kinds}
            self._second_order_terms()
        df = np.min(np.diff(np.sort(f))) if len(f) > 1 else f[0]
        span = min(1.0 / df, 600.0) + self.ramp + self.start     # one repeat (or 10 min)
        f_top = np.max(f) * (2 if self.order == 2 else 1)
        self._dt = 1.0 / (40 * f_top)
        self._setup(self.paddle, self.depth, self.ramp, self.start, span)

    def _second_order_terms(self):
        """The second-order paddle motion X2(t) = Re sum_m x2_m e^{i omega2_m t} and the bound
        elevation at the paddle Re sum_m eta2_m e^{i omega2_m t} from the transfer matrices and
        the current phases, the pairs of one frequency merged."""
        xh = -1j * self.x_amp * np.exp(1j * self.phases)     # X_i = Re(xh_i e^{i w_i t})
        ah = self.amplitudes * np.exp(1j * self.phases)       # eta_i = Re(ah_i e^{i w_i t})
        w = self.omega
        # every ordered pair: 1/2 of each for the sum (a != b twice, a = b the self term's
        # 1/2), w_a > w_b only for the difference (the matrices are 0 elsewhere)
        W = [(w[:, None] + w[None, :]).ravel()]
        C = [(0.5 * self._transfer["sum"] * np.outer(xh, xh)).ravel()]
        E = [(0.5 * self._bound["sum"] * np.outer(ah, ah)).ravel()]
        if "difference" in self._transfer:
            W.append((w[:, None] - w[None, :]).ravel())
            C.append((self._transfer["difference"] * np.outer(xh, np.conj(xh))).ravel())
            E.append((self._bound["difference"] * np.outer(ah, np.conj(ah))).ravel())
        W, C, E = np.concatenate(W), np.concatenate(C), np.concatenate(E)
        keep = W > 0
        W, C, E = W[keep], C[keep], E[keep]
        key = np.round(W / (1e-9 * w.max())).astype(np.int64)
        uniq, inv = np.unique(key, return_inverse=True)
        self.x2 = np.zeros(len(uniq), complex)
        np.add.at(self.x2, inv, C)
        self.eta2 = np.zeros(len(uniq), complex)
        np.add.at(self.eta2, inv, E)
        self.omega2 = np.zeros(len(uniq))
        np.maximum.at(self.omega2, inv, W)

    def _x2(self, t):
        """X2 and its two time derivatives at times t (array), no ramp."""
        x, v, a = np.zeros(len(t)), np.zeros(len(t)), np.zeros(len(t))
        if len(self.omega2) == 0:
            return x, v, a
        chunk = max(1, 2_000_000 // len(self.omega2))
        c, s, w = self.x2.real, self.x2.imag, self.omega2
        for k in range(0, len(t), chunk):
            arg = np.outer(t[k:k + chunk], w)
            co, si = np.cos(arg), np.sin(arg)
            # Re(x2 e^{iwt}) = Re(x2) cos wt - Im(x2) sin wt
            x[k:k + chunk] = co @ c - si @ s
            v[k:k + chunk] = -(si @ (c * w)) - co @ (s * w)
            a[k:k + chunk] = -(co @ (c * w * w)) + si @ (s * w * w)
        return x, v, a

    def _sample_dt(self):
        return self._dt

    def swl_many(self, t):
        t = np.asarray(t, float) - self.start
        x, v = np.empty(len(t)), np.empty(len(t))
        chunk = max(1, 2_000_000 // len(self.omega))     # bounds the (times x components) work array
        for k in range(0, len(t), chunk):
            arg = np.outer(t[k:k + chunk], self.omega) + self.phases
            x[k:k + chunk] = np.sin(arg) @ self.x_amp
            v[k:k + chunk] = np.cos(arg) @ (self.x_amp * self.omega)
        r = np.array([smooth_ramp(ti, self.ramp)[:2] for ti in t])
        X, V = r[:, 0] * x, r[:, 0] * v + r[:, 1] * x
        if self.order == 2:
            x2, v2, _ = self._x2(t)
            X, V = X + r[:, 0] ** 2 * x2, V + r[:, 0] ** 2 * v2 + 2 * r[:, 0] * r[:, 1] * x2
        on = t > 0
        return np.where(on, X, 0.0), np.where(on, V, 0.0)

    def swl(self, t):
        t = t - self.start
        if t <= 0:
            return 0.0, 0.0, 0.0
        arg = self.omega * t + self.phases
        s, c = np.sin(arg), np.cos(arg)
        x = float(s @ self.x_amp)
        v = float(c @ (self.x_amp * self.omega))
        a = -float(s @ (self.x_amp * self.omega ** 2))
        r, dr, ddr = smooth_ramp(t, self.ramp)
        X, V, A = r * x, r * v + dr * x, r * a + 2 * dr * v + ddr * x
        if self.order == 2:
            x2, v2, a2 = (float(q[0]) for q in self._x2(np.array([t])))
            r2, dr2, ddr2 = r * r, 2 * r * dr, 2 * (dr * dr + r * ddr)
            X, V, A = (X + r2 * x2, V + r2 * v2 + dr2 * x2,
                       A + r2 * a2 + 2 * dr2 * v2 + ddr2 * x2)
        return X, V, A

    def eta_target(self, t):
        """The far-field elevation at the paddle: the components', ramped, and to second
        order the bound waves of the corrected pairs, with the ramp squared."""
        t = t - self.start
        if t <= 0:
            return 0.0
        r = smooth_ramp(t, self.ramp)[0]
        out = r * float(np.cos(self.omega * t + self.phases) @ self.amplitudes)
        if len(self.eta2):
            arg = self.omega2 * t
            out += r * r * float(np.cos(arg) @ self.eta2.real - np.sin(arg) @ self.eta2.imag)
        return out

    def eta(self, x, t):
        """The linear elevation (m) at distance x (m) from the paddle and times t (s): the
        target sea, sum a_i cos(w_i t + phi_i - k_i x) (no ramp, no near field). x and t
        broadcast against each other."""
        x, t = np.broadcast_arrays(np.asarray(x, float), np.asarray(t, float) - self.start)
        out = np.empty(x.shape)
        xf, tf, of = x.ravel(), t.ravel(), out.reshape(-1)
        chunk = max(1, 2_000_000 // len(self.omega))
        for k in range(0, len(xf), chunk):
            arg = (np.outer(tf[k:k + chunk], self.omega) + self.phases
                   - np.outer(xf[k:k + chunk], self.k))
            of[k:k + chunk] = np.cos(arg) @ self.amplitudes
        return out if out.ndim else float(out)

    def redraw_phases(self, rng, duration, tries=50):
        """New uniform random phases from the numpy Generator ``rng`` (a new sea of the same
        spectrum), kept only if the paddle stays within the bounds the scene was sized with
        over ``duration`` s after ``start`` (else drawn again, up to ``tries`` times)."""
        check_range("duration", duration, 0, lo_open=True)
        old = self.phases
        for _ in range(tries):
            self.phases = rng.uniform(0.0, 2 * math.pi, len(self.frequencies))
            if self.order == 2:
                self._second_order_terms()
            xmax, vmax = _swl_bounds(self, self.start + duration, self._dt)
            wm = self.wavemaker
            if (abs(wm.from_swl(xmax, 0.0, 0.0, self.depth)[0]) <= self._max_offset
                    and vmax / wm.lever(self.depth) <= self._max_speed):
                return self.phases
        self.phases = old
        if self.order == 2:
            self._second_order_terms()
        raise ValueError(f"no phases within the paddle's bounds in {tries} draws")

    @property
    def hm0(self):
        """Significant height of the components, 4 sqrt(sum a_i^2 / 2) (m)."""
        return 4 * math.sqrt(0.5 * float(np.sum(self.amplitudes ** 2)))

    def __repr__(self):
        return (f"Spectral({len(self.frequencies)} components, {self.paddle}, Hm0={self.hm0:.4g} m, "
                f"{self.meta})")


def _components(spectrum, hs, tp, gamma, n_components, f_range, depth):
    check_choice("spectrum", spectrum, theory.SPECTRA)
    check_range("hs", hs, 0, 0.5 * depth, lo_open=True)
    check_range("tp", tp, 0.1, 60)
    check_int("n_components", n_components, 1, 5000)
    lo, hi = (0.5 / tp, 3.0 / tp) if f_range is None else (float(f_range[0]), float(f_range[1]))
    if not (0 < lo < 1.0 / tp < hi):
        raise ValueError(f"f_range must be (f_lo, f_hi) Hz with 0 < f_lo < 1/tp = {1 / tp:.4g} < f_hi, "
                         f"got {f_range!r}")
    df = (hi - lo) / n_components
    f = lo + df * (np.arange(n_components) + 0.5)
    if spectrum == "jonswap":
        gamma = 3.3 if gamma is None else gamma
        check_range("gamma", gamma, 1, 20)
        S = theory.jonswap(f, hs, tp, gamma)
    else:
        if gamma is not None and gamma != 1:
            raise ValueError("gamma applies to spectrum='jonswap' only")
        S = theory.pierson_moskowitz(f, hs, tp)
    return f, S, df


def irregular(paddle="piston", depth=0.3, hs=0.03, tp=1.0, spectrum="jonswap", gamma=None,
              n_components=200, f_range=None, seed=0, ramp=None, start=0.0, g=theory.G,
              order=1, second_order=None, method="full", n_evanescent=30):
    """Irregular waves from a spectrum: ``n_components`` equal bands over ``f_range`` Hz
    (default 0.5 / tp to 3 / tp), amplitudes a_i = sqrt(2 S(f_i) df) scaled so that the
    components' Hm0 is exactly ``hs`` (m), phases uniform random from ``seed``. The signal
    repeats after 1/df s (df = band width): 200 components over 2.5/tp repeat after 80 tp.
    ``ramp`` default: one peak period. ``order=2`` generates to second order (``Spectral``:
    ``second_order`` "both" (default) or "sum", ``method``, ``n_evanescent``; the transfer
    of 200 components' 40,000 pairs takes ~5 s)."""
    f, S, df = _components(spectrum, hs, tp, gamma, n_components, f_range, depth)
    a = np.sqrt(2 * S * df)
    a *= hs / (4 * math.sqrt(0.5 * float(np.sum(a * a))))
    check_int("seed", seed, 0)
    phases = np.random.default_rng(seed).uniform(0.0, 2 * math.pi, len(f))
    return Spectral(f, a, phases, paddle, depth, tp if ramp is None else ramp, start, g,
                    meta=dict(kind="irregular", spectrum=spectrum, hs=hs, tp=tp,
                              gamma=(3.3 if gamma is None else gamma) if spectrum == "jonswap"
                              else 1.0, seed=seed,
                              n_components=n_components, repeat_s=1.0 / df),
                    order=order, second_order=second_order, method=method,
                    n_evanescent=n_evanescent)


def focused(paddle="piston", depth=0.3, amplitude=0.03, tp=1.0, focus_x=2.0, focus_t=10.0,
            spectrum="jonswap", gamma=None, n_components=100, f_range=None, ramp=None,
            start=0.0, g=theory.G, order=1, second_order=None, method="full", n_evanescent=30):
    """A focused wave group (linear NewWave, Tromans et al. 1991): the components of a
    spectrum with amplitudes a_i = amplitude S(f_i) / sum S (so they sum to the linear crest
    ``amplitude`` m) and phases that put every crest at ``focus_x`` m from the paddle at
    ``focus_t`` s: eta(x, t) = sum a_i cos(k_i (x - x_f) - w_i (t - t_f)). ``focus_t`` must
    leave the group time to form: at least focus_x over the group speed of the shortest
    component plus the ramp. ``order=2`` adds the second-order paddle motion (``Spectral``)."""
    f, S, df = _components(spectrum, 0.1 * depth, tp, gamma, n_components, f_range, depth)
    check_range("amplitude", amplitude, 0, 0.5 * depth, lo_open=True)
    check_range("focus_x", focus_x, 0, lo_open=True)
    check_range("focus_t", focus_t, 0, lo_open=True)
    ramp = tp if ramp is None else ramp
    t_need = focus_x / theory.group_velocity(1.0 / f[-1], depth, g) + ramp + start
    if focus_t < t_need:
        raise ValueError(f"focus_t must be at least {t_need:.3g} s (the shortest component's "
                         f"group needs that to reach focus_x = {focus_x} m), got {focus_t}")
    a = amplitude * S / float(np.sum(S))
    k = np.array([theory.wavenumber(1.0 / fi, depth, g) for fi in f])
    w = 2 * math.pi * f
    # eta(0, t) = sum a_i cos(w_i (t - t_f) + k_i x_f), with t counted from ``start``
    phases = np.mod(k * focus_x - w * (focus_t - start), 2 * math.pi)
    return Spectral(f, a, phases, paddle, depth, ramp, start, g,
                    meta=dict(kind="focused", spectrum=spectrum, amplitude=amplitude, tp=tp,
                              focus_x=focus_x, focus_t=focus_t, n_components=n_components),
                    order=order, second_order=second_order, method=method,
                    n_evanescent=n_evanescent)


@dataclass
class SecondOrder(PaddleSignal):
    """Second-order regular waves of height ``height`` (m) and ``period`` (s): X(t) =
    r (S/2) sin wt + r^2 (A_s sin 2wt + A_c cos 2wt), S the Biesel stroke and A_s + i A_c the
    superharmonic correction (``theory.second_order_paddle(paddle, height, period, depth,
    method)``; ``method="full"``, the default, with the first-order evanescent modes, Schaffer
    1996; ``"progressive"`` or ``"depth_mean"`` without them, Madsen 1971)."""
    height: float
    period: float
    paddle: str = "piston"
    depth: float = 0.3
    method: str = "full"
    ramp: float = None
    start: float = 0.0
    g: float = theory.G

    def __post_init__(self):
        check_range("height", self.height, 0, lo_open=True)
        check_range("period", self.period, 0.1, 60)
        check_range("depth", self.depth, 0, lo_open=True)
        check_choice("method", self.method, theory.SECOND_ORDER_METHODS)
        if self.height > theory.breaking_height(self.period, self.depth, self.g):
            raise ValueError(f"height must be below the breaking limit "
                             f"{theory.breaking_height(self.period, self.depth, self.g):.4g} m, "
                             f"got {self.height}")
        if self.ramp is None:
            self.ramp = self.period
        wm = wavemakers.get(self.paddle)
        if wm.name == "flap" and self.method != "full":
            import warnings
            warnings.warn(f"second-order generation with a flap and method={self.method!r} leaves "
                          "out the first-order evanescent modes, which make most of a flap's free "
                          "second harmonic (at kd 0.8 it predicts a tenth of it): use "
                          "method='full' (docs/results.md, 'Second-order generation with the "
                          "evanescent modes')", stacklevel=2)
        kd = theory.wavenumber(self.period, self.depth, self.g) * self.depth
        self.x1 = 0.5 * self.height / wm.transfer(kd)
        a2 = complex(theory.second_order_paddle(self.paddle, self.height, self.period,
                                                self.depth, self.method, g=self.g))
        self.x2, self.x2c = a2.real, a2.imag          # sin 2wt and cos 2wt amplitudes (m)
        self.omega = 2 * math.pi / self.period
        self.a2 = theory.stokes2_bound_amplitude(0.5 * self.height, self.period, self.depth, self.g)
        self._setup(self.paddle, self.depth, self.ramp, self.start, self.ramp + 2 * self.period)

    def _sample_dt(self):
        return self.period / 200

    def swl(self, t):
        t = t - self.start
        if t <= 0:
            return 0.0, 0.0, 0.0
        w = self.omega
        r, dr, ddr = smooth_ramp(t, self.ramp)
        s1, c1, s2, c2 = math.sin(w * t), math.cos(w * t), math.sin(2 * w * t), math.cos(2 * w * t)
        A, B, C = self.x1, self.x2, self.x2c
        r2, dr2, ddr2 = r * r, 2 * r * dr, 2 * (dr * dr + r * ddr)
        # the second harmonic B sin 2wt + C cos 2wt and its two time derivatives
        h, dh, ddh = B * s2 + C * c2, 2 * w * (B * c2 - C * s2), -4 * w * w * (B * s2 + C * c2)
        x = A * r * s1 + r2 * h
        v = A * (dr * s1 + r * w * c1) + dr2 * h + r2 * dh
        a = A * (ddr * s1 + 2 * dr * w * c1 - r * w * w * s1) + ddr2 * h + 2 * dr2 * dh + r2 * ddh
        return x, v, a

    def swl_many(self, t):
        out = np.array([self.swl(ti)[:2] for ti in np.asarray(t, float)])
        return out[:, 0], out[:, 1]

    def eta_target(self, t):
        """The far-field elevation at the paddle: (H/2) r cos wt plus the bound second
        harmonic r^2 a2 cos 2wt (the surface at the face carries it, so an absorber comparing
        without it would radiate a free harmonic of about half a2 back out)."""
        t = t - self.start
        if t <= 0:
            return 0.0
        r = smooth_ramp(t, self.ramp)[0]
        w = self.omega
        return 0.5 * self.height * r * math.cos(w * t) + self.a2 * r * r * math.cos(2 * w * t)


def regular(paddle="piston", depth=0.3, height=0.02, period=1.0, ramp=None, start=0.0,
            g=theory.G):
    """First-order regular waves as a one-component ``Spectral`` signal (what an absorbing
    paddle follows when asked for motion="sine")."""
    check_range("height", height, 0, lo_open=True)
    check_range("period", period, 0.1, 60)
    return Spectral(np.array([1.0 / period]), np.array([0.5 * height]), np.array([0.0]), paddle,
                    depth, period if ramp is None else ramp, start, g,
                    meta=dict(kind="regular", height=height, period=period))


def absorption_gain(paddle, period, depth, g=theory.G):
    """The absorber's gain G (1/s) tuned to ``period``: the paddle speed per metre of wave
    elevation that generates a progressive wave of that elevation, w / m(kd) (m = H/S,
    Biesel). For a piston it tends to sqrt(g/d) in shallow water, the classic linear
    absorber's gain (Schaffer & Klopman 2000; for a flap, in SWL units, to 2 sqrt(g/d)); at
    kd = 1.37 the shallow gain is 18 % high for a piston. The command reaches the wall over
    ``control_dt`` (the ``Commanded`` ramp), a delay that alone would leave a reflection of
    about |tan(w control_dt / 2)| (5 % at T = 1.2 s and 20 ms); in SPH at d/10 a shorter
    interval measured worse (10 ms: 0.109, 5 ms: 0.095, 20 ms: 0.056; docs/results.md)."""
    kd = theory.wavenumber(period, depth, g) * depth
    return 2 * math.pi / period / wavemakers.get(paddle).transfer(kd)


def shallow_absorption_gain(paddle, depth, g=theory.G):
    """The absorber's gain (1/s) for long waves, the kd -> 0 limit of ``absorption_gain``: the
    wall's SWL speed that carries a long wave's flux sqrt(g d) eta, over eta. sqrt(g/d) for a
    piston (its whole face moves), 2 sqrt(g/d) for a flap hinged on the floor (its face sweeps
    half the depth's flux per SWL speed)."""
    kd = 1e-4
    return math.sqrt(g / depth) * kd / wavemakers.get(paddle).transfer(kd)


# the absorber's default gauge distance from the paddle's face, in depths: a flap's face carries
# its own near field (the evanescent modes, strongest where its top moves most), which the
# far-field gain answers as if it were an incoming wave; d/5 out it has decayed. Chosen on the
# reflection run of docs/results.md ("Active absorption at a flap"): flap at d/10 0 / 1 / 2 / 3 dx
# out 11.2 / 7.2 / 1.4 / 3.7 %, at d/20 2 / 4 dx 5.7 / 2.8 %; a piston 0 / 1 / 2 dx 5.2 / 5.9 / 8.1 %
GAUGE_DEPTHS = {"piston": 0.0, "flap": 0.2}


@dataclass
class Absorbing(Commanded):
    """Active wave absorption at the paddle (AWAS): the paddle's SWL velocity is commanded
    every ``control_dt`` s to

        u = V_target(t + control_dt) + G (eta_target(t) - eta_measured(t)) - (X - X_target) / drift_time

    eta_measured is the water column height in front of the paddle's face (``gauge_dx`` dx
    out; by default ``GAUGE_DEPTHS`` of the depth, 0 for other wavemakers: at the face for a
    piston, d/5 out for a flap, whose own near field at its face the far-field gain would
    otherwise answer; hat-weighted over +-``gauge_width_dx`` dx, folded at the wall) minus its still
    level: two cascaded running means over ``level_time`` s, a second-order high-pass that
    passes the waves (phase error ~ 1/(w level_time)^2, 2.5 % at one period) and removes
    the still level, its slow settling and the SPH surface's low-frequency noise, which the
    absorber would otherwise chase with long slow strokes (a long wave of amplitude a needs
    a stroke of ~ a sqrt(g/d) / w). G (1/s) is the gain (``absorption_gain`` at the target's
    peak period by default); the last term is the drift correction (``drift_time`` s; 0
    turns it off), applied to the position error's running mean over level_time / 3 so it
    does not act at the wave frequency. The defaults the scene builder uses (level_time one
    period, drift_time two) were chosen on a d/10 closed flume (docs/results.md, "Active
    absorption"): reflection 5-6 % and a mean offset within 7 % of the stroke over 60 s.
    ``target`` is a ``PaddleSignal`` or None (absorb only). The wall then follows the
    command within the ``Commanded`` limits
    (``max_offset_``, ``max_speed_``, ``max_accel``, in the motion's units)."""
    target: PaddleSignal = None
    depth: float = 0.3
    paddle: str = "piston"
    gain: float = 1.0
    drift_time: float = 2.0
    control_dt: float = 0.02
    level_time: float = 1.0
    gauge_dx: float = None
    gauge_width_dx: float = 4.0
    _next: float = field(default=0.0, repr=False)
    _level: float = field(default=None, repr=False)
    _level2: float = field(default=None, repr=False)
    _xerr: float = field(default=0.0, repr=False)
    log: list = field(default_factory=list, repr=False)

    def __post_init__(self):
        super().__post_init__()
        self.wavemaker = wavemakers.get(self.paddle)
        if self.kind != self.wavemaker.kind:
            raise ValueError(f"kind must match the paddle ({self.wavemaker.kind!r}), got {self.kind!r}")
        if self.target is not None and not isinstance(self.target, PaddleSignal):
            raise ValueError("target must be a solver.wavegen signal (Spectral, SecondOrder) or None")
        check_range("gain", self.gain, 0)
        check_range("drift_time", self.drift_time, 0)
        check_range("control_dt", self.control_dt, 1e-4, 1.0)
        check_range("level_time", self.level_time, self.control_dt)
        if self.gauge_dx is not None:
            check_range("gauge_dx", self.gauge_dx, 0, 20)
        check_range("gauge_width_dx", self.gauge_width_dx, 1, 20)

    def reset(self, t=0.0):
        super().reset(t)
        self._next = t
        self._level = None
        self.log = []

    def state(self):
        # the wall's and the filters' clocks and values (not the target, not the log)
        return {k: v for k, v in self.__dict__.items()
                if k.startswith("_") and (v is None or isinstance(v, (int, float)))}

    def observe(self, sim, plane):
        """Called by the simulation before each step: at every control instant, read the
        surface at the paddle and set the velocity command."""
        t = sim.time
        if t < self._next - 1e-12:
            return
        self._next = t + self.control_dt
        if self.target is not None and t < self.target.start - 1e-12:
            # before the target starts (a scene's settling) the paddle holds still and the
            # still level is taken when it starts: absorbing the start lattice's settling
            # would walk the paddle to the end of its stroke before the first wave
            self._level = None
            self.command(0.0, self.control_dt)
            return
        from .diagnostics import column_heights, wall_extent
        from .walls import N0
        # the paddle's face and the side the water is on: a paddle at x = 0 faces +x, a far
        # paddle (the far wall's plane) faces -x and its gauge lies at smaller x
        facing = 1.0 if sim.walls.planes[plane, N0] > 0 else -1.0
        x_face = wall_extent(sim)[0 if facing > 0 else 1]
        dxp = sim.scene.dx
        off = (GAUGE_DEPTHS.get(self.paddle, 0.0) * self.depth if self.gauge_dx is None
               else self.gauge_dx * dxp)
        h = float(column_heights(sim, [x_face + facing * off], self.gauge_width_dx * dxp)[0])
        if self._level is None:
            self._level = self._level2 = h
            self._xerr = 0.0
        # the still level: two cascaded running means (a second-order high-pass on eta, whose
        # phase error at the wave frequency is ~ 1/(w level_time)^2 instead of 1/(w level_time))
        a_l = min(self.control_dt / self.level_time, 1.0)
        self._level += a_l * (h - self._level)
        self._level2 += a_l * (self._level - self._level2)
        eta_m = h - self._level2
        wm, d = self.wavemaker, self.depth
        x_now, _ = wm.to_swl(self._x, self._v, d)
        if self.target is not None:
            x_t, v_t, _ = self.target.swl(t + self.control_dt)
            eta_t = self.target.eta_target(t)
        else:
            x_t = v_t = eta_t = 0.0
        u = v_t + self.gain * (eta_t - eta_m)
        # drift correction on the position error's running mean over a third of level_time
        # (the wave-frequency part of the error is the absorber's own work; only the slow
        # part is drift)
        self._xerr += min(3 * self.control_dt / self.level_time, 1.0) * ((x_now - x_t) - self._xerr)
        if self.drift_time > 0:
            u -= self._xerr / self.drift_time
        # SWL speed -> the motion's units (rad/s for a flap) at the current position
        off1 = wm.from_swl(x_now, u, 0.0, d)
        self.command(off1[1], self.control_dt)
        self.log.append((t, float(x_now), float(u), eta_m, float(eta_t)))

    def history(self):
        """(t, X m, u m/s, eta_measured m, eta_target m) arrays of the updates so far."""
        a = np.array(self.log, float).reshape(-1, 5)
        return tuple(a[:, k] for k in range(5))


# name -> what the scene builder makes for ``motion=`` (besides "sine" and "commanded")
MOTIONS = {"second_order": SecondOrder, "jonswap": irregular, "pierson_moskowitz": irregular,
           "focused": focused}
