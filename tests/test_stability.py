"""Hard cases (short versions; long ones in benchmarks): each must stay finite, keep every
particle in the tank, keep the density error bounded, and never gain more mechanical energy
than the walls put in."""
import pytest

from solver import scenes, validation
from sph_gym.presets import PRESETS


# the limited Riemann dissipation (WCSPH(dissipation="riemann")) on every hard case but the
# still tanks at the scenes' settings: there its quadratic damping left the settling currents
# of the d/30 still tank (c0 = 10 sqrt(g d), delta 0.1) at 0.055 m/s, three times the 1 %
# sqrt(g d) bound (docs/results.md, "Why waves decay at the fast preset"); at the fast preset
# (FAST_RIEMANN below) both still tanks settle (0.005 / 0.013 m/s)
RIEMANN = {"dissipation": "riemann"}
# the environments' fast preset on the cases at their resolution (d/10-d/12, walls driven hard,
# a still tank): its low dissipation must not cost stability
FAST = PRESETS["fast"]["scheme"]
FAST_CASES = ("bang_bang_wall", "wall_starts_instantly", "flap_large_angle", "steep_waves",
              "very_coarse_flume", "still_tank_coarse")
# with a linear floor under the limiter (riemann_floor) the still tank settles: 0.004 m/s
RIEMANN_FLOOR = {"dissipation": "riemann", "riemann_floor": 0.02}
# the fast preset with the renormalised density diffusion (an option, docs/results.md
# "Renormalised density diffusion"): the walls driven hard, the flap's hinge (17.1 % bulk
# compression against 15.4 % with the preset; bound 20 %) and a still tank (0.0045 m/s)
FAST_RENORM = dict(FAST, diffusion_correction="renormalised")
RENORM_CASES = ("bang_bang_wall", "flap_large_angle", "still_tank_coarse")
# the fast preset with the walls' renormalised horizontal pressure gradient (an option,
# docs/results.md "The walls' horizontal pressure gradient"): the walls driven hard, the
# flap's hinge and a coarse still tank (all 30 cases pass with it; these three in the suite)
FAST_PGRAD = dict(FAST, wall_pressure_gradient="renormalised")
PGRAD_CASES = ("bang_bang_wall", "flap_large_angle", "still_tank_coarse")
# the fast preset with the Riemann dissipation (tests/test_riemann.py): the fast preset's
# cases (the flap's hinge 9.8 % bulk compression against its scaled bound 10.2 %)
FAST_RIEMANN = dict(FAST, dissipation="riemann")
# particle shifting (tests/test_shifting.py) on every hard case at the scenes' settings and on
# the fast preset's cases
SHIFT = {"shifting": 0.1}
FAST_SHIFT = dict(FAST, shifting=0.1)
# the "waves" preset (shifting 1, tapered in the walls' bands): the flap hinge 10.0 % (bound 10.2)
WAVES = PRESETS["waves"]["scheme"]
CASES = ([(name, None) for name in sorted(validation.HARD_CASES)]
         + [(name, RIEMANN) for name in sorted(validation.HARD_CASES)
            if not name.startswith("still_tank")]
         + [(name, FAST) for name in FAST_CASES] + [("still_tank", RIEMANN_FLOOR)]
         + [(name, FAST_RENORM) for name in RENORM_CASES]
         + [(name, FAST_PGRAD) for name in PGRAD_CASES]
         + [(name, FAST_RIEMANN) for name in FAST_CASES]
         + [(name, SHIFT) for name in sorted(validation.HARD_CASES)]
         + [(name, FAST_SHIFT) for name in FAST_CASES]
         + [(name, WAVES) for name in FAST_CASES])


def _label(scheme):
    return {None: "artificial", id(RIEMANN): "riemann", id(RIEMANN_FLOOR): "riemann-floor",
            id(FAST): "fast", id(FAST_RENORM): "fast-renormalised",
            id(FAST_PGRAD): "fast-wall-gradient", id(FAST_RIEMANN): "fast-riemann",
            id(SHIFT): "shifting", id(FAST_SHIFT): "fast-shifting",
            id(WAVES): "waves"}[None if scheme is None else id(scheme)]


@pytest.mark.parametrize("name,scheme", CASES, ids=[f"{n}-{_label(s)}" for n, s in CASES])
def test_hard_case(name, scheme):
    """Short versions of solver.validation.HARD_CASES (benchmarks/stability.py runs the long
    ones): bang-bang wall at its limits, a velocity step, a flap at +-27 degrees, waves at 0.8x
    breaking, dam breaks into the far wall (2-D, 3-D, a 3-D corner column), two columns
    colliding, dx = d/8, and a still tank."""
    r = validation.hard_case(name, scheme=scheme)
    assert r["finite"] and r["outside"] == 0, r
    assert r["energy_gain"] <= 0.01, r            # 1 % of m N g H_tank beyond the walls' work
    # compression of the bulk; detached spray (> 5 % below rho0, a few particles at most)
    # keeps the density deficit of the neighbours it lost and is bounded by count instead
    # the density bounds hold for the scenes' c0 = 10 v_ref; a weakly compressible fluid's
    # compression scales as (v / c0)^2, so at the fast preset's c0 = 5 v_ref it may be 4x
    c0_factor = (scheme or {}).get("c0_factor", 10.0)
    assert r["bulk_density_error"] < r["rho_bound"] * (10.0 / c0_factor) ** 2, r
    assert r["spray_fraction"] < 0.05, r
    if r["speed_bound"] is not None:
        assert r["max_speed"] < r["speed_bound"], r


def test_float32_is_rejected_not_ignored():
    """The solver runs in float64 only: a float32 setting, in the scheme's settings or on the
    command line, is refused by name, never silently ignored."""
    import subprocess
    import sys
    with pytest.raises(ValueError, match="no setting 'dtype'"):
        scenes.hydrostatic_tank(scheme={"dtype": "float32"})
    r = subprocess.run([sys.executable, "-m", "solver", "run", "hydrostatic_tank", "--set",
                        "dtype=float32"], capture_output=True, text=True, timeout=300)
    assert r.returncode != 0 and "dtype" in r.stderr


def test_fast_preset_still_tank_stays_still_over_30_s():
    """The WaveAbsorb tank (1.2 m x 0.3 m) at rest at the fast preset (d/10, c0 = 5 sqrt(g d))
    for 30 s: the particles' rms speed stays below 25 mm/s (1.5 % of sqrt(g d)) at every 3-s
    sample, ends below 10 mm/s (the last three samples) and the collision safety net never
    acts. With the delta term's linearised hydrostatic correction the tank gathered speed by
    itself: rms 5 -> 99 mm/s, 454 collisions (benchmarks/still_tank_long.py); now at most
    18.6 mm/s (at 15 s) and 4.1-6.6 mm/s over the last 9 s."""
    import numpy as np

    from solver import Simulation
    sc = scenes.hydrostatic_tank(dim=2, dx=0.03, depth=0.3, length=1.2, scheme=FAST)
    sim = Simulation(sc)
    rms = []
    for _ in range(10):
        sim.advance(3.0)
        rms.append(float(np.sqrt((sim.particles.v ** 2).sum(axis=1).mean())))
    assert max(rms) < 0.025 and max(rms[-3:]) < 0.01, rms
    assert sim.collisions == 0, sim.collisions
