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
