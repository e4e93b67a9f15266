"""Implicit incompressible SPH (IISPH, Ihmsen et al. 2014): the large-time-step scheme.

Why this scheme: the weakly compressible step is bounded by the sound speed,
``dt <= C h / (c0 + v)``, and c0 cannot fall much below 5 sqrt(g d) without a few per cent of
hydrostatic compression. An incompressible scheme solves for the pressure that keeps the
density at rho0 instead, so its step is bounded by the flow (``C h / v``) and the body forces
(``C sqrt(h / |a|)``, |a| at least g), not by c0. Of the pressure solvers, IISPH needs only the
operators this solver already has -- the continuity sum, the pressure gradient and their wall
terms from the same half-space tables -- and is matrix-free and fully parallel.

Equations (i/j: the particle and its neighbour; grad_i W_ij = -F(r) r_ij; docs/physics.md,
"The IISPH scheme"):

* non-pressure forces ``a*_i``: gravity, Monaghan's artificial viscosity with a velocity scale
  ``c_visc = visc_speed_factor v_ref`` in place of a sound speed (alpha c_visc as WCSPH's
  alpha c0 gives the same dissipation), the laminar term (``physics.nu``), the walls'
  viscosity and their hydrostatic continuation; ``v*_i = v_i + dt a*_i``
* pressure    ``a^p_i = -sum_j m (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij + p_i c_i``, where
  ``c_i`` is the walls' mirror term per unit pressure (``(2 / rho_i) Lam n`` and the corner
  corrections of ``solver.walls``)
* density     advanced by the continuity sum of the new velocity,
  ``rho_i <- rho_i + dt D_i(v*_i + dt a^p_i)``, D the pairs' ``sum_j m v_ij . grad_i W_ij``
  and the walls' energy-consistent ``-2 rho_i Lam (v_i - v_w).n`` (``= d0_i - rho_i^2 c_i.v_i``)
* the pressure solve: p >= 0 with ``rho_i + dt D_i(...) - rho0 + (beta - 1)(rho_i - rho0) = 0``
  where p > 0 and <= 0 where p = 0 (a complementarity problem; ``beta`` the
  ``density_relaxation``). Because the walls are energy-consistent, the operator
  ``p -> -dt^2 D(a^p(p))`` is symmetric positive in the weights 1/rho_i^2 (``sum_i m
  a^p(p).a^p(q)`` written twice), so the default ``solver="cg"`` is a conjugate-gradient
  solve on the particles that are compressed or under pressure (Jacobi-preconditioned,
  warm-started from the last step's p, then floored at 0; after ``cg_rounds`` active-set
  rounds the solve goes on with Jacobi sweeps, because the rounds can cycle); ``solver=
  "jacobi"`` is Ihmsen et al.'s relaxed Jacobi, ``p_i <- max(0, p_i + omega e_i / A_ii)``,
  with their diagonal and the walls' part,
  ``A_ii = dt^2 / rho_i^2 (|sum_j m grad_i W_ij - rho_i^2 c_i|^2 + sum_j m^2 |grad_i W_ij|^2)``.
  Both stop when the mean complementarity residual is below ``tolerance`` rho0. (Jacobi's low
  modes converge at ~2 % a sweep in a 10-particle-deep tank: at a 1e-3 stop the hydrostatic
  pressure lagged by a third, and a still tank sloshed.)
* a particle the solve leaves without pressure and thinned more than ``splash_deficit`` below
  rho0 returns to rho0 (a splash forgets its expansion);
* time integration: symplectic Euler, ``v_n+1 = v* + dt a^p``, ``x_n+1 = x_n + dt v_n+1``,
  then the collision safety net with the walls at t_n+1.

Tried and dropped: summation density (the positions as the density's anchor): its
derivative at a wall is half the mirror's continuity term, so either the pressure's wall term
is half what balances hydrostatics or the prediction is inconsistent; a still tank did not
settle (0.3 m/s after 1.5 s).

The time step is the smallest of the flow's limit ``cfl h / v_max``, the body-force limit
``body_force sqrt(h / max(|a|_max, g))`` and the viscous limit: ~8x WCSPH's acoustic step at
the fast preset's c0 = 5 sqrt(g d) (docs/results.md, "IISPH behind the seam").
"""
import math
import warnings
from collections import namedtuple
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from ..checks import check_choice, check_int, check_range
from ..eos import TENSION_DEFICIT
from ..kernels import kernel_f, kernel_lap
from ..neighbors import colour_slabs, slab_range
from ..walls import VISC_EPS, collide_one, plane_terms
from .base import (S_ABSORBED, S_AMAX, S_BAD, S_IMPULSE_WORK, S_NHIT, S_VMAX, S_WALL_POWER,
                   BODY_FORCE_FACTOR, CompiledCall, SchemeSettings, TimeStep, smallest_limit,
                   viscous_limit)
from .wcsph import FASTMATH, WALL_ALPHA_MIN

# the arrays the passes read and write, in storage order; cg holds the conjugate-gradient
# vectors (rows CG_*), a_d the pressure acceleration of its search direction, gv the pairs'
# m F r_ij in neighbour-list layout (n, list capacity, dim)
Fluid = namedtuple("Fluid", "x v rho p vs a_np a_p cw d0 diag g_sum f_sum ir2 rho_pred "
                            "p_next rho_new pw0 pwc u a_d cg gv")
CG_DELTA, CG_RES, CG_Z, CG_DIR, CG_KD, CG_MASK, N_CG = 0, 1, 2, 3, 4, 5, 6
# the scheme's constants as the passes read them (SI units)
Params = namedtuple("Params", "h mass rho0 g av nu visc_w c_r s_min omega beta rho_splash "
                               "cg_rounds")
SOLVERS = ("cg", "jacobi")
# Jacobi's relaxation by dimension: it converges for omega < 2 / lambda_max(D^-1 K), and
# lambda_max is ~3.3 in 2-D (omega < 0.61) but ~4.9 in 3-D (omega < 0.41: at 0.5 a 3-D still
# tank diverged at t = 0.28 s)
OMEGA_DEFAULT = {2: 0.5, 3: 0.3}


@dataclass(frozen=True)
class IISPH(SchemeSettings):
    """Implicit incompressible SPH settings (the fields of ``SchemeSettings`` and these).

    Parameters
    ----------
    alpha : float
        Monaghan artificial viscosity (0-2) with the velocity scale ``c_visc``.
    visc_speed_factor : float
        c_visc over the scene's ``v_ref`` (1-200): the artificial viscosity's speed scale
        (WCSPH uses its sound speed there; 5 matches the fast preset's c0 = 5 v_ref).
    solver : str
        "cg" (conjugate gradient, default) or "jacobi" (Ihmsen et al.'s relaxed Jacobi).
    tolerance : float
        The solve stops when the mean complementarity residual is below this fraction of rho0
        (1e-6 to 0.05; default 1e-4).
    min_iterations, max_iterations : int
        Iterations per step, at least / at most (1-1000). A step that reaches
        ``max_iterations`` above the tolerance warns once and is counted in
        ``unconverged_steps``.
    omega : float or None
        Jacobi relaxation (0-1; Ihmsen et al.: 0.5); None: 0.5 in 2-D, 0.3 in 3-D, where 0.5
        diverges. Used by "jacobi" and by "cg" after its rounds.
    cg_rounds : int
        "cg": active-set rounds of conjugate gradients before the solve goes on with Jacobi
        sweeps (1-100; default 3).
    density_relaxation : float
        beta, the fraction of the density error rho - rho0 a step removes (0-1): 1 is IISPH's
        density-invariant solve; smaller values mix in the divergence-free one (the
        stabilised ISPH of Asai et al. 2012).
    body_force : float
        C of the body-force limit dt <= C sqrt(h / max(|a|_max, g)) (0.05-1; WCSPH's is 0.25).
    splash_deficit : float
        A particle the solve leaves without pressure whose density has fallen more than this
        fraction below rho0 (a splash, a spreading front) forgets its expansion -- its density
        is rho0 again, so it resists as soon as it is compressed (0-1; default 0.02, the
        deficit of WCSPH's tension floor). Without it (1) the continuity density of a dam
        break's spray falls without bound (30 % of the particles more than 5 % below rho0);
        resetting every pressureless particle (0) cost a piston wave 6.9 % of its height per
        wavelength instead of 4.3 %.
    cfl : float
        Courant number of the flow's limit dt <= cfl h / v_max (the shared field; 0.4).
    """
    alpha: float = 0.02
    visc_speed_factor: float = 10.0
    solver: str = "cg"
    tolerance: float = 1e-4
    min_iterations: int = 1
    max_iterations: int = 200
    omega: float = None
    cg_rounds: int = 3
    density_relaxation: float = 1.0
    body_force: float = BODY_FORCE_FACTOR
    splash_deficit: float = TENSION_DEFICIT

    name = "iisph"

    def validate(self):
        super().validate()
        check_range("alpha", self.alpha, 0, 2)
        check_range("visc_speed_factor", self.visc_speed_factor, 1, 200)
        check_choice("solver", self.solver, SOLVERS)
        check_range("tolerance", self.tolerance, 1e-6, 0.05)
        check_int("min_iterations", self.min_iterations, 1, 1000)
        check_int("max_iterations", self.max_iterations, 1, 1000)
        if self.max_iterations < self.min_iterations:
            raise ValueError(f"max_iterations must be >= min_iterations={self.min_iterations}, "
                             f"got {self.max_iterations}")
        if self.omega is not None:
            check_range("omega", self.omega, 0, 1, lo_open=True)
        check_int("cg_rounds", self.cg_rounds, 1, 100)
        check_range("density_relaxation", self.density_relaxation, 0, 1)
        check_range("body_force", self.body_force, 0.05, 1)
        check_range("splash_deficit", self.splash_deficit, 0, 1)

    def create(self, sim):
        return IISPHStep(self, sim)


class IISPHStep(TimeStep):
    """The IISPH time step of one simulation (see the module docstring).

    Attributes
    ----------
    iterations : int
        Solver iterations of the last step (``iterations_total`` over the run).
    residual : float
        The last step's mean complementarity residual over rho0 when its solve stopped.
    unconverged_steps : int
        Steps whose solve stopped at ``max_iterations`` above the tolerance.
    """
    carried = ()        # every scheme array is rebuilt each step from x, v, rho and p
    saved = ()

    def __init__(self, settings, sim):
        super().__init__(settings, sim)
        sc = sim.scene
        ph = sc.physics
        n, dim = sim.n, sim.dim
        c_visc = settings.visc_speed_factor * sc.v_ref
        self.params = Params(sc.h, sim.mass, ph.rho0, ph.g,
                             2.0 * settings.alpha * c_visc * sc.h, ph.nu,
                             max(settings.alpha, WALL_ALPHA_MIN) * c_visc * sc.h * sc.h * 2.0,
                             settings.c_R, sim.s_min,
                             settings.omega if settings.omega is not None
                             else OMEGA_DEFAULT[dim],
                             settings.density_relaxation,
                             (1.0 - settings.splash_deficit) * ph.rho0, settings.cg_rounds)
        sa = sim.scheme_arrays()
        z = lambda *s: np.zeros(s)   # noqa: E731
        self._fluid = Fluid(sa.x, sa.v, sa.rho, sa.p, z(n, dim), z(n, dim), z(n, dim), z(n, dim),
                            z(n), z(n), z(n, dim), z(n), z(n), z(n), z(n), z(n), z(n), z(n),
                            z(n, dim), z(n, dim), z(N_CG, n),
                            z(n, 1, dim))   # gv: sized to the lists at the first step
        self._x_ref = sa.x_ref
        self._sa = sa
        self.iterations = 0
        self.iterations_total = 0
        self.residual = 0.0
        self.unconverged_steps = 0
        self._warned = False
        self.speed_limit = 20.0 * sc.v_ref
        self.speed_limit_reason = (f"exceeds 20 v_ref = {self.speed_limit:.3g} m/s (the "
                                   f"pressure solve broke down)")
        self._prepare = CompiledCall(prepare_pass)
        self._solve = CompiledCall(cg_solve if settings.solver == "cg" else jacobi_solve)
        self._advance = CompiledCall(advance_pass)

    def initial_density(self, p_hydrostatic):
        # the lattice is not compressed; its hydrostatic pressure is the solve's first guess
        self._sa.p[:] = p_hydrostatic
        return np.full(len(p_hydrostatic), self.params.rho0)

    def evaluate(self):
        fl = self._fluid
        self.stats[S_VMAX] = np.sqrt((fl.v ** 2).sum(axis=1)).max()
        self.stats[S_AMAX] = self.params.g

    def stable_dt(self):
        s = self.sim
        st = self.settings
        h = self.params.h
        vmax = max(self.stats[S_VMAX], s.wall_speed)
        amax = max(self.stats[S_AMAX], self.params.g)
        return smallest_limit({"cfl": st.cfl * h / vmax if vmax > 0 else math.inf,
                               "body_force": st.body_force * math.sqrt(h / amax),
                               "viscous": viscous_limit(h, self.params.nu)})

    def step(self, dt):
        s = self.sim
        fl = self._fluid
        if fl.gv.shape[:2] != s.neighbours.nbr.shape:     # the lists grew
            fl = self._fluid = fl._replace(gv=np.zeros(s.neighbours.nbr.shape + (s.dim,)))
        st = self.settings
        self._prepare(fl, s.neighbours, s.kernel, s.walls, self.params, dt, s.dim)
        it, err = self._solve(fl, s.neighbours, s.kernel, self.params, dt, s.dim, st.tolerance,
                              st.min_iterations, st.max_iterations)
        self.iterations = it
        self.iterations_total += it
        self.residual = err
        if err > st.tolerance:
            self.unconverged_steps += 1
            if not self._warned:
                self._warned = True
                warnings.warn(f"IISPH: the pressure solve stopped at max_iterations="
                              f"{st.max_iterations} with a mean residual of {err:.3g} rho0 "
                              f"(tolerance {st.tolerance:g}) at t={s.time + dt:.6g} s, step "
                              f"{s.n_steps + 1}; raise max_iterations or lower dt (cfl, "
                              f"body_force). Counted in scheme.unconverged_steps; warned once.",
                              RuntimeWarning, stacklevel=3)
        disp = self._advance(fl, self._x_ref, s.walls.planes, s.domain, self.params, dt, s.dim,
                             self.stats)
        if s.lists_stale(disp):
            s.rebuild_neighbours()

    def snapshot(self):
        out = super().snapshot()
        out["scheme_counters"] = np.array([self.iterations_total, self.unconverged_steps], float)
        return out

    def restore(self, snap):
        super().restore(snap)
        c = snap["scheme_counters"]
        self.iterations_total, self.unconverged_steps = int(c[0]), int(c[1])

    def snapshot_keys(self):
        return super().snapshot_keys() + ("scheme_counters",)


# ------------------------------------------------------------------------ the passes
@njit(cache=True, parallel=True, fastmath=FASTMATH)
def prepare_pass(fl, nb, kern, walls, prm, dt, dim):
    """The non-pressure accelerations a* and v* = v + dt a*, and what the pressure solve
    needs of each particle: the walls' pressure term per unit pressure c_i (cw), the walls'
    continuity at zero velocity d0, the Jacobi diagonal A_ii, 1/rho^2 and the walls' power
    per unit mass at zero pressure (pw0) and per unit pressure (pwc)."""
    x = fl.x
    v = fl.v
    rho = fl.rho
    a_np = fl.a_np
    g_sum = fl.g_sum
    f_sum = fl.f_sum
    cw = fl.cw
    d0 = fl.d0
    pw0 = fl.pw0
    pwc = fl.pwc
    gv = fl.gv
    nbr = nb.nbr
    nnbr = nb.nnbr
    slab = nb.slab
    kind = kern.kind
    kc = kern.c
    H = kern.H
    H2 = H * H
    hs = prm.h
    eps = VISC_EPS * hs * hs
    m = prm.mass
    av = prm.av
    nu = prm.nu
    g = prm.g
    visc_w = prm.visc_w
    zi = dim - 1
    for i in prange(x.shape[0]):
        f_sum[i] = 0.0
        for d in range(dim):
            a_np[i, d] = 0.0
            g_sum[i, d] = 0.0
    for colour in range(2):
        for k in prange(colour_slabs(slab, colour)):
            lo, hi = slab_range(slab, colour, k)
            for i in range(lo, hi):
                ax = 0.0
                ay = 0.0
                az = 0.0
                gx = 0.0
                gy = 0.0
                gz = 0.0
                fs = 0.0
                rhoi = rho[i]
                xi0 = x[i, 0]
                xi1 = x[i, 1]
                xi2 = x[i, 2] if dim == 3 else 0.0
                vi0 = v[i, 0]
                vi1 = v[i, 1]
                vi2 = v[i, 2] if dim == 3 else 0.0
                for jj in range(nnbr[i]):
                    j = nbr[i, jj]
                    r0 = xi0 - x[j, 0]
                    r1 = xi1 - x[j, 1]
                    r2 = (xi2 - x[j, 2]) if dim == 3 else 0.0
                    rr = r0 * r0 + r1 * r1 + r2 * r2
                    if rr >= H2:
                        for d in range(dim):
                            gv[i, jj, d] = 0.0
                        continue
                    r = math.sqrt(rr)
                    f = kernel_f(kind, r, H, kc)
                    mf = m * f
                    # the pair's m F r_ij, which every iteration of the solve reads
                    gv[i, jj, 0] = mf * r0
                    gv[i, jj, 1] = mf * r1
                    if dim == 3:
                        gv[i, jj, 2] = mf * r2
                    # sum_j m grad_i W_ij = -m F r_ij (and +m F r_ij for j)
                    gx -= mf * r0
                    gy -= mf * r1
                    gz -= mf * r2
                    g_sum[j, 0] += mf * r0
                    g_sum[j, 1] += mf * r1
                    if dim == 3:
                        g_sum[j, 2] += mf * r2
                    q = mf * mf * rr
                    fs += q
                    f_sum[j] += q
                    v0 = vi0 - v[j, 0]
                    v1 = vi1 - v[j, 1]
                    v2 = (vi2 - v[j, 2]) if dim == 3 else 0.0
                    vr = v0 * r0 + v1 * r1 + v2 * r2
                    sc = -mf * av * min(vr, 0.0) / ((rr + eps) * (rhoi + rho[j]))
                    ax += sc * r0
                    ay += sc * r1
                    az += sc * r2
                    bx = -sc * r0
                    by = -sc * r1
                    bz = -sc * r2
                    if nu > 0.0:
                        lw = nu * m * kernel_lap(kind, r, H, kc)
                        li = lw / rho[j]
                        lj = lw / rhoi
                        ax -= li * v0
                        ay -= li * v1
                        az -= li * v2
                        bx += lj * v0
                        by += lj * v1
                        bz += lj * v2
                    a_np[j, 0] += bx
                    a_np[j, 1] += by
                    if dim == 3:
                        a_np[j, 2] += bz
                # the walls at zero pressure (hydrostatic continuation, viscosity, continuity
                # at v_i) and at unit pressure: the difference is the term per unit pressure
                dra, wxa, wya, wza, pwa, _ = plane_terms(walls, kern, x[i], vi0, vi1, vi2, rhoi,
                                                         0.0, 0.0, g, visc_w, dim)
                _, wxb, wyb, wzb, pwb, _ = plane_terms(walls, kern, x[i], vi0, vi1, vi2, rhoi,
                                                       1.0 / (rhoi * rhoi), 1.0, g, visc_w, dim)
                c0_ = wxb - wxa
                c1_ = wyb - wya
                c2_ = wzb - wza
                cw[i, 0] = c0_
                cw[i, 1] = c1_
                if dim == 3:
                    cw[i, 2] = c2_
                # the walls' continuity is d0 - rho^2 c.v (the same mirror as the pressure's)
                d0[i] = dra + rhoi * rhoi * (c0_ * vi0 + c1_ * vi1 + c2_ * vi2)
                pw0[i] = pwa
                pwc[i] = pwb - pwa
                a_np[i, 0] += ax + wxa
                a_np[i, 1] += ay + wya
                if dim == 3:
                    a_np[i, 2] += az + wza
                a_np[i, zi] -= g
                g_sum[i, 0] += gx
                g_sum[i, 1] += gy
                if dim == 3:
                    g_sum[i, 2] += gz
                f_sum[i] += fs
    vs = fl.vs
    diag = fl.diag
    ir2 = fl.ir2
    dt2 = dt * dt
    for i in prange(x.shape[0]):
        rhoi = rho[i]
        r2 = rhoi * rhoi
        b2 = 0.0
        for d in range(dim):
            vs[i, d] = v[i, d] + dt * a_np[i, d]
            b = g_sum[i, d] - r2 * cw[i, d]      # d(v'_i)/dp_i = -dt b / rho_i^2
            b2 += b * b
        diag[i] = dt2 / r2 * (b2 + f_sum[i])
        ir2[i] = 1.0 / r2


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def gradient_pass(q, ir2, cw, gv, out, nb, dim):
    """The pressure acceleration of the pressure field q added to out (zeroed by the caller):
    sum_j m (q_i/rho_i^2 + q_j/rho_j^2) F r_ij + q_i c_i, with the pairs' m F r_ij (gv) from
    the preparation pass."""
    nbr = nb.nbr
    nnbr = nb.nnbr
    slab = nb.slab
    for colour in range(2):
        for k in prange(colour_slabs(slab, colour)):
            lo, hi = slab_range(slab, colour, k)
            for i in range(lo, hi):
                ax = 0.0
                ay = 0.0
                az = 0.0
                qi_r2 = q[i] * ir2[i]
                for jj in range(nnbr[i]):
                    j = nbr[i, jj]
                    c = qi_r2 + q[j] * ir2[j]
                    b0 = c * gv[i, jj, 0]
                    b1 = c * gv[i, jj, 1]
                    ax += b0
                    ay += b1
                    out[j, 0] -= b0
                    out[j, 1] -= b1
                    if dim == 3:
                        b2 = c * gv[i, jj, 2]
                        az += b2
                        out[j, 2] -= b2
                qi = q[i]
                out[i, 0] += ax + qi * cw[i, 0]
                out[i, 1] += ay + qi * cw[i, 1]
                if dim == 3:
                    out[i, 2] += az + qi * cw[i, 2]


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def divergence_pass(u, gv, out, nb, dim):
    """The pairs' continuity sum of the velocity field u, sum_j m (u_i - u_j) . grad_i W_ij
    = -sum_j (u_i - u_j) . m F r_ij, added to out (zeroed by the caller)."""
    nbr = nb.nbr
    nnbr = nb.nnbr
    slab = nb.slab
    for colour in range(2):
        for k in prange(colour_slabs(slab, colour)):
            lo, hi = slab_range(slab, colour, k)
            for i in range(lo, hi):
                acc = 0.0
                ui0 = u[i, 0]
                ui1 = u[i, 1]
                ui2 = u[i, 2] if dim == 3 else 0.0
                for jj in range(nnbr[i]):
                    j = nbr[i, jj]
                    c = (u[j, 0] - ui0) * gv[i, jj, 0] + (u[j, 1] - ui1) * gv[i, jj, 1]
                    if dim == 3:
                        c += (u[j, 2] - ui2) * gv[i, jj, 2]
                    acc += c                      # the same for i and j
                    out[j] += c
                out[i] += acc


@njit(cache=True, parallel=True)
def zero_accumulators(vec, scal, dim):
    """vec = 0 (n x dim) and scal = 0 (n): the accumulators of a gradient pass and a
    divergence pass."""
    for i in prange(vec.shape[0]):
        scal[i] = 0.0
        for d in range(dim):
            vec[i, d] = 0.0


@njit(cache=True, parallel=True)
def new_velocity(fl, dt, dim):
    """u = v* + dt a^p (the velocity the continuity sum of the residual reads)."""
    u = fl.u
    vs = fl.vs
    a_p = fl.a_p
    for i in prange(u.shape[0]):
        for d in range(dim):
            u[i, d] = vs[i, d] + dt * a_p[i, d]


@njit(cache=True, parallel=True)
def residual_update(fl, prm, dt, dim):
    """e_i = rho_i + dt (pairs_i + d0_i - rho_i^2 c_i . u_i) - rho0 + (beta - 1)(rho_i - rho0)
    for the current p (pairs_i in rho_pred, u = v* + dt a^p); writes the new density
    rho_i + dt D_i(u) to rho_new and the relaxed Jacobi update
    max(0, p_i + omega e_i / A_ii) to p_next. Returns the mean complementarity residual over
    rho0 (|e| where p > 0, max(e, 0) where p = 0)."""
    p = fl.p
    rho = fl.rho
    u = fl.u
    cw = fl.cw
    d0 = fl.d0
    diag = fl.diag
    rho_pred = fl.rho_pred
    p_next = fl.p_next
    rho_new = fl.rho_new
    cg = fl.cg
    rho0 = prm.rho0
    omega = prm.omega
    beta = prm.beta
    n = p.shape[0]
    err = 0.0
    for i in prange(n):
        rhoi = rho[i]
        cv = 0.0
        for d in range(dim):
            cv += cw[i, d] * u[i, d]
        drho = dt * (rho_pred[i] + d0[i] - rhoi * rhoi * cv)
        rho_new[i] = rhoi + drho
        e = drho + beta * (rhoi - rho0)
        cg[CG_RES, i] = e
        err += abs(e) if p[i] > 0.0 else max(e, 0.0)
        if diag[i] > 0.0:
            p_next[i] = max(0.0, p[i] + omega * e / diag[i])
        else:
            p_next[i] = 0.0
    return err / (n * rho0)


@njit(cache=True)
def residual(fl, nb, kern, prm, dt, dim):
    """a^p of the current p (fl.a_p), the new density and the residual e (cg[CG_RES]);
    returns the mean complementarity residual over rho0."""
    zero_accumulators(fl.a_p, fl.rho_pred, dim)
    gradient_pass(fl.p, fl.ir2, fl.cw, fl.gv, fl.a_p, nb, dim)
    new_velocity(fl, dt, dim)
    divergence_pass(fl.u, fl.gv, fl.rho_pred, nb, dim)
    return residual_update(fl, prm, dt, dim)


@njit(cache=True, parallel=True)
def accept_jacobi(fl):
    p = fl.p
    p_next = fl.p_next
    for i in prange(p.shape[0]):
        p[i] = p_next[i]


@njit(cache=True)
def jacobi_solve(fl, nb, kern, prm, dt, dim, tol, it_min, it_max):
    """Relaxed Jacobi sweeps until the mean residual is below tol (at least it_min, at most
    it_max). Leaves a^p of the accepted pressure in fl.a_p; returns (sweeps, residual)."""
    it = 0
    while True:
        err = residual(fl, nb, kern, prm, dt, dim)
        if (err <= tol and it >= it_min) or it >= it_max:
            break
        accept_jacobi(fl)
        it += 1
    return it, err


@njit(cache=True, parallel=True)
def cg_start(fl):
    """The active set (compressed or under pressure), delta = 0, the weighted residual
    W e (W = 1/rho^2) on it, z = W e / K_ii, the first direction; returns (res . z, n_active)."""
    p = fl.p
    rho = fl.rho
    diag = fl.diag
    cg = fl.cg
    n = p.shape[0]
    rz = 0.0
    na = 0
    for i in prange(n):
        e = cg[CG_RES, i]
        active = (p[i] > 0.0 or e > 0.0) and diag[i] > 0.0
        cg[CG_MASK, i] = 1.0 if active else 0.0
        cg[CG_DELTA, i] = 0.0
        if active:
            w = 1.0 / (rho[i] * rho[i])
            r = w * e
            z = r / (w * diag[i])
            cg[CG_RES, i] = r
            cg[CG_Z, i] = z
            cg[CG_DIR, i] = z
            rz += r * z
            na += 1
        else:
            cg[CG_RES, i] = 0.0
            cg[CG_Z, i] = 0.0
            cg[CG_DIR, i] = 0.0
    return rz, na


@njit(cache=True, parallel=True)
def cg_operator_finish(fl, dt, dim):
    """K d = -dt^2 W (pairs + wall part of the continuity of a_d) on the active set, into
    cg[CG_KD]; returns d . K d."""
    rho = fl.rho
    a_d = fl.a_d
    cw = fl.cw
    cg = fl.cg
    pairs = fl.rho_pred
    dt2 = dt * dt
    dkd = 0.0
    for i in prange(rho.shape[0]):
        if cg[CG_MASK, i] > 0.0:
            rhoi = rho[i]
            cv = 0.0
            for d in range(dim):
                cv += cw[i, d] * a_d[i, d]
            kd = -dt2 * (pairs[i] - rhoi * rhoi * cv) / (rhoi * rhoi)
            cg[CG_KD, i] = kd
            dkd += cg[CG_DIR, i] * kd
        else:
            cg[CG_KD, i] = 0.0
    return dkd


@njit(cache=True, parallel=True)
def cg_update(fl, alpha):
    """delta += alpha d, res -= alpha K d, z = res / K_ii; returns (res . z, the mean |e| over
    rho0 of the active set, e = res / W)."""
    rho = fl.rho
    diag = fl.diag
    cg = fl.cg
    n = rho.shape[0]
    rz = 0.0
    err = 0.0
    for i in prange(n):
        if cg[CG_MASK, i] > 0.0:
            cg[CG_DELTA, i] += alpha * cg[CG_DIR, i]
            r = cg[CG_RES, i] - alpha * cg[CG_KD, i]
            cg[CG_RES, i] = r
            w = 1.0 / (rho[i] * rho[i])
            z = r / (w * diag[i])
            cg[CG_Z, i] = z
            rz += r * z
            err += abs(r / w)
    return rz, err


@njit(cache=True, parallel=True)
def cg_direction(fl, beta):
    cg = fl.cg
    for i in prange(cg.shape[1]):
        cg[CG_DIR, i] = cg[CG_Z, i] + beta * cg[CG_DIR, i]


@njit(cache=True, parallel=True)
def cg_accept(fl):
    """p = max(p + delta, 0) on the active set."""
    p = fl.p
    cg = fl.cg
    for i in prange(p.shape[0]):
        if cg[CG_MASK, i] > 0.0:
            p[i] = max(p[i] + cg[CG_DELTA, i], 0.0)


@njit(cache=True)
def cg_solve(fl, nb, kern, prm, dt, dim, tol, it_min, it_max):
    """Conjugate gradients for the pressure correction on the active set (module docstring),
    warm-started from the last step's p, then p floored at 0; repeated with the active set
    of the floored pressure (an active-set method for the complementarity problem: particles
    that want tension leave it) for at most ``prm.cg_rounds`` rounds, then relaxed Jacobi
    sweeps (which handle the floor particle by particle) until the residual of the floored
    pressure is below tol. (The rounds alone can cycle: in a dam break at a/10 the set
    alternated by 350-500 particles a round and the solve stalled at 2.6e-3 whatever the
    iterations.) Leaves a^p of the accepted pressure in fl.a_p. Returns (iterations,
    residual)."""
    n = fl.p.shape[0]
    rho0 = prm.rho0
    it = 0
    rounds = 0
    err = residual(fl, nb, kern, prm, dt, dim)
    while not ((err <= tol and it >= it_min) or it >= it_max):
        if rounds >= prm.cg_rounds:
            accept_jacobi(fl)
            it += 1
            err = residual(fl, nb, kern, prm, dt, dim)
            continue
        rounds += 1
        rz, na = cg_start(fl)
        while it < it_max and na > 0 and rz > 0.0:
            zero_accumulators(fl.a_d, fl.rho_pred, dim)
            gradient_pass(fl.cg[CG_DIR], fl.ir2, fl.cw, fl.gv, fl.a_d, nb, dim)
            divergence_pass(fl.a_d, fl.gv, fl.rho_pred, nb, dim)
            dkd = cg_operator_finish(fl, dt, dim)
            if not (dkd > 0.0):
                break
            alpha = rz / dkd
            rz_new, e_abs = cg_update(fl, alpha)
            it += 1
            if e_abs / (n * rho0) <= tol:
                break
            cg_direction(fl, rz_new / rz)
            rz = rz_new
        cg_accept(fl)
        err = residual(fl, nb, kern, prm, dt, dim)
        if na == 0:
            break
    return it, err


@njit(cache=True, parallel=True)
def advance_pass(fl, x_ref, planes, dom, prm, dt, dim, stats):
    """rho = the accepted pressure's predicted density (or rho0 after a splash reset),
    v = v* + dt a^p, the absorbing zone, x += dt v, the collision safety net (walls at t + dt),
    the step report and the divergence check; returns the largest displacement since the last
    list build."""
    x = fl.x
    v = fl.v
    vs = fl.vs
    a_p = fl.a_p
    a_np = fl.a_np
    rho = fl.rho
    p = fl.p
    pw0 = fl.pw0
    pwc = fl.pwc
    tank_lo = dom.tank_lo
    tank_hi = dom.tank_hi
    margin = dom.margin
    x0 = dom.absorber[0]
    x1 = dom.absorber[1]
    smax = dom.absorber[2]
    mass = prm.mass
    rho0 = prm.rho0
    n = x.shape[0]
    removed = 0.0
    vmax2 = 0.0
    amax2 = 0.0
    power = 0.0
    work = 0.0
    n_hit = 0
    d2max = 0.0
    bad = n
    for i in prange(n):
        # splash_deficit: a spread particle without pressure forgets its expansion
        r_new = fl.rho_new[i]
        rho[i] = rho0 if (p[i] <= 0.0 and r_new < prm.rho_splash) else r_new
        s_a = 0.0
        for d in range(dim):
            ad = a_np[i, d] + a_p[i, d]
            s_a += ad * ad
            v[i, d] = vs[i, d] + dt * a_p[i, d]
        power += mass * (pw0[i] + p[i] * pwc[i])
        if smax > 0.0 and x[i, 0] > x0:
            q = min((x[i, 0] - x0) / (x1 - x0), 1.0)
            f = math.exp(-smax * q * q * dt)
            v2 = 0.0
            for d in range(dim):
                v2 += v[i, d] * v[i, d]
                v[i, d] *= f
            removed += 0.5 * mass * v2 * (1.0 - f * f)
        for d in range(dim):
            x[i, d] += dt * v[i, d]
        h, w, _, _ = collide_one(x, v, i, planes, dim, prm.s_min, prm.c_r, mass)
        n_hit += h
        work += w
        s_v = 0.0
        d2 = 0.0
        ok = math.isfinite(rho[i]) and math.isfinite(p[i])
        for d in range(dim):
            s_v += v[i, d] * v[i, d]
            t = x[i, d] - x_ref[i, d]
            d2 += t * t
            ok = ok and math.isfinite(x[i, d]) and math.isfinite(v[i, d])
            ok = ok and x[i, d] >= tank_lo[d] - margin
            if d < dim - 1:
                ok = ok and x[i, d] <= tank_hi[d] + margin
        if not ok:
            bad = min(bad, i)
        vmax2 = max(vmax2, s_v)
        amax2 = max(amax2, s_a)
        d2max = max(d2max, d2)
    stats[S_ABSORBED] = removed
    stats[S_VMAX] = math.sqrt(vmax2)
    stats[S_AMAX] = math.sqrt(amax2)
    stats[S_WALL_POWER] = power
    stats[S_IMPULSE_WORK] = work
    stats[S_NHIT] = n_hit
    stats[S_BAD] = bad if bad < n else -1
    return math.sqrt(d2max)


__all__ = ["IISPH", "IISPHStep"]
