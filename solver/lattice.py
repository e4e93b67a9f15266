"""The initial particles: each fluid block filled on a square (cubic) lattice of spacing dx,
compressed vertically to the hydrostatic density of the scene's scheme."""
import numpy as np


def lattice_particles(scene, compression):
    """Positions, velocities and hydrostatic pressures (Pa) of the initial fluid lattice.

    ``compression`` q (1/m, ``SchemeSettings.lattice_compression``): a weakly compressible
    fluid at rest is denser at depth, rho0/rho ~ 1 - q (top - z) with q = g / c0^2, so the
    lattice is compressed vertically to match, z' = z - int_0^z (1 - rho0/rho) dz; each
    particle's volume m/rho then matches its spacing (else the SPH gradient under-reads by
    rho0/rho and the settled floor pressure comes out ~2 % high)."""
    dx, dim = scene.dx, scene.dim
    xs, ps, vs = [], [], []
    rho0, g = scene.physics.rho0, scene.physics.g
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
        q = compression
        pts[:, -1] = base + zr - q * (hr * zr - 0.5 * zr * zr)
        top = base + hr - 0.5 * q * hr * hr
        xs.append(pts)
        ps.append(rho0 * g * np.maximum(top - pts[:, -1], 0.0))
        vel = np.zeros(dim) if b.velocity is None else np.asarray(b.velocity, float)
        vs.append(np.tile(vel, (len(pts), 1)))
    return np.concatenate(xs), np.concatenate(vs), np.concatenate(ps)
