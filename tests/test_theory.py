"""Linear wave theory against the worked examples of docs/physics.md ("Wavemakers")."""
import math

import pytest

from solver import theory, wavemakers

PISTON = wavemakers.get("piston")
FLAP = wavemakers.get("flap")


@pytest.mark.parametrize("T,kd,hs", [(0.8, 1.962, 1.664), (1.0, 1.373, 1.299),
                                     (1.5, 0.805, 0.798), (2.0, 0.579, 0.577)])
def test_piston_examples(T, kd, hs):
    k = theory.wavenumber(T, 0.3)
    assert k * 0.3 == pytest.approx(kd, abs=1e-3)
    assert PISTON.transfer(k * 0.3) == pytest.approx(hs, abs=1e-3)


def test_dispersion_roundtrip_and_limits():
    for T in (0.5, 1.0, 3.0):
        k = theory.wavenumber(T, 0.4)
        assert theory.period_from_k(k, 0.4) == pytest.approx(T, rel=1e-12)
    # deep water: w^2 = g k; shallow: c = sqrt(g d)
    k = theory.wavenumber(0.5, 10.0)
    assert k == pytest.approx((2 * math.pi / 0.5) ** 2 / 9.81, rel=1e-6)
    T = 200.0
    assert 2 * math.pi / T / theory.wavenumber(T, 0.1) == pytest.approx(math.sqrt(9.81 * 0.1), rel=1e-3)


def test_flap_below_piston_and_deep_limits():
    for kd in (0.3, 0.8, 1.4, 3.0):
        assert FLAP.transfer(kd) < PISTON.transfer(kd)
    assert PISTON.transfer(20.0) == pytest.approx(2.0, rel=1e-6)
    # deep-water flap: H/S -> 2 (1 - 1/kd)
    assert FLAP.transfer(20.0) == pytest.approx(2 * (1 - 1 / 20.0), rel=1e-6)


def test_breaking_limits():
    # shallow water: McCowan 0.78 d; deep: Miche H/L = 0.142
    assert theory.breaking_height(20.0, 0.2) == pytest.approx(0.78 * 0.2)
    L = theory.wavelength(0.6, 5.0)
    assert theory.breaking_height(0.6, 5.0) == pytest.approx(0.142 * L, rel=1e-3)


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_sloshing_damping_against_boundary_layer_quadrature(mode):
    """The closed-form laminar damping ratio against a direct quadrature: the Stokes-layer
    dissipation rho U^2 sqrt(nu w / 2) / 2 per unit area, U the tangential velocity of
    theory.standing_mode_velocity along the floor and both end walls, over twice the mode's
    energy (from its own velocity field: kinetic energy at the flat-surface instant)."""
    import numpy as np
    L, d, nu, a = 1.2, 0.3, 1e-6, 0.01
    T = theory.standing_wave_period(L, d, mode)
    w = 2 * math.pi / T
    xs = np.linspace(0, L, 4001)
    zs = np.linspace(0, d, 2001)
    u_floor, _ = theory.standing_mode_velocity(xs, np.zeros_like(xs), mode, a, L, d)
    _, w_left = theory.standing_mode_velocity(np.zeros_like(zs), zs, mode, a, L, d)
    _, w_right = theory.standing_mode_velocity(np.full_like(zs, L), zs, mode, a, L, d)
    layer = 0.5 * math.sqrt(nu * w / 2)        # per rho, per unit area, per U^2
    diss = layer * (np.trapezoid(u_floor ** 2, xs) + np.trapezoid(w_left ** 2, zs)
                    + np.trapezoid(w_right ** 2, zs))
    X, Z = np.meshgrid(xs[::10], zs[::10], indexing="ij")
    u, v = theory.standing_mode_velocity(X, Z, mode, a, L, d)
    energy = 0.5 * np.trapezoid(np.trapezoid(u ** 2 + v ** 2, zs[::10], axis=1), xs[::10])
    assert energy == pytest.approx(theory.G * a * a * L / 4, rel=2e-3)   # the mode's energy
    k = mode * math.pi / L
    gamma = diss / (2 * energy) + 2 * nu * k * k
    assert theory.sloshing_damping_ratio(mode, L, d, nu) == pytest.approx(gamma / w, rel=1e-3)


def _fd_wavemaker(paddle, period, depth, c=None, length_depths=3.0, n_z=40):
    """|eta(x)| (m) per metre of stroke from a finite-difference solution of the linear
    wavemaker problem (second order, ghost nodes): c^2 lap phi - g phi_z + w^2 phi = 0 (c None:
    lap phi = 0), u = U f(z) on the wall, phi_z = 0 on the floor, -w^2 phi + g phi_z = 0 at the
    surface, phi_x = i k phi (the progressive mode alone) at x = length_depths d. Independent
    of theory's mode sums: the check of both."""
    import numpy as np
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla
    g = 9.81
    w = 2 * math.pi / period
    if c is None:
        beta2, kw2, k = 0.0, 0.0, theory.wavenumber(period, depth)
    else:
        beta2, kw2 = g / c ** 2, (w / c) ** 2
        k = theory.compressible_biesel_ratio(paddle, period, depth, c)[1]
    h = depth / n_z
    nx = int(round(length_depths * depth / h))
    nxp, nzp = nx + 1, n_z + 1
    z = -depth + h * np.arange(nzp)
    shape = np.ones(nzp) if paddle == "piston" else (z + depth) / depth
    U = 0.5 * w                                  # per metre of stroke
    idx = lambda i, j: i * nzp + j
    A = sp.lil_matrix((nxp * nzp, nxp * nzp), dtype=complex)
    b = np.zeros(nxp * nzp, dtype=complex)
    for i in range(nxp):
        for j in range(nzp):
            r = idx(i, j)
            # lap phi - beta2 phi_z + kw2 phi, the ghosts folded in through the boundary rows
            cx = {}                              # column -> coefficient
            def add(ii, jj, v):
                cx[idx(ii, jj)] = cx.get(idx(ii, jj), 0) + v
            add(i, j, -4 / h ** 2 + kw2)
            # x direction
            if i == 0:            # ghost phi_{-1} = phi_1 - 2 h U f
                add(1, j, 2 / h ** 2)
                b[r] += 2 * h * U * shape[j] / h ** 2
            elif i == nx:         # ghost phi_{N+1} = phi_{N-1} + 2 h i k phi_N
                add(nx - 1, j, 2 / h ** 2)
                add(nx, j, 2j * k * h / h ** 2)
            else:
                add(i - 1, j, 1 / h ** 2)
                add(i + 1, j, 1 / h ** 2)
            # z direction and the phi_z term
            if j == 0:            # floor: ghost phi_{-1} = phi_1, phi_z = 0
                add(i, 1, 2 / h ** 2)
            elif j == n_z:        # surface: ghost phi_{+1} = phi_{-1} + 2 h (w^2/g) phi
                add(i, n_z - 1, 2 / h ** 2)
                add(i, n_z, 2 * h * w * w / g / h ** 2 - beta2 * w * w / g)
            else:
                add(i, j - 1, 1 / h ** 2 + beta2 / (2 * h))
                add(i, j + 1, 1 / h ** 2 - beta2 / (2 * h))
            for col, v in cx.items():
                A[r, col] = v
    phi = spla.spsolve(A.tocsc(), b)
    top = phi.reshape(nxp, nzp)[:, -1]
    return h * np.arange(nxp), w / 9.81 * np.abs(top)


@pytest.mark.parametrize("paddle", ["piston", "flap"])
def test_wavemaker_near_field_against_finite_differences(paddle):
    """The evanescent modes' sum (theory.wavemaker_near_field) against an independent
    finite-difference solution, 0.25-3 depths from the wall; far out it is Biesel's."""
    import numpy as np
    d, T = 0.3, 1.0
    x, eta = _fd_wavemaker(paddle, T, d)
    sel = x >= 0.25 * d - 1e-12
    H = theory.wavemaker_near_field(paddle, T, d, x[sel])
    assert np.max(np.abs(2 * eta[sel] / H - 1)) < 0.002     # measured 1.5e-4 / 2.7e-4
    # the near field differs from Biesel by more than the check's tolerance at 0.25 d ...
    assert abs(H[0] / theory.biesel_ratio(paddle, T, d) - 1) > 0.01
    # ... and not at all 10 depths out
    assert theory.wavemaker_near_field(paddle, T, d, [10 * d])[0] == pytest.approx(
        theory.biesel_ratio(paddle, T, d), rel=1e-8)


@pytest.mark.parametrize("paddle", ["piston", "flap"])
def test_compressible_biesel_against_finite_differences(paddle):
    """H/S in the weakly compressible, stratified fluid: the limit c -> infinity is Biesel's;
    at c = 2 sqrt(g d) (an effect of a few %) the mode solution agrees with the finite
    differences far out; at the fast preset's c0 = 5 sqrt(g d) the effect is small
    (-0.2 % piston, -0.8 % flap at kd = 1.37: docs/results.md)."""
    import numpy as np
    d, T = 0.3, 1.0
    hs, k = theory.compressible_biesel_ratio(paddle, T, d, 1e5)
    assert hs == pytest.approx(theory.biesel_ratio(paddle, T, d), rel=1e-8)
    assert k == pytest.approx(theory.wavenumber(T, d), rel=1e-8)
    c = 2 * math.sqrt(9.81 * d)
    hs_c, _ = theory.compressible_biesel_ratio(paddle, T, d, c)
    x, eta = _fd_wavemaker(paddle, T, d, c=c)
    effect = hs_c / hs - 1
    assert abs(effect) > 0.01
    # beyond 2 d the evanescent modes are gone: the FD height is the mode's everywhere there
    # (the interior, not only the radiation node, whose condition uses the mode's k)
    far = x >= 2 * d
    assert np.max(np.abs(2 * eta[far] / hs_c - 1)) < 0.002     # measured 1.3e-4 at the end
    hs5, _ = theory.compressible_biesel_ratio(paddle, T, d, 5 * math.sqrt(9.81 * d))
    assert -0.012 < hs5 / hs - 1 < 0
