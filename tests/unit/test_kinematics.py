"""The plane table follows the wall's Motion: a translating wall moves along its normal, a
rotating one turns about its hinge, and the material velocity the wall terms use is the time
derivative of the wall's position (checked by finite differences)."""
import math

import numpy as np
import pytest

from solver.motion import ROTATE, TRANSLATE, Sine
from solver.scene import Plane
from solver.walls import PlaneTable, signed_distance, wall_accel_n, wall_velocity


def _table(motion, dim=2):
    normal = (1.0,) + (0.0,) * (dim - 1)
    return PlaneTable((Plane((0.0,) * dim, normal, motion, "paddle"),), dim)


@pytest.mark.parametrize("dim", [2, 3])
def test_piston_row_is_the_motion(dim):
    m = Sine(0.03, 1.1, kind=TRANSLATE, ramp=0.4)
    tab = _table(m, dim)
    for t in (0.0, 0.13, 0.5, 0.97, 2.2):
        tab.update(t)
        off, vel, acc = m.at(t)
        w = tab.view(0)
        np.testing.assert_allclose(w.point, [off] + [0.0] * (dim - 1), atol=1e-15)
        np.testing.assert_allclose(w.velocity, [vel] + [0.0] * (dim - 1), atol=1e-15)
        np.testing.assert_allclose(w.acceleration, [acc] + [0.0] * (dim - 1), atol=1e-15)
        np.testing.assert_allclose(w.normal, [1.0] + [0.0] * (dim - 1), atol=1e-15)


@pytest.mark.parametrize("dim", [2, 3])
def test_flap_row_turns_about_the_hinge(dim):
    m = Sine(0.2, 1.3, kind=ROTATE, ramp=0.3)
    tab = _table(m, dim)
    z = 0.25                        # a material point of the flap, 0.25 m above the hinge
    e = 1e-6
    for t in (0.21, 0.6, 1.7):
        def point(tt):
            tab.update(tt)
            th = m.at(tt)[0]          # positive: the top moves toward +x
            p = np.zeros(dim)
            p[0], p[-1] = z * math.sin(th), z * math.cos(th)
            return p, th
        p_m, _ = point(t - e)
        p_p, _ = point(t + e)
        p, th = point(t)
        w = tab.view(0)
        np.testing.assert_allclose(w.normal[[0, dim - 1]], [math.cos(th), -math.sin(th)], atol=1e-14)
        assert abs(signed_distance(tab.table, 0, p, dim)) < 1e-14     # the point is on the wall
        u = np.array(wall_velocity(tab.table, 0, p, dim))[:dim]
        np.testing.assert_allclose(u, (p_p - p_m) / (2 * e), rtol=1e-6, atol=1e-9)
        # normal acceleration of the material point against the second difference
        acc_fd = (p_p - 2 * p + p_m) / (e * e)
        assert wall_accel_n(tab.table, 0, p, dim) == pytest.approx(float(acc_fd @ w.normal),
                                                                   rel=1e-3, abs=1e-6)


def test_static_walls_are_not_refilled():
    from solver.motion import Static
    tab = PlaneTable((Plane((0.0, 0.0), (0.0, 1.0), Static(), "floor"),), 2)
    before = tab.table.copy()
    tab.update(3.0)
    np.testing.assert_array_equal(tab.table, before)
    assert tab.view(0).name == "floor"
