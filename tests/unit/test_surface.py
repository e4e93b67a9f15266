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


def _flap_tank(theta, dx=0.001, depth=0.3, length=1.2):
    """A still tank whose x = 0 wall is a flap hinged on the floor, turned by theta (rad,
    > 0 leaning into the fluid), with a fine square lattice filling exactly the fluid
    region (right of the face, below the still level): a stand-in for a Simulation with the
    attributes ``column_heights`` reads."""
    from types import SimpleNamespace

    from solver.walls import N0, NCOL, P0
    xs = np.arange(0.5 * dx - 0.05, length, dx)
    zs = np.arange(0.5 * dx, depth, dx)
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    keep = (X > Z * np.tan(theta)) & (X < length)
    x = np.column_stack([X[keep], Z[keep]])
    planes = np.zeros((3, NCOL))
    planes[0, N0:N0 + 2] = (np.cos(theta), -np.sin(theta))     # the flap through (0, 0)
    planes[1, N0 + 1] = 1.0                                      # the floor
    planes[2, P0], planes[2, N0] = length, -1.0                  # the far wall
    scene = SimpleNamespace(width=1.0, tank_lo=np.array([-0.1, 0.0]),
                            tank_hi=np.array([length, 0.5]), depth=depth, dx=dx)
    rho0 = 1000.0
    return SimpleNamespace(particles=SimpleNamespace(x=x, rho=np.full(len(x), rho0)),
                           mass=rho0 * dx * dx, dim=2, scene=scene,
                           walls=SimpleNamespace(planes=planes))


@pytest.mark.parametrize("theta", [0.03, -0.03, 0.1])
def test_still_water_at_a_tilted_flap_reads_flat(theta):
    """Still water against a flap turned by theta (its still-water line displaced
    X = d tan(theta), 9 mm at 0.03 rad): every bin of the tank, those at the flap included,
    reads the still level within the lattice's staircase along the face (measured 0.01 mm
    at dx = 1 mm, 0.5 mm at 2 mm, 1 mm at 4 mm), where the fold at the vertical alone reads
    the wedge under the face as a 36 mm elevation in the first bin (12 % of d): the
    reading without the wedge correction is checked to be that far off, so the test can
    fail."""
    from solver.diagnostics import _wedge_correction, bin_half_width, wall_extent
    d = 0.3
    sim = _flap_tank(theta)
    lo, hi = wall_extent(sim)
    assert lo == pytest.approx(d * np.tan(theta), rel=1e-12)
    edges = np.linspace(lo, 1.2, 33)
    h = diagnostics.surface_heights(sim, edges)
    assert np.max(np.abs(h - d)) < 2e-4 * d, np.max(np.abs(h - d)) / d
    b = bin_half_width(sim, edges[1] - edges[0])
    c = 0.5 * (edges[1:] + edges[:-1])
    wedge = _wedge_correction(sim, c, b, lo, hi)
    assert abs(wedge[0]) > 0.1 * d                             # the first bin's wedge reading
    assert np.sign(wedge[0]) == np.sign(theta)
    assert np.all(wedge[c > lo + 2 * b] == 0.0)                # nothing beyond the hat's reach
