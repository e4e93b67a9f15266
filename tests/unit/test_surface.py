"""The surface measurement on a known lattice: a still tank reads flat in every bin, for any
bin width and resolution, and a probe reads the column height anywhere, walls included."""
import numpy as np
import pytest

from solver import Simulation, diagnostics, scenes


def _lattice(dx, length=1.2, depth=0.3):
    return Simulation(scenes.hydrostatic_tank(dx=dx, depth=depth, length=length))


@pytest.mark.parametrize("n_over", [10, 20, 30, 40])
def test_bins_flat_on_a_still_lattice(n_over):
    """Every bin count from 5 to 64 over a 1.2 m tank reads the same height to round-off
    (before the hat's half-width was rounded to whole dx, the 32 bins of this tank at d/30
    rippled by 0.27 dx)."""
    dx = 0.3 / n_over
    sim = _lattice(dx)
    col = diagnostics.column_heights(sim, [0.6], 10 * dx)[0]
    for n_bins in (5, 8, 13, 16, 32, 64):
        h = sim.surface_heights(np.linspace(0.0, 1.2, n_bins + 1))
        assert np.ptp(h) < 1e-9 * dx, (n_bins, np.ptp(h) / dx)
        np.testing.assert_allclose(h, col, rtol=1e-12)


def test_unrounded_hat_would_ripple():
    """The same lattice read with a hat of half-width 2.3 dx (no whole number of dx): the
    ripple the rounding removes (so the test above can fail)."""
    dx = 0.01
    sim = _lattice(dx)
    c = np.linspace(0.1, 1.1, 41)
    h = diagnostics.column_heights(sim, c, 2.3 * dx)
    assert np.ptp(h) > 0.05 * dx


def test_probe_reads_the_column_anywhere():
    dx = 0.02
    sim = _lattice(dx)
    ref = diagnostics.column_heights(sim, [0.6], 4 * dx)[0]
    # the column height is the particle volume per unit length: N_z dx^2 / dx over rho0/rho
    vol = (sim.mass / sim.particles.rho).sum() / 1.2
    assert ref == pytest.approx(vol, rel=1e-12)
    for x in (0.0, 0.003, 0.5 * dx, 0.311, 1.19, 1.2):
        assert sim.probe(x) == pytest.approx(ref, rel=1e-12)
    with pytest.raises(ValueError, match="outside the fluid"):
        sim.probe(1.3)
    with pytest.raises(ValueError, match="half_width"):
        sim.probe(0.5, half_width=0.0)


def test_surface_follows_a_known_displacement():
    """Shift the top layer of one column up by dz: the bins read a hat-weighted bump whose
    integral over x is that column's extra volume."""
    dx = 0.02
    sim = _lattice(dx)
    h0 = sim.surface_heights(np.linspace(0, 1.2, 61))
    x = sim.particles.x
    vol = sim.mass / sim.particles.rho
    col = np.abs(x[:, 0] - 0.61) < 1e-9          # one column of the lattice
    grow = 0.5 * vol[col].sum()                  # its volume grows by half
    sim._rho[col] /= 1.5
    h1 = sim.surface_heights(np.linspace(0, 1.2, 61))
    assert np.sum(h1 - h0) * 0.02 == pytest.approx(grow, rel=1e-9)
    assert np.argmax(h1 - h0) == 30


def _flap_tank(theta, dx=0.001, depth=0.3, length=1.2, rows="face", side="lo", dim=2,
               width=0.02):
    """A still tank whose x = 0 wall (``side="lo"``; or the x = length wall, "hi") is a flap
    hinged on the floor, turned by theta (rad, > 0 leaning into the fluid), filled to the
    still level by a square lattice of spacing dx: rows that start dx/2 from the face at
    each height, as SPH particles sit along a wall (``rows="face"``), or a regular lattice cut
    by the face ("grid"). A stand-in for a Simulation with the attributes ``column_heights``
    reads (2-D, or 3-D with ``width`` across)."""
    from types import SimpleNamespace

    from solver.walls import N0, NCOL, P0
    zs = np.arange(0.5 * dx, depth, dx)
    t = np.tan(theta)
    pts = []
    for z in zs:
        if side == "lo":
            f = z * t
            xs = (np.arange(f + 0.5 * dx, length, dx) if rows == "face" else
                  np.arange(0.5 * dx - 0.05, length, dx))
            xs = xs[(xs > f) & (xs < length)]
        else:
            f = length - z * t
            xs = (np.arange(f - 0.5 * dx, 0.0, -dx) if rows == "face" else
                  np.arange(0.5 * dx, length + 0.05, dx))
            xs = xs[(xs < f) & (xs > 0.0)]
        pts += [(x, z) for x in xs]
    x2 = np.array(pts)
    ys = np.arange(0.5 * dx, width, dx) if dim == 3 else None
    if dim == 3:
        x = np.array([(a, y, b) for a, b in x2 for y in ys])
    else:
        x = x2
    planes = np.zeros((3, NCOL))
    c, sn = np.cos(theta), np.sin(theta)
    if side == "lo":
        planes[0, N0], planes[0, N0 + dim - 1] = c, -sn            # the flap through (0, 0)
        planes[2, P0], planes[2, N0] = length, -1.0                 # the far wall
    else:
        planes[0, N0] = 1.0                                         # the x = 0 wall
        planes[2, P0], planes[2, N0], planes[2, N0 + dim - 1] = length, -c, -sn
    planes[1, N0 + dim - 1] = 1.0                                   # the floor
    lo = np.array([-0.1] + [0.0] * (dim - 1))
    hi = np.array([length + 0.1] + ([width] if dim == 3 else []) + [0.5])
    scene = SimpleNamespace(width=width if dim == 3 else 1.0, tank_lo=lo, tank_hi=hi,
                            depth=depth, dx=dx)
    rho0 = 1000.0
    return SimpleNamespace(particles=SimpleNamespace(x=x, rho=np.full(len(x), rho0)),
                           mass=rho0 * dx ** dim, dim=dim, scene=scene,
                           walls=SimpleNamespace(planes=planes))


def _vertical_fold(sim, centres, b):
    """The reading folded at the verticals through the walls' still-water lines (the fold
    before session 18), for the tests' can-fail checks."""
    from solver import diagnostics as D
    lo, hi = D.wall_extent(sim)
    xs = sim.particles.x[:, 0]
    vol = sim.mass / sim.particles.rho
    w = (D._hat(xs[None, :] - centres[:, None], b) + D._hat(2 * lo - xs[None, :] - centres[:, None], b)
         + D._hat(2 * hi - xs[None, :] - centres[:, None], b))
    return w @ vol / sim.scene.width + sim.scene.tank_lo[-1]


@pytest.mark.parametrize("theta,dx,side,dim", [
    (0.03, 0.03, "lo", 2), (-0.03, 0.03, "lo", 2), (0.1, 0.015, "lo", 2),
    (0.03, 0.03, "hi", 2), (-0.1, 0.015, "hi", 2), (0.03, 0.03, "lo", 3)])
def test_still_water_at_a_tilted_flap_reads_flat(theta, dx, side, dim):
    """Still water against a flap turned by theta (its still-water line displaced
    X = d tan(theta), 9 mm at 0.03 rad), particles in rows along its face as SPH puts them, at
    the environments' resolutions: the 0.06 m bins over the flap's half of the tank and a
    4 dx gauge at the face read the still level to round-off, the flap's bins included, because each particle is folded at
    the face at its own height. Folded at the vertical through the still-water line (before
    session 18) the first bin read the wedge under the face as 12-36 mm of elevation: checked,
    so the test can fail."""
    from solver import diagnostics as D
    d, L = 0.3, 1.2
    sim = _flap_tank(theta, dx=dx, side=side, dim=dim, width=3 * dx)
    lo, hi = D.wall_extent(sim)
    edges = np.arange(0.0, L + 1e-9, 0.06)
    h = D.surface_heights(sim, edges)
    # (rows that start dx/2 from the flap end off the lattice at the other wall: read the
    # flap's half of the tank)
    half = slice(0, len(h) // 2) if side == "lo" else slice(len(h) // 2, None)
    assert np.max(np.abs(h[half] - d)) < 1e-9, np.max(np.abs(h[half] - d))
    face = lo if side == "lo" else hi
    assert D.column_heights(sim, [face], 4 * dx)[0] == pytest.approx(d, abs=1e-9)
    c = 0.5 * (edges[1:] + edges[:-1])
    old = _vertical_fold(sim, c, D.bin_half_width(sim, 0.06))
    end = 0 if side == "lo" else -1
    assert abs(old[end] - d) > 0.01 and np.sign(old[end] - d) == np.sign(theta)


def test_still_water_at_a_tilted_flap_on_a_cut_lattice():
    """A regular 1 mm lattice cut by the face (rows not aligned with it) reads the still level
    within the staircase's 0.1 mm in every 0.0375 m bin, at +-0.03 and 0.1 rad."""
    from solver import diagnostics as D
    for theta in (0.03, -0.03, 0.1):
        sim = _flap_tank(theta, dx=0.001, rows="grid")
        lo, _ = D.wall_extent(sim)
        h = D.surface_heights(sim, np.linspace(lo, 1.2, 33))
        assert np.max(np.abs(h - 0.3)) < 1e-4, (theta, np.max(np.abs(h - 0.3)))
