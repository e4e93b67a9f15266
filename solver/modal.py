"""Linear potential-flow model of a closed 2-D tank with a wavemaker at x = 0: its sloshing
modes driven by the wall (docs/physics.md, "The linear modal model of the tank").

The tank is 0 <= x <= L, -d <= z <= 0 (z from the still surface here), a wall at x = 0 whose
horizontal velocity is U(t) f(z) (piston f = 1; flap hinged on the floor f = 1 + z/d, U the
speed at the still-water level) and a fixed wall at x = L. Linear theory with the potential
split as phi = U psi + sum_n b_n cos(k_n x) cosh(k_n (z + d)) / cosh(k_n d), where psi carries
the wall's flux (psi_x = f at x = 0, psi = 0 on z = 0), gives for the surface
eta = a_0 + sum_n a_n cos(k_n x), k_n = n pi / L:

    a_n'' + 2 zeta_n w_n a_n' + w_n^2 a_n = c_n U'(t),     w_n^2 = g k_n tanh(k_n d),
    c_n = (2 / L) int_{-d}^0 f(z) cosh(k_n (z + d)) dz / cosh(k_n d),
    a_0 = (X / L) int_{-d}^0 f(z) dz            (the volume the wall has pushed in),

(c_n from Green's identity with cos(k_n x) cosh(k_n (z + d)); piston c_n = 2 tanh(k_n d) /
(k_n L)). The wall's velocity is piecewise linear in time (as the environments' actuator
makes it), so U' is constant over a sub-step and each mode is advanced by its exact
transition matrix: no time-step error, the same numbers the optimal-control bound uses
(``sph_gym.bound``). The energy of mode n with the wall stopped is
rho g L / 4 (a_n^2 + (a_n' - c_n U)^2 / w_n^2) per metre of span.

``LinearTank`` is the physics; ``ModalSimulation`` puts a ``Commanded`` wall on it with the
part of ``Simulation``'s interface the environments use (their ``backend="linear"``).
"""
import copy
import math

import numpy as np

from .checks import check_int, check_range
from .motion import Commanded
from .theory import G

PADDLE_SHAPES = ("piston", "flap")


def shape_integrals(paddle, k, depth):
    """(int f cosh(k (z + d)) dz / cosh(k d), int f dz) over -d <= z <= 0 for the wall shape
    f of ``paddle`` (piston f = 1, flap f = 1 + z/d), k an array of wavenumbers (1/m)."""
    k = np.asarray(k, dtype=np.float64)
    kd = k * depth
    if paddle == "piston":
        return np.tanh(kd) / k, depth
    if paddle == "flap":
        # int_0^d (s/d) cosh(k s) ds = sinh(kd)/k - (cosh(kd) - 1)/(k^2 d)
        return np.tanh(kd) / k - (1.0 - 1.0 / np.cosh(kd)) / (k * k * depth), 0.5 * depth
    raise ValueError(f"paddle must be one of {PADDLE_SHAPES} for the modal model, got {paddle!r}")


class LinearTank:
    """The modal model: ``n_modes`` sloshing modes of a tank ``length`` x ``depth`` (m) driven
    by a ``paddle`` ("piston" or "flap") at x = 0.

    ``zeta``: damping ratio of every mode (a number or one per mode; default 0, potential
    flow). Real water's laminar layers give ~5e-4 (``theory.sloshing_damping_ratio``); the
    fast SPH preset ~0.008. State: ``a`` (m), ``adot`` (m/s) per mode, the wall position
    ``X`` (m, at the still-water level) and velocity ``U`` (m/s)."""

    def __init__(self, length, depth, paddle="piston", n_modes=64, zeta=0.0, g=G, rho=1000.0):
        check_range("length", length, 0, lo_open=True)
        check_range("depth", depth, 0, lo_open=True)
        check_int("n_modes", n_modes, 1, 4096)
        check_range("g", g, 0, lo_open=True)
        check_range("rho", rho, 0, lo_open=True)
        z = np.broadcast_to(np.asarray(zeta, dtype=np.float64), (n_modes,)).copy()
        if not (np.all(np.isfinite(z)) and np.all(z >= 0) and np.all(z < 1)):
            raise ValueError(f"zeta must be in [0, 1) (a number or {n_modes} of them), got {zeta!r}")
        self.length, self.depth, self.paddle, self.g, self.rho = (
            float(length), float(depth), paddle, float(g), float(rho))
        self.n_modes = int(n_modes)
        self.k = np.arange(1, n_modes + 1) * math.pi / self.length
        self.omega = np.sqrt(self.g * self.k * np.tanh(self.k * self.depth))
        self.zeta = z
        ic, vol = shape_integrals(paddle, self.k, self.depth)
        self.c = 2.0 / self.length * ic
        self.volume_per_stroke = vol / self.length      # a_0 = X * this
        self.reset()

    # ----------------------------------------------------------------- state
    def reset(self):
        self.a = np.zeros(self.n_modes)
        self.adot = np.zeros(self.n_modes)
        self.X = 0.0
        self.U = 0.0

    def state(self):
        return {"a": self.a.copy(), "adot": self.adot.copy(), "X": self.X, "U": self.U}

    def set_state(self, s):
        self.a, self.adot = np.array(s["a"], dtype=np.float64), np.array(s["adot"], dtype=np.float64)
        self.X, self.U = float(s["X"]), float(s["U"])

    # ----------------------------------------------------------------- time stepping
    def transition(self, h):
        """Exact propagator of every mode over h seconds: (Phi (n, 2, 2), Gam (n, 2)) with
        (a, a')(h) = Phi @ (a, a')(0) + Gam * U' for a constant wall acceleration U'."""
        w, z = self.omega, self.zeta
        wd = w * np.sqrt(1.0 - z * z)
        e = np.exp(-z * w * h)
        cs, sn = np.cos(wd * h), np.sin(wd * h)
        phi = np.empty((self.n_modes, 2, 2))
        phi[:, 0, 0] = e * (cs + z * w / wd * sn)
        phi[:, 0, 1] = e * sn / wd
        phi[:, 1, 0] = -e * w * w / wd * sn
        phi[:, 1, 1] = e * (cs - z * w / wd * sn)
        # the particular solution a_p = c U' / w^2 is constant: (I - Phi) (a_p, 0)
        ap = self.c / (w * w)
        gam = np.stack([(1.0 - phi[:, 0, 0]) * ap, -phi[:, 1, 0] * ap], axis=1)
        return phi, gam

    def step(self, h, U_end, tr=None):
        """Advance h seconds with the wall's velocity going linearly from U to ``U_end``
        (``tr``: a cached ``transition(h)``)."""
        phi, gam = self.transition(h) if tr is None else tr
        slope = (U_end - self.U) / h
        a, ad = self.a, self.adot
        self.a = phi[:, 0, 0] * a + phi[:, 0, 1] * ad + gam[:, 0] * slope
        self.adot = phi[:, 1, 0] * a + phi[:, 1, 1] * ad + gam[:, 1] * slope
        self.X += 0.5 * (self.U + U_end) * h
        self.U = float(U_end)

    def interval_map(self, h, m):
        """The exact linear map of ``m`` sub-steps of h seconds, the wall's velocity linear
        within each, reaching u_1 ... u_m at their ends. State s = (a (n), a' (n), X, U).

        Returns (A (ns, ns), Bu (ns, m), Xs (m, ns + m)): s_m = A s_0 + Bu u, and the wall
        position at each sub-step's end, X_j = Xs[j - 1] @ (s_0, u)."""
        n = self.n_modes
        ns = 2 * n + 2
        cols = ns + m
        phi, gam = self.transition(h)
        E = np.eye(cols)
        a, ad, X, U = E[:n], E[n:2 * n], E[2 * n], E[2 * n + 1]
        Xs = np.empty((m, cols))
        for j in range(m):
            u = E[ns + j]
            slope = (u - U) / h
            a, ad = (phi[:, 0, 0, None] * a + phi[:, 0, 1, None] * ad + gam[:, 0, None] * slope,
                     phi[:, 1, 0, None] * a + phi[:, 1, 1, None] * ad + gam[:, 1, None] * slope)
            X = X + 0.5 * (U + u) * h
            U = u
            Xs[j] = X
        S = np.vstack([a, ad, X[None], U[None]])
        return S[:, :ns], S[:, ns:], Xs

    def state_vector(self):
        """s = (a, a', X, U), the state ``interval_map`` acts on."""
        return np.concatenate([self.a, self.adot, [self.X, self.U]])

    # ----------------------------------------------------------------- disturbances
    def standing_mode(self, n, amplitude):
        """Add mode n with eta = amplitude cos(k_n x) sin(w_n t): flat surface, rising."""
        self.adot[n - 1] += amplitude * self.omega[n - 1]

    # ----------------------------------------------------------------- outputs
    def elevation(self, x):
        """eta (m) at x (a number or an array)."""
        x = np.asarray(x, dtype=np.float64)
        return self.volume_per_stroke * self.X + np.cos(np.multiply.outer(x, self.k)) @ self.a

    def bin_matrix(self, x_edges):
        """(n_bins, n_modes): the mean of cos(k_n x) over each bin of ``x_edges``."""
        e = np.asarray(x_edges, dtype=np.float64)
        s = np.sin(np.multiply.outer(e, self.k))
        return (s[1:] - s[:-1]) / (np.diff(e)[:, None] * self.k[None, :])

    def bin_elevations(self, x_edges, B=None):
        """Mean eta (m) over each bin of ``x_edges`` (``B``: a cached ``bin_matrix``)."""
        B = self.bin_matrix(x_edges) if B is None else B
        return self.volume_per_stroke * self.X + B @ self.a

    def mode_energy(self):
        """Energy (J per m of span) of each mode, with the wall's own flow taken out:
        rho g L / 4 (a_n^2 + (a_n' - c_n U)^2 / w_n^2)."""
        v = self.adot - self.c * self.U
        return 0.25 * self.rho * self.g * self.length * (self.a ** 2 + (v / self.omega) ** 2)

    def wave_energy(self):
        """Total wave energy (J per m of span) above the still tank, sum of ``mode_energy``."""
        return float(np.sum(self.mode_energy()))


class SurfaceWaveEnergy:
    """The wave energy above the still tank (J per m of span) read from a surface measured in
    ``n_bins`` equal bins: each bin's elevation eta_j and rate eta_j' (m, m/s), and the wall's
    velocity U (m/s at the still-water level), the same linear theory as ``LinearTank``'s
    ``mode_energy`` (docs/physics.md, "The wave energy from the surface").

    The bins' cosine transform (DCT-II at their centres) gives each mode's measured amplitude
    and rate, A_n = (2 / N) sum_j eta_j cos(k_n x_j) and A_n' from eta_j' alike, n = 1..N-1;
    then

        E = rho g L w / 4 sum_n (A_n^2 + (A_n' - t_n c_n U)^2 / w_n^2),

    w_n and c_n those of ``LinearTank``, t_n the bins' transfer of mode n (``transfer``: the
    measured amplitude of cos(k_n x) over its true one; the SPH hat of half-width b reads a
    mode at sinc^2(k_n b / 2), a bin mean of width w at sinc(k_n w / 2)), so the wall's own flow
    is taken out as the bins see it. Its potential part equals the bins' potential energy about
    their mean (the transform is orthogonal), so the kinetic part is what this adds; the mean
    level (the volume the wall has pushed in) is not a wave. The total is the wave energy of
    the modes the bins resolve, each as the bins read it."""

    def __init__(self, length, depth, paddle, n_bins, transfer, g=G, rho=1000.0, width=1.0):
        check_range("length", length, 0, lo_open=True)
        check_range("depth", depth, 0, lo_open=True)
        check_int("n_bins", n_bins, 2, 4096)
        check_range("width", width, 0, lo_open=True)
        n = np.arange(1, n_bins)
        j = np.arange(n_bins)
        self.n_bins = int(n_bins)
        self.k = n * math.pi / length
        self.omega = np.sqrt(g * self.k * np.tanh(self.k * depth))
        ic, _ = shape_integrals(paddle, self.k, depth)
        t = np.broadcast_to(np.asarray(transfer, dtype=np.float64), self.k.shape)
        if not (np.all(np.isfinite(t)) and np.all(np.abs(t) <= 1.0 + 1e-12)):
            raise ValueError(f"transfer must be finite and within [-1, 1], got {transfer!r}")
        self.wall_rate = t * 2.0 / length * ic          # t_n c_n
        self.dct = 2.0 / n_bins * np.cos(np.outer(n, j + 0.5) * math.pi / n_bins)
        self.scale = 0.25 * rho * g * length * width

    def modes(self, eta, rate, U):
        """(A_n, (A_n' - t_n c_n U) / w_n): each resolved mode's two energy coordinates (m)."""
        a = self.dct @ np.asarray(eta, dtype=np.float64)
        v = (self.dct @ np.asarray(rate, dtype=np.float64) - self.wall_rate * float(U)) / self.omega
        return a, v

    def __call__(self, eta, rate, U):
        """(potential, kinetic) wave energy (J per m of span, times ``width``)."""
        a, v = self.modes(eta, rate, U)
        return self.scale * float(a @ a), self.scale * float(v @ v)


class ModalSimulation:
    """A ``LinearTank`` behind the part of ``solver.Simulation``'s interface that the flume
    environments use (time, ``advance``, ``command_wall``, ``wall_state``, ``surface_heights``,
    ``probe``, ``snapshot``/``restore``): their ``backend="linear"``.

    ``wall``: the ``Commanded`` motion of the paddle (in its own units: m for a piston, rad
    for a flap; it is copied), ``lever`` its metres at the still-water level per unit.
    ``max_substep`` (s): the wall's actuator and the modes are advanced in equal sub-steps of
    at most this (the modes exactly; the sub-step only sets where the actuator's limits act).
    The far wall is fixed: a far paddle (``far_paddle``) is not modelled and is refused.
    ``scene``: the SPH scene it stands for, if any (its geometry, for drawing only)."""

    def __init__(self, tank, wall, lever=1.0, max_substep=0.005, scene=None):
        if not isinstance(tank, LinearTank):
            raise ValueError(f"tank must be a LinearTank, got {type(tank).__name__}")
        if not isinstance(wall, Commanded):
            raise ValueError(f"wall must be a solver.motion.Commanded motion, got {type(wall).__name__}")
        check_range("lever", lever, 0, lo_open=True)
        check_range("max_substep", max_substep, 1e-5, 0.1)
        self.tank, self.lever, self.max_substep = tank, float(lever), float(max_substep)
        self.scene = scene
        self.wall = copy.deepcopy(wall)
        self.wall.reset(0.0)
        self.time = 0.0
        self.n_steps = 0
        self.first_call_seconds = 0.0   # nothing to compile
        self._tr = {}
        self._B = {}

    def substeps(self, duration):
        """Sub-steps ``advance(duration)`` takes."""
        return max(1, int(math.ceil(duration / self.max_substep - 1e-9)))

    def _transition(self, h):
        key = round(h, 15)
        if key not in self._tr:
            self._tr[key] = self.tank.transition(h)
        return self._tr[key]

    def advance(self, duration):
        if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration >= 0):
            raise ValueError(f"duration must be a finite number >= 0 s, got {duration!r}")
        if duration == 0:
            return 0
        m = self.substeps(duration)
        h = duration / m
        tr = self._transition(h)
        t0 = self.time
        for j in range(1, m + 1):
            _, v, _ = self.wall.advance_to(t0 + j * h)
            self.tank.step(h, v * self.lever, tr)
        self.time = t0 + duration
        self.n_steps += m
        return m

    def play(self, h, velocities):
        """Advance the wall along given velocities (m/s at the still-water level) at the ends
        of sub-steps of h seconds, bypassing the actuator (an optimal-control solution's
        motion, exactly): the modes and the wall's reported state follow it."""
        tr = self._transition(h)
        for v in velocities:
            self.tank.step(h, float(v), tr)
        self.time += h * len(velocities)
        self.n_steps += len(velocities)
        self.wall.set_state(dict(self.wall.state(), _x=self.tank.X / self.lever,
                                 _v=self.tank.U / self.lever, _a=0.0, _t=self.time))

    def command_wall(self, u, duration, plane=None):
        self.wall.command(u, duration)

    def plane_index(self, name):
        if name != "paddle":
            raise ValueError(f"the linear backend has one moving wall, 'paddle'; got {name!r}")
        return 0

    def wall_state(self, plane=0):
        return self.wall.current()

    def _bins(self, x_edges):
        """The tank's ``bin_matrix`` of ``x_edges``, cached (the envs ask every step)."""
        key = tuple(np.round(np.asarray(x_edges, dtype=np.float64), 12))
        if key not in self._B:
            self._B[key] = self.tank.bin_matrix(x_edges)
        return self._B[key]

    def surface_heights(self, x_edges):
        return self.tank.depth + self.tank.bin_elevations(x_edges, self._bins(x_edges))

    def surface_rates(self, x_edges, eps=1e-6):
        """d/dt of ``surface_heights`` (m/s) now: the wall's displaced volume's rate and each
        mode's, averaged over the bins. (The heights are linear in the state, so the central
        difference with the state drifted +-eps s at its rate, what the SPH backend computes,
        is this rate for any eps.)"""
        if not eps > 0:
            raise ValueError(f"eps must be > 0 s, got {eps!r}")
        return self.tank.volume_per_stroke * self.tank.U + self._bins(x_edges) @ self.tank.adot

    def probe(self, x, half_width=None):
        return self.tank.depth + float(self.tank.elevation(float(x)))

    def density_error(self):
        return 0.0      # incompressible

    def snapshot(self):
        return {"tank": self.tank.state(), "wall": copy.deepcopy(self.wall.state()),
                "time": self.time, "n_steps": self.n_steps}

    def restore(self, snap):
        self.tank.set_state(snap["tank"])
        self.wall.set_state(copy.deepcopy(snap["wall"]))
        self.time, self.n_steps = snap["time"], snap["n_steps"]
