"""``Scene``: a plain, validated description of one simulation.

A scene holds geometry (the tank box), fluid blocks, planes with their motions, the physical
constants (``Physics``), the SPH scheme with its numerical settings (``solver.schemes``), the
dimension ``dim`` and particle spacing ``dx``. It declares what it needs (the scheme, an
absorbing zone, laminar viscosity) so the solver runs only that. Coordinates: x along the tank from the back wall (for a wave machine,
from the paddle's rest position), the last coordinate vertical, up from the floor.
Validation happens here, before any allocation or compilation.
"""
import math
from dataclasses import dataclass, field, fields, replace

from .checks import check_dim, check_keys, check_range
from .checks import check_vec as _vec
from .motion import ROTATE, Motion, Static
from .schemes import SchemeSettings, WCSPH
from .theory import G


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
    """Physical constants of the fluid and the world (the numerical settings belong to the
    scene's scheme, ``solver.schemes``).

    Parameters
    ----------
    rho0 : float
        Rest density (kg/m^3).
    g : float
        Gravity (m/s^2), pointing down the last axis.
    nu : float
        Kinematic viscosity (m^2/s) of the laminar term; 0 switches it off. Water's is 1e-6;
        at tank scale it is negligible next to a weakly compressible scheme's artificial
        viscosity (docs/physics.md, "Viscosity").
    """
    rho0: float = 1000.0
    g: float = G
    nu: float = 0.0

    def validate(self):
        check_range("rho0", self.rho0, 0, lo_open=True)
        check_range("g", self.g, 0)
        check_range("nu", self.nu, 0, 10)


def physics_from(spec):
    """A ``Physics`` from None (the defaults), a ``Physics`` or a dict of its fields."""
    if spec is None:
        return Physics()
    if isinstance(spec, Physics):
        return spec
    if isinstance(spec, dict):
        check_keys("physics", spec, [f.name for f in fields(Physics)])
        return Physics(**spec)
    raise ValueError(f"physics must be a Physics, a dict or None, got {type(spec).__name__}")


@dataclass(frozen=True)
class Scene:
    """Everything a ``Simulation`` needs. Build one with ``solver.scenes``.

    Parameters
    ----------
    name : str
        What the scene is (reports, the settled-state cache key).
    dim : int
        2 (a vertical x-z slice of unit span) or 3.
    dx : float
        Particle spacing (m).
    tank_lo, tank_hi : tuple
        The container (m); a particle outside it (horizontally, or below the floor) is an
        error. The top is open.
    fluid : tuple of FluidBlock
    planes : tuple of Plane
        The walls, each with its motion.
    physics : Physics
        Physical constants (rho0, g, nu).
    scheme : SchemeSettings
        The SPH scheme and its numerical settings (``solver.schemes``; default ``WCSPH()``).
    absorber : Absorber or None
        A damping zone in front of the far wall.
    depth : float or None
        Still-water depth (m) for the surface diagnostics.
    v_ref : float
        The scene's characteristic fluid speed (m/s); a weakly compressible scheme sets its
        sound speed from it.
    probes : tuple
        x positions (m) of surface-elevation probes.
    meta : dict
        Builder arguments and derived quantities, for reports.
    """
    name: str
    dim: int
    dx: float
    tank_lo: tuple
    tank_hi: tuple
    fluid: tuple
    planes: tuple
    physics: Physics = field(default_factory=Physics)
    scheme: SchemeSettings = field(default_factory=WCSPH)
    absorber: Absorber = None
    depth: float = None
    v_ref: float = 1.0
    probes: tuple = ()
    meta: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        check_dim(self.dim)
        check_range("dx", self.dx, 0, lo_open=True)
        lo = _vec("tank_lo", self.tank_lo, self.dim)
        hi = _vec("tank_hi", self.tank_hi, self.dim)
        if any(b <= a for a, b in zip(lo, hi)):
            raise ValueError(f"tank_hi must exceed tank_lo in every axis, got {lo} and {hi}")
        ext = min(b - a for a, b in zip(lo, hi))
        if self.dx > ext / 4:
            raise ValueError(f"dx must be at most a quarter of the smallest tank extent "
                             f"({ext / 4:.4g} m), got {self.dx!r}")
        if not isinstance(self.physics, Physics):
            raise ValueError(f"physics must be a solver.Physics, got {type(self.physics).__name__}")
        self.physics.validate()
        if not isinstance(self.scheme, SchemeSettings):
            raise ValueError(f"scheme must be a solver.schemes setting (e.g. WCSPH()), got "
                             f"{type(self.scheme).__name__}")
        self.scheme.validate()
        check_range("v_ref", self.v_ref, 0, lo_open=True)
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
            check_range("absorber.x_start", a.x_start, lo[0], hi[0])
            check_range("absorber.x_end", a.x_end, a.x_start, hi[0] + 1e-12, lo_open=True)
            check_range("absorber.sigma_max", a.sigma_max, 0)
        if self.depth is not None:
            check_range("depth", self.depth, 0, hi[-1] - lo[-1], lo_open=True)
        for xp in self.probes:
            check_range("probe x", xp, lo[0], hi[0])

    @property
    def H(self):
        """Kernel support radius (m): ``scheme.support`` particle spacings."""
        return self.scheme.support * self.dx

    @property
    def h(self):
        """Smoothing length h = H/2 (m)."""
        return 0.5 * self.H

    @property
    def width(self):
        """Tank width (m) across the flow in 3-D; 1 (unit span) in 2-D."""
        return 1.0 if self.dim == 2 else self.tank_hi[1] - self.tank_lo[1]

    def with_physics(self, **changes):
        """A copy with some Physics fields changed (validated)."""
        check_keys("physics", changes, [f.name for f in fields(Physics)])
        return replace(self, physics=replace(self.physics, **changes))

    def with_scheme(self, **changes):
        """A copy with some of the scheme's settings changed (validated)."""
        check_keys(f"scheme {type(self.scheme).__name__}", changes,
                   [f.name for f in fields(self.scheme)])
        return replace(self, scheme=replace(self.scheme, **changes))
