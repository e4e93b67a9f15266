"""The plane walls' pressure and continuity terms are one mirror: the work the wall pressure
does on a particle's motion relative to the wall is what its internal energy loses,
m a.(v - v_w) + m p / rho^2 drho = 0 (solver/walls.py). With the wall's own velocity in the
continuity mirror (the factor 1 used before session 13) the sum is m p / rho Lam v_n, and a
paddle's wave came out ~4 % low three depths out."""
import numpy as np
import pytest

from solver import Simulation, scenes
from solver.walls import plane_terms


@pytest.fixture(scope="module")
def sim():
    return Simulation(scenes.hydrostatic_tank(dim=2, dx=0.02, depth=0.2, width=0.4))


@pytest.mark.parametrize("where", ["floor", "corner", "side wall"])
def test_wall_pressure_work_equals_internal_energy_change(sim, where):
    dx = sim.scene.dx
    lo = sim.scene.tank_lo
    hi = sim.scene.tank_hi
    x = {"floor": [0.5 * (lo[0] + hi[0]), lo[1] + 0.7 * dx],
         "corner": [lo[0] + 0.6 * dx, lo[1] + 1.1 * dx],
         "side wall": [hi[0] - 0.9 * dx, 0.5 * (lo[1] + hi[1])]}[where]
    xi = np.array(x + [0.0])
    rng = np.random.default_rng(3)
    rho, p = 1003.0, 2500.0
    for _ in range(5):
        v = rng.normal(0.0, 0.1, 3)
        v[2] = 0.0
        # g = 0 and no viscosity: the pressure parts alone (static walls)
        dr, ax, ay, az, _, _ = plane_terms(sim.walls, sim.kernel, xi, v[0], v[1], 0.0, rho,
                                           p / rho ** 2, p, 0.0, 0.0, 2)
        work = ax * v[0] + ay * v[1]            # per unit mass
        internal = p / rho ** 2 * dr
        assert abs(dr) > 1e-3                   # the particle is within reach of the wall
        assert work + internal == pytest.approx(0.0, abs=1e-9 * abs(work))


def test_wall_holds_no_tension(sim):
    """Under tension (p < 0) a wall neither expands nor pulls the fluid beside it: it may
    leave the wall (a splash running off a wall was sucked back and compressed 10 % in a
    double dam break before this rule)."""
    xi = np.array([0.5 * (sim.scene.tank_lo[0] + sim.scene.tank_hi[0]),
                   sim.scene.tank_lo[1] + 0.7 * sim.scene.dx, 0.0])
    rho, p = 990.0, -800.0
    dr, ax, ay, az, _, _ = plane_terms(sim.walls, sim.kernel, xi, 0.02, 0.3, 0.0, rho,
                                       p / rho ** 2, p, 0.0, 0.0, 2)
    assert dr == 0.0 and ax == 0.0 and ay == 0.0
    # the same particle under compression is pushed away and compressed as it approaches
    dr, ax, ay, az, _, _ = plane_terms(sim.walls, sim.kernel, xi, 0.02, -0.3, 0.0, rho,
                                       -p / rho ** 2, -p, 0.0, 0.0, 2)
    assert dr > 0.0 and ay > 0.0


@pytest.mark.parametrize("where", ["face", "corner"])
def test_a_moving_wall_does_the_work_its_ledger_records(sim, where):
    """A wall moving at w: the fluid's energy changes at a.v + p/rho^2 drho (per unit mass),
    which must equal the power the wall terms report (the ledger behind ``wall_work`` and the
    stability check's energy balance), at the face and in its corner with the floor (where
    the corner's correction force once did unrecorded work: +8 % of the power)."""
    from solver.walls import V0, Walls
    planes = sim.walls.planes.copy()
    lo = sim.scene.tank_lo
    k = next(k for k in range(planes.shape[0])
             if planes[k, 3] > 0.5)            # the wall facing +x (normal into the fluid)
    planes[k, V0] = 0.3                        # moving into the fluid at 0.3 m/s
    walls = Walls(planes, sim.walls.tabs, sim.walls.dx)
    dx = sim.scene.dx
    xi = np.array([lo[0] + 0.8 * dx, lo[1] + (1.2 if where == "corner" else 5.0) * dx, 0.0])
    rho, p = 1002.0, 1800.0
    rng = np.random.default_rng(5)
    for _ in range(5):
        v = rng.normal(0.0, 0.1, 3)
        v[2] = 0.0
        dr, ax, ay, az, pw, _ = plane_terms(walls, sim.kernel, xi, v[0], v[1], 0.0, rho,
                                            p / rho ** 2, p, 0.0, 0.0, 2)
        assert ax * v[0] + ay * v[1] + p / rho ** 2 * dr == pytest.approx(pw, rel=1e-9)
