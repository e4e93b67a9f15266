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

is at most 1 there. In SPH it is the reference the issue asks for, not a strict bound: SPH
is not the linear model (its waves are damped, dispersed and nonlinear; ``validate``).

The QP is solved with Clarabel (an interior-point solver: the optimum to ~1e-8, which a bound
needs), as a sparse problem in the states and the velocities (n_steps (2 n_modes + 2) + n_steps
m variables), in about a second for a 10 s episode.
"""
import math
import time

import numpy as np

REWARD_CLIP = 4.0     # WaveAbsorb's reward is -min(E / E_0, 4); the QP's objective is unclipped


def _require_clarabel():
    try:
        import clarabel
    except ImportError as e:     # a dependency of sph-gym; a broken install gets a clear hint
        raise ImportError("the optimal-control bound needs clarabel: pip install clarabel") from e
    return clarabel


def linear_twin(env):
    """The same WaveAbsorb configuration on the linear backend (``env`` itself if it is one)."""
    e = env.unwrapped
    if getattr(e, "backend", None) == "linear":
        return e
    kwargs = dict(e.init_kwargs)
    for k in ("threads", "cache_dir", "render_mode"):
        kwargs.pop(k, None)
    kwargs["backend"] = "linear"
    return type(e)(**kwargs)


def reward_operator(env):
    """Q (ns, ns) with the step reward -s' Q s of the linear model's state s = (a, a', X, U)
    after ``reset`` (the episode's E_0 is part of it)."""
    e = env.unwrapped
    tank = e.tank
    n = tank.n_modes
    ns = 2 * n + 2
    ph = e.scene.physics
    if e.reward_kind == "surface":
        # E_s = rho g w / 2 sum_b eta_b^2 dx_b, eta_b = B a + X vol/L
        C = np.zeros((e.n_bins, ns))
        C[:, :n] = tank.bin_matrix(e.x_edges)
        C[:, 2 * n] = tank.volume_per_stroke
        w = 0.5 * ph.rho0 * ph.g * e.scene.width * (e.length / e.n_bins)
    else:
        # wave energy: rho g L w / 4 (a_n^2 + (a_n' - c_n U)^2 / w_n^2)
        C = np.zeros((2 * n, ns))
        C[:n, :n] = np.eye(n)
        C[n:, n:2 * n] = np.diag(1.0 / tank.omega)
        C[n:, 2 * n + 1] = -tank.c / tank.omega
        w = 0.25 * ph.rho0 * ph.g * e.length * e.scene.width
    return (w / e.e0) * (C.T @ C)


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


def optimal_control_bound(env, seed=None, options=None):
    """The optimal-control bound of the episode ``env.reset(seed=seed, options=options)``
    would start (on the linear twin of ``env``; ``env`` itself is not touched). Returns a
    ``Bound``."""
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
    Q = reward_operator(tw)
    s0 = tank.state_vector()
    vmax, amax, xmax = tw.max_speed, tw.max_accel, tw.max_stroke
    # the actuator's limits (SWL units), as the Commanded wall applies them (flap: via lever)
    nx, nu = K * ns, K * m
    nz = nx + nu

    def xi(k):          # columns of s_k, k = 1..K
        return nx + 0 if False else (k - 1) * ns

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
    # objective: sum_k s_k' Q s_k  (Clarabel minimises 1/2 z' P z)
    Qs = sp.csc_matrix(np.triu(2.0 * Q))
    P = sp.block_diag([Qs] * K + [sp.csc_matrix((nu, nu))], format="csc")
    Acon = sp.vstack([Aeq, G], format="csc")
    b = np.concatenate([beq, g])
    cones = [clarabel.ZeroConeT(nx), clarabel.NonnegativeConeT(G.shape[0])]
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
    ratios = np.einsum("ki,ij,kj->k", S, Q, S)
    return Bound(value=-float(np.sum(ratios)), rewards=-ratios, velocity=u, substep=h,
                 status=status, solve_seconds=dt_solve, max_energy_ratio=float(ratios.max()),
                 n_steps=K, substeps=m, e0=tw.e0)


def replay(env, bound, seed=None, options=None):
    """The return the linear twin of ``env`` gets when its wall follows ``bound.velocity``
    exactly (the modes stepped as the backend steps them): the QP's value, recomputed."""
    tw = linear_twin(env)
    tw.reset(seed=seed, options=options)
    tank = tw.tank
    tr = tank.transition(bound.substep)
    total = 0.0
    u = bound.velocity.reshape(bound.n_steps, bound.substeps)
    for k in range(bound.n_steps):
        for j in range(bound.substeps):
            tank.step(bound.substep, float(u[k, j]), tr)
        total -= min(tw._energy() / tw.e0, REWARD_CLIP)
    return total


def normalised_score(R, R_baseline, R_bound):
    """s = (R - R_baseline) / (R_bound - R_baseline): 0 for the baseline, 1 for the bound."""
    gap = R_bound - R_baseline
    if not gap > 0:
        raise ValueError(f"the bound ({R_bound}) must exceed the baseline's return ({R_baseline})")
    return (R - R_baseline) / gap
