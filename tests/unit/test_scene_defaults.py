"""Each scene picks the scheme defaults that fit it (docs/results.md, "The piston wave machine
at cfl 0.8"): the piston wave machine runs WCSPH at a Courant number of 0.8, a flap and the
impact scenes at the scheme's 0.4; IISPH keeps its own flow-speed Courant number; whatever the
caller sets wins."""
import pytest

from solver import scenes
from solver.schemes.base import SchemeSettings


def _cfl(scene):
    return scene.scheme.cfl


def test_piston_wave_machine_runs_at_cfl_08_and_flap_at_04():
    assert _cfl(scenes.wave_machine(dx=0.03)) == pytest.approx(0.8)
    assert _cfl(scenes.wave_machine(dx=0.03, paddle="flap")) == pytest.approx(0.4)
    assert scenes.WAVE_MACHINE_CFL == {"piston": 0.8, "flap": 0.4}
    # the scene's other defaults stay the wave machine's
    sc = scenes.wave_machine(dx=0.03)
    assert (sc.scheme.alpha, sc.scheme.delta) == (0.02, 0.1)


def test_impact_scenes_keep_the_scheme_default():
    default = SchemeSettings.__dataclass_fields__["cfl"].default
    assert default == pytest.approx(0.4)
    assert _cfl(scenes.dam_break(dim=2, dx=scenes.MARTIN_MOYCE_A / 10)) == pytest.approx(default)
    assert _cfl(scenes.hydrostatic_tank(dx=0.03)) == pytest.approx(default)


def test_caller_and_iisph_keep_their_courant_number():
    assert _cfl(scenes.wave_machine(dx=0.03, scheme={"cfl": 0.4})) == pytest.approx(0.4)
    assert _cfl(scenes.wave_machine(dx=0.03, scheme={"alpha": 0.01})) == pytest.approx(0.8)
    iisph = scenes.wave_machine(dx=0.03, scheme={"name": "iisph"})
    assert type(iisph.scheme).__name__ == "IISPH"
    assert _cfl(iisph) == pytest.approx(0.4)
