"""Rendering: a still tank is drawn as a solid body of water, with no background showing
between particle rows or columns, at the environments' vertical stretch and at 1:1."""
import numpy as np
import pytest

from solver import Simulation, scenes
from solver.render import Rasterizer, render_simulation


@pytest.mark.parametrize("width,stretch", [(960, 1.0), (960, 2.3), (517, 1.7), (300, 1.0)])
def test_still_tank_has_no_gaps(width, stretch):
    sc = scenes.hydrostatic_tank(dx=0.03, depth=0.3, length=1.2)
    sim = Simulation(sc)
    r = Rasterizer(0.0, 1.2, 0.0, 0.45, width, z_stretch=stretch)
    img = render_simulation(sim, rast=r)
    bg = np.all(img == 245, axis=2)
    # the water body, one pixel in from its edges and clear of the wall lines
    i0, j_top = r.to_px(0.02, 0.29)
    i1, j_bot = r.to_px(1.18, 0.01)
    inside = bg[j_top:j_bot, i0:i1]
    assert inside.size > 1000 and not inside.any()
    # and above the water, background
    _, j_air = r.to_px(0.0, 0.4)
    assert bg[j_air, i0:i1].all()
