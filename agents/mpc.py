"""Model-predictive control of the absorbing wall on the linear modal model of the tank.

``ModelPredictive`` is a causal controller for the WaveAbsorb-type environments: at every
control instant it estimates the tank's modal state and solves the optimal-control problem of
``sph_gym.bound`` from that state over the rest of the episode (or ``horizon`` intervals), then
sends the first interval's command. With the exact state on the linear backend and the whole
remaining episode as its horizon it is the bound's optimum played in closed loop (Bellman's
principle; the same command sequence as ``knots="interval"``); with the state estimated from
what the environment shows it runs in SPH, where its feedback corrects what the model gets
wrong (SPH's damping, its slightly long periods, the nonlinearity). It is also the teacher the
distilled agent of ``agents.distill`` learns from.

The QP is condensed (docs/physics.md, "Model-predictive control"): with the wall's velocity
linear within each control interval (what the actuator makes of a command within its limits),
the model's state at the control instants is s_i = A~ s_(i-1) + b U_i, U_i the velocity at the
end of interval i, so the return over H intervals is -|f + T U|^2 with f the free response
C A~^i s_0 and T the lower block-Toeplitz matrix of the Markov parameters C A~^l b. Its
variables are the H velocities; its constraints the actuator's limits (|U_i| <= max_speed,
|U_i - U_(i-1)| <= max_accel dt, |X| <= max_stroke at every sub-step end). Clarabel solves it
in a few milliseconds to ~30 ms (H = 200).

The state estimate ("observer", from the observation only): a steady-state Kalman filter on
all the model's modes -- predicted with the model from the last estimate and the wall's
measured motion over the interval, corrected by the bins' elevations less the mean rise the
wall's displacement makes. It starts from the still tank (a disturbance that starts flat is
found within the first intervals) or, where the first observation carries the surface's
rates (``reset_rate="velocity"``: StrokeLimitedAbsorb-v1/v2, WaveAbsorb-v2/v3), from the
modes' rates those give: a regularised least-squares fit (the Gaussian prior of
``reset_prior``, the rates' noise ``rate_noise``), so the first command already answers a
mode that starts flat and rising. A least-squares fit of the first modes with rates from two
successive fits was tried first and dropped: in SPH its rates were too noisy (docs/physics.md).
"""

import numpy as np

STATE_SOURCES = ("observer", "model")
# the plans' default smoothing weight per reward (None: every other reward)
SMOOTHING = {None: 10.0, "wave_energy": 30.0}


class ModelPredictive:
    """Receding-horizon optimal control of a WaveAbsorb-type environment's wall.

    ``env``: the environment (SPH or linear backend; a piston or a flap).
    ``state``: "observer" (default; the state estimated from the observation's elevations and
    the wall's position and velocity: what any policy sees) or "model" (the linear backend's
    exact modal state: privileged, for checking the controller against the bound).
    ``horizon``: intervals looked ahead (default 100, 5 s at 50 ms; at most the rest of the
    episode; None: always to the end of the episode, the bound's own horizon -- slower).
    ``model_zeta``: the damping ratio of the model's modes (default 0, the backend's potential
    flow; SPH's fast preset damps mode 1 with ~0.008).
    ``linear_modes``: the model's modes (default 32, the linear backend's).
    ``surface_noise`` (m, default 5e-4: the SPH surface's noise floor per bin at d/10) and
    ``process_noise`` ((m, m/s) per interval on each mode's amplitude and rate, default
    (1e-4, 2e-3): the model's error against SPH): the filter's noise levels.
    ``rate_noise`` (m/s per bin, default 2e-3: about the settled SPH tank's surface rate at
    d/10, 1.6e-3 sqrt(g d) = 2.7e-3 m/s at most) and ``reset_prior`` (m, default 0.1 x
    depth: mode n's amplitude is a priori within reset_prior / n, its rate within omega_n
    times that): the first estimate's fit of the modes' rates to the reset rates (used where
    the environment observes them).
    ``smoothing`` (J/m per (m/s)^2, default 10; 30 for ``reward="wave_energy"``): weight of
    sum (U_i - U_(i-1))^2 in the plan's cost, whose energy is in J/m with E_0 = 1 J/m.
    Without it the plans are bang-bang and in SPH the loop chases the fluid's answer to the
    jerks (docs/physics.md). The wave energy counts about twice the potential energy, so the
    weight needs to be about twice as large for the same effect: on seeds 0-2 of StrokeLimitedAbsorb-v2 in
    SPH at d/10, 10 and 15 chased (mean -80.6, -62.2), 20 and 40 did not (-52.1, -52.4); 30
    sits between those two (docs/results.md, "The wave energy reward").
    The defaults were chosen on seeds 0-2 of StrokeLimitedAbsorb-v0 in SPH at d/10.

    ``estimate(obs)`` advances the filter by one interval: the policy calls it once a step.
    Called as ``policy(obs, info) -> action`` after ``policy.reset(obs, info)``. ``last_solve``
    holds the last QP's status and seconds."""

    def __init__(self, env, state="observer", horizon=100, model_zeta=0.0, linear_modes=32,
                 surface_noise=5e-4, process_noise=(1e-4, 2e-3), smoothing=None,
                 rate_noise=2e-3, reset_prior=None):
        from sph_gym.bound import linear_twin
        self.env = e = env.unwrapped
        if state not in STATE_SOURCES:
            raise ValueError(f"state must be one of {STATE_SOURCES}, got {state!r}")
        if state == "model" and getattr(e, "backend", None) != "linear":
            raise ValueError("state='model' reads the linear backend's exact modal state: it "
                             "needs backend='linear' (use state='observer' in SPH)")
        if not hasattr(e, "reward_kind"):
            raise ValueError(f"ModelPredictive controls WaveAbsorb-type environments, got "
                             f"{type(e).__name__}")
        K = int(round(e.episode_seconds / e.dt))
        if horizon is not None and not (isinstance(horizon, int) and horizon >= 1):
            raise ValueError(f"horizon must be an int >= 1 (control intervals; at most the "
                             f"episode's {K} are used) or None, got {horizon!r}")
        if not (isinstance(surface_noise, (int, float)) and surface_noise > 0):
            raise ValueError(f"surface_noise must be a number > 0 (m), got {surface_noise!r}")
        pn = tuple(process_noise)
        if len(pn) != 2 or not all(isinstance(v, (int, float)) and v > 0 for v in pn):
            raise ValueError(f"process_noise must be (m, m/s), both > 0, got {process_noise!r}")
        self.surface_noise, self.process_noise = float(surface_noise), tuple(float(v) for v in pn)
        if not (isinstance(rate_noise, (int, float)) and rate_noise > 0):
            raise ValueError(f"rate_noise must be a number > 0 (m/s), got {rate_noise!r}")
        if reset_prior is None:
            reset_prior = 0.1 * e.depth
        if not (isinstance(reset_prior, (int, float)) and reset_prior > 0):
            raise ValueError(f"reset_prior must be a number > 0 (m) or None, got {reset_prior!r}")
        self.rate_noise, self.reset_prior = float(rate_noise), float(reset_prior)
        if smoothing is None:
            smoothing = SMOOTHING.get(e.reward_kind, SMOOTHING[None])
        if not (isinstance(smoothing, (int, float)) and smoothing >= 0):
            raise ValueError(f"smoothing must be a number >= 0, got {smoothing!r}")
        self.smoothing = float(smoothing)
        if not (isinstance(model_zeta, (int, float)) and 0 <= model_zeta < 1):
            raise ValueError(f"model_zeta must be in [0, 1), got {model_zeta!r}")
        if not (isinstance(linear_modes, int) and 1 <= linear_modes <= 512):
            raise ValueError(f"linear_modes must be an int in [1, 512], "
                             f"got {linear_modes!r}")
        if state == "model":
            twin = e
            if float(e.tank.zeta.max()) != float(model_zeta) and model_zeta != 0.0:
                raise ValueError("state='model' uses the backend's own model: leave model_zeta")
        else:
            over = dict(linear_modes=linear_modes, linear_zeta=float(model_zeta))
            if e.init_kwargs.get("reward") == "modal_energy":
                over["reward"] = "surface_waves"
            twin = linear_twin(e, **over)
        self.state_source, self.horizon_cap = state, horizon
        self.K = K
        self._twin = twin
        self._build(twin)
        self.last_solve = None

    # ----------------------------------------------------------------- the condensed QP
    def _build(self, tw):
        tank, sim = tw.tank, tw.sim
        dt = tw.dt
        m = sim.substeps(dt)
        h = dt / m
        n = tank.n_modes
        ns = 2 * n + 2
        iX, iU = 2 * n, 2 * n + 1
        A, Bu, Xs = tank.interval_map(h, m)
        f = np.arange(1, m + 1) / m
        Lp, Lc = 1.0 - f, f                       # u_j = Lp_j U_(i-1) + Lc_j U_i
        At = A.copy()
        At[:, iU] += Bu @ Lp                      # U_(i-1) is the state's last component
        b = Bu @ Lc
        Xt = Xs[:, :ns].copy()
        Xt[:, iU] += Xs[:, ns:] @ Lp
        xb = Xs[:, ns:] @ Lc
        self.n, self.ns, self.m, self.dt = n, ns, m, dt
        self.iX, self.iU = iX, iU
        self.At, self.b, self.Xt, self.xb = At, b, Xt, xb
        self.Hmax = self.K if self.horizon_cap is None else min(self.horizon_cap, self.K)
        H = self.Hmax
        # powers of A~ (for the free response) and the Markov parameters A~^l b
        P = np.empty((H + 1, ns, ns))
        P[0] = np.eye(ns)
        for i in range(1, H + 1):
            P[i] = At @ P[i - 1]
        self.P = P
        self.M = np.einsum("lij,j->li", P[:H], b)           # (H, ns): A~^l b
        # stroke rows: X_(i,j) = Xt_j s_(i-1) + xb_j U_i, s_(i-1) = P_(i-1) s0 + sum M U
        self.XP = np.einsum("jk,ikl->ijl", Xt, P[:H])       # (H, m, ns): Xt_j P_(i-1)
        self.XM = np.einsum("jk,lk->lj", Xt, self.M)        # (H, m): Xt_j M_l
        # the stroke as the actuator applies it, at the still-water level (a flap's limit is an
        # angle, atan(max_stroke / d): a little under max_stroke there)
        self.xmax = sim.wall.max_offset() * sim.lever
        self.volume_per_stroke = tank.volume_per_stroke
        self._kalman_gain(tw)
        self._operators()

    def _operators(self):
        """T (H, p, H): the reward's response to the velocities. The reward operator is taken
        with E_0 = 1 J/m: a scale, which does not move the optimum."""
        from sph_gym.bound import reward_operator
        tw = self._twin
        e0, tw.e0 = tw.e0, 1.0
        C = reward_operator(tw)
        tw.e0 = e0
        H, p = self.Hmax, C.shape[0]
        Y = self.M @ C.T                                    # (H, p): C A~^l b
        CP = np.einsum("pk,ikl->ipl", C, self.P[1:])        # (H, p, ns): C A~^i, i = 1..H
        T = np.zeros((H, p, H))
        for i in range(H):                                   # row block i+1, columns l <= i+1
            T[i, :, :i + 1] = Y[i::-1].T
        self.T, self.CP = T, CP
        self._hess, self._rows = {}, {}

    def _hessian(self, H):
        if H not in self._hess:
            TH = self.T[:H, :, :H].reshape(-1, H)
            D = np.eye(H) - np.eye(H, k=-1)
            self._hess[H] = 2.0 * (TH.T @ TH + self.smoothing * (D.T @ D))
        return self._hess[H]

    def _matrices(self, H):
        """(P upper triangle, G) of the horizon-H QP as sparse matrices: they depend on H only
        (the state enters the linear term and the constraints' right-hand side)."""
        if H not in self._rows:
            import scipy.sparse as sp
            I = np.eye(H)
            D = I - np.eye(H, k=-1)
            # X rows (H m, H): sum over l = 1..i of Xt_j A~^(i-l) b U_l, plus xb_j U_(i+1)
            GX = np.zeros((H, self.m, H))
            for i in range(H):
                GX[i, :, i] = self.xb
                if i:
                    GX[i, :, :i] = self.XM[i - 1::-1].T
            GX = GX.reshape(-1, H)
            G = np.vstack([I, -I, D, -D, GX, -GX])
            self._rows[H] = (sp.csc_matrix(np.triu(self._hessian(H))), sp.csc_matrix(G))
        return self._rows[H]

    def solve(self, s0, H):
        """The optimal velocities U_1 ... U_H (m/s at the still-water level) from state s0."""
        import clarabel
        e = self.env
        TH = self.T[:H, :, :H].reshape(-1, H)
        fr = (self.CP[:H] @ s0).reshape(-1)
        q = 2.0 * (TH.T @ fr)
        q[0] -= 2.0 * self.smoothing * s0[self.iU]       # (U_1 - U_0)^2
        Pm, G = self._matrices(H)
        vmax, amax, xmax = e.max_speed, e.max_accel, self.xmax
        du0 = np.zeros(H)
        du0[0] = s0[self.iU]
        xc = (self.XP[:H] @ s0).reshape(-1)
        g = np.concatenate([np.full(H, vmax), np.full(H, vmax), amax * self.dt + du0,
                            amax * self.dt - du0, xmax - xc, xmax + xc])
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        solver = clarabel.DefaultSolver(Pm, q, G, g, [clarabel.NonnegativeConeT(G.shape[0])],
                                        settings)
        sol = solver.solve()
        self.last_solve = (str(sol.status), float(sol.solve_time))
        if "Solved" not in str(sol.status):
            return np.zeros(H)
        return np.asarray(sol.x)

    # ----------------------------------------------------------------- the state estimate
    def _kalman_gain(self, tw):
        """The steady-state Kalman gain of the modes from the bins' elevations (the wall's
        motion a known input; process noise ``process_noise`` (m per interval on a, m/s on
        a'), measurement noise ``surface_noise`` (m per bin))."""
        from scipy.linalg import solve_discrete_are
        n = self.n
        z = slice(0, 2 * n)
        Az = self.At[z, z]
        Cz = np.hstack([tw.tank.bin_matrix(tw.x_edges), np.zeros((tw.n_bins, n))])
        qa, qv = self.process_noise
        Q = np.diag(np.concatenate([np.full(n, qa * qa), np.full(n, qv * qv)]))
        R = np.eye(tw.n_bins) * self.surface_noise ** 2
        P = solve_discrete_are(Az.T, Cz.T, Q, R)
        S = Cz @ P @ Cz.T + R
        self.L = np.linalg.solve(S, Cz @ P).T          # (2n, n_bins): P C' S^-1
        self.Cz = Cz
        # the first estimate's rates from the reset rates: the posterior mean of a' under the
        # prior a'_n ~ N(0, (omega_n reset_prior / n)^2) and rates r = C a' + N(0, rate_noise^2)
        C = Cz[:, :n]
        sd = tw.tank.omega * self.reset_prior / np.arange(1, n + 1)
        S0 = (C * sd * sd) @ C.T + np.eye(tw.n_bins) * self.rate_noise ** 2
        self.L_rate = np.linalg.solve(S0, C * sd * sd).T   # (n, n_bins)
        self.reads_reset_rate = bool(getattr(self.env, "observe_rate", False)
                                     and getattr(self.env, "reset_rate", "zero") == "velocity")

    def estimate(self, obs):
        """The model's state s = (a, a', X, U) estimated from the observation: the model's
        prediction from the last estimate and the wall's ramp, corrected by the bins'
        elevations through the Kalman gain."""
        e = self.env
        nb, d = e.n_bins, e.depth
        X, U = e.wall()
        if self.state_source == "model":
            return e.tank.state_vector()
        eta = np.asarray(obs[:nb], dtype=np.float64) * d
        if self._s is None:
            s = np.zeros(self.ns)                # the still tank the episode starts from
            if self.reads_reset_rate:
                # the rates after the elevations (the wall is at rest at reset)
                from solver.theory import G      # the observation's scale (sph_gym.envs.flume)
                r = np.asarray(obs[nb:2 * nb], dtype=np.float64) * np.sqrt(G * d)
                s[self.n:2 * self.n] = self.L_rate @ r
        else:
            s = self.At @ self._s + self.b * U
        z = slice(0, 2 * self.n)
        y = eta - self.volume_per_stroke * X
        s[z] += self.L @ (y - self.Cz @ s[z])
        s[self.iX], s[self.iU] = X, U
        self._s = s
        return s.copy()

    # ----------------------------------------------------------------- policy API
    def reset(self, obs=None, info=None):
        self._s = None

    def __call__(self, obs, info):
        e = self.env
        s0 = self.estimate(obs)
        k = int(round(info["sim_time"] / e.dt))
        H = min(self.K - k, self.Hmax)
        if H <= 0:
            return np.zeros(1, dtype=np.float32)
        U = self.solve(s0, H)
        return np.array([np.clip(U[0] / e.max_speed, -1, 1)], dtype=np.float32)
