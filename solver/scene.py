"""``Scene``: a plain, validated description of one simulation.

A scene holds geometry (the tank box), fluid blocks, planes with their motions, physical and
numerical parameters, the dimension ``dim`` and particle spacing ``dx``. It also declares the
physics it uses (density diffusion, laminar viscosity, absorbing zone) so the solver runs only
what the scene asks for. Coordinates: x along the tank from the back wall (for a wave machine,
from the paddle's rest position), the last coordinate vertical, up from the floor.
Validation happens here, before any allocation or compilation.
"""
import math
from dataclasses import dataclass, field, replace

from .eos import EOS
from .kernels import KERNELS
from .motion import ROTATE, Motion, Static


def _check_range(name, value, lo=None, hi=None, lo_open=False, hi_open=False):
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if ok and lo is not None:
        ok = value > lo if lo_open else value >= lo
    if ok and hi is not None:
        ok = value < hi if hi_open else value <= hi
    if not ok:
        lo_s = "" if lo is None else (f"> {lo}" if lo_open else f">= {lo}")
        hi_s = "" if hi is None else (f"< {hi}" if hi_open else f"<= {hi}")
        rng = " and ".join(s for s in (lo_s, hi_s) if s)
        raise ValueError(f"{name} must be a finite number {rng}, got {value!r}")


def _vec(name, value, dim):
    try:
        t = tuple(float(c) for c in value)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of {dim} numbers, got {value!r}") from None
    if len(t) != dim or not all(math.isfinite(c) for c in t):
        raise ValueError(f"{name} must be {dim} finite numbers, got {value!r}")
    return t


@dataclass(frozen=True)
class FluidBlock:
    """An axis-aligned block of fluid filled on a lattice of spacing dx. ``surface(x)``
    (optional) is an elevation (m) added to the block's top as a function of x (standing wave)."""
    lo: tuple
    hi: tuple
    surface: callable = None
    velocity: tuple = None


@dataclass(frozen=True)
class Plane:
    """A wall: a point on it, its unit normal pointing into the fluid, and its motion.
    For a rotating motion the point is the hinge; for a translation the plane moves along its
    normal."""
    point: tuple
    normal: tuple
    motion: Motion = field(default_factory=Static)
    name: str = ""


@dataclass(frozen=True)
class Absorber:
    """Damping zone x_start < x < x_end where v relaxes as exp(-sigma t),
    sigma = sigma_max ((x - x_start)/(x_end - x_start))^2 (1/s)."""
    x_start: float
    x_end: float
    sigma_max: float


@dataclass(frozen=True)
class Physics:
    """Physical and numerical parameters.

    rho0: rest density (kg/m^3). g: gravity (m/s^2). c0: sound speed (m/s); ``None`` means
    ``c0_factor * v_ref`` of the scene (physics.md section 7: c0 >= 10 v_max keeps density errors
    near 1 %). eos: "tait" or "linear". kernel: "wendland" or "muller" (the paper's set).
    support: kernel support radius over dx (H = support * dx). alpha: Monaghan artificial
    viscosity. nu: kinematic viscosity (m^2/s; 0 switches the laminar term off -- at tank scale
    it is negligible next to alpha, physics.md section 8). delta: density diffusion (delta-SPH;
    0 switches it off). density: "continuity" or "summation" (the paper's eq. 5). c_R: restitution
    of the collision safety net (the paper's 0.5). cfl: acoustic Courant number.
    """
    rho0: float = 1000.0
    g: float = 9.81
    c0: float = None
    c0_factor: float = 10.0
    eos: str = "tait"
    gamma: float = 7.0
    kernel: str = "wendland"
    support: float = 3.0
    alpha: float = 0.02
    nu: float = 0.0
    delta: float = 0.1
    density: str = "continuity"
    c_R: float = 0.5
    cfl: float = 0.4

    def validate(self):
        _check_range("rho0", self.rho0, 0, lo_open=True)
        _check_range("g", self.g, 0)
        if self.c0 is not None:
            _check_range("c0", self.c0, 0, lo_open=True)
        _check_range("c0_factor", self.c0_factor, 1, 200)
        if self.eos not in EOS:
            raise ValueError(f"eos must be one of {sorted(EOS)}, got {self.eos!r}")
        _check_range("gamma", self.gamma, 1, 10)
        if self.kernel not in KERNELS:
            raise ValueError(f"kernel must be one of {sorted(KERNELS)}, got {self.kernel!r}")
        _check_range("support", self.support, 1.5, 5.0)
        _check_range("alpha", self.alpha, 0, 2)
        _check_range("nu", self.nu, 0, 10)
        _check_range("delta", self.delta, 0, 1)
        if self.density not in ("continuity", "summation"):
            raise ValueError(f"density must be 'continuity' or 'summation', got {self.density!r}")
        _check_range("c_R", self.c_R, 0, 1)
        _check_range("cfl", self.cfl, 0, 0.5, lo_open=True)


@dataclass(frozen=True)
class Scene:
    """Everything a ``Simulation`` needs. Build one with ``solver.scenes``.

    tank_lo / tank_hi: the container (m); a particle outside it (horizontally, or below the floor)
    is an error. The top is open. depth: still-water depth (m) for surface diagnostics.
    v_ref: the scene's characteristic fluid speed (m/s), which sets c0. probes: x positions (m)
    of surface-elevation probes. meta: builder arguments and derived quantities, for reports."""
    name: str
    dim: int
    dx: float
    tank_lo: tuple
    tank_hi: tuple
    fluid: tuple
    planes: tuple
    physics: Physics = field(default_factory=Physics)
    absorber: Absorber = None
    depth: float = None
    v_ref: float = 1.0
    probes: tuple = ()
    meta: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        if self.dim not in (2, 3) or isinstance(self.dim, bool):
            raise ValueError(f"dim must be 2 or 3, got {self.dim!r}")
        _check_range("dx", self.dx, 0, lo_open=True)
        lo = _vec("tank_lo", self.tank_lo, self.dim)
        hi = _vec("tank_hi", self.tank_hi, self.dim)
        if any(b <= a for a, b in zip(lo, hi)):
            raise ValueError(f"tank_hi must exceed tank_lo in every axis, got {lo} and {hi}")
        ext = min(b - a for a, b in zip(lo, hi))
        if self.dx > ext / 4:
            raise ValueError(f"dx must be at most a quarter of the smallest tank extent "
                             f"({ext / 4:.4g} m), got {self.dx!r}")
        self.physics.validate()
        _check_range("v_ref", self.v_ref, 0, lo_open=True)
        if not self.fluid:
            raise ValueError("fluid must hold at least one FluidBlock")
        for b in self.fluid:
            blo = _vec("fluid block lo", b.lo, self.dim)
            bhi = _vec("fluid block hi", b.hi, self.dim)
            if any(q <= p for p, q in zip(blo, bhi)):
                raise ValueError(f"fluid block hi must exceed lo, got {blo} and {bhi}")
            if any(p < a - 1e-12 for p, a in zip(blo, lo)) or any(q > c + 1e-12 for q, c in zip(bhi, hi)):
                raise ValueError(f"fluid block {blo}..{bhi} lies outside the tank {lo}..{hi}")
            if any(q - p < self.dx for p, q in zip(blo, bhi)):
                raise ValueError(f"fluid block {blo}..{bhi} is thinner than dx={self.dx}")
        if not self.planes:
            raise ValueError("planes must hold at least one Plane (a floor)")
        for pl in self.planes:
            _vec(f"plane {pl.name!r} point", pl.point, self.dim)
            nrm = _vec(f"plane {pl.name!r} normal", pl.normal, self.dim)
            if abs(math.sqrt(sum(c * c for c in nrm)) - 1) > 1e-9:
                raise ValueError(f"plane {pl.name!r} normal must be a unit vector, got {nrm}")
            if not isinstance(pl.motion, Motion):
                raise ValueError(f"plane {pl.name!r} motion must be a solver.motion.Motion")
            if pl.motion.kind == ROTATE and abs(nrm[self.dim - 1]) > 1e-9:
                raise ValueError(f"plane {pl.name!r}: a rotating wall must start vertical")
        if self.absorber is not None:
            a = self.absorber
            _check_range("absorber.x_start", a.x_start, lo[0], hi[0])
            _check_range("absorber.x_end", a.x_end, a.x_start, hi[0] + 1e-12, lo_open=True)
            _check_range("absorber.sigma_max", a.sigma_max, 0)
        if self.depth is not None:
            _check_range("depth", self.depth, 0, hi[-1] - lo[-1], lo_open=True)
        for xp in self.probes:
            _check_range("probe x", xp, lo[0], hi[0])

    @property
    def H(self):
        """Kernel support radius (m)."""
        return self.physics.support * self.dx

    @property
    def h(self):
        """Smoothing length h = H/2 (m)."""
        return 0.5 * self.H

    @property
    def c0(self):
        """Sound speed (m/s)."""
        ph = self.physics
        return ph.c0 if ph.c0 is not None else ph.c0_factor * self.v_ref

    @property
    def width(self):
        """Tank width (m) across the flow in 3-D; 1 (unit span) in 2-D."""
        return 1.0 if self.dim == 2 else self.tank_hi[1] - self.tank_lo[1]

    def with_physics(self, **changes):
        """A copy with some Physics fields changed (validated)."""
        return replace(self, physics=replace(self.physics, **changes))
