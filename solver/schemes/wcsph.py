"""Weakly compressible SPH (WCSPH): the solver's first scheme.

Why this scheme: every wall of a wave tank is a plane, the flows are gentle or impulsive but
never need a pressure solve to stay stable, and an explicit scheme with a stiff equation of
state is simple, robust on impacts and fully parallel. Its cost is the acoustic time step,
which a large-time-step scheme (an incompressible pressure solver) would remove.

Equations (docs/physics.md, "The WCSPH scheme"; i/j name the particle and its neighbour,
r_ij = x_i - x_j, v_ij = v_i - v_j, grad_i W_ij = -F(r) r_ij, h = H/2):

* continuity   ``drho_i = sum_j m (v_i - v_j) . grad_i W_ij``  (Monaghan 1992, eq. 2.17), or
  density summation ``rho_i = sum_j m W_ij`` (+ the walls' missing kernel volume)
* diffusion    ``drho_i += delta h c0 sum_j V_j 2 (rho_j - rho_i - rho^H_ji) F_ij``
  (delta-SPH, Molteni & Colagrossi 2009, with the hydrostatic correction of Fourtakas et al.
  2019 taken from the equation of state at the pair's own density,
  ``rho^H_ji = (G_i + G_j) / 2 (z_i - z_j)``, ``G = rho g / c(rho)^2``, ``c^2 = dp/drho``:
  with the linearised ``rho0 g / c0^2`` the Tait fluid at c0 = 5 sqrt(g d) is 3.6 % compressed
  at the floor, where the true gradient is 16 % smaller; the diffusion then drives the
  density off its hydrostatic profile, and a still tank gathers speed by itself); or, with
  ``diffusion_correction="renormalised"``, ``rho_j - rho_i + (G_i + G_j) / 2 . r_ij`` with the
  renormalised gradients G (Antuono et al. 2010): zero for any linear density field, so a
  wave's dynamic pressure is not diffused away at the free surface
* pressure     ``a_i = -sum_j m (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij``, p from the Tait or
  linear equation of state (``solver.eos``) with a tension floor
* art. visc.   ``Pi_ij = -alpha c0 h mu_ij / rhobar_ij``, ``mu_ij = h v_ij.r_ij / (r^2 + 0.01 h^2)``
  for approaching pairs (Monaghan 1992, eq. 4.2; no beta term)
* laminar      ``a_i += nu sum_j V_j (v_j - v_i) L(r_ij)`` (Morris et al. 1997)
* gravity and the plane walls (``solver.walls``: a reflected-velocity mirror, so the wall
  terms conserve energy; a collided particle's continuity term follows the motion it made).
* particle shifting (optional, ``shifting``): ``dr_i = -s (v_ref dt / h) H^2 sum_j V_j
  grad_i W_ij`` added to the drift (Lind et al. 2012, with the step of Sun et al. 2017), the
  hydrostatic density of the new depth carried, none across a wall or within H of the free
  surface (docs/physics.md, "Particle shifting").

Time integration: kick-drift-kick leapfrog with the density advanced like a position, from the
half-step velocity, so the acoustic subsystem (rho, v) is leapfrogged too::

    v_1/2   = v_n + dt/2 a_n
    x_n+1   = x_n + dt v_1/2 (+ dr_n)              (then collisions with the planes at t_n+1)
    rho_n+1 = rho_n + dt drho(x_n+1, v_1/2)        (or density summation at x_n+1)
    a_n+1   = forces(x_n+1, v_1/2, rho_n+1)
    v_n+1   = v_1/2 + dt/2 a_n+1

(One fused pass with a density predictor was unstable without diffusion: the explicit-midpoint
amplification sqrt(1 + (w dt)^4 / 4) > 1 grew a lattice mode e-fold every ~50 steps.) The time
step is the smallest of the acoustic, body-force and viscous limits.

A step is 7 parallel regions (kick-drift, the two slab colours of the continuity pass, the
density update, the two colours of the force pass, the closing kick): the O(N) updates,
including the pair passes' inputs (1/rho, p/rho^2, zeroed accumulators), are fused into the
pass before them, because at 5,000 particles each fork-join costs about 1 % of the step.
"""
import math
from collections import namedtuple
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from ..checks import check_choice, check_range
from ..eos import (EOS, density_from_pressure, floored_pressure, hydrostatic_density_gradient,
                   tension_floor)
from ..kernels import kernel_f, kernel_f_free, kernel_lap, kernel_w
from ..neighbors import colour_slabs, slab_range
from ..walls import (GAM, LAM, N0, VISC_EPS, collide_one, plane_terms, signed_distance,
                     table_lookup, tangential_gradient_terms)
from .base import (N_STATS, S_ABSORBED, S_AMAX, S_BAD, S_IMPULSE_WORK, S_NHIT, S_VMAX,
                   S_WALL_POWER, CompiledCall, SchemeSettings, TimeStep, acoustic_limit,
                   body_force_limit, smallest_limit, viscous_limit)

# no 'nnan'/'ninf': the divergence checks rely on NaN propagating
FASTMATH = {'nsz', 'arcp', 'contract', 'afn', 'reassoc'}
WALL_ALPHA_MIN = 0.02   # the walls' artificial viscosity is at least this (damps wall chatter)
# the least continuity density (a fraction of rho0). A detached particle (more than
# eos.SPRAY_DEFICIT below rho0) carries no pressure, and where its neighbours spread apart --
# a film thinning on the floor -- its density keeps falling with nothing to restore it: the
# continuity sum's rate, sum_j m_j v_ij . grad W_ij, does not scale with rho_i, so it passes
# zero. In the 3-D dam break into a corner (the solver's default scheme) a floor particle
# went from 0.94 rho0 to below zero in 0.02 s, 3.07 s in, and its 1/rho in the neighbours'
# density diffusion blew the step up (docs/results.md, "A film particle's density"). No bulk
# particle comes near it; spray of the dam breaks' hard cases does at times.
RHO_FLOOR = 0.1

# the arrays the passes read and write, in storage (cell) order
Fluid = namedtuple("Fluid", "x v rho p a drho inv_rho hyd pr2 wall_power grad gm pgrad pgm "
                             "wall_near shift surf q")
# the fast path's packed copy of what its pair loops read of a neighbour j, one row a particle
# (``Fluid.q``; empty elsewhere): x (dim), v (dim), rho, then hyd (the continuity pass) or
# p/rho^2 (the force pass), 1/rho -- 64 bytes in 2-D. As separate arrays each neighbour cost
# five cache lines; packed, the fast preset's pair loops ran 1.2x faster (docs/results.md, "The
# fast path's pairs within H"). Columns: x at 0, v at dim, rho, hyd or pr2 and 1/rho at 2 dim,
# 2 dim + 1, 2 dim + 2 (``pack_row``).
Q_COLS = {2: 8, 3: 12}
# the scheme's constants as the passes read them (SI units)
Params = namedtuple("Params", "h mass rho0 g c0 gamma eos alpha nu delta wall_alpha p_min "
                              "c_R s_min lam_smin riemann_eta riemann_floor renormalised wall_pgrad "
                              "shift_k shift_cap shift_walls")
# the fast path's pairs within the support H (``continuity_pass_fast`` fills them from the
# Verlet lists, ``force_pass_fast`` reads them): per particle i, j[i, :n[i]] and the kernel's
# gradient factor f[i, :n[i]] at the same positions
Pairs = namedtuple("Pairs", "j f n")
DISSIPATIONS = ("artificial", "riemann")
DIFFUSION_CORRECTIONS = ("hydrostatic", "renormalised")
WALL_PRESSURE_GRADIENTS = ("hydrostatic", "renormalised")   # WCSPH.wall_pressure_gradient
SHIFTING_WALLS = ("slide", "none", "taper")                  # WCSPH.shifting_walls
# a particle's renormalisation matrix M (the identity in a full support) is trusted when it is
# not nearly flat, det M > RENORM_ISOTROPY (tr M / dim)^dim, and not nearly empty, tr M / dim >
# RENORM_FILL; otherwise (spray, a string of particles) the hydrostatic gradient stands in.
# (A settled tank's corners at the surface: ratio >= 0.6, tr/dim >= 0.25.)
RENORM_ISOTROPY = 0.1
RENORM_FILL = 0.1
# particle shifting (WCSPH.shifting): a particle whose kernel completeness sum_j V_j W_ij
# (+ the walls' missing volume) is below SHIFT_SURFACE is a free-surface particle (a settled
# d/10 tank: top row 0.75-0.82, the next 0.985, the interior 1.005); it and every particle
# within H of one do not shift; one shift moves a particle at most SHIFT_CAP h
SHIFT_SURFACE = 0.9
SHIFT_CAP = 0.05
# the force pass's sums per particle for it: the shift's pair sum (dim), the completeness and
# the surface-band flag
SHIFT_COLS = {2: 2 + 2, 3: 3 + 2}


@dataclass(frozen=True)
class WCSPH(SchemeSettings):
    """Weakly compressible SPH settings (the fields of ``SchemeSettings`` and these).

    Parameters
    ----------
    c0 : float or None
        Artificial sound speed (m/s); None: ``c0_factor`` times the scene's ``v_ref``. The
        density error scales as (v_max / c0)^2: c0 >= 10 v_max keeps it near 1 %.
    c0_factor : float
        c0 over v_ref when ``c0`` is None (1-200).
    eos : str
        "tait" (gamma = ``gamma``) or "linear" (``solver.eos``).
    gamma : float
        Tait exponent (1-10).
    alpha : float
        Monaghan artificial viscosity (0-2).
    delta : float
        delta-SPH density diffusion (0-1; 0 switches it off, which ruins waves).
    density : str
        "continuity" (the density advanced from drho/dt, default) or "summation" (the source
        paper's eq. 5, with the walls' missing kernel volume filled in; no tension).
    dissipation : str
        The pairs' numerical dissipation: "artificial" (Monaghan's artificial viscosity,
        ``alpha``; default) or "riemann": the dissipative part of a linearised Riemann
        solver's interface pressure with the dissipation limiter of Zhang, Hu & Adams (2017),
        Pi_ij = 2 beta dU / (rho_i + rho_j), dU = max(-v_ij . r_ij / r, 0),
        beta = min(``riemann_eta`` dU, c0): quadratic in dU where the flow is smooth (waves),
        as strong as the unlimited solver in impacts. The walls keep ``alpha``.
    riemann_eta : float
        The limiter's slope eta (Zhang et al.: 3), 0.1-100.
    diffusion_correction : str
        What the delta-SPH diffusion subtracts from a pair's density difference, so that it
        does not diffuse a density field the flow should keep: "hydrostatic" (default; the
        hydrostatic difference between the pair's heights, Fourtakas et al. 2019) or
        "renormalised" (the linear difference from each particle's renormalised density
        gradient, Antuono et al. 2010: the term vanishes for any linear density field,
        including a wave's dynamic pressure near the free surface; one more pair pass a
        step). A particle whose renormalisation matrix is nearly flat or empty (spray;
        ``RENORM_ISOTROPY``, ``RENORM_FILL``) keeps the hydrostatic gradient.
    wall_pressure_gradient : str
        How the walls continue the pressure into their ghost half-spaces (``solver.walls``):
        "hydrostatic" (default; p_i plus the hydrostatic gradient, Adami et al. 2012) or
        "renormalised": the *horizontal* part of the gradient is the particle's own
        renormalised pressure gradient (the force pass's own, summed over its fluid
        neighbours before the walls' term is added; Randles & Libersky 1996) instead of
        hydrostatic zero, so a particle within H of a wall feels the
        whole horizontal pressure gradient of a wave, not only the part its cut support keeps
        (``walls.tangential_gradient_terms``: Psit(s) times the tangential part). At the
        floor under waves, at the side walls of a narrow 3-D channel and at a flap's face
        this is most of the gradient that drives the flow. The vertical part stays
        hydrostatic: at a vertical wall its estimate is biased near the surface (+0.45 m/s^2
        in a still d/10 tank) and at the floor's corners (+0.27), and continuing it tripled
        sloshing mode 1's damping (docs/results.md, "The walls' horizontal pressure
        gradient"). It leaves a particle in tension or detached (p <= 0) alone: there its
        gradient is noise (docs/results.md, "A film particle's density"), and where two
        planes meet off square (a flap's hinge; ``walls.hinge_weight``: there both planes
        continued it into the wedge they share, docs/results.md "The flap hinge"). Costs one
        more accumulation in the force pass, on the fast path too (1.01-1.07x).
    riemann_floor : float
        A linear floor under the limiter, beta >= ``riemann_floor`` c0 (0-1; default 0, the
        limiter of Zhang et al.): the quadratic dissipation alone leaves particle-scale
        currents undamped (a still tank does not settle), and a linear term damps a
        disturbance of wavenumber k at a rate ~ nu k^2, so particle-scale noise
        (k ~ 1/dx) goes (L/dx)^2 times faster than a wave of length L.
    shifting : float
        Particle shifting (0-10; default 0, off): each step moves every particle by
        ``dr_i = -shifting (v_ref dt / h) H^2 sum_j V_j grad_i W_ij`` away from where its
        neighbours crowd (Fickian shifting, Lind et al. 2012, with the scale of Sun et al.
        2017's delta-plus-SPH, CFL Ma (2h)^2 = (U dt / h) H^2 for U = v_ref), so the particles
        keep an even arrangement instead of the strings and clumps a Lagrangian flow leaves
        behind; the particle takes the hydrostatic density of its new depth, its velocity is
        kept. Within H of a plane the component along its normal goes, plane by plane (the
        wall's own pressure keeps the particles at their distance; where two planes meet at
        an angle, a flap's hinge, some of the first one's comes back); a particle whose
        kernel completeness ``sum_j V_j W_ij`` (with the walls' missing volume) is below
        ``SHIFT_SURFACE`` is at the free surface, and it and every particle within H of one
        do not shift (there the sum is the cut support's, not disorder); one shift is capped
        at ``SHIFT_CAP`` h. Sun et al.'s anti-clustering term ``1 + 0.2 (W_ij / W(dx))^4`` is
        left out: its rest state is not a hydrostatically compressed lattice (W(dx) is the
        uncompressed spacing's), and at shifting 0.05 it kept a still d/10 tank's currents
        at 0.012 sqrt(g d) against 0.0026 without it (docs/results.md, "Particle
        shifting"). Costs one kernel evaluation, four sums and a flag a pair in the force
        pass, and one more parallel pass.
    shifting_walls : str
        What particle shifting does within H of a plane: ``"slide"`` (default) removes the
        component along the plane's normal, so the particles shift along the wall;
        ``"none"`` does not shift them at all; ``"taper"`` slides them with the shift scaled
        by (s / H)^2 at a distance s, so that it sets in smoothly (the "waves" preset's). Sliding relieved a flap's hinge at shifting 0.1
        (5.5 % compression against 10.1 % without shifting; "none" at shifting 1: 9.6 %)
        and damps sloshing mode 3 less, but modes 1-2 and the waves more (docs/results.md,
        "Shifting without the walls' bands"). Needs ``shifting`` > 0.
    """
    c0: float = None
    c0_factor: float = 10.0
    eos: str = "tait"
    gamma: float = 7.0
    alpha: float = 0.02
    delta: float = 0.1
    density: str = "continuity"
    dissipation: str = "artificial"
    riemann_eta: float = 3.0
    riemann_floor: float = 0.0
    diffusion_correction: str = "hydrostatic"
    wall_pressure_gradient: str = "hydrostatic"
    shifting: float = 0.0
    shifting_walls: str = "slide"

    name = "wcsph"

    def validate(self):
        super().validate()
        if self.c0 is not None:
            check_range("c0", self.c0, 0, lo_open=True)
        check_range("c0_factor", self.c0_factor, 1, 200)
        check_choice("eos", self.eos, EOS)
        check_range("gamma", self.gamma, 1, 10)
        check_range("alpha", self.alpha, 0, 2)
        check_range("delta", self.delta, 0, 1)
        check_choice("density", self.density, ("continuity", "summation"))
        check_choice("dissipation", self.dissipation, DISSIPATIONS)
        check_range("riemann_eta", self.riemann_eta, 0.1, 100)
        check_range("riemann_floor", self.riemann_floor, 0, 1)
        check_choice("diffusion_correction", self.diffusion_correction, DIFFUSION_CORRECTIONS)
        check_choice("wall_pressure_gradient", self.wall_pressure_gradient,
                     WALL_PRESSURE_GRADIENTS)
        if self.diffusion_correction == "renormalised" and (self.density == "summation"
                                                            or self.delta == 0):
            raise ValueError("diffusion_correction='renormalised' corrects the delta-SPH "
                             "diffusion of continuity density: it needs density='continuity' "
                             f"and delta > 0 (got density={self.density!r}, delta={self.delta})")
        check_range("shifting", self.shifting, 0, 10)
        if self.shifting > 0 and self.density == "summation":
            raise ValueError(f"shifting={self.shifting} needs density='continuity' (summation "
                             "recomputes the density from the positions the shift moves; only "
                             "continuity density is tested with it)")
        check_choice("shifting_walls", self.shifting_walls, SHIFTING_WALLS)
        if self.shifting_walls != "slide" and self.shifting == 0:
            raise ValueError(f"shifting_walls={self.shifting_walls!r} needs shifting > 0 "
                             "(got shifting=0: no particle shifts)")
        if self.dissipation != "riemann" and self.riemann_floor > 0:
            raise ValueError(f"riemann_floor={self.riemann_floor} needs dissipation='riemann' "
                             f"(got {self.dissipation!r}, whose pairs use alpha)")

    def sound_speed(self, scene):
        """c0 (m/s) for ``scene``."""
        return self.c0 if self.c0 is not None else self.c0_factor * scene.v_ref

    def lattice_density(self, scene):
        eos, rho0, c0 = EOS[self.eos], scene.physics.rho0, self.sound_speed(scene)
        return lambda p: density_from_pressure(eos, p, rho0, c0, self.gamma)

    def create(self, sim):
        return WCSPHStep(self, sim)


class WCSPHStep(TimeStep):
    """The WCSPH time step of one simulation (see the module docstring)."""
    carried = ("a", "drho", "inv_rho", "hyd")   # (the drift writes inv_rho and hyd before
                                                # a list rebuild reorders the particles)
    saved = ("drho", "a")

    def __init__(self, settings, sim):
        super().__init__(settings, sim)
        sc = sim.scene
        ph = sc.physics
        n, dim = sim.n, sim.dim
        self.c0 = settings.sound_speed(sc)
        self._eos = EOS[settings.eos]
        self._summation = settings.density == "summation"
        # tension cut-off (eos.tension_floor); none at all with summation, which
        # underestimates the density at the surface
        p_min = 0.0 if self._summation else tension_floor(ph.rho0, self.c0)
        self.a = np.zeros((n, dim))
        self.drho = np.zeros(n)
        self.inv_rho = np.zeros(n)      # scratch the fused passes fill (1/rho, p/rho^2, the
        self.hyd = np.zeros(n)          # local hydrostatic density gradient)
        self.pr2 = np.zeros(n)
        self.wall_power = np.zeros(n)
        renorm = settings.diffusion_correction == "renormalised"
        # the renormalised density gradient and its accumulators (the unnormalised gradient,
        # then the symmetric matrix's 3 or 6 components, in one row: one cache line for
        # the pair pass's scatter); empty where unused
        self.grad = np.zeros((n if renorm else 0, dim))
        self.gm = np.zeros((n if renorm else 0, dim + (3 if dim == 2 else 6)))
        if renorm:      # the force pass leaves grad for the next step's continuity pass
            self.carried = WCSPHStep.carried + ("grad",)
            self.saved = WCSPHStep.saved + ("grad",)
        wall_pgrad = settings.wall_pressure_gradient == "renormalised"
        # the renormalised pressure gradient the walls continue into their ghost regions
        # (the force pass's own, for the particles within H of a plane) and its accumulators
        # (scratch: the pass computes and uses them)
        self.pgrad = np.zeros((n if wall_pgrad else 0, dim))
        self.pgm = np.zeros((n if wall_pgrad else 0, dim + (3 if dim == 2 else 6)))
        self.wall_near = np.zeros(n if wall_pgrad else 0)   # 1: within H of a plane
        # particle shifting: per particle the shift's pair sum (dim), the kernel completeness
        # and the surface-band flag (SHIFT_COLS), summed by the force pass, read by the next
        # drift
        shifting = settings.shifting > 0
        self.shift = np.zeros((n if shifting else 0, SHIFT_COLS[dim]))
        # and the completeness the last pass found, by which the next finds the surface band
        self.surf = np.ones(n if shifting else 0)
        if shifting:
            self.saved = self.saved + ("shift", "surf")
            self.carried = self.carried + ("surf",)
        kern = sim.kernel
        shift_k = settings.shifting * sc.v_ref * kern.H ** 2 / sc.h   # m^2/s
        self.params = Params(sc.h, sim.mass, ph.rho0, ph.g, self.c0, settings.gamma, self._eos,
                             settings.alpha, ph.nu, settings.delta,
                             max(settings.alpha, WALL_ALPHA_MIN), p_min, settings.c_R,
                             sim.s_min, table_lookup(sim.walls.tabs, LAM, sim.s_min, sim.H),
                             settings.riemann_eta if settings.dissipation == "riemann" else 0.0,
                             settings.riemann_floor * self.c0, renorm, wall_pgrad,
                             shift_k, SHIFT_CAP * sc.h,
                             SHIFTING_WALLS.index(settings.shifting_walls))
        self.speed_limit = self.c0
        self.speed_limit_reason = (f"exceeds the sound speed c0={self.c0:.3g} m/s (the weakly "
                                   f"compressible model broke down)")
        self._kick = CompiledCall(kick_drift)
        # the presets' configuration takes the fast passes, in 2-D and 3-D (same formulas;
        # "the fast path" below); every other the general ones
        self.fast_path = (not self._summation and not renorm
                          and self.params.riemann_eta == 0.0 and self.params.nu == 0.0)
        # the fast passes' compile-time switches (zero-size arrays whose rank is the switch)
        self._shift_on = np.empty((0,) * (2 if shifting else 1))
        self._pg_on = np.empty((0,) * (2 if wall_pgrad else 1))
        self._dim_on = np.empty((0,) * dim)
        self._pairs = None          # the fast path's pairs within H (``_fast_pairs``)
        self.select_passes(self.fast_path)
        sa = sim.scheme_arrays()
        # the arrays are updated in place (never reallocated), so the tuples are built once
        self.q = np.zeros((n if self.fast_path else 0, Q_COLS[dim]))
        self._fluid = Fluid(sa.x, sa.v, sa.rho, sa.p, self.a, self.drho, self.inv_rho,
                            self.hyd, self.pr2, self.wall_power, self.grad, self.gm,
                            self.pgrad, self.pgm, self.wall_near, self.shift, self.surf, self.q)
        self._x_ref = sa.x_ref

    def fluid(self):
        """The ``Fluid`` tuple the passes take."""
        return self._fluid

    def select_passes(self, fast):
        """Use the fast passes (``fast``; only where ``fast_path`` allows them) or the general
        ones. The two agree to round-off; the tests compare them."""
        if fast and not self.fast_path:
            raise ValueError("fast passes need a continuity-density scheme with artificial "
                             "viscosity, the hydrostatic delta correction and no laminar "
                             "viscosity")
        self._fast = fast
        self._close = CompiledCall(continuity_step_fast if fast else
                                   summation_step if self._summation else continuity_step)

    def _fast_pairs(self):
        """The fast path's ``Pairs``, shaped as the Verlet lists (which a rebuild may widen)."""
        nbr = self.sim.neighbours.nbr
        if self._pairs is None or self._pairs.j.shape != nbr.shape:
            self._pairs = Pairs(np.zeros(nbr.shape, dtype=np.int32), np.zeros(nbr.shape),
                                np.zeros(nbr.shape[0], dtype=np.int32))
        return self._pairs

    def _force(self):
        s = self.sim
        if self._fast:
            pairs = self._fast_pairs()
            pack_rows(self._fluid, self.pr2, s.dim)
            pairs_within(self._fluid.x, s.neighbours, s.kernel, pairs, s.dim)
            force_pass_fast(self._fluid, s.neighbours, s.kernel, s.walls, self.params,
                            self._shift_on, self._pg_on, pairs, self._dim_on)
        else:
            force_pass(self._fluid, s.neighbours, s.kernel, s.walls, self.params, s.dim)

    def initial_density(self, p_hydrostatic):
        st = self.settings
        return density_from_pressure(self._eos, p_hydrostatic, self.params.rho0, self.c0,
                                     st.gamma)

    def evaluate(self):
        s = self.sim
        fl = self.fluid()
        if self._summation:
            summation_pass(fl, s.neighbours, s.kernel, s.walls, self.params, s.dim)
        pressure_prepare(fl, self.params, s.dim)
        self._force()
        if self.shift.shape[0] > 0:     # once more, now that the surface particles are known
            pressure_prepare(fl, self.params, s.dim)
            self._force()
        self.stats[S_VMAX] = np.sqrt((fl.v ** 2).sum(axis=1)).max()
        self.stats[S_AMAX] = np.sqrt((self.a ** 2).sum(axis=1)).max()

    def stable_dt(self):
        s = self.sim
        vmax = max(self.stats[S_VMAX], s.wall_speed)
        h = self.params.h
        return smallest_limit({"acoustic": acoustic_limit(self.settings.cfl, h, self.c0, vmax),
                               "body_force": body_force_limit(h, self.stats[S_AMAX]),
                               "viscous": viscous_limit(h, self.params.nu)})

    def step(self, dt):
        s = self.sim
        fl = self._fluid
        disp = self._kick(fl, self._x_ref, s.walls.planes, self.params, dt, s.dim, self.stats)
        if s.lists_stale(disp):
            s.rebuild_neighbours()
            if self._fast:      # the reorder moved the rows kick_drift packed
                pack_rows(fl, self.hyd, s.dim)
        if self._fast:
            self._close(fl, s.neighbours, s.kernel, s.walls, self.params, s.domain, dt,
                        self._shift_on, self._pg_on, self._dim_on, self._fast_pairs(),
                        self.stats)
        else:
            self._close(fl, s.neighbours, s.kernel, s.walls, self.params, s.domain, dt, s.dim,
                        self.stats)


# ------------------------------------------------------------------------ the passes
@njit(cache=True, parallel=True)
def kick_drift(fl, x_ref, planes, prm, dt, dim, stats):
    """Half kick, drift (and the particle shift, where on), collisions with the planes
    (already at t + dt), and the inputs of the continuity pass (inv_rho = 1/rho, drho = 0),
    in one parallel pass. Returns the largest displacement since the last neighbour-list
    build."""
    x = fl.x
    v = fl.v
    a = fl.a
    rho = fl.rho
    inv_rho = fl.inv_rho
    drho = fl.drho
    hyd = fl.hyd
    eos, rho0, c0, gamma, g = prm.eos, prm.rho0, prm.c0, prm.gamma, prm.g
    s_min = prm.s_min
    lam_smin = prm.lam_smin
    c_r = prm.c_R
    mass = prm.mass
    half = 0.5 * dt
    d2max = 0.0
    n_hit = 0
    work = 0.0
    shift = fl.shift
    packed = fl.q
    shifting = shift.shape[0] > 0
    sk = prm.shift_k * dt
    cap2 = prm.shift_cap * prm.shift_cap
    for i in prange(x.shape[0]):
        for d in range(dim):
            v[i, d] += half * a[i, d]
            x[i, d] += dt * v[i, d]
        if shifting:
            # the particle shift the last force pass prepared (WCSPH.shifting), capped
            q = 0.0
            for d in range(dim):
                q += (sk * shift[i, d]) ** 2
            sc = sk if q <= cap2 else sk * math.sqrt(cap2 / q)
            for d in range(dim):
                x[i, d] -= sc * shift[i, d]
            # the density of the depth it now sits at: rho += dz d rho / dz with the
            # hydrostatic gradient (a shifted particle would carry its depth's density to
            # another). The velocity is left: a first-order correction of velocity and density
            # with the force pass's gradients changed the waves' decay by 0.04 % per
            # wavelength and sloshing's zeta by <= 1.4e-4 at shifting 0.25, and cost 5-9 % more
            # of the throughput.
            rho[i] += sc * shift[i, dim - 1] * hydrostatic_density_gradient(eos, rho[i], rho0, c0,
                                                                           gamma, g)
        h, w, dvn, ds = collide_one(x, v, i, planes, dim, s_min, c_r, mass)
        inv_rho[i] = 1.0 / rho[i]
        hyd[i] = hydrostatic_density_gradient(eos, rho[i], rho0, c0, gamma, g)
        # a collided particle: the walls' continuity term will read its rebound velocity,
        # but over the step it moved (v_rebound - dvn) dt + ds relative to the wall; this
        # makes the term -2 rho Lam(s_min) times that motion over dt. (With the rebound alone
        # a particle resting on a wall lost density every step -- a 3-D dam-break front fell
        # to 0.63 rho0 on the floor; with the approach alone, one caught at a flap's hinge
        # gained 7 %.)
        drho[i] = 2.0 * rho[i] * lam_smin * (dvn - ds / dt) if fl.p[i] >= 0.0 else 0.0
        if packed.shape[0] > 0:          # (the fast path's packed rows)
            pack_row(packed, x, v, rho, hyd, inv_rho, dim, i)
        n_hit += h
        work += w
        d2 = 0.0
        for d in range(dim):
            t = x[i, d] - x_ref[i, d]
            d2 += t * t
        d2max = max(d2max, d2)
    stats[S_NHIT] = n_hit
    stats[S_IMPULSE_WORK] = work
    return math.sqrt(d2max)


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def continuity_pass(fl, nb, kern, walls, prm, dim):
    """drho/dt (continuity, delta-SPH diffusion, the walls' continuity terms) added to
    fl.drho (zeroed by kick_drift), with fl.inv_rho = 1/rho given."""
    x = fl.x
    v = fl.v
    rho = fl.rho
    p = fl.p
    inv_rho = fl.inv_rho
    drho_out = fl.drho
    nbr = nb.nbr
    nnbr = nb.nnbr
    slab = nb.slab
    kind = kern.kind
    kc = kern.c
    H = kern.H
    H2 = H * H
    hs = prm.h
    m = prm.mass
    rho0 = prm.rho0
    c0 = prm.c0
    delta = prm.delta
    g = prm.g
    dcoef = delta * hs * c0 * 2.0 * m
    hyd = fl.hyd                    # the local hydrostatic density gradient (kg/m^4)
    grad = fl.grad                  # or the renormalised gradient (the last force pass's)
    renorm = prm.renormalised
    for colour in range(2):
        for k in prange(colour_slabs(slab, colour)):
            lo, hi = slab_range(slab, colour, k)
            for i in range(lo, hi):
                dr = 0.0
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
                        continue
                    f = kernel_f(kind, math.sqrt(rr), H, kc)       # grad_i W = -f r_ij
                    vr = (vi0 - v[j, 0]) * r0 + (vi1 - v[j, 1]) * r1
                    if dim == 3:
                        vr += (vi2 - v[j, 2]) * r2
                    cont = m * f * vr                    # the same for i and j
                    dj = -cont
                    dr -= cont
                    if delta > 0.0:
                        if renorm:
                            # less the linear difference of the renormalised gradients
                            gr = (grad[i, 0] + grad[j, 0]) * r0 + (grad[i, 1] + grad[j, 1]) * r1
                            if dim == 3:
                                gr += (grad[i, 2] + grad[j, 2]) * r2
                            diff = rho[j] - rhoi + 0.5 * gr
                        else:
                            # less the hydrostatic difference between their heights
                            # (trapezoid of the local gradients)
                            rz = r1 if dim == 2 else r2                  # z_i - z_j
                            diff = rho[j] - rhoi - 0.5 * (hyd[i] + hyd[j]) * rz
                        dr += dcoef * diff * f * inv_rho[j]
                        dj -= dcoef * diff * f * inv_rho[i]
                    drho_out[j] += dj
                w_dr, _, _, _, _, _ = plane_terms(walls, kern, x[i], vi0, vi1, vi2, rhoi, 0.0,
                                                  p[i], g, 0.0, dim)
                drho_out[i] += dr + w_dr


@njit(cache=True, inline="always")
def renormalise_one(grad, gm, hyd_i, dim, i):
    """grad[i] = M_i^-1 u_i from the accumulators gm[i] = (u_i, M_i) the force pass filled
    (docstring of ``WCSPH.diffusion_correction``): <grad rho>_i = M_i^-1 sum_j V_j (rho_j - rho_i) grad_i W_ij,
    M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij = sum_j V_j F r_ij (x) r_ij (the identity in a
    full support; Antuono et al. 2010 after Randles & Libersky 1996), exact for a linear field
    wherever M_i is regular -- also at a free surface or a wall, where the support is cut. A
    particle whose M_i is nearly flat or empty (spray; ``RENORM_ISOTROPY``, ``RENORM_FILL``)
    takes the hydrostatic gradient (0, ..., -hyd_i) instead."""
    if dim == 2:
        u0 = gm[i, 0]
        u1 = gm[i, 1]
        a = gm[i, 2]
        b = gm[i, 3]
        c = gm[i, 4]
        det = a * c - b * b
        tr = 0.5 * (a + c)
        if tr > RENORM_FILL and det > RENORM_ISOTROPY * tr * tr:
            grad[i, 0] = (c * u0 - b * u1) / det
            grad[i, 1] = (a * u1 - b * u0) / det
        else:
            grad[i, 0] = 0.0
            grad[i, 1] = -hyd_i
    else:
        u0 = gm[i, 0]
        u1 = gm[i, 1]
        u2 = gm[i, 2]
        a = gm[i, 3]        # xx, xy, yy, xz, yz, zz
        b = gm[i, 4]
        c = gm[i, 5]
        e = gm[i, 6]
        f = gm[i, 7]
        q = gm[i, 8]
        # cofactors of the symmetric [[a, b, e], [b, c, f], [e, f, q]]
        c00 = c * q - f * f
        c01 = e * f - b * q
        c02 = b * f - c * e
        c11 = a * q - e * e
        c12 = b * e - a * f
        c22 = a * c - b * b
        det = a * c00 + b * c01 + e * c02
        tr = (a + c + q) / 3.0
        if tr > RENORM_FILL and det > RENORM_ISOTROPY * tr * tr * tr:
            grad[i, 0] = (c00 * u0 + c01 * u1 + c02 * u2) / det
            grad[i, 1] = (c01 * u0 + c11 * u1 + c12 * u2) / det
            grad[i, 2] = (c02 * u0 + c12 * u1 + c22 * u2) / det
        else:
            grad[i, 0] = 0.0
            grad[i, 1] = 0.0
            grad[i, 2] = -hyd_i


@njit(cache=True, inline="always")
def prepare_forces_one(rho, p, inv_rho, pr2, a, grad, gm, dim, i, pgm, shift):
    """The force pass's inputs for particle i: inv_rho = 1/rho, pr2 = p/rho^2, a = 0 (and
    the renormalised gradient's accumulators, where used, 0).
    (Arrays, not the Fluid tuple: parfors lost stores through tuple fields in a prange.)"""
    r = 1.0 / rho[i]
    inv_rho[i] = r
    pr2[i] = p[i] * r * r
    for d in range(dim):
        a[i, d] = 0.0
    if gm.shape[0] > 0:
        for c in range(gm.shape[1]):
            gm[i, c] = 0.0
    if pgm.shape[0] > 0:
        for c in range(pgm.shape[1]):
            pgm[i, c] = 0.0
    if shift.shape[0] > 0:
        for c in range(shift.shape[1]):
            shift[i, c] = 0.0


@njit(cache=True, parallel=True)
def update_density_pressure(fl, prm, dt, dim):
    """rho += dt drho (at least ``RHO_FLOOR`` rho0), p = floored_pressure(rho), and the
    inputs of the force pass (inv_rho, p/rho^2, a = 0), in one parallel pass."""
    rho = fl.rho
    drho = fl.drho
    p = fl.p
    inv_rho = fl.inv_rho
    pr2 = fl.pr2
    a = fl.a
    grad = fl.grad
    gm = fl.gm
    pgm = fl.pgm
    shift = fl.shift
    q = fl.q
    eos, rho0, c0, gamma, p_min = prm.eos, prm.rho0, prm.c0, prm.gamma, prm.p_min
    rho_min = RHO_FLOOR * rho0
    for i in prange(rho.shape[0]):
        r = rho[i] + dt * drho[i]
        if rho_min > r > -math.inf:     # (NaN and -inf pass to the divergence checks)
            r = rho_min
        rho[i] = r
        p[i] = floored_pressure(eos, r, rho0, c0, gamma, p_min)
        prepare_forces_one(rho, p, inv_rho, pr2, a, grad, gm, dim, i, pgm, shift)
        if q.shape[0] > 0:          # the fast path's packed rows, for its force pass
            q[i, 2 * dim] = r
            q[i, 2 * dim + 1] = pr2[i]
            q[i, 2 * dim + 2] = inv_rho[i]


@njit(cache=True, parallel=True)
def pressure_prepare(fl, prm, dim):
    """p = floored_pressure(rho) and the force pass's inputs, in one parallel pass."""
    rho = fl.rho
    p = fl.p
    inv_rho = fl.inv_rho
    pr2 = fl.pr2
    a = fl.a
    grad = fl.grad
    gm = fl.gm
    pgm = fl.pgm
    shift = fl.shift
    eos, rho0, c0, gamma, p_min = prm.eos, prm.rho0, prm.c0, prm.gamma, prm.p_min
    for i in prange(rho.shape[0]):
        p[i] = floored_pressure(eos, rho[i], rho0, c0, gamma, p_min)
        prepare_forces_one(rho, p, inv_rho, pr2, a, grad, gm, dim, i, pgm, shift)


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def force_pass(fl, nb, kern, walls, prm, dim):
    """Accelerations (pressure, artificial and laminar viscosity, gravity, walls) added to
    fl.a (zeroed by the caller), with inv_rho = 1/rho and pr2 = p/rho^2 given.
    ``fl.wall_power[i]`` receives the power the walls' pressure terms put into particle i (W).
    With ``prm.renormalised`` it also leaves the renormalised density gradient at these
    positions in ``fl.grad`` (``renormalise_one``), which the next step's continuity pass
    uses: one drift later, the same lag as the density the continuity pass reads."""
    x = fl.x
    v = fl.v
    rho = fl.rho
    p = fl.p
    inv_rho = fl.inv_rho
    pr2 = fl.pr2
    a_out = fl.a
    wall_power = fl.wall_power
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
    c0 = prm.c0
    alpha = prm.alpha
    nu = prm.nu
    g = prm.g
    av = 2.0 * alpha * c0 * hs     # Pi_ij = -av vr / ((r^2 + eps) (rho_i + rho_j)) for vr < 0
    eta_r = prm.riemann_eta        # > 0: the limited Riemann dissipation instead (loop-invariant)
    beta_min = prm.riemann_floor   # its linear floor (m/s)
    r_min = 1e-9 * H
    visc_w = prm.wall_alpha * c0 * hs * hs * 2.0
    zi = dim - 1
    # the renormalised density gradient for the next step's diffusion (zeroed by the caller)
    renorm = prm.renormalised
    grad = fl.grad
    gm = fl.gm
    # the renormalised pressure gradient for the walls' ghost regions (summed here, used below)
    wpg = prm.wall_pgrad
    pgrad = fl.pgrad
    pgm = fl.pgm
    near = fl.wall_near
    # particle shifting's sums (zeroed by the caller): the shift, the completeness, the band flag
    shift = fl.shift
    shifting = shift.shape[0] > 0
    surf = fl.surf
    band = dim + 1
    if wpg:
        # only a particle within H of a plane uses its gradient: pairs with neither skip it
        for i in prange(x.shape[0]):
            near[i] = near_a_plane(walls.planes, x[i], H, dim)
    for colour in range(2):
        for k in prange(colour_slabs(slab, colour)):
            lo, hi = slab_range(slab, colour, k)
            for i in range(lo, hi):
                ax = 0.0
                ay = 0.0
                az = 0.0
                rhoi = rho[i]
                pi_r2 = pr2[i]
                xi0 = x[i, 0]
                xi1 = x[i, 1]
                xi2 = x[i, 2] if dim == 3 else 0.0
                vi0 = v[i, 0]
                vi1 = v[i, 1]
                vi2 = v[i, 2] if dim == 3 else 0.0
                vol_i = m * inv_rho[i]     # (for the renormalised gradient)
                g0 = 0.0
                g1 = 0.0
                g2 = 0.0
                m00 = 0.0
                m01 = 0.0
                m11 = 0.0
                m02 = 0.0
                m12 = 0.0
                m22 = 0.0
                pg0 = 0.0
                pg1 = 0.0
                pg2 = 0.0
                pm00 = 0.0
                pm01 = 0.0
                pm11 = 0.0
                pm02 = 0.0
                pm12 = 0.0
                pm22 = 0.0
                pi_ = p[i]
                sh0 = 0.0           # particle shifting's sums for i
                sh1 = 0.0
                sh2 = 0.0
                shc = 0.0
                shb = 0.0
                surf_i = surf[i] if shifting else 1.0
                for jj in range(nnbr[i]):
                    j = nbr[i, jj]
                    r0 = xi0 - x[j, 0]
                    r1 = xi1 - x[j, 1]
                    r2 = (xi2 - x[j, 2]) if dim == 3 else 0.0
                    rr = r0 * r0 + r1 * r1 + r2 * r2
                    if rr >= H2:
                        continue
                    r = math.sqrt(rr)
                    f = kernel_f(kind, r, H, kc)       # grad_i W = -f r_ij
                    v0 = vi0 - v[j, 0]
                    v1 = vi1 - v[j, 1]
                    v2 = (vi2 - v[j, 2]) if dim == 3 else 0.0
                    vr = v0 * r0 + v1 * r1 + v2 * r2
                    if eta_r > 0.0:
                        # limited Riemann dissipation: 2 beta dU / (rho_i + rho_j),
                        # beta = min(max(eta dU, beta_min), c0)
                        du = -min(vr, 0.0) / max(r, r_min)
                        beta = min(max(eta_r * du, beta_min), c0)
                        coef = pi_r2 + pr2[j] + 2.0 * beta * du / (rhoi + rho[j])
                    else:
                        # artificial viscosity for approaching pairs only, branch-free: about
                        # half the pairs approach, in no order a branch predictor could learn
                        coef = pi_r2 + pr2[j] - av * min(vr, 0.0) / ((rr + eps) * (rhoi + rho[j]))
                    # a_i -= m coef grad_i W = + m coef f r_ij; a_j gets the opposite
                    sc = m * coef * f
                    ax += sc * r0
                    ay += sc * r1
                    az += sc * r2
                    bx = -sc * r0
                    by = -sc * r1
                    bz = -sc * r2
                    if nu > 0.0:
                        lw = nu * m * kernel_lap(kind, r, H, kc)
                        li = lw * inv_rho[j]
                        lj = lw * inv_rho[i]
                        ax -= li * v0
                        ay -= li * v1
                        az -= li * v2
                        bx += lj * v0
                        by += lj * v1
                        bz += lj * v2
                    a_out[j, 0] += bx
                    a_out[j, 1] += by
                    if dim == 3:
                        a_out[j, 2] += bz
                    if renorm:
                        # V_j (rho_j - rho_i) grad_i W_ij and V_j F r_ij (x) r_ij, and the same
                        # vectors for j with V_i (grad_j W_ji = +F r_ij, rho_i - rho_j)
                        # gm rows: the gradient's dim components, then xx, xy, yy (, xz, yz, zz)
                        vj = m * inv_rho[j]
                        dfr = -f * (rho[j] - rhoi)
                        g0 += vj * dfr * r0
                        g1 += vj * dfr * r1
                        q00 = f * r0 * r0
                        q01 = f * r0 * r1
                        q11 = f * r1 * r1
                        m00 += vj * q00
                        m01 += vj * q01
                        m11 += vj * q11
                        gm[j, 0] += vol_i * dfr * r0
                        gm[j, 1] += vol_i * dfr * r1
                        gm[j, dim] += vol_i * q00
                        gm[j, dim + 1] += vol_i * q01
                        gm[j, dim + 2] += vol_i * q11
                        if dim == 3:
                            g2 += vj * dfr * r2
                            q02 = f * r0 * r2
                            q12 = f * r1 * r2
                            q22 = f * r2 * r2
                            m02 += vj * q02
                            m12 += vj * q12
                            m22 += vj * q22
                            gm[j, 2] += vol_i * dfr * r2
                            gm[j, 6] += vol_i * q02
                            gm[j, 7] += vol_i * q12
                            gm[j, 8] += vol_i * q22
                    if shifting:
                        # V grad W (the shift's sum) and V W (the completeness), for i and
                        # for j (grad_i W_ij = -f r_ij = -grad_j W_ji)
                        w = kernel_w(kind, r, H, kc)
                        vj = m * inv_rho[j]
                        sh0 -= vj * f * r0
                        sh1 -= vj * f * r1
                        sh2 -= vj * f * r2
                        shc += vj * w
                        shift[j, 0] += vol_i * f * r0
                        shift[j, 1] += vol_i * f * r1
                        if dim == 3:
                            shift[j, 2] += vol_i * f * r2
                        shift[j, dim] += vol_i * w
                        if surf[j] < SHIFT_SURFACE:      # i is within H of the surface
                            shb = 1.0
                        if surf_i < SHIFT_SURFACE:
                            shift[j, band] = 1.0
                    if wpg and near[i] + near[j] > 0.0:
                        # V_j (p_j - p_i) grad_i W_ij and V_j F r_ij (x) r_ij, and j's
                        vj = m * inv_rho[j]
                        dfp = -f * (p[j] - pi_)
                        q00 = f * r0 * r0
                        q01 = f * r0 * r1
                        q11 = f * r1 * r1
                        pg0 += vj * dfp * r0
                        pg1 += vj * dfp * r1
                        pm00 += vj * q00
                        pm01 += vj * q01
                        pm11 += vj * q11
                        pgm[j, 0] += vol_i * dfp * r0
                        pgm[j, 1] += vol_i * dfp * r1
                        pgm[j, dim] += vol_i * q00
                        pgm[j, dim + 1] += vol_i * q01
                        pgm[j, dim + 2] += vol_i * q11
                        if dim == 3:
                            q02 = f * r0 * r2
                            q12 = f * r1 * r2
                            q22 = f * r2 * r2
                            pg2 += vj * dfp * r2
                            pm02 += vj * q02
                            pm12 += vj * q12
                            pm22 += vj * q22
                            pgm[j, 2] += vol_i * dfp * r2
                            pgm[j, 6] += vol_i * q02
                            pgm[j, 7] += vol_i * q12
                            pgm[j, 8] += vol_i * q22
                _, wx, wy, wz, pw, _ = plane_terms(walls, kern, x[i], vi0, vi1, vi2, rhoi,
                                                   pi_r2, p[i], g, visc_w, dim)
                wall_power[i] = m * pw
                if wpg:
                    pgm[i, 0] += pg0
                    pgm[i, 1] += pg1
                    pgm[i, dim] += pm00
                    pgm[i, dim + 1] += pm01
                    pgm[i, dim + 2] += pm11
                    if dim == 3:
                        pgm[i, 2] += pg2
                        pgm[i, 6] += pm02
                        pgm[i, 7] += pm12
                        pgm[i, 8] += pm22
                if shifting:
                    shift[i, 0] += sh0
                    shift[i, 1] += sh1
                    if dim == 3:
                        shift[i, 2] += sh2
                    shift[i, dim] += shc
                    if shb > 0.0:
                        shift[i, band] = 1.0
                a_out[i, 0] += ax + wx
                a_out[i, 1] += ay + wy
                if dim == 3:
                    a_out[i, 2] += az + wz
                a_out[i, zi] -= g
                if renorm:
                    gm[i, 0] += g0
                    gm[i, 1] += g1
                    gm[i, dim] += m00
                    gm[i, dim + 1] += m01
                    gm[i, dim + 2] += m11
                    if dim == 3:
                        gm[i, 2] += g2
                        gm[i, 6] += m02
                        gm[i, 7] += m12
                        gm[i, 8] += m22
    if shifting:
        w0 = kernel_w(kind, 0.0, H, kc)
        for i in prange(x.shape[0]):
            finish_shift_one(shift, surf, walls, H, m * inv_rho[i] * w0, x[i], dim, i,
                             prm.shift_walls)
    if renorm:
        eos, rho0, gamma = prm.eos, prm.rho0, prm.gamma
        for i in prange(x.shape[0]):
            renormalise_one(grad, gm, hydrostatic_density_gradient(eos, rho[i], rho0, c0, gamma, g),
                            dim, i)
    if wpg:
        # the walls' continuation of this pass's gradient, once every pair has been summed:
        # the horizontal part of -grad p / rho (its vertical part stays hydrostatic: the
        # class docstring). (Read one step late, from the last pass, the term fed the mode
        # it continues with a lag: at cfl 0.8 sloshing mode 1 grew, then broke up.)
        for i in prange(x.shape[0]):
            if near[i] > 0.0:
                continue_wall_gradient(pgrad, pgm, a_out, walls, kern, x[i], rho[i], p[i], g,
                                       dim, i)


@njit(cache=True, inline="always")
def near_a_plane(planes, xi, H, dim):
    """1.0 if xi lies within H of a wall plane, else 0.0 (the walls' pressure gradient: only
    such a particle uses its renormalised gradient)."""
    q = 0.0
    for kp in range(planes.shape[0]):
        if signed_distance(planes, kp, xi, dim) < H:
            q = 1.0
    return q


@njit(cache=True, inline="always")
def continue_wall_gradient(pgrad, pgm, a_out, walls, kern, xi, rho_i, p_i, g, dim, i):
    """The walls' continuation of particle i's renormalised pressure gradient (its sums in
    pgm, once every pair is in): the horizontal part of -grad p / rho, Psit(s) times its
    part tangential to the planes (``walls.tangential_gradient_terms``), added to a_out[i].
    None in tension and none on spray, whose pressure is 0: there the gradient is noise from
    a nearly empty support."""
    if p_i > 0.0:
        renormalise_one(pgrad, pgm, rho_i * g, dim, i)
        ir = 1.0 / rho_i
        d1 = (-pgrad[i, 1] * ir) if dim == 3 else 0.0
        tx, ty, tz = tangential_gradient_terms(walls, kern, xi, -pgrad[i, 0] * ir, d1, 0.0,
                                               dim)
        a_out[i, 0] += tx
        a_out[i, 1] += ty
        if dim == 3:
            a_out[i, 2] += tz


@njit(cache=True, inline="always")
def finish_shift_one(shift, surf, walls, H, self_w, xi, dim, i, wall_mode):
    """Turn particle i's pair sums (``force_pass``) into the shift's direction sum
    (``WCSPH.shifting``; the drift multiplies it by -shifting v_ref dt H^2 / h): the walls'
    missing volume (Gam) completes the completeness; within H of a plane the component along
    its normal goes (plane by plane; ``wall_mode`` indexes SHIFTING_WALLS: 1 "none", all of
    it; 2 "taper", the rest scaled by (s / H)^2 too); at the free surface
    (completeness < SHIFT_SURFACE) and within H of a surface particle of the last pass, all
    of it. Leaves the completeness in ``surf`` for the next pass."""
    planes = walls.planes
    tabs = walls.tabs
    c = shift[i, dim] + self_w
    s0 = shift[i, 0]
    s1 = shift[i, 1]
    s2 = shift[i, 2] if dim == 3 else 0.0
    for kp in range(planes.shape[0]):
        s = signed_distance(planes, kp, xi, dim)
        if not (s < H):
            continue
        c += table_lookup(tabs, GAM, s, H)
        if wall_mode == 1:
            s0 = 0.0
            s1 = 0.0
            s2 = 0.0
            continue
        if wall_mode == 2:
            # a shift that sets in smoothly with the distance: a step at s = H would crowd
            # the particles at the band's edge
            fac = max(s, 0.0) / H
            fac *= fac
            s0 *= fac
            s1 *= fac
            s2 *= fac
        # the wall's own pressure keeps a particle at its distance (completing the sum with
        # the mirror half-space's -Lam(s) n instead leaves a settled lattice 0.035 / dx off
        # balance at s = dx/2 -- the sum is discrete, Lam an integral -- and a still tank
        # flows). Plane by plane: exact where planes meet at right angles; where a flap meets
        # the floor at an angle part of the first plane's component comes back with the
        # second's removal, and that relieves the hinge (the flap_large_angle hard case at the
        # fast preset: 5.5 % compression against 10.1 % without shifting; removing both
        # exactly, with orthonormalised normals, gave 10.3 %)
        n0 = planes[kp, N0]
        n1 = planes[kp, N0 + 1]
        n2 = planes[kp, N0 + 2] if dim == 3 else 0.0
        sn = s0 * n0 + s1 * n1 + s2 * n2
        s0 -= sn * n0
        s1 -= sn * n1
        s2 -= sn * n2
    if c < SHIFT_SURFACE or shift[i, dim + 1] > 0.0:
        # near the free surface the sum is the cut support's, not disorder: it would push the
        # particles out through the surface (a settled tank's second row: 0.08 dx a step at
        # shifting 1). (Shifting along the surface needs a normal independent of this sum.)
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
    shift[i, 0] = s0
    shift[i, 1] = s1
    surf[i] = c
    if dim == 3:
        shift[i, 2] = s2


@njit(cache=True, parallel=True)
def summation_pass(fl, nb, kern, walls, prm, dim):
    """rho_i = sum_j m W_ij + rho0 Gam (the source paper's eq. 5 with the walls' missing
    kernel volume filled in)."""
    x = fl.x
    rho_out = fl.rho
    nbr = nb.nbr
    nnbr = nb.nnbr
    slab = nb.slab
    kind = kern.kind
    kc = kern.c
    H = kern.H
    H2 = H * H
    m = prm.mass
    rho0 = prm.rho0
    n = x.shape[0]
    for i in prange(n):
        rho_out[i] = 0.0
    for colour in range(2):
        for k in prange(colour_slabs(slab, colour)):
            lo, hi = slab_range(slab, colour, k)
            for i in range(lo, hi):
                acc = m * kernel_w(kind, 0.0, H, kc)
                for jj in range(nnbr[i]):
                    j = nbr[i, jj]
                    rr = 0.0
                    for d in range(dim):
                        t = x[i, d] - x[j, d]
                        rr += t * t
                    if rr < H2:
                        w = m * kernel_w(kind, math.sqrt(rr), H, kc)
                        acc += w
                        rho_out[j] += w
                _, _, _, _, _, gam = plane_terms(walls, kern, x[i], 0.0, 0.0, 0.0, rho0, 0.0,
                                                 0.0, 0.0, 0.0, dim)
                rho_out[i] += acc + rho0 * gam


@njit(cache=True, parallel=True)
def kick_absorb_check(fl, dom, mass, dt, dim, stats):
    """Closing half kick, the absorbing zone (v *= exp(-sigma(x) dt), sigma = sigma_max
    ((x - x0)/(x1 - x0))^2), the step report (``base.S_*``) and the divergence check (first
    particle with a non-finite state or outside the tank; the vertical top is open), in one
    parallel pass. The state update is per particle, so it is the same for any thread count."""
    x = fl.x
    v = fl.v
    a = fl.a
    rho = fl.rho
    wall_power = fl.wall_power
    tank_lo = dom.tank_lo
    tank_hi = dom.tank_hi
    margin = dom.margin
    n = x.shape[0]
    half = 0.5 * dt
    x0 = dom.absorber[0]
    x1 = dom.absorber[1]
    smax = dom.absorber[2]
    removed = 0.0
    vmax2 = 0.0
    amax2 = 0.0
    power = 0.0
    bad = n
    for i in prange(n):
        s_v = 0.0
        s_a = 0.0
        for d in range(dim):
            v[i, d] += half * a[i, d]
            s_a += a[i, d] * a[i, d]
        if smax > 0.0 and x[i, 0] > x0:
            q = min((x[i, 0] - x0) / (x1 - x0), 1.0)
            f = math.exp(-smax * q * q * dt)
            v2 = 0.0
            for d in range(dim):
                v2 += v[i, d] * v[i, d]
                v[i, d] *= f
            removed += 0.5 * mass * v2 * (1.0 - f * f)
        ok = math.isfinite(rho[i])
        for d in range(dim):
            s_v += v[i, d] * v[i, d]
            ok = ok and math.isfinite(x[i, d]) and math.isfinite(v[i, d])
            ok = ok and x[i, d] >= tank_lo[d] - margin
            if d < dim - 1:
                ok = ok and x[i, d] <= tank_hi[d] + margin
        if not ok:
            bad = min(bad, i)
        vmax2 = max(vmax2, s_v)
        amax2 = max(amax2, s_a)
        power += wall_power[i]
    stats[S_ABSORBED] = removed
    stats[S_VMAX] = math.sqrt(vmax2)
    stats[S_AMAX] = math.sqrt(amax2)
    stats[S_WALL_POWER] = power
    stats[S_BAD] = bad if bad < n else -1


@njit(cache=True)
def continuity_step(fl, nb, kern, walls, prm, dom, dt, dim, stats):
    """The rest of a step after kick_drift (and the list rebuild), continuity density."""
    continuity_pass(fl, nb, kern, walls, prm, dim)
    update_density_pressure(fl, prm, dt, dim)
    force_pass(fl, nb, kern, walls, prm, dim)
    kick_absorb_check(fl, dom, prm.mass, dt, dim, stats)


@njit(cache=True)
def summation_step(fl, nb, kern, walls, prm, dom, dt, dim, stats):
    """The rest of a step after kick_drift (and the list rebuild), summation density."""
    summation_pass(fl, nb, kern, walls, prm, dim)
    pressure_prepare(fl, prm, dim)
    force_pass(fl, nb, kern, walls, prm, dim)
    kick_absorb_check(fl, dom, prm.mass, dt, dim, stats)


# ------------------------------------------------------------------------ the fast path
# The presets' configuration -- continuity density, artificial viscosity, the hydrostatic
# delta correction, no laminar viscosity, with or without shifting and the walls' renormalised
# pressure gradient -- has pair loops of its own. The general passes read their options at run
# time, and Numba compiles each prange body as a function of its own, to which those options
# are run-time arguments: every optional term's branches, sums and scatters (and the 3-D
# components) stay live in its pair loop. These loops are the general ones with those removed,
# the dimension and shifting compile-time switches, and the walls' terms in a loop of their
# own (the same formulas; their trajectories agree to round-off, tests/unit/test_forces.py):
# the fast preset's 2-D solver step ran ~1.5x faster (docs/results.md, "The 2-D fast path").
# (Specialising the general passes by argument type instead compiled them once per
# combination of options, 60-70 s each.) Two changes of the data on top (docs/results.md,
# "The fast path's pairs within H"): the continuity pass leaves the pairs within H with their
# kernel factors (``Pairs``), so the force pass, at the same positions, neither tests
# distances nor evaluates the kernel again; and both read a neighbour's values from one packed
# row (``Fluid.q``) instead of five arrays.
@njit(cache=True, parallel=True, fastmath=FASTMATH)
def continuity_pass_fast(fl, nb, kern, walls, prm, pairs, dim_on):
    """``continuity_pass`` for the fast path (hydrostatic delta correction; at delta 0 its
    term adds exact zeros), in ``dim_on.ndim`` dimensions (a zero-size array: each dimension
    compiles apart, its third components gone in 2-D). Leaves the pairs within H and their
    kernel factors in ``pairs`` for the force pass, which sees the same positions (the Verlet
    lists' other ~30 % lie in the skin). Reads the neighbours from the packed rows ``fl.q``."""
    x = fl.x
    v = fl.v
    rho = fl.rho
    p = fl.p
    drho_out = fl.drho
    q = fl.q
    nbr = nb.nbr
    nnbr = nb.nnbr
    slab = nb.slab
    kind = kern.kind
    kc = kern.c
    H = kern.H
    H2 = H * H
    m = prm.mass
    g = prm.g
    dcoef = prm.delta * prm.h * prm.c0 * 2.0 * m
    pj = pairs.j
    pf = pairs.f
    pn = pairs.n
    for colour in range(2):
        for k in prange(colour_slabs(slab, colour)):
            D = dim_on.ndim                 # (read in the body: see force_pass_fast)
            lo, hi = slab_range(slab, colour, k)
            for i in range(lo, hi):
                dr = 0.0
                xi0 = q[i, 0]
                xi1 = q[i, 1]
                xi2 = q[i, 2] if D == 3 else 0.0
                vi0 = q[i, D]
                vi1 = q[i, D + 1]
                vi2 = q[i, D + 2] if D == 3 else 0.0
                rhoi = q[i, 2 * D]
                hydi = q[i, 2 * D + 1]
                iri = q[i, 2 * D + 2]
                c = 0
                for jj in range(nnbr[i]):
                    j = nbr[i, jj]
                    r0 = xi0 - q[j, 0]
                    r1 = xi1 - q[j, 1]
                    r2 = xi2 - q[j, 2] if D == 3 else 0.0
                    rr = r0 * r0 + r1 * r1 + r2 * r2
                    f = kernel_f_free(kind, math.sqrt(rr), H, kc)       # grad_i W = -f r_ij
                    # (branch-free: the listed pairs beyond H come in no order a branch
                    # predictor could learn; there f = 0 and the terms add zeros)
                    pj[i, c] = j
                    pf[i, c] = f
                    c += rr < H2
                    vr = (vi0 - q[j, D]) * r0 + (vi1 - q[j, D + 1]) * r1
                    if D == 3:
                        vr += (vi2 - q[j, D + 2]) * r2
                    cont = m * f * vr
                    dj = -cont
                    dr -= cont
                    # less the hydrostatic difference between their heights
                    rz = r2 if D == 3 else r1
                    diff = q[j, 2 * D] - rhoi - 0.5 * (hydi + q[j, 2 * D + 1]) * rz
                    dr += dcoef * diff * f * q[j, 2 * D + 2]
                    dj -= dcoef * diff * f * iri
                    drho_out[j] += dj
                pn[i] = c
                drho_out[i] += dr
    # the walls' terms in a loop of their own: inlined, they made a bare pair loop 1.36x slower
    for i in prange(x.shape[0]):
        D = dim_on.ndim
        vz = v[i, 2] if D == 3 else 0.0
        w_dr, _, _, _, _, _ = plane_terms(walls, kern, x[i], v[i, 0], v[i, 1], vz, rho[i], 0.0,
                                          p[i], g, 0.0, D)
        drho_out[i] += w_dr


@njit(cache=True, inline="always")
def pack_row(q, x, v, rho, col, inv_rho, dim, i):
    """Particle i's packed row (``Fluid.q``), with ``col`` (hyd or pr2) after rho."""
    for d in range(dim):
        q[i, d] = x[i, d]
        q[i, dim + d] = v[i, d]
    q[i, 2 * dim] = rho[i]
    q[i, 2 * dim + 1] = col[i]
    q[i, 2 * dim + 2] = inv_rho[i]


@njit(cache=True, parallel=True)
def pack_rows(fl, col, dim):
    """The fast path's packed rows (``Fluid.q``) from the arrays, with ``col`` (hyd or pr2)."""
    q = fl.q
    x = fl.x
    v = fl.v
    rho = fl.rho
    inv_rho = fl.inv_rho
    for i in prange(q.shape[0]):
        pack_row(q, x, v, rho, col, inv_rho, dim, i)


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def pairs_within(x, nb, kern, pairs, dim):
    """The pairs within H and their kernel factors, as ``continuity_pass_fast`` leaves them
    (for a force pass without a continuity pass before it: ``WCSPHStep.evaluate``)."""
    nbr = nb.nbr
    nnbr = nb.nnbr
    kind = kern.kind
    kc = kern.c
    H = kern.H
    H2 = H * H
    pj = pairs.j
    pf = pairs.f
    pn = pairs.n
    for i in prange(x.shape[0]):
        c = 0
        for jj in range(nnbr[i]):
            j = nbr[i, jj]
            rr = 0.0
            for d in range(dim):
                t = x[i, d] - x[j, d]
                rr += t * t
            if rr >= H2:
                continue
            pj[i, c] = j
            pf[i, c] = kernel_f(kind, math.sqrt(rr), H, kc)
            c += 1
        pn[i] = c


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def force_pass_fast(fl, nb, kern, walls, prm, shift_on, pg_on, pairs, dim_on):
    """``force_pass`` for the fast path (artificial viscosity; particle shifting's sums where
    it is on), over the pairs within H that ``continuity_pass_fast`` (or ``pairs_within``) left
    in ``pairs``: no distance test, no kernel gradient to evaluate again (``nb`` gives the
    slabs). ``shift_on`` and ``dim_on`` are zero-size arrays whose rank is the switch
    (``shift_on`` and ``pg_on``, the walls' renormalised pressure gradient: 2 on, 1 off;
    ``dim_on``: the dimension), read inside the ``prange`` bodies so
    that each combination compiles apart -- as a run-time branch the shifting sums made the
    fast preset's force pass 1.2x slower. Reads the neighbours from the packed rows ``fl.q``."""
    x = fl.x
    v = fl.v
    rho = fl.rho
    p = fl.p
    inv_rho = fl.inv_rho
    q = fl.q
    pr2 = fl.pr2
    a_out = fl.a
    wall_power = fl.wall_power
    shift = fl.shift
    surf = fl.surf
    pgrad = fl.pgrad
    pgm = fl.pgm
    near = fl.wall_near
    pj = pairs.j
    pf = pairs.f
    pn = pairs.n
    slab = nb.slab
    kind = kern.kind
    kc = kern.c
    H = kern.H
    hs = prm.h
    eps = VISC_EPS * hs * hs
    m = prm.mass
    g = prm.g
    av = 2.0 * prm.alpha * prm.c0 * hs
    visc_w = prm.wall_alpha * prm.c0 * hs * hs * 2.0
    if pg_on.ndim == 2:
        # the walls' renormalised pressure gradient (as force_pass): only a particle within H
        # of a plane uses it, so pairs with neither skip its sums
        for i in prange(x.shape[0]):
            near[i] = near_a_plane(walls.planes, x[i], H, dim_on.ndim)
    for colour in range(2):
        for k in prange(colour_slabs(slab, colour)):
            shifting = shift_on.ndim == 2      # (read in the body: see above)
            wpg = pg_on.ndim == 2
            D = dim_on.ndim
            lo, hi = slab_range(slab, colour, k)
            for i in range(lo, hi):
                ax = 0.0
                ay = 0.0
                az = 0.0
                xi0 = q[i, 0]
                xi1 = q[i, 1]
                xi2 = q[i, 2] if D == 3 else 0.0
                vi0 = q[i, D]
                vi1 = q[i, D + 1]
                vi2 = q[i, D + 2] if D == 3 else 0.0
                rhoi = q[i, 2 * D]
                pi_r2 = q[i, 2 * D + 1]
                vol_i = m * q[i, 2 * D + 2]
                sh0 = 0.0
                sh1 = 0.0
                sh2 = 0.0
                shc = 0.0
                shb = 0.0
                surf_i = surf[i] if shifting else 1.0
                pg0 = 0.0
                pg1 = 0.0
                pg2 = 0.0
                pm00 = 0.0
                pm01 = 0.0
                pm11 = 0.0
                pm02 = 0.0
                pm12 = 0.0
                pm22 = 0.0
                pi_ = p[i] if wpg else 0.0
                near_i = near[i] if wpg else 0.0
                for jj in range(pn[i]):
                    j = pj[i, jj]
                    f = pf[i, jj]                      # grad_i W = -f r_ij
                    r0 = xi0 - q[j, 0]
                    r1 = xi1 - q[j, 1]
                    r2 = xi2 - q[j, 2] if D == 3 else 0.0
                    rr = r0 * r0 + r1 * r1 + r2 * r2
                    vr = (vi0 - q[j, D]) * r0 + (vi1 - q[j, D + 1]) * r1
                    if D == 3:
                        vr += (vi2 - q[j, D + 2]) * r2
                    coef = (pi_r2 + q[j, 2 * D + 1]
                            - av * min(vr, 0.0) / ((rr + eps) * (rhoi + q[j, 2 * D])))
                    sc = m * coef * f
                    ax += sc * r0
                    ay += sc * r1
                    a_out[j, 0] -= sc * r0
                    a_out[j, 1] -= sc * r1
                    if D == 3:
                        az += sc * r2
                        a_out[j, 2] -= sc * r2
                    if shifting:
                        w = kernel_w(kind, math.sqrt(rr), H, kc)
                        vj = m * q[j, 2 * D + 2]
                        sh0 -= vj * f * r0
                        sh1 -= vj * f * r1
                        shc += vj * w
                        shift[j, 0] += vol_i * f * r0
                        shift[j, 1] += vol_i * f * r1
                        if D == 3:
                            sh2 -= vj * f * r2
                            shift[j, 2] += vol_i * f * r2
                        shift[j, D] += vol_i * w
                        if surf[j] < SHIFT_SURFACE:
                            shb = 1.0
                        if surf_i < SHIFT_SURFACE:
                            shift[j, D + 1] = 1.0
                    if wpg:
                        if near_i + near[j] > 0.0:
                            # V_j (p_j - p_i) grad_i W_ij and V_j F r_ij (x) r_ij, and j's
                            vj = m * q[j, 2 * D + 2]
                            dfp = -f * (p[j] - pi_)
                            q00 = f * r0 * r0
                            q01 = f * r0 * r1
                            q11 = f * r1 * r1
                            pg0 += vj * dfp * r0
                            pg1 += vj * dfp * r1
                            pm00 += vj * q00
                            pm01 += vj * q01
                            pm11 += vj * q11
                            pgm[j, 0] += vol_i * dfp * r0
                            pgm[j, 1] += vol_i * dfp * r1
                            pgm[j, D] += vol_i * q00
                            pgm[j, D + 1] += vol_i * q01
                            pgm[j, D + 2] += vol_i * q11
                            if D == 3:
                                q02 = f * r0 * r2
                                q12 = f * r1 * r2
                                q22 = f * r2 * r2
                                pg2 += vj * dfp * r2
                                pm02 += vj * q02
                                pm12 += vj * q12
                                pm22 += vj * q22
                                pgm[j, 2] += vol_i * dfp * r2
                                pgm[j, 6] += vol_i * q02
                                pgm[j, 7] += vol_i * q12
                                pgm[j, 8] += vol_i * q22
                if wpg:
                    pgm[i, 0] += pg0
                    pgm[i, 1] += pg1
                    pgm[i, D] += pm00
                    pgm[i, D + 1] += pm01
                    pgm[i, D + 2] += pm11
                    if D == 3:
                        pgm[i, 2] += pg2
                        pgm[i, 6] += pm02
                        pgm[i, 7] += pm12
                        pgm[i, 8] += pm22
                if shifting:
                    shift[i, 0] += sh0
                    shift[i, 1] += sh1
                    if D == 3:
                        shift[i, 2] += sh2
                    shift[i, D] += shc
                    if shb > 0.0:
                        shift[i, D + 1] = 1.0
                a_out[i, 0] += ax
                a_out[i, 1] += ay
                if D == 3:
                    a_out[i, 2] += az
    for i in prange(x.shape[0]):         # the walls, as in continuity_pass_fast
        D = dim_on.ndim
        vz = v[i, 2] if D == 3 else 0.0
        _, wx, wy, wz, pw, _ = plane_terms(walls, kern, x[i], v[i, 0], v[i, 1], vz, rho[i],
                                           pr2[i], p[i], g, visc_w, D)
        wall_power[i] = m * pw
        a_out[i, 0] += wx
        if D == 3:
            a_out[i, 1] += wy
            a_out[i, 2] += wz - g
        else:
            a_out[i, 1] += wy - g
    if pg_on.ndim == 2:
        # the walls' continuation of this pass's gradient (as force_pass)
        for i in prange(x.shape[0]):
            if near[i] > 0.0:
                continue_wall_gradient(pgrad, pgm, a_out, walls, kern, x[i], rho[i], p[i], g,
                                       dim_on.ndim, i)
    if shift.shape[0] > 0:
        w0 = kernel_w(kind, 0.0, H, kc)
        for i in prange(x.shape[0]):
            finish_shift_one(shift, surf, walls, H, m * inv_rho[i] * w0, x[i], dim_on.ndim, i,
                             prm.shift_walls)


@njit(cache=True)
def continuity_step_fast(fl, nb, kern, walls, prm, dom, dt, shift_on, pg_on, dim_on, pairs,
                         stats):
    """``continuity_step`` on the fast passes."""
    dim = dim_on.ndim
    continuity_pass_fast(fl, nb, kern, walls, prm, pairs, dim_on)
    update_density_pressure(fl, prm, dt, dim)
    force_pass_fast(fl, nb, kern, walls, prm, shift_on, pg_on, pairs, dim_on)
    kick_absorb_check(fl, dom, prm.mass, dt, dim, stats)


__all__ = ["WCSPH", "WCSPHStep", "Fluid", "Params", "Pairs", "N_STATS"]
