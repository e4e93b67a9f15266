"""Closed-form linear wave theory (docs/physics.md, "Linear waves" and "Wavemakers"): the
references the solver is validated against and the environments draw their targets from.
``G`` is the default gravity of these formulas; every function takes ``g``."""
import math

G = 9.81  # m/s^2


def wavenumber(period, depth, g=G):
    """k (1/m) from the dispersion relation w^2 = g k tanh(k d), by Newton iteration."""
    if not (period > 0 and depth > 0):
        raise ValueError(f"period and depth must be > 0, got {period!r}, {depth!r}")
    w2 = (2 * math.pi / period) ** 2
    k = max(w2 / g, math.sqrt(w2 / (g * depth)))
    for _ in range(100):
        th = math.tanh(k * depth)
        f = g * k * th - w2
        df = g * th + g * k * depth * (1 - th * th)
        dk = f / df
        k -= dk
        if abs(dk) < 1e-14 * k:
            break
    return k


def period_from_k(k, depth, g=G):
    return 2 * math.pi / math.sqrt(g * k * math.tanh(k * depth))


def wavelength(period, depth, g=G):
    return 2 * math.pi / wavenumber(period, depth, g)


def group_velocity(period, depth, g=G):
    k = wavenumber(period, depth, g)
    c = 2 * math.pi / period / k
    kd = k * depth
    return 0.5 * c * (1 + 2 * kd / math.sinh(2 * kd))


def biesel_ratio(paddle, period, depth, g=G):
    """H/S of the wavemaker type ``paddle`` (a name in ``solver.wavemakers.WAVEMAKERS``) at
    this period and depth (Biesel's linear transfer function)."""
    from .wavemakers import get
    wm = get(paddle)
    return wm.transfer(wavenumber(period, depth, g) * depth)


def stroke_for_height(paddle, height, period, depth, g=G):
    """Stroke S (m, peak to peak) that makes a wave of height ``height`` (Biesel)."""
    return height / biesel_ratio(paddle, period, depth, g)


def _evanescent_wavenumbers(period, depth, n, g=G):
    """The first ``n`` roots mu of w^2 = -g mu tan(mu d), one in each ((j - 1/2) pi, j pi)/d:
    the evanescent modes cos mu (z + d) e^(-mu x) of linear wavemaker theory."""
    from scipy.optimize import brentq
    w2 = (2 * math.pi / period) ** 2
    f = lambda m: w2 + g * m * math.tan(m * depth)
    eps = 1e-12 / depth                                  # f < 0 just above lo, > 0 below hi
    return [brentq(f, (j - 0.5) * math.pi / depth + eps, j * math.pi / depth - eps, xtol=1e-14)
            for j in range(1, n + 1)]


def wavemaker_near_field(paddle, period, depth, x, stroke=1.0, n_modes=60, g=G):
    """First-harmonic wave height H(x) (m) of a wall moving with stroke ``stroke`` (m, peak to
    peak at the still-water level) at distances ``x`` (m, an array) from its mean position:
    the progressive mode plus ``n_modes`` evanescent ones (Dean & Dalrymple 1991, sec. 6.2;
    docs/physics.md, "Wavemakers"). Far from the wall it is Biesel's H; within ~2 depths the
    evanescent modes change it (at kd = 1.37 a piston's is 2 % above Biesel's at 0.25 d, a
    flap's 2.3 % below at 0.4 d)."""
    import numpy as np
    for name, val in (("period", period), ("depth", depth), ("stroke", stroke)):
        if not val > 0:
            raise ValueError(f"{name} must be > 0, got {val!r}")
    if not (isinstance(n_modes, int) and n_modes >= 1):
        raise ValueError(f"n_modes must be an integer >= 1, got {n_modes!r}")
    w = 2 * math.pi / period
    k = wavenumber(period, depth, g)
    f, _ = _paddle_shape(paddle, depth)
    zq, wq = np.polynomial.legendre.leggauss(200)
    z = 0.5 * depth * (zq - 1.0)
    wq = 0.5 * depth * wq
    x = np.asarray(x, dtype=float)
    U = 0.5 * w * stroke                    # the wall's velocity amplitude at the SWL
    # each mode phi_n = a_n F_n(z) e^{i kappa_n x}, u(0, z) = sum i kappa_n a_n F_n = U f(z)
    modes = [(np.cosh(k * (z + depth)), math.cosh(k * depth), 1j * k)]
    modes += [(np.cos(m * (z + depth)), math.cos(m * depth), -m)
              for m in _evanescent_wavenumbers(period, depth, n_modes, g)]
    eta = np.zeros(x.shape, dtype=complex)
    for F, F0, ikappa in modes:
        a = U * np.sum(wq * F * f(z)) / np.sum(wq * F * F) / ikappa
        eta = eta + (w / g) * a * F0 * np.exp(ikappa * x)     # eta = (w/g) |phi(z = 0)|
    return 2.0 * np.abs(eta)


def compressible_biesel_ratio(paddle, period, depth, c, g=G):
    """H/S of a wavemaker in a barotropic fluid of constant sound speed ``c`` (m/s) at rest
    under gravity, the weakly compressible fluid of the solver with its sound speed taken
    constant (the Tait fluid's c^2 rises ~25 % to the floor at c0 = 5 sqrt(g d)): the velocity potential obeys
    phi_tt = c^2 lap phi - g phi_z (docs/physics.md, "Wavemakers"), its progressive mode is
    e^(beta z) [cosh m(z + d) - (beta / m) sinh m(z + d)] with beta = g / (2 c^2) and
    k^2 = m^2 - beta^2 + w^2 / c^2, and the modes are orthogonal under the weight
    e^(-2 beta z). Returns (H/S, k): for c -> infinity Biesel's H/S and the dispersion
    relation's k."""
    import numpy as np
    if not c > 0:
        raise ValueError(f"c must be > 0 m/s, got {c!r}")
    w = 2 * math.pi / period
    beta = g / (2 * c * c)

    def F(zz, m):
        s = zz + depth
        return np.exp(beta * zz) * (np.cosh(m * s) - beta / m * np.sinh(m * s))

    def surface(m):             # -w^2 F(0) + g F'(0), F'(0) = e^0 (m - beta^2 / m) sinh(m d)
        return -w * w * F(0.0, m) + g * (m - beta * beta / m) * math.sinh(m * depth)

    k0 = wavenumber(period, depth, g)
    a, b = 0.5 * k0, 2.0 * k0                     # surface(a) < 0 < surface(b)
    if not (surface(a) < 0 < surface(b)):
        raise ValueError(f"no progressive mode found near the incompressible k = {k0:.4g} 1/m "
                         f"for c = {c!r} m/s: the sound speed must be well above sqrt(g d) = "
                         f"{math.sqrt(g * depth):.3g} m/s")
    from scipy.optimize import brentq
    m = brentq(surface, a, b, xtol=1e-14)
    k = math.sqrt(m * m - beta * beta + w * w / (c * c))
    f, _ = _paddle_shape(paddle, depth)
    zq, wq = np.polynomial.legendre.leggauss(200)
    z = 0.5 * depth * (zq - 1.0)
    wq = 0.5 * depth * wq * np.exp(-2 * beta * z)
    U = 1.0
    amp = U * np.sum(wq * F(z, m) * f(z)) / np.sum(wq * F(z, m) ** 2) / k
    H = 2 * (w / g) * abs(amp * F(0.0, m))
    return H / (2 * U / w), k


def standing_wave_period(tank_length, depth, mode=1, g=G):
    return period_from_k(mode * math.pi / tank_length, depth, g)


def standing_mode_velocity(x, z, mode, amplitude, tank_length, depth, g=G):
    """Linear sloshing mode ``mode`` of a closed tank with eta = amplitude cos(k x) sin(w t),
    k = mode pi / L: its velocity (u, w) at (x, z) at t = 0, when the surface is flat and
    rising (numpy arrays)."""
    import numpy as np
    k = mode * math.pi / tank_length
    w = 2 * math.pi / period_from_k(k, depth, g)
    A = amplitude * w / (k * math.sinh(k * depth))
    return (-A * k * np.sin(k * x) * np.cosh(k * z), A * k * np.cos(k * x) * np.sinh(k * z))


NU_WATER = 1.0e-6    # kinematic viscosity of water near 20 C (m^2/s): the laminar reference


def sloshing_damping_ratio(mode, tank_length, depth, nu=NU_WATER, g=G):
    """Damping ratio zeta = gamma / omega of sloshing mode ``mode`` in a 2-D closed tank from
    the laminar (Stokes) boundary layers at the floor and the two end walls plus the
    interior's viscous decay 2 nu k^2; a clean free surface adds nothing at this order
    (docs/physics.md, "Sloshing damping"). The amplitude decays as exp(-zeta omega t).

    A Stokes layer under an outer tangential velocity U cos(w t) dissipates
    rho U^2 sqrt(nu w / 2) / 2 per unit area on average; with the mode's wall velocities
    (``standing_mode_velocity``) and its energy rho g a^2 L / 4 per unit width this gives
    gamma = sqrt(nu w / 2) w^2 / (g sinh^2 kd L) (L/2 + sinh(2kd)/(2k) - d) + 2 nu k^2."""
    k = mode * math.pi / tank_length
    w = 2 * math.pi / period_from_k(k, depth, g)
    walls = tank_length / 2 + math.sinh(2 * k * depth) / (2 * k) - depth
    gamma = (math.sqrt(nu * w / 2) * w * w / (g * math.sinh(k * depth) ** 2 * tank_length)
             * walls + 2 * nu * k * k)
    return gamma / w


def breaking_height(period, depth, g=G):
    """Largest regular-wave height before breaking: the Miche limit
    H/L = 0.142 tanh(kd), which tends to McCowan's H/d = 0.78 in shallow water."""
    k = wavenumber(period, depth, g)
    return min(0.142 * math.tanh(k * depth) * 2 * math.pi / k, 0.78 * depth)


# ------------------------------------------------------------------ sea spectra
def jonswap(f, hs, tp, gamma=3.3, sigma_a=0.07, sigma_b=0.09):
    """JONSWAP variance density S(f) (m^2/Hz) at frequencies ``f`` (Hz) for significant
    height ``hs`` (m, Hm0 = 4 sqrt(m0)) and peak period ``tp`` (s) (Hasselmann et al. 1973):
    S = alpha f^-5 exp(-5/4 (fp/f)^4) gamma^r, r = exp(-(f - fp)^2 / (2 sigma^2 fp^2)),
    sigma = sigma_a below fp and sigma_b above. alpha is fixed numerically so that the
    spectrum's integral over all f is hs^2 / 16 (DNV's closed form, A_gamma = 1 - 0.287 ln
    gamma, agrees within 0.2 % at gamma = 3.3; Goda's is normalised to H1/3, 7 % higher).
    ``gamma = 1`` is the Pierson-Moskowitz spectrum."""
    import numpy as np
    import numbers
    for name, val in (("hs", hs), ("tp", tp), ("gamma", gamma), ("sigma_a", sigma_a),
                      ("sigma_b", sigma_b)):
        if not (isinstance(val, numbers.Real) and not isinstance(val, bool)
                and math.isfinite(val) and val > 0):
            raise ValueError(f"{name} must be a finite number > 0, got {val!r}")
    if gamma < 1 or gamma > 20:
        raise ValueError(f"gamma must be in [1, 20], got {gamma!r}")
    fp = 1.0 / tp

    def shape(fr):
        fr = np.asarray(fr, float)
        out = np.zeros_like(fr)
        m = fr > 0
        fm = fr[m]
        sig = np.where(fm <= fp, sigma_a, sigma_b)
        r = np.exp(-(fm - fp) ** 2 / (2 * sig ** 2 * fp ** 2))
        out[m] = fm ** -5 * np.exp(-1.25 * (fp / fm) ** 4) * gamma ** r
        return out

    grid = np.linspace(0.3 * fp, 30 * fp, 60001)
    s = shape(grid)
    m0 = float(np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(grid)))
    return shape(f) * (hs * hs / 16.0) / m0


def pierson_moskowitz(f, hs, tp):
    """Pierson-Moskowitz variance density (m^2/Hz): ``jonswap`` with gamma = 1."""
    return jonswap(f, hs, tp, gamma=1.0)


SPECTRA = {"jonswap": jonswap, "pierson_moskowitz": pierson_moskowitz}


# ------------------------------------------------------------------ second order
def stokes2_bound_amplitude(amplitude, period, depth, g=G):
    """Amplitude (m) of the bound second harmonic of a Stokes wave of first-order amplitude
    ``amplitude``: a2 = k a^2 cosh kd (2 + cosh 2kd) / (4 sinh^3 kd), locked to the first
    harmonic (eta_2 = a2 cos 2(kx - wt); Dean & Dalrymple 1991, sec. 11.2)."""
    k = wavenumber(period, depth, g)
    kd = k * depth
    return k * amplitude ** 2 * math.cosh(kd) * (2 + math.cosh(2 * kd)) / (4 * math.sinh(kd) ** 3)


def _paddle_shape(paddle, depth):
    """f(z) and f'(z), z from the still water level (-depth at the floor): the paddle's
    displacement at height z per metre at the still water level (docs/physics.md,
    "Second-order generation")."""
    from .wavemakers import get
    kind = get(paddle).name
    if kind == "piston":
        return (lambda z: 1.0 + 0.0 * z), (lambda z: 0.0 * z)
    if kind == "flap":
        return (lambda z: (z + depth) / depth), (lambda z: 1.0 / depth + 0.0 * z)
    raise ValueError(f"no second-order theory for paddle {paddle!r} (piston and flap have one)")


SECOND_ORDER_METHODS = ("full", "progressive", "depth_mean")


def second_order_paddle(paddle, height, period, depth, method="full", n_evanescent=100, g=G):
    """Amplitude A2 (m at the still-water level) of the second-harmonic paddle motion that
    suppresses the free second harmonic of a regular wave of height ``height``: the paddle
    moves X(t) = (S/2) sin wt + Im(A2 e^{2iwt}) = (S/2) sin wt + Re(A2) sin 2wt + Im(A2) cos 2wt,
    S the first-order (Biesel) stroke. Complex for ``method="full"``, real otherwise.

    The second-order paddle condition (docs/physics.md, "Second-order generation"),
    u2(0, z) = f dX2/dt - X1 f du1/dx + X1 f' w1 - u_bound(0, z), f(z) the paddle's shape
    (1 for a piston, (z + d)/d for a flap hinged on the floor), is projected on the free
    progressive mode cosh k2(z + d) at 2w and that mode's amplitude set to zero.
    ``method``: ``"full"`` (default; Schaffer 1996) takes the first-order field with its
    ``n_evanescent`` evanescent modes and the bound waves of every pair of modes: at kd 0.8
    the piston's A2 is 24 % larger than without them, and a flap's changes sign and phase
    (its progressive-mode value predicts a tenth of the free harmonic SPH and the full theory
    show). The series converges as ~1/n (the modes' velocities are singular where the paddle
    meets the surface): 100 modes alone are 0.12 / 0.31 % from the limit at kd 0.8 (piston /
    flap), so the 1/n is extrapolated away from n and n // 2 modes (``_pair_transfer``): with
    the default 100, within 1e-5 / 3e-5 of 400 modes' value. ``"progressive"``:
    the progressive first-order wave only (Madsen's forcing); ``"depth_mean"``: that forcing
    projected on a uniform profile (the depth-integrated flux), for a piston Madsen's (1971)
    closed form A2 = H^2/(32 d) (3 cosh kd / sinh^3 kd - 2/m1), m1 = H/S."""
    from .wavemakers import get
    x1 = 0.5 * height / get(paddle).transfer(wavenumber(period, depth, g) * depth)
    T, _, _ = _pair_transfer(paddle, [1.0 / period], depth, "sum", method, n_evanescent, g)
    # X1 sin wt = Re(-i X1 e^{iwt}), the self term 1/2 T (-i X1)^2, A2 = i X2h
    a2 = -0.5j * T[0, 0] * x1 * x1
    return a2 if method == "full" else float(a2.real)


def free_second_harmonic_amplitude(paddle, height, period, depth, a2_paddle=0.0,
                                   method="full", n_evanescent=100, g=G):
    """Complex amplitude (m) of the free second harmonic eta = Re(F e^{i(2wt - k2 x)}) that
    a paddle with second-harmonic motion ``a2_paddle`` (m at the SWL, complex as
    ``second_order_paddle`` returns; 0: first-order generation) radiates, k2 the wavenumber
    at 2w, taken relative to the bound harmonic's phase: F / a2 (a2 the Stokes amplitude) is
    -1 when the free wave cancels the bound one at the paddle; real for the progressive-mode
    methods (the sign against the bound harmonic's cos 2(kx - wt)). Zero at
    ``a2_paddle = second_order_paddle(...)`` with the same method by construction."""
    # the free wave is the progressive mode's amplitude whatever the paddle's A2 was sized by
    forcing = "progressive" if method == "depth_mean" else method
    from .wavemakers import get
    x1 = 0.5 * height / get(paddle).transfer(wavenumber(period, depth, g) * depth)
    _, F, E = _pair_transfer(paddle, [1.0 / period], depth, "sum", forcing, n_evanescent, g)
    # No phase to take out: X1 sin wt drives the progressive mode with c0 = i w <f Z0> /
    # (k <Z0^2>), <f Z0> > 0 for both paddles, so eta1 = Re(a e^{i(wt - kx)}) with a > 0 and
    # the bound harmonic, locked to eta1^2, has phase 0 at x = 0
    xh, x2h = -1j * x1, -1j * complex(a2_paddle)
    F = 0.5 * F[0, 0] * xh * xh + E[0, 0] * x2h
    return F if method == "full" else float(F.real)


SECOND_ORDER_KINDS = ("sum", "difference")


def _first_order_fields(paddle, frequencies, depth, g, method, n_evanescent):
    """Per component (frequencies Hz) the first-order field a unit paddle motion
    Re(e^{iwt}) at the SWL makes, phi1 = Re sum_j c_j cosh k_j (z + d) e^{i(wt - k_j x)}
    (the progressive mode and, for ``method="full"``, ``n_evanescent`` evanescent ones,
    k_j = -i mu_j), as a dict of arrays: w (N,), k and c (N, M), at z = 0 U = u1, W = w1,
    N = eta1 and Q = (g phi1_z + phi1_tt)_z (N, M), on the quadrature grid ``z``, ``wq``
    du1/dx and w1 at the paddle (N, nq), and the paddle's shape f, f' there."""
    import numpy as np
    f, fz = _paddle_shape(paddle, depth)
    d = depth
    n_modes = 1 + (n_evanescent if method == "full" else 0)
    zq, wq = np.polynomial.legendre.leggauss(max(64, 8 * n_modes))
    z = 0.5 * d * (zq - 1.0)                         # -d .. 0
    wq = 0.5 * d * wq
    fv, fzv = f(z), fz(z)
    ws, ks, cs, dudx, w1 = [], [], [], [], []
    for fr in np.asarray(frequencies, float):
        period = 1.0 / fr
        w = 2 * math.pi * fr
        kj = [complex(wavenumber(period, d, g))]
        if method == "full":
            kj += [-1j * m for m in _evanescent_wavenumbers(period, d, n_evanescent, g)]
        kj = np.array(kj)
        Z = np.cosh(np.outer(kj, z + d))
        c = (1j * w * (Z * fv) @ wq) / (-1j * kj * ((Z * Z) @ wq))      # u1(0, z) = f dX1/dt
        ws.append(w)
        ks.append(kj)
        cs.append(c)
        dudx.append((-(kj ** 2) * c) @ Z)
        w1.append((kj * c) @ np.sinh(np.outer(kj, z + d)))
    k, c = np.array(ks), np.array(cs)
    ch, sh = np.cosh(k * d), np.sinh(k * d)
    w = np.array(ws)
    return dict(w=w, k=k, c=c, U=-1j * k * c * ch, W=k * c * sh, N=-(1j * w[:, None] / g) * c * ch,
                Q=c * g * k ** 2 / ch, dudx=np.array(dudx), w1=np.array(w1), z=z, wq=wq,
                f=fv, fz=fzv)


def _pair_forcing(fo, a, difference, d, g):
    """Component a of the first-order fields ``fo`` with every component b (b's complex
    conjugate for the difference: frequency -w_b, wavenumbers -conj(k_b), so that the
    difference is the same sum): the pairs with a positive frequency W = w_a +- w_b, as
    (indices b, W, the free wavenumber k_W at W, the free-surface forcing R (nb, Ma, Mb) of
    each mode pair (j, l) with wavenumber K = k_aj +- k_bl, K, b's fields), where
    g phi2_z + phi2_tt = -(u1^2 + w1^2)_t - eta1 (g phi1_z + phi1_tt)_z at z = 0 has the
    amplitude R for the pair's cross terms (twice a component's self term); None if no
    pair has W > 0."""
    import numpy as np
    cb = np.conj if difference else (lambda v: v)
    wb = -fo["w"] if difference else fo["w"]
    Wf = fo["w"][a] + wb
    ok = np.nonzero(Wf > 1e-9 * fo["w"][a])[0]
    if len(ok) == 0:
        return None
    Wo = Wf[ok]
    kw = np.array([wavenumber(2 * math.pi / x, d, g) for x in Wo])
    fb = {key: cb(fo[key][ok]) for key in ("U", "W", "N", "Q", "dudx", "w1")}
    kb = -np.conj(fo["k"][ok]) if difference else fo["k"][ok]
    Ua, Wa, Na, Qa, ka = fo["U"][a], fo["W"][a], fo["N"][a], fo["Q"][a], fo["k"][a]
    R = (-1j * Wo[:, None, None] * (Ua[None, :, None] * fb["U"][:, None, :]
                                     + Wa[None, :, None] * fb["W"][:, None, :])
         - 0.5 * (Na[None, :, None] * fb["Q"][:, None, :] + fb["N"][:, None, :] * Qa[None, :, None]))
    K = ka[None, :, None] + kb[:, None, :]
    return ok, Wo, kw, R, K, fb


def second_order_transfer(paddle, frequencies, depth, kind="sum", method="full",
                          n_evanescent=30, g=G):
    """Second-order wavemaker transfer for every pair of linear components (docs/physics.md,
    "Second-order generation"): for components whose paddle motions at the SWL are
    X_a = Re(Xh_a e^{i w_a t}) (m), the paddle motion at w_a + w_b (``kind="sum"``) or
    w_a - w_b (``"difference"``, w_a > w_b) that cancels the free wave their interaction
    radiates is Re(T_ab Xh_a Xh_b e^{i(w_a + w_b)t}) (sum, a != b; 1/2 T_aa Xh_a^2 for a
    component with itself) or Re(T_ab Xh_a conj(Xh_b) e^{i(w_a - w_b)t}) (difference).

    The same problem as ``second_order_paddle``'s, for two frequencies: each pair of
    first-order modes (j of a, l of b; b's complex conjugate for the difference) forces a
    bound potential cosh K(z + d) e^{-iKx}, K = k_aj + k_bl, through the second-order free-
    surface condition, and the paddle condition u2 = f dX2/dt - X1 f du1/dx + X1 f' w1 less
    the bound potentials' u is projected on the free progressive mode at the pair's frequency
    (Schaffer 1996's construction; ``method`` as in ``second_order_paddle``, with
    ``n_evanescent`` modes for "full": 30 by default, as the N^2 pairs cost N^2 (1 + n)^2;
    the series' 1/n truncation error extrapolated away, ``_pair_transfer``). ``F`` is the
    progressive mode's free wave whichever ``method`` sized ``T`` (for "depth_mean", the
    "progressive" method's F, as ``free_second_harmonic_amplitude``).

    Returns (T, F) (N, N) complex: T as above (m per m^2; 0 where the pair has no frequency,
    the difference of a component with itself or with a higher one), F the free wave's
    elevation Re(F_ab Xh_a Xh_b e^{i(Wt - k_W x)}) (1/m) first-order generation radiates
    (the same factor convention)."""
    T, F, _ = _pair_transfer(paddle, frequencies, depth, kind, method, n_evanescent, g)
    if method == "depth_mean":
        # "depth_mean" sizes T by a depth-mean projection; the free wave first-order
        # generation radiates is the progressive mode's amplitude whatever sized T
        # (as ``free_second_harmonic_amplitude``)
        _, F, _ = _pair_transfer(paddle, frequencies, depth, kind, "progressive", n_evanescent, g)
    return T, F


def _pair_transfer(paddle, frequencies, depth, kind, method, n_evanescent, g):
    """``second_order_transfer``'s (T, F) and E (N, N): the free wave's elevation per unit
    paddle motion at the pair's frequency (Re(E X2h e^{i(Wt - k_W x)}) for X2 = Re(X2h e^{iWt})).

    For ``method="full"`` the evanescent series' truncation error, ~c / n (the modes'
    velocities are singular where the paddle meets the surface), is extrapolated away from n
    and n // 2 modes (Richardson: X = (n X_n - m X_m) / (n - m)), for 1.25 times the cost of
    n modes: at n = 30 a sum pair at 2.5 + 2.9 Hz in 0.3 m is within ~1 % of the limit
    against 28 % off with 30 modes alone, a pair at 0.6 + 0.75 Hz within 3e-4 against 4e-3
    (docs/physics.md, "Second order for many components")."""
    if method == "full" and n_evanescent >= 2:
        m = n_evanescent // 2
        T, F, E = _pair_transfer_modes(paddle, frequencies, depth, kind, method, n_evanescent, g)
        Tm, Fm, _ = _pair_transfer_modes(paddle, frequencies, depth, kind, method, m, g)
        n = n_evanescent
        return (n * T - m * Tm) / (n - m), (n * F - m * Fm) / (n - m), E
    return _pair_transfer_modes(paddle, frequencies, depth, kind, method, n_evanescent, g)


def _pair_transfer_modes(paddle, frequencies, depth, kind, method, n_evanescent, g):
    """``_pair_transfer`` with ``n_evanescent`` modes as they are (no extrapolation)."""
    import numpy as np
    if kind not in SECOND_ORDER_KINDS:
        raise ValueError(f"kind must be one of {SECOND_ORDER_KINDS}, got {kind!r}")
    if method not in SECOND_ORDER_METHODS:
        raise ValueError(f"method must be one of {SECOND_ORDER_METHODS}, got {method!r}")
    if not (isinstance(n_evanescent, (int, np.integer)) and 1 <= n_evanescent <= 400):
        raise ValueError(f"n_evanescent must be an integer in [1, 400], got {n_evanescent!r}")
    fr = np.asarray(frequencies, float)
    if not (fr.ndim == 1 and len(fr) >= 1 and np.all(np.isfinite(fr)) and np.all(fr > 0)):
        raise ValueError("frequencies must be a 1-D array of finite values > 0 Hz")
    d = depth
    fo = _first_order_fields(paddle, fr, d, g, method, n_evanescent)
    z, wq, fv, fzv = fo["z"], fo["wq"], fo["f"], fo["fz"]
    n = len(fr)
    T = np.zeros((n, n), complex)
    F = np.zeros((n, n), complex)
    E = np.zeros((n, n), complex)
    for a in range(n):
        pair = _pair_forcing(fo, a, kind == "difference", d, g)
        if pair is None:
            continue
        ok, Wo, kw, R, K, fb = pair
        Y0 = np.cosh(np.outer(kw, z + d))             # the free mode at each pair's frequency
        if method == "depth_mean":
            Y = np.ones_like(Y0)
            bound = (R / (g * K * np.sinh(K * d) - (Wo ** 2)[:, None, None] * np.cosh(K * d))
                     * np.sinh(K * d) / K)
        else:
            Y = Y0
            # each pair's bound potential P cosh K(z + d) e^{-iKx}, P = R / (g K sinh Kd -
            # W^2 cosh Kd), has u = -i K P cosh K(z + d) at the paddle; on the free mode the
            # projection carries the same denominator, P <cosh K(z + d) cosh k_W(z + d)> =
            # R cosh k_W d / (g (K^2 - k_W^2)), used as such: an evanescent mode paired with
            # itself is nearly resonant with an evanescent one at W (the denominator ~1e-6
            # of W^2)
            bound = R * np.cosh(kw * d)[:, None, None] / (g * (K * K - (kw ** 2)[:, None, None]))
        # the paddle condition's products of the two components' motions and fields (unit
        # motions: all but f dX2/dt and the bound potentials' u)
        S = (-0.5 * fv * (fb["dudx"] + fo["dudx"][a]) + 0.5 * fzv * (fb["w1"] + fo["w1"][a]))
        norm = -1j * kw * ((Y * Y0) @ wq)
        D0 = ((S * Y) @ wq - np.sum(-1j * K * bound, axis=(1, 2))) / norm
        P = 1j * Wo * ((fv * Y) @ wq) / norm
        T[a, ok] = -D0 / P
        # eta = -(1/g) phi_t at z = 0
        F[a, ok] = -(1j * Wo / g) * D0 * np.cosh(kw * d)
        E[a, ok] = -(1j * Wo / g) * P * np.cosh(kw * d)
    return T, F, E


def second_order_bound_elevation(frequencies, depth, kind="sum", g=G):
    """The bound second-order elevation of every pair of progressive linear components of
    amplitudes a_a, a_b (eta_a = a_a cos(w_a t - k_a x + phi_a)): eta2 = a_a a_b L_ab
    cos((w_a + w_b) t - (k_a + k_b) x + phi_a + phi_b) (``kind="sum"``, a != b; 1/2 L_aa
    a_a^2 for a component with itself: Stokes' second harmonic) or a_a a_b L_ab
    cos((w_a - w_b) t - (k_a - k_b) x + phi_a - phi_b) (``"difference"``, w_a > w_b; in the
    narrow-band limit Longuet-Higgins & Stewart's set-down under the group). Returns L
    (N, N, 1/m; 0 where the pair has no frequency), from the same free-surface forcing as
    ``second_order_transfer``: eta2 = -(1/g)(phi2_t + |grad phi1|^2 / 2 + eta1 phi1_tz)
    at z = 0, phi2 the bound potential R cosh K(z + d) / (g K sinh Kd - W^2 cosh Kd)."""
    import numpy as np
    if kind not in SECOND_ORDER_KINDS:
        raise ValueError(f"kind must be one of {SECOND_ORDER_KINDS}, got {kind!r}")
    fr = np.asarray(frequencies, float)
    if not (fr.ndim == 1 and len(fr) >= 1 and np.all(np.isfinite(fr)) and np.all(fr > 0)):
        raise ValueError("frequencies must be a 1-D array of finite values > 0 Hz")
    d = depth
    fo = _first_order_fields("piston", fr, d, g, "progressive", 1)
    n = len(fr)
    L = np.zeros((n, n))
    for a in range(n):
        pair = _pair_forcing(fo, a, kind == "difference", d, g)
        if pair is None:
            continue
        ok, Wo, _, R, K, fb = pair
        R, K = R[:, 0, 0], K[:, 0, 0]
        P = R / (g * K * np.sinh(K * d) - Wo ** 2 * np.cosh(K * d))
        wa = fo["w"][a]
        wb = -fo["w"][ok] if kind == "difference" else fo["w"][ok]
        Ua, Wa, Na = fo["U"][a, 0], fo["W"][a, 0], fo["N"][a, 0]
        Ub, Wb, Nb = fb["U"][:, 0], fb["W"][:, 0], fb["N"][:, 0]
        eta2 = -(1.0 / g) * (1j * Wo * P * np.cosh(K * d) + 0.5 * (Ua * Ub + Wa * Wb)
                             + 0.5j * (wb * Na * Wb + wa * Nb * Wa))
        # per unit first-order amplitude: eta1 = Re(N e^{i(wt - kx)}) for each component
        L[a, ok] = np.real(eta2 / (Na * Nb))
    return L
