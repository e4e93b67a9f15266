"""The initial particles: each fluid block filled on a square (cubic) lattice of spacing dx,
compressed vertically to the hydrostatic density of the scene's scheme."""
import numpy as np

GAUSS_POINTS = 16      # Gauss-Legendre points of the compression integral (exact to round-off)


def lattice_particles(scene, density=None):
    """Positions, velocities and hydrostatic pressures (Pa) of the initial fluid lattice.

    ``density`` (``SchemeSettings.lattice_density``): the scheme's density at pressure p
    (vectorised, kg/m^3), or None for an incompressible scheme. A weakly compressible fluid
    at rest is denser at depth, so the lattice is compressed vertically to match: each
    lattice row keeps its mass, so the pressure at a particle is the weight of the block's
    water above it, ``p = rho0 g (h - z)`` in the *uncompressed* heights (whatever the
    equation of state; h is the block's top, which the last row's half-spacing may miss by
    a fraction of dx), and its height becomes ``z' = int_0^z rho0 / rho(p(s)) ds``. Each
    particle's volume m/rho then matches its spacing (to 1e-5; with the Tait equation of
    state a linearised compression leaves the floor's particles 0.6 % too large at
    c0 = 5 sqrt(g d), and a pressure from the compressed depth ~2 % low; uncompressed, the
    SPH gradient under-reads by rho0/rho and the settled floor pressure comes out ~2 % high)."""
    dx, dim = scene.dx, scene.dim
    xs, ps, vs = [], [], []
    rho0, g = scene.physics.rho0, scene.physics.g
    xi, wi = np.polynomial.legendre.leggauss(GAUSS_POINTS)
    xi, wi = 0.5 * (xi + 1.0), 0.5 * wi          # on [0, 1]
    for b in scene.fluid:
        axes = [np.arange(lo + 0.5 * dx, hi - 0.25 * dx, dx) for lo, hi in zip(b.lo, b.hi)]
        if b.surface is not None:
            top = b.hi[-1] + max(0.0, float(np.max(b.surface(axes[0]))))
            axes[-1] = np.arange(b.lo[-1] + 0.5 * dx, top, dx)
        grid = np.meshgrid(*axes, indexing="ij")
        pts = np.stack([q.ravel() for q in grid], axis=1)
        top = np.full(len(pts), b.hi[-1])
        if b.surface is not None:
            top = b.hi[-1] + b.surface(pts[:, 0])
            keep = pts[:, -1] < top
            pts, top = pts[keep], top[keep]
        base = b.lo[-1]
        zr = pts[:, -1] - base
        hr = top - base
        p = rho0 * g * np.maximum(hr - zr, 0.0)
        if density is not None:
            s = zr[:, None] * xi[None, :]              # quadrature heights below each particle
            ratio = rho0 / density(rho0 * g * np.maximum(hr[:, None] - s, 0.0))
            pts[:, -1] = base + zr * (ratio @ wi)
        xs.append(pts)
        ps.append(p)
        vel = np.zeros(dim) if b.velocity is None else np.asarray(b.velocity, float)
        vs.append(np.tile(vel, (len(pts), 1)))
    return np.concatenate(xs), np.concatenate(vs), np.concatenate(ps)
