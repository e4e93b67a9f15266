"""The optimal-control bound of a WaveAbsorb episode: the best return any wall motion could
get in the linear modal model of the tank (``solver.modal``), with full knowledge of the
episode's disturbance (docs/physics.md, "The optimal-control bound").

The episode's return is minus a sum of quadratic forms of the model's state at the control
instants, and the state is linear in the wall's velocity, so maximising the return is a
convex quadratic programme. Its variables are the wall's velocity at the end of every
sub-step of the linear backend (``linear_substep``), its constraints the actuator's limits at
that resolution: |U| <= max_speed, |U_j - U_{j-1}| <= max_accel h, |X_j| <= max_stroke. Every
motion the environment's actuator can make (velocity linear within each sub-step, within
those limits) is a feasible point, so the optimum bounds every policy's return in the linear
backend -- a causal agent, a scripted baseline, anything -- and its normalised score

    s = (R - R_baseline) / (R_bound - R_baseline)

is at most 1 there. In SPH it is a reference, not a strict bound: SPH is not the linear model
(its waves are damped, dispersed and nonlinear).

The QP is solved with Clarabel (an interior-point solver: the optimum to ~1e-8, which a bound
needs), as a sparse problem in the states and the velocities (n_steps (2 n_modes + 2) + n_steps
m variables), in about 8 s for a 10 s episode of StrokeLimitedAbsorb-v0.
"""
import math
import time

import numpy as np


def _require_clarabel():
    try:
        import clarabel
    except ImportError as e:     # a dependency of sph-gym; a broken install gets a clear hint
        raise ImportError("the optimal-control bound needs clarabel: pip install clarabel") from e
    return clarabel


def linear_twin(env, **overrides):
    """The same WaveAbsorb configuration on the linear backend (``env`` itself if it is one and
    ``overrides``, keyword arguments of the env such as ``linear_modes``, change nothing)."""
    e = env.unwrapped
    kwargs = dict(e.init_kwargs)
    if getattr(e, "backend", None) == "linear" and all(
            kwargs.get(k, e.config.get(k)) == v for k, v in overrides.items()):
        return e
    for k in ("threads", "cache_dir", "render_mode", "settle_seconds"):
        kwargs.pop(k, None)
    kwargs.update(overrides, backend="linear")
    return type(e)(**kwargs)


def reward_operator(env):
    """C: the step reward is -|C s|^2 for the linear model's state s = (a, a', X, U) at the
    control instant (the episode's E_0 is part of it)."""
    e = env.unwrapped
    tank = e.tank
    n = tank.n_modes
    ns = 2 * n + 2
    ph = e.scene.physics
    B = np.zeros((e.n_bins, ns))             # the bins' elevations: B a + X vol / L
    B[:, :n] = tank.bin_matrix(e.x_edges)
    B[:, 2 * n] = tank.volume_per_stroke
    # E = rho g w / 2 sum_b (eta_b - mean)^2 dx_b; for "surface_waves" the mean level (X vol / L:
    # the modes average to zero over the bins) is left out
    if e.reward_kind == "modal_energy":      # rho g L w / 4 (a_n^2 + (a_n' - c_n U)^2 / w_n^2)
        C = np.zeros((2 * n, ns))
        C[:n, :n] = np.eye(n)
        C[n:, n:2 * n] = np.diag(1.0 / tank.omega)
        C[n:, 2 * n + 1] = -tank.c / tank.omega
        w = 0.25 * ph.rho0 * ph.g * e.length * e.scene.width / e.e0
        return math.sqrt(w) * C
    if e.reward_kind == "wave_energy":
        # the env's estimate from its bins (solver.modal.SurfaceWaveEnergy): the bins' cosine
        # transform of the elevations (B a + X vol / L) and of their rates (B a' + U vol / L;
        # the transform drops the mean), the wall's flow as the bins see it taken out
        we = e._wave_energy
        DB = we.dct @ tank.bin_matrix(e.x_edges)
        C = np.zeros((2 * len(we.k), ns))
        C[:len(we.k), :n] = DB
        C[len(we.k):, n:2 * n] = DB / we.omega[:, None]
        C[len(we.k):, 2 * n + 1] = -we.wall_rate / we.omega
        return math.sqrt(we.scale / e.e0) * C
    if e.reward_kind == "surface_waves":
        B[:, 2 * n] = 0.0
    w = 0.5 * ph.rho0 * ph.g * e.scene.width * (e.length / e.n_bins) / e.e0
    return math.sqrt(w) * B


class Bound:
    """The result of ``optimal_control_bound``: ``value`` (the return bound), ``rewards`` (per
    step), ``velocity`` (the optimal wall velocity at every sub-step end, m/s at the still-water
    level), ``substep`` (s), ``status``, ``solve_seconds``, ``max_energy_ratio`` (the largest
    E/E_0 on the optimum: the reward's clip at 4 is inactive when below 4)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return (f"Bound(value={self.value:.4f}, status={self.status!r}, "
                f"solve_seconds={self.solve_seconds:.2f})")


KNOTS = ("substep", "interval")


def optimal_control_bound(env, seed=None, options=None, knots="substep"):
    """The optimal-control bound of the episode ``env.reset(seed=seed, options=options)``
    would start (on the linear twin of ``env``; ``env`` itself is not touched). Returns a
    ``Bound``.

    ``knots="substep"`` (default): the wall's velocity free at every sub-step end -- a strict
    bound on every policy of the linear backend. ``"interval"``: linear within each control
    interval, as the actuator ramps a command when its braking does not act -- the best
    open-loop command sequence (``agents.baselines.PlayedMotion`` replays it), tighter, but a
    policy whose wall brakes at its stroke ends moves in ways it does not include."""
    if knots not in KNOTS:
        raise ValueError(f"knots must be one of {KNOTS}, got {knots!r}")
    clarabel = _require_clarabel()
    import scipy.sparse as sp

    tw = linear_twin(env)
    tw.reset(seed=seed, options=options)
    tank, sim = tw.tank, tw.sim
    K = int(round(tw.episode_seconds / tw.dt))
    m = sim.substeps(tw.dt)
    h = tw.dt / m
    n = tank.n_modes
    ns = 2 * n + 2
    A, Bu, Xs = tank.interval_map(h, m)
    C = reward_operator(tw)
    s0 = tank.state_vector()
    # the stroke as the actuator applies it at the still-water level (a flap's limit is the
    # angle atan(max_stroke / d), a little under max_stroke there)
    vmax, amax, xmax = tw.max_speed, tw.max_accel, sim.wall.max_offset() * sim.lever
    # the actuator's limits (SWL units), as the Commanded wall applies them (flap: via lever)
    nx, nu = K * ns, K * m
    nz = nx + nu

    def xi(k):          # columns of s_k, k = 1..K
        return (k - 1) * ns

    def ui(k):          # columns of u within interval k = 1..K
        return nx + (k - 1) * m

    # equalities: s_k - A s_{k-1} - Bu u_k = 0   (s_0 known)
    rows, cols, vals = [], [], []
    beq = np.zeros(nx)
    Acoo, Bcoo = sp.coo_matrix(A), sp.coo_matrix(Bu)
    for k in range(1, K + 1):
        r0 = (k - 1) * ns
        rows.append(r0 + np.arange(ns)); cols.append(xi(k) + np.arange(ns)); vals.append(np.ones(ns))
        if k > 1:
            rows.append(r0 + Acoo.row); cols.append(xi(k - 1) + Acoo.col); vals.append(-Acoo.data)
        else:
            beq[:ns] = A @ s0
        rows.append(r0 + Bcoo.row); cols.append(ui(k) + Bcoo.col); vals.append(-Bcoo.data)
    Aeq = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                        shape=(nx, nz))
    # inequalities G z <= g
    I_u = sp.identity(nu, format="csc")
    Zx = sp.csc_matrix((nu, nx))
    Gs = [sp.hstack([Zx, I_u]), sp.hstack([Zx, -I_u])]
    gs = [np.full(nu, vmax), np.full(nu, vmax)]
    D = sp.diags([np.ones(nu), -np.ones(nu - 1)], [0, -1], shape=(nu, nu), format="csc")
    du0 = np.zeros(nu)
    du0[0] = s0[-1]                 # u_1 - U_0
    Gs += [sp.hstack([Zx, D]), sp.hstack([Zx, -D])]
    gs += [amax * h + du0, amax * h - du0]
    # wall position at every sub-step end: X_kj = Xs[j] @ (s_{k-1}, u_k)
    Xs_s, Xs_u = Xs[:, :ns], Xs[:, ns:]
    rows, cols, vals = [], [], []
    xconst = np.zeros(nu)
    Ss, Su = sp.coo_matrix(Xs_s), sp.coo_matrix(Xs_u)
    for k in range(1, K + 1):
        r0 = (k - 1) * m
        if k > 1:
            rows.append(r0 + Ss.row); cols.append(xi(k - 1) + Ss.col); vals.append(Ss.data)
        else:
            xconst[:m] = Xs_s @ s0
        rows.append(r0 + Su.row); cols.append(ui(k) + Su.col); vals.append(Su.data)
    GX = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(nu, nz))
    Gs += [GX, -GX]
    gs += [xmax - xconst, xmax + xconst]
    G = sp.vstack(Gs, format="csc")
    g = np.concatenate(gs)
    # objective: sum_k s_k' C'C s_k (Clarabel minimises 1/2 z' P z), upper triangle
    Qs = sp.csc_matrix(np.triu(2.0 * (C.T @ C)))
    P = sp.block_diag([Qs] * K + [sp.csc_matrix((nu, nu))], format="csc")
    n_eq = nx
    if knots == "interval" and m > 1:
        # u_kj = (1 - j/m) u_(k-1)m + (j/m) u_km within each interval (u_0 = U(0))
        rows, cols, vals = [], [], []
        beq_l = []
        r = 0
        for k in range(1, K + 1):
            for j in range(1, m):
                f = j / m
                rows += [r, r]
                cols += [ui(k) + j - 1, ui(k) + m - 1]
                vals += [1.0, -f]
                if k > 1:
                    rows.append(r); cols.append(ui(k - 1) + m - 1); vals.append(-(1 - f))
                    beq_l.append(0.0)
                else:
                    beq_l.append((1 - f) * s0[-1])
                r += 1
        Alin = sp.csc_matrix((vals, (rows, cols)), shape=(r, nz))
        Aeq = sp.vstack([Aeq, Alin], format="csc")
        beq = np.concatenate([beq, beq_l])
        n_eq += r
    Acon = sp.vstack([Aeq, G], format="csc")
    b = np.concatenate([beq, g])
    cones = [clarabel.ZeroConeT(n_eq), clarabel.NonnegativeConeT(G.shape[0])]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = 1e-10
    settings.tol_feas = 1e-10
    t0 = time.perf_counter()
    solver = clarabel.DefaultSolver(P, np.zeros(nz), Acon, b, cones, settings)
    sol = solver.solve()
    dt_solve = time.perf_counter() - t0
    status = str(sol.status)
    if "Solved" not in status:
        raise RuntimeError(f"the optimal-control QP was not solved: {status}")
    z = np.asarray(sol.x)
    S = z[:nx].reshape(K, ns)
    u = z[nx:]
    ratios = np.sum((S @ C.T) ** 2, axis=1)
    return Bound(value=-float(np.sum(ratios)), rewards=-ratios, velocity=u, substep=h,
                 status=status, solve_seconds=dt_solve, max_energy_ratio=float(ratios.max()),
                 n_steps=K, substeps=m, e0=tw.e0, knots=knots)


def replay(env, bound, seed=None, options=None):
    """The return the linear twin of ``env`` gets when its wall follows ``bound.velocity``
    exactly (``ModalSimulation.play``; the reward computed as the env computes it): the QP's
    value, recomputed."""
    tw = linear_twin(env)
    tw.reset(seed=seed, options=options)
    total = 0.0
    u = bound.velocity.reshape(bound.n_steps, bound.substeps)
    for k in range(bound.n_steps):
        tw.sim.play(bound.substep, u[k])
        tw._after_step()
        total += tw._reward(0.0)
    return total


def normalised_score(R, R_baseline, R_bound):
    """s = (R - R_baseline) / (R_bound - R_baseline): 0 for the baseline, 1 for the bound."""
    gap = R_bound - R_baseline
    if not gap > 0:
        raise ValueError(f"the bound ({R_bound}) must exceed the baseline's return ({R_baseline})")
    return (R - R_baseline) / gap


class ReflectionReference:
    """The result of ``steady_reflection_reference``: ``ratio`` (the least steady reflected
    energy over a_i^2), ``motion`` (the optimal periodic SWL displacement, m, at ``n`` samples
    of a period), ``first_harmonic`` (its complex amplitude at w, m), ``status``, and from
    ``reflection_reference`` also ``value`` (the episode's reference return, -ratio per
    counted step) and ``counted_steps``."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return f"ReflectionReference(ratio={self.ratio:.4f}, status={self.status!r})"


def steady_reflection_reference(period, height, depth, max_stroke, max_speed=None,
                                max_accel=None, paddle="piston", n=128, g=None,
                                gauge_half_width=None, fitted_harmonics=3):
    """The best steady state of a wall absorbing regular waves (``period`` s, ``height`` m)
    within its limits, in linear theory: over periodic SWL displacements X(t) with
    |X| <= max_stroke, |dX/dt| <= max_speed, |d2X/dt2| <= max_accel (finite differences at n
    samples a period), minimise the waves it sends away,

        J = |a_i + m_1 X_1|^2 + sum_{j >= 2} |m_j X_j|^2,   ratio = J / a_i^2,

    X_j the motion's complex amplitude at the j-th harmonic, m_j = H/S of the wavemaker at
    k_j d (Biesel; the amplitude of the free wave a displacement of unit amplitude makes),
    a_i = height / 2 (a still wall reflects the incident wave whole; its phase is free in the
    steady state, so a_i is taken real). A convex QP (Clarabel). Every steady periodic motion
    the wall can make is feasible (the constraints at n samples are a relaxation of the
    continuous ones), so in linear theory ``ratio`` bounds the steady reflected energy of any
    controller; an episode also has the start-up, and SPH is not linear theory, so there it
    is a reference.

    ``gauge_half_width`` (m): weigh the harmonics above ``fitted_harmonics`` as the reflected
    reward reads them -- through its gauges' hat, transfer sinc^2(k b / 2), in the fit's
    residual (the fitted columns, up to 3 w, are read back at full amplitude) -- so that the
    reference bounds what the reward measures in the steady state, not only the true J."""
    from solver import theory, wavemakers
    from solver.checks import check_int, check_range
    g = theory.G if g is None else g
    check_range("period", period, 0.1, 60)
    check_range("height", height, 0, lo_open=True)
    check_range("depth", depth, 0, lo_open=True)
    check_range("max_stroke", max_stroke, 0, lo_open=True)
    check_int("n", n, 8, 4096)
    if n % 2:
        raise ValueError(f"n must be even (the Nyquist harmonic is one real row), got {n}")
    clarabel = _require_clarabel()
    import scipy.sparse as sp
    wm = wavemakers.get(paddle)
    a = 0.5 * float(height)
    h = period / n
    th = 2 * math.pi * np.arange(n) / n
    rows, target = [], []
    for j in range(1, n // 2 + 1):
        # deep water beyond k d = 20 (the transfer has reached its limit; cosh overflows)
        k = theory.wavenumber(period / j, depth, g)
        kd = min(k * depth, 20.0)
        m = wm.transfer(kd)
        if gauge_half_width and j > fitted_harmonics:
            m *= np.sinc(k * gauge_half_width / (2 * math.pi)) ** 2
        if j < n // 2:
            rows += [m * 2.0 / n * np.cos(j * th), m * 2.0 / n * np.sin(j * th)]
            target += [a if j == 1 else 0.0, 0.0]
        else:              # Nyquist: one real amplitude
            rows.append(m / n * np.cos(j * th))
            target.append(0.0)
    M = np.array(rows)
    e = np.array(target)
    P = sp.csc_matrix(2.0 * M.T @ M)
    q = 2.0 * M.T @ e
    eye = sp.identity(n, format="csc")
    cons, lims = [eye, -eye], [np.full(n, max_stroke)] * 2
    D1 = (sp.eye(n, k=1, format="csc") - eye).tolil()
    D1[n - 1, 0] = 1.0                                  # periodic
    D1 = D1.tocsc()
    if max_speed is not None:
        check_range("max_speed", max_speed, 0, lo_open=True)
        cons += [D1, -D1]
        lims += [np.full(n, max_speed * h)] * 2
    if max_accel is not None:
        check_range("max_accel", max_accel, 0, lo_open=True)
        D2 = (D1 @ (-D1.T)).tocsc()                     # x_{j+1} - 2 x_j + x_{j-1}
        cons += [D2, -D2]
        lims += [np.full(n, max_accel * h * h)] * 2
    A = sp.vstack(cons, format="csc")
    b = np.concatenate(lims)
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = 1e-10
    settings.tol_feas = 1e-10
    sol = clarabel.DefaultSolver(P, q, A, b, [clarabel.NonnegativeConeT(A.shape[0])],
                                 settings).solve()
    status = str(sol.status)
    if "Solved" not in status:
        raise RuntimeError(f"the reflection reference's QP was not solved: {status}")
    x = np.asarray(sol.x)
    r = M @ x + e
    X1 = 2.0 / n * np.sum(x * np.exp(-1j * th))
    return ReflectionReference(ratio=float(r @ r) / (a * a), motion=x, first_harmonic=complex(X1),
                               status=status, n=n, period=float(period), height=float(height))


def reflection_reference(env, n=128):
    """``steady_reflection_reference`` for the episode ``env`` (a ReflectAbsorb-type env, after
    ``reset``) is running: its incident period and height, the wall's stroke, speed and
    acceleration limits, its gauges' hat; ``value`` = -ratio times the steps whose reward is
    counted."""
    e = env.unwrapped
    if (getattr(e, "reward_kind", None) != "reflected" or not getattr(e, "incident_absorption", False)
            or getattr(e, "reflection_window", None) != "two_periods"):
        raise ValueError("reflection_reference needs the reflected reward over two periods with "
                         "an absorbing far paddle (a steady state to compare with): "
                         "sph_gym/ReflectAbsorb-v0")
    if getattr(e, "_count_from", None) is None:
        raise ValueError("reflection_reference reads the episode's incident wave: reset the env "
                         "first")
    ref = steady_reflection_reference(e.incident_period, e.incident_height, e.depth, e.max_stroke,
                                      e.max_speed, e.max_accel, e.paddle, n, e.scene.physics.g,
                                      gauge_half_width=e._gauge_half_width)
    K = int(round(e.episode_seconds / e.dt))
    t = e.dt * np.arange(1, K + 1)
    counted = int(np.sum(t >= getattr(e, "_count_from", 0.0) - 1e-9))
    ref.counted_steps = counted
    ref.value = -ref.ratio * counted
    return ref
