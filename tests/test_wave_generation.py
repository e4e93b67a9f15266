"""Wave generation in SPH against theory (docs/physics.md, "Second-order generation",
"Irregular and focused waves", "Active absorption"), at resolutions CI affords; the longer
and finer versions are benchmarks/wave_generation.py (docs/results.md, "Wave generation").

Each bound below is the figure measured at that resolution with a margin, and says where it
falls short of the issue's target (which the benchmark checks at d/20)."""
import math

import numpy as np
import pytest

from solver import theory, validation
from sph_gym.presets import PRESETS

FAST = PRESETS["fast"]["scheme"]


@pytest.fixture(scope="module")
def second_order_runs():
    kw = dict(dx=0.03, scheme=FAST)
    return (validation.second_order_generation(second_order=False, **kw),
            validation.second_order_generation(second_order=True, **kw))


def _scaled_theory(run, paddle="piston"):
    """The full theory's free harmonic for first-order generation (complex, relative to the
    bound harmonic), scaled by the square of the first harmonic SPH carries (the forcing is
    quadratic in it)."""
    scale = (run["first"] / (0.5 * run["height"])) ** 2
    return scale * complex(theory.free_second_harmonic_amplitude(paddle, run["height"],
                                                                 run["period"], 0.3))


def test_first_order_generation_radiates_the_predicted_free_harmonic(second_order_runs):
    """kd = 0.8, H/L = 0.03: with the first-order sine the free second harmonic (split from
    the bound one along a beat length of gauges) has the phase of the full theory's (with the
    first-order evanescent modes; -173 against -179 degrees from the bound one) and 0.72 of
    its size at d/10 (0.85 at d/20, benchmarks/second_order.py; the free harmonic decays along
    the array, docs/results.md "Second-order generation with the evanescent modes")."""
    first, _ = second_order_runs
    F = _scaled_theory(first)
    assert 0.55 < first["free"] / abs(F) < 0.95
    phase = np.angle(first["free_complex"] / first["bound_complex"] / F)
    assert abs(math.degrees(phase)) < 20
    assert first["bound"] == pytest.approx(first["bound_theory"], rel=0.25)


def test_second_order_generation_suppresses_the_free_harmonic(second_order_runs):
    """The second-order paddle motion sized by the full theory removes most of the free
    harmonic: 82 % at d/10 with the series extrapolated (session 36; over five runs whose
    corrections differ by 0.1-0.2 % 75 +- 6 %, the least 68 %: the free harmonic left, ~0.5 mm,
    scatters by ~0.1 mm, benchmarks/results/second_order_d10_session36.md; 80 +- 2 %, least
    77 %, before the extrapolation; 86 +- 3 % at d/20 over three runs, the least 83 %; the
    issue asks 70 %, which the bound 0.35 leaves room below for that scatter), against 62.5 %
    with Madsen's progressive-mode forcing (60 % at this preset in session 20)."""
    first, second = second_order_runs
    assert second["free"] < 0.35 * first["free"]
    # the bound harmonic is the wave's own and stays
    assert second["bound"] == pytest.approx(first["bound"], rel=0.1)


def test_flap_second_order_with_the_evanescent_modes():
    """A flap's free harmonic is mostly the first-order evanescent modes' (the progressive-mode
    theory predicts a tenth of it, at 180 degrees from the bound harmonic, 150 from the full
    theory's +30): SPH's has
    0.81 of the full theory's size and +5 degrees of phase at d/10 (+40 at d/20), and the
    correction the full theory sizes removes 65 % (60 +- 9 % over five runs whose corrections
    differ by 0.1-0.2 %, the least 52 %; 87 % at d/20, 83 +- 4 % over three runs, the least
    80 %), where the progressive-mode one removed none (-8 % at d/10, -23 % at d/20): asserted
    with room for that scatter."""
    kw = dict(paddle="flap", dx=0.03, scheme=FAST)
    first = validation.second_order_generation(second_order=False, **kw)
    second = validation.second_order_generation(second_order=True, **kw)
    F = _scaled_theory(first, "flap")
    assert 0.5 < first["free"] / abs(F) < 1.1
    phase = np.angle(first["free_complex"] / first["bound_complex"] / F)
    assert abs(math.degrees(phase)) < 45
    assert second["free"] < 0.7 * first["free"]


def test_bichromatic_second_order_suppresses_the_free_sum_wave():
    """Two components (0.6 and 0.75 Hz, 15 mm each; kd 0.68 and 0.93): with first-order
    generation the free wave at the sum frequency (split from the bound one along a beat
    length of gauges) has 0.79 of the pair theory's size (``theory.second_order_transfer``,
    scaled by the components' measured amplitudes) and -8 degrees of its phase at d/10 (1.08
    and +13 at d/20), the bound wave 1.03 of its theory's (``second_order_bound_elevation``);
    the pairs' superharmonic paddle motion removes 74 % of the free wave (79 % at d/20; a
    flap 68 % at d/10, benchmarks/second_order.py). Bounds with room for the regular case's
    scatter (+-2-4 %, test above)."""
    kw = dict(dx=0.03, scheme=FAST)
    first = validation.second_order_bichromatic(second_order=False, **kw)
    second = validation.second_order_bichromatic(second_order=True, **kw)
    scale = first["first"][0] * first["first"][1] / first["amplitude"] ** 2
    F = scale * first["free_theory_complex"]
    assert 0.55 < first["free"] / abs(F) < 1.2
    assert abs(math.degrees(np.angle(first["free_complex"] / F))) < 30
    assert first["bound"] == pytest.approx(first["bound_theory"], rel=0.15)
    assert second["free"] < 0.35 * first["free"]
    assert second["bound"] == pytest.approx(first["bound"], rel=0.1)


def test_bichromatic_second_order_suppresses_the_free_difference_wave():
    """The subharmonic: 0.8 and 1.2 Hz (20 and 15 mm), the wave at f2 - f1 = 0.4 Hz (4.2 m
    long) over half its 5.1 m beat from 3 d. With first-order generation SPH's free wave there
    has the pair theory's phase (+7 degrees) and 1.5 times its size at d/10 (the bound wave
    too: 1.49 against 1.0 mm scaled by the components' mean measured amplitudes, the second
    losing a quarter of its own over the array; benchmarks/second_order_pairs.py); the
    subharmonic paddle motion (``second_order="both"``) removes 88 % of it. Bounds with room
    for scatter."""
    kw = dict(dx=0.03, scheme=FAST, f1=0.8, f2=1.2, amplitude=0.02, amplitude2=0.015,
              kind="difference", span_beats=0.5, n_groups=4)
    first = validation.second_order_bichromatic(second_order=False, **kw)
    second = validation.second_order_bichromatic(second_order=True, **kw)
    scale = first["first"][0] * first["first"][1] / (first["amplitude"] * first["amplitude2"])
    F = scale * first["free_theory_complex"]
    assert 0.7 < first["free"] / abs(F) < 2.2
    assert abs(math.degrees(np.angle(first["free_complex"] / F))) < 30
    assert second["free"] < 0.4 * first["free"]


def test_irregular_sea_keeps_its_peak_period_and_spectrum():
    """JONSWAP (Hs 0.04 m, Tp 1 s, gamma 3.3) over 100 peak periods, gauge at 3 depths: a sea
    the resolution does not carry (the next test has one it does). Tp (S^4-weighted peak)
    within 5 % (measured -1.1 %). Hm0 at d/10 is 11.6 % low (-8.4 % at d/20 with the waves
    preset): the energy split by band (docs/results.md, "Where the irregular sea's height goes")
    puts 9 of its 22 points of lost energy in the peak band (0.7-1.3 fp keeps 0.86-0.92: a
    regular wave's loss over a long record) and 13 above 1.3 fp (the short components keep
    0.1-0.6 of theirs: the kernel against their wavelength) -- the speed-against-error
    issue's gap, not the generation's: the components' own Hm0 is exact
    (tests/test_wavegen.py)."""
    r = validation.irregular_generation(dx=0.03, scheme=FAST)
    assert abs(r["tp_error"]) < 0.05
    assert -0.2 < r["hm0_error"] < 0.0
    # the peak band arrives with most of its energy (0.86 / 0.92 measured in 1.0-1.3 / 0.7-1.0 fp)
    edges = np.asarray(r["band_edges"])
    ratios = r["band_ratios"]
    peak = (edges[:-1] >= 0.7) & (edges[1:] <= 1.3)
    assert np.all(ratios[peak] > 0.75)
    # the shape over 0.7-1.6 fp (each spectrum normalised to unit energy there; L1
    # distance 0 = same shape, 2 = disjoint): 0.091 from the target sea's (measured at d/10;
    # 0.18 before the hydrostatic fix), and nearer JONSWAP's than Pierson-Moskowitz's (the
    # analytic pair is 0.41 apart)
    assert r["shape_error"] < 0.15
    f, S = r["f"], r["S"]
    band = (f >= 0.7) & (f <= 1.6)

    def dist(ref):
        return np.abs(S[band] / S[band].sum() - ref / ref.sum()).sum()
    assert dist(theory.jonswap(f[band], 0.04, 1.0, 3.3)) < 0.5 * dist(theory.pierson_moskowitz(f[band], 0.04, 1.0))


def test_irregular_sea_the_resolution_carries_arrives_with_its_height():
    """Issue 14's irregular row: Hm0 and Tp at a gauge 3 depths out (0.38 Lp) within 5 % of
    the target over 100 peak periods, for a sea whose components the resolution carries --
    JONSWAP Hs 0.04 m, Tp 1.5 s (kp d 0.8) in 0.3 m at d/10 (the fast preset): its spectrum up
    to 1.7 fp has k H <= 0.5 (H = 3 dx), where short regular waves arrive whole (docs/results.md,
    "Which irregular seas a resolution carries"). Against the target's own record at the gauge
    (the same realisation through the same estimate) Hm0 is -3.6 % and Tp +0.1 % (over 30 seeds
    the benchmark's mean and range are in that section); against Hs and Tp this seed reads
    -3.6 % and -1.7 % (its record reads Hs within 0.02 % by itself; other seeds' records read
    Hs within +-5 %, sd 2.3 %, so a seed's Hm0 against Hs scatters by that much more). (The Tp 1 s sea of the
    test above is not carried: 37 % of its energy lies above k H = 0.5 at d/10.)"""
    tp = 1.5
    r = validation.irregular_generation(dx=0.03, scheme=FAST, tp=tp, hs=0.04)
    assert abs(r["hm0_gauge_error"]) < 0.05 and abs(r["tp_gauge_error"]) < 0.05
    assert abs(r["hm0_error"]) < 0.05 and abs(r["tp_error"]) < 0.05
    assert r["shape_error"] < 0.1
    # every band up to 2 fp keeps most of its energy (0.98 / 0.95 / 0.93 / 0.88 / 0.89)
    edges = np.asarray(r["band_edges"])
    assert np.all(r["band_ratios"][edges[1:] <= 2.0] > 0.8)
    f, S = r["f"], r["S"]
    band = (f >= 0.7 / tp) & (f <= 1.6 / tp)

    def dist(ref):
        return np.abs(S[band] / S[band].sum() - ref / ref.sum()).sum()
    assert dist(theory.jonswap(f[band], 0.04, tp, 3.3)) < 0.5 * dist(
        theory.pierson_moskowitz(f[band], 0.04, tp))


def test_focused_group_focuses_at_the_fast_preset():
    """The same group at d/10 (CI's resolution): place within Lp/10, time within 0.1 Tp and
    the crest within 10 % of linear theory, as the issue asks (measured -0.062 m, +0.023 s,
    -4.6 %; before the delta term's hydrostatic fix the crest was 15 % low at d/10)."""
    r = validation.focused_generation(dx=0.03, scheme=FAST, span_wavelengths=0.5)
    assert abs(r["dx_error"]) < 0.1 * r["wavelength"]
    assert abs(r["dt_error"]) < 0.1
    assert abs(r["crest_error"]) < 0.1


@pytest.mark.slow
def test_focused_group_focuses_where_and_when_asked():
    """NewWave group (crest 0.02 m, Tp 1 s) focused 1.5 m out at 10 s, at d/20: place
    within a tenth of a peak wavelength, time within 0.1 Tp, crest within 10 % of linear
    theory (the benchmark, gauges over +-0.75 Lp: +0.005 m, +0.006 s, -3.3 %; at d/10 the
    place and time hold and the crest is 7.2 % low at the fast preset, session 36; 15 % before
    the delta term's hydrostatic fix)."""
    r = validation.focused_generation(dx=0.015, span_wavelengths=0.5)
    assert abs(r["dx_error"]) < 0.1 * r["wavelength"]
    assert abs(r["dt_error"]) < 0.1
    assert abs(r["crest_error"]) < 0.1
    assert r["linear_crest"] == pytest.approx(0.02, rel=1e-9)


@pytest.fixture(scope="module")
def reflection_runs():
    kw = dict(dx=0.03, scheme=FAST)
    return (validation.awas_reflection(absorb=True, **kw),
            validation.awas_reflection(absorb=False, **kw))


def test_active_absorption_removes_the_reflection(reflection_runs):
    """Regular waves (T 1.2 s, H 0.025 m) sent at the paddle by a far paddle: the wave
    going back out over the one coming in, from three gauges (Mansard & Funke). A still
    wall reflects nearly all (0.89 at d/10: the rest is the run's dissipation between the
    gauges and the wall); the active absorber less than 10 % (measured 5-6 %)."""
    awas, wall = reflection_runs
    assert wall["kr"] > 0.8
    assert awas["kr"] < 0.10
    assert awas["incident"] == pytest.approx(wall["incident"], rel=0.15)


def test_active_absorption_at_a_flap(reflection_runs):
    """The same incident waves absorbed by a flap (its gain in still-water-level units, its
    gauge d/5 out of the face's near field): reflection below 10 % (measured 1.4 %; 11.2 %
    with the gauge at the face; 80 % before the surface gauge folded each particle at the
    face at its own height, when the absorber chased its own tilt)."""
    _, wall = reflection_runs
    flap = validation.awas_reflection(absorb=True, paddle="flap", dx=0.03, scheme=FAST)
    assert flap["kr"] < 0.10
    assert flap["incident"] == pytest.approx(wall["incident"], rel=0.15)


def test_active_absorber_makes_waves_in_a_closed_flume_without_drifting():
    """Generation with absorption in a closed 4 m flume (the far wall reflects) for 60 s:
    the paddle's mean position stays within 10 % of the first-order stroke S (over the run
    and over its second half; measured 2.4 / 3.0 %), its slow strokes (5-period means)
    within half of S (17.5 %), and the outgoing wave within 15 % of the target (-10.8 %: the
    SPH's own loss at d/10). The benchmark's 6 m flume: 0.3 / 7.1 / 37.7 %."""
    r = validation.awas_generation(absorb=True, dx=0.03, scheme=FAST, duration=60.0, length=4.0)
    assert r["drift"] < 0.1
    assert r["drift_last_half"] < 0.1
    assert r["excursion"] < 0.5
    assert r["outgoing"] / math.sqrt(2) == pytest.approx(r["height"], rel=0.15)
    assert np.isfinite(r["paddle_x"]).all()
