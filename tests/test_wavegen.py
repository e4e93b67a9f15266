"""Wave generation's theory and signals (solver.theory spectra and second order,
solver.wavegen), checked against closed forms and against themselves (derivatives, phases,
normalisation); the SPH validations are in tests/test_wave_generation.py."""
import math

import numpy as np
import pytest

from solver import scenes, theory, wavegen, wavemakers
from solver.__main__ import main as solver_main


# ------------------------------------------------------------------ spectra
@pytest.mark.parametrize("gamma", [1.0, 3.3, 7.0])
def test_jonswap_integrates_to_hs(gamma):
    hs, tp = 0.05, 1.2
    f = np.linspace(0.01, 20.0, 200001)
    S = theory.jonswap(f, hs, tp, gamma)
    m0 = np.trapezoid(S, f)
    assert 4 * math.sqrt(m0) == pytest.approx(hs, rel=2e-3)
    assert f[np.argmax(S)] == pytest.approx(1 / tp, rel=2e-3)


def test_jonswap_peak_enhancement_is_gamma():
    """Far above the peak gamma^r -> 1, so the peak-to-tail ratio over Pierson-Moskowitz's
    is gamma itself."""
    tp, hs, g = 1.0, 0.04, 3.3
    fp = 1 / tp
    J = theory.jonswap(np.array([fp, 3 * fp]), hs, tp, g)
    P = theory.pierson_moskowitz(np.array([fp, 3 * fp]), hs, tp)
    assert (J[0] / J[1]) / (P[0] / P[1]) == pytest.approx(g, rel=1e-6)


@pytest.mark.parametrize("kw,name", [({"hs": 0.0}, "hs"), ({"tp": -1.0}, "tp"),
                                     ({"gamma": 0.5}, "gamma"), ({"gamma": 30.0}, "gamma")])
def test_jonswap_rejects_bad_arguments(kw, name):
    args = {"hs": 0.03, "tp": 1.0, "gamma": 3.3, **kw}
    with pytest.raises(ValueError, match=name):
        theory.jonswap(np.array([1.0]), **args)


# ------------------------------------------------------------------ second order
@pytest.mark.parametrize("period", [1.0, 1.507, 3.0])
def test_depth_mean_second_order_is_madsen(period):
    """The depth-integrated form of the second-order paddle condition is Madsen's (1971)
    closed form A2 = H^2/(32 d) (3 cosh kd / sinh^3 kd - 2/m1)."""
    d, H = 0.3, 0.05
    kd = theory.wavenumber(period, d) * d
    m1 = theory.biesel_ratio("piston", period, d)
    madsen = H * H / (32 * d) * (3 * math.cosh(kd) / math.sinh(kd) ** 3 - 2 / m1)
    assert theory.second_order_paddle("piston", H, period, d, "depth_mean") == \
        pytest.approx(madsen, rel=1e-10)


def test_second_order_shallow_limit_and_cancellation():
    """In shallow water the free mode's profile is uniform, so the projection tends to
    Madsen's form, and first-order generation radiates a free harmonic nearly equal and
    opposite to the bound one (F -> -B); the correction cancels it, with every method."""
    d, H, T = 0.3, 0.02, 6.0                          # kd = 0.18
    prog = theory.second_order_paddle("piston", H, T, d, "progressive")
    mean = theory.second_order_paddle("piston", H, T, d, "depth_mean")
    assert prog == pytest.approx(mean, rel=2e-3)
    B = theory.stokes2_bound_amplitude(H / 2, T, d)
    F = theory.free_second_harmonic_amplitude("piston", H, T, d, method="progressive")
    assert F / B == pytest.approx(-1.0, abs=0.05)
    for paddle in ("piston", "flap"):
        for method in ("progressive", "full"):
            a2 = theory.second_order_paddle(paddle, H, 1.5, d, method)
            assert abs(theory.free_second_harmonic_amplitude(paddle, H, 1.5, d, a2,
                                                             method=method)) < 1e-12


def test_full_second_order_has_the_progressive_limit_and_converges():
    """With the first-order evanescent modes (Schaffer 1996): no evanescent terms are left in
    shallow water for a piston (uniform motion, nearly the progressive mode's profile: within
    0.1 % of the progressive-mode value at kd 0.18, 0.03 % computed) and a flap's change is
    small there (2.4 % computed; 5 % allowed); the series over the modes converges (100 against
    300 modes within 0.3 % at kd 0.8). At kd 0.8 the
    piston's correction is 24 % larger than the progressive-mode one with nearly its phase,
    and a flap's is about nine times larger, with the opposite sign and 30 degrees off (-150)
    (the evanescent modes make most of a flap's free harmonic: SPH shows it,
    tests/test_wave_generation.py)."""
    d = 0.3
    for paddle, tol in (("piston", 1e-3), ("flap", 0.05)):
        full = theory.second_order_paddle(paddle, 0.02, 6.0, d)
        prog = theory.second_order_paddle(paddle, 0.02, 6.0, d, "progressive")
        assert abs(full / prog - 1) < tol
    kd = 0.8
    T = theory.period_from_k(kd / d, d)
    H = 0.03 * 2 * math.pi * d / kd
    for paddle in ("piston", "flap"):
        a100 = theory.second_order_paddle(paddle, H, T, d)
        a300 = theory.second_order_paddle(paddle, H, T, d, n_evanescent=300)
        assert abs(a100 / a300 - 1) < 3e-3
    p_full = theory.second_order_paddle("piston", H, T, d)
    p_prog = theory.second_order_paddle("piston", H, T, d, "progressive")
    assert abs(p_full) / p_prog == pytest.approx(1.24, abs=0.02)
    assert abs(np.angle(p_full)) < math.radians(3)
    f_full = theory.second_order_paddle("flap", H, T, d)
    f_prog = theory.second_order_paddle("flap", H, T, d, "progressive")
    assert abs(f_full) / f_prog == pytest.approx(9.1, abs=0.3)
    assert math.degrees(np.angle(f_full)) == pytest.approx(-150, abs=3)


def test_second_order_rejects_bad_settings():
    with pytest.raises(ValueError, match="method"):
        theory.second_order_paddle("piston", 0.02, 1.5, 0.3, "madsen")
    with pytest.raises(ValueError, match="n_evanescent"):
        theory.second_order_paddle("piston", 0.02, 1.5, 0.3, n_evanescent=0)
    with pytest.raises(ValueError, match="method"):
        wavegen.SecondOrder(0.03, 1.5, method="madsen")


def test_second_order_target_includes_the_bound_harmonic():
    """What an absorber compares the face's elevation with: the first harmonic and the bound
    second harmonic locked to it (else the absorber would radiate a free one back out)."""
    sig = wavegen.SecondOrder(0.05, 1.5)
    w = 2 * math.pi / 1.5
    a2 = theory.stokes2_bound_amplitude(0.025, 1.5, 0.3)
    for t in (3.1, 4.45):
        assert sig.eta_target(t) == pytest.approx(0.025 * math.cos(w * t) + a2 * math.cos(2 * w * t),
                                                  rel=1e-12)


def test_flap_second_order_warns_without_the_evanescent_modes():
    """Madsen's progressive-mode forms leave out what makes a flap's free harmonic: they warn;
    the full theory, the default, does not."""
    with pytest.warns(UserWarning, match="flap"):
        wavegen.SecondOrder(0.03, 1.5, paddle="flap", method="progressive")
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sig = wavegen.SecondOrder(0.03, 1.5, paddle="flap")
    assert sig.method == "full" and sig.x2c != 0.0


def test_stokes_bound_amplitude_deep_water():
    """Deep water: a2 = k a^2 / 2."""
    d, T, a = 3.0, 0.8, 0.01
    k = theory.wavenumber(T, d)
    assert theory.stokes2_bound_amplitude(a, T, d) == pytest.approx(0.5 * k * a * a, rel=1e-3)


# ------------------------------------------------------------------ second order, pairs
@pytest.mark.parametrize("period", [0.8, 1.5, 3.0])
def test_pair_forcing_gives_stokes_second_harmonic(period):
    """The pairs' free-surface forcing and bound potential, a component with itself: the
    bound elevation 1/2 L_aa a^2 is Stokes' second harmonic (Dean & Dalrymple 1991)."""
    d, a = 0.3, 0.01
    L = theory.second_order_bound_elevation([1.0 / period], d, "sum")
    assert 0.5 * L[0, 0] * a * a == pytest.approx(theory.stokes2_bound_amplitude(a, period, d),
                                                  rel=1e-9)


@pytest.mark.parametrize("f0", [0.5, 0.8, 1.2])
def test_pair_forcing_gives_the_set_down_under_a_group(f0):
    """The difference-frequency forcing (b's complex conjugate) and bound potential in the
    narrow-band limit: the long wave bound to a group, Longuet-Higgins & Stewart's (1962)
    -S_xx / (rho (g d - cg^2)), S_xx = rho g a1 a2 (2n - 1/2) for the pair's cross term
    (within 2e-5 at df = f0 / 400, computed; 0.1-1.1 % at f0 / 16: the finite bandwidth's
    own change, larger in deeper water)."""
    d, g = 0.3, theory.G
    k = theory.wavenumber(1.0 / f0, d)
    kd = k * d
    n = 0.5 * (1 + 2 * kd / math.sinh(2 * kd))
    cg = theory.group_velocity(1.0 / f0, d)
    lhs = -g * (2 * n - 0.5) / (g * d - cg * cg)
    for df, tol in ((f0 / 400, 1e-4), (f0 / 16, 2e-2)):
        L = theory.second_order_bound_elevation([f0 - df / 2, f0 + df / 2], d, "difference")
        assert L[1, 0] == pytest.approx(lhs, rel=tol)
        assert L[0, 1] == 0.0 and L[0, 0] == 0.0       # no pair with w_a <= w_b
    # and the sum of two nearly equal components is twice the self term's bound wave
    L = theory.second_order_bound_elevation([f0, f0 * 1.001], d, "sum")
    assert L[0, 1] == pytest.approx(L[0, 0], rel=1e-2)


def test_pair_transfer_is_symmetric_and_continuous():
    """The sum-frequency transfer is symmetric in the pair and tends to the self term as the
    frequencies meet (the cross term is twice the self term's, so T_ab -> T_aa); the
    difference transfer of a pair (a, b) and of (b, a) are complex conjugates in effect (only
    w_a > w_b is kept), and grows as 1 / (w_a - w_b): a long wave's displacement for a
    finite flux."""
    d = 0.3
    for paddle in ("piston", "flap"):
        T, F = theory.second_order_transfer(paddle, [0.6, 0.75, 0.9], d, "sum")
        assert np.allclose(T, T.T, rtol=1e-12, atol=0)
        T2, _ = theory.second_order_transfer(paddle, [0.6, 0.6 * 1.0005], d, "sum")
        assert abs(T2[0, 1] / T2[0, 0] - 1) < 5e-3
        D, _ = theory.second_order_transfer(paddle, [0.6, 0.6 + 0.02, 0.6 + 0.04], d,
                                            "difference")
        assert D[0, 1] == 0 and D[1, 1] == 0 and D[1, 0] != 0
        assert abs(D[2, 0]) / abs(D[1, 0]) == pytest.approx(0.5, rel=0.1)
    with pytest.raises(ValueError, match="kind"):
        theory.second_order_transfer("piston", [0.6], d, "super")


def test_pair_free_wave_does_not_depend_on_the_method_sizing_the_correction():
    """F, the free wave first-order generation radiates, is the progressive mode's amplitude
    whichever method sizes T: "depth_mean" (Madsen's depth-mean estimate of the correction)
    gives the "progressive" method's F for every pair, and its self term is the regular
    ``free_second_harmonic_amplitude`` (a depth-mean projection of the free wave read 7.4
    times it for a piston at 1 Hz in 0.3 m)."""
    d, fr = 0.3, [0.6, 0.8, 1.0]
    for kind in ("sum", "difference"):
        _, Fm = theory.second_order_transfer("piston", fr, d, kind, method="depth_mean")
        _, Fp = theory.second_order_transfer("piston", fr, d, kind, method="progressive")
        assert np.allclose(Fm, Fp, rtol=1e-12, atol=0)
    H = 0.02
    _, F = theory.second_order_transfer("piston", [1.0], d, "sum", method="depth_mean")
    x1 = theory.stroke_for_height("piston", H, 1.0, d) / 2
    free = theory.free_second_harmonic_amplitude("piston", H, 1.0, d, method="depth_mean")
    assert abs(0.5 * F[0, 0] * x1 * x1) == pytest.approx(abs(free), rel=1e-6)


def test_spectral_second_order_of_one_component_is_second_order_regular():
    """One component generated to second order (superharmonics) is the regular
    ``SecondOrder`` signal (30 against its 100 evanescent modes: within 0.5 %), phase and
    ramp included, and so is the absorber's target (the bound harmonic)."""
    H, T, d = 0.04, 1.5, 0.3
    reg = wavegen.SecondOrder(H, T, depth=d)
    one = wavegen.Spectral(np.array([1.0 / T]), np.array([H / 2]), np.zeros(1), depth=d,
                           ramp=T, order=2, second_order="sum")
    lin = wavegen.Spectral(np.array([1.0 / T]), np.array([H / 2]), np.zeros(1), depth=d, ramp=T)
    for t in (0.4, 1.1, 3.3, 7.9):
        x2_reg = reg.swl(t)[0] - lin.swl(t)[0]
        x2_one = one.swl(t)[0] - lin.swl(t)[0]
        assert x2_one == pytest.approx(x2_reg, rel=5e-3, abs=5e-3 * abs(reg.x2))
        # the absorber's target: the component and its bound harmonic, as SecondOrder's
        assert one.eta_target(t) == pytest.approx(reg.eta_target(t), rel=1e-9, abs=1e-12)
    assert lin.eta_target(2.0) != one.eta_target(2.0)


def test_spectral_second_order_bookkeeping():
    """Second-order irregular signals: consistent in time, the subharmonic part included by
    default, recomputed with new phases; settings that need order 2 refuse order 1."""
    both = wavegen.irregular(hs=0.03, tp=1.0, n_components=40, order=2)
    summ = wavegen.irregular(hs=0.03, tp=1.0, n_components=40, order=2, second_order="sum")
    assert both.second_order == "both" and np.min(both.omega2) < np.min(summ.omega2)
    _fd_check(both, [0.3, 0.77, 5.13])
    redrawn = wavegen.irregular(hs=0.03, tp=1.0, n_components=40, order=2)
    phases = redrawn.redraw_phases(np.random.default_rng(3), 20.0)
    fresh = wavegen.Spectral(redrawn.frequencies, redrawn.amplitudes, phases, ramp=1.0,
                             order=2)
    for t in (2.2, 9.7):
        assert redrawn.swl(t) == pytest.approx(fresh.swl(t), rel=1e-10, abs=1e-14)
    with pytest.raises(ValueError, match="method.*order=2"):
        wavegen.irregular(method="progressive")
    with pytest.raises(ValueError, match="second_order"):
        wavegen.irregular(order=2, second_order="difference")
    with pytest.raises(ValueError, match="order"):
        wavegen.focused(order=3)
    # a focused group to second order keeps its linear focus and gains the pairs' motion
    foc = wavegen.focused(amplitude=0.02, focus_t=10.0, n_components=30, order=2)
    assert float(foc.eta(2.0, 10.0)) == pytest.approx(0.02, rel=1e-12)
    assert len(foc.x2) > 0 and np.max(np.abs(foc.x2)) > 0


# ------------------------------------------------------------------ signals
def _fd_check(sig, ts, eps=1e-5):
    """velocity and acceleration of ``sig.swl`` against central differences of its offset."""
    for t in ts:
        x, v, a = sig.swl(t)
        xp, vp, _ = sig.swl(t + eps)
        xm, vm, _ = sig.swl(t - eps)
        assert v == pytest.approx((xp - xm) / (2 * eps), rel=1e-5, abs=1e-9)
        assert a == pytest.approx((vp - vm) / (2 * eps), rel=1e-4, abs=1e-7)


def test_signals_are_consistent_in_time():
    ts = [0.3, 0.77, 1.9, 5.13]
    _fd_check(wavegen.irregular(hs=0.03, tp=1.0, n_components=50), ts)
    _fd_check(wavegen.SecondOrder(0.05, 1.5), ts)
    _fd_check(wavegen.SecondOrder(0.05, 1.5, paddle="flap"), ts)     # with a cos 2wt part
    _fd_check(wavegen.focused(amplitude=0.02, focus_t=10.0, n_components=30), ts)


def test_flap_swl_conversion_round_trip():
    flap = wavemakers.get("flap")
    d = 0.3
    for x, v, a in [(0.02, 0.1, 0.3), (-0.05, -0.2, 1.0)]:
        th, om, al = flap.from_swl(x, v, a, d)
        assert flap.to_swl(th, om, d) == pytest.approx((x, v), rel=1e-12)
        # angular acceleration against differentiating atan(X(t)/d) for X = x + v t + a t^2/2
        e = 1e-5
        f = lambda t: math.atan((x + v * t + 0.5 * a * t * t) / d)
        assert al == pytest.approx((f(e) - 2 * f(0) + f(-e)) / (e * e), rel=1e-4)


def test_irregular_signal_targets():
    sig = wavegen.irregular(hs=0.03, tp=1.2, n_components=120, seed=4)
    assert sig.hm0 == pytest.approx(0.03, rel=1e-12)
    same = wavegen.irregular(hs=0.03, tp=1.2, n_components=120, seed=4)
    other = wavegen.irregular(hs=0.03, tp=1.2, n_components=120, seed=5)
    assert np.array_equal(sig.phases, same.phases) and not np.allclose(sig.phases, other.phases)
    # each component's elevation at the paddle is m_i V_i / w_i (Biesel, in phase with the
    # paddle's velocity)
    one = wavegen.regular(height=0.02, period=1.0)
    t = 3.3
    x, v, _ = one.swl(t)
    m = theory.biesel_ratio("piston", 1.0, 0.3)
    assert one.eta_target(t) == pytest.approx(m * v / (2 * math.pi), rel=1e-12)


def test_focused_signal_focuses():
    sig = wavegen.focused(amplitude=0.025, tp=1.0, focus_x=1.5, focus_t=10.0)
    assert float(sig.eta(1.5, 10.0)) == pytest.approx(0.025, rel=1e-12)
    xs, ts = np.linspace(0.5, 2.5, 81), np.linspace(8.0, 12.0, 201)
    grid = sig.eta(xs[None, :], ts[:, None])
    i, j = np.unravel_index(np.argmax(grid), grid.shape)
    assert abs(xs[j] - 1.5) < 0.03 and abs(ts[i] - 10.0) < 0.03
    with pytest.raises(ValueError, match="focus_t"):
        wavegen.focused(focus_x=3.0, focus_t=2.0)


def test_absorption_gain_shallow_limit():
    d = 0.3
    g = wavegen.absorption_gain("piston", 8.0, d)          # kd = 0.14
    assert g == pytest.approx(math.sqrt(9.81 / d), rel=0.01)


# ------------------------------------------------------------------ scene builder and CLI
@pytest.mark.parametrize("kw,match", [
    ({"motion": "jonswap", "height": 0.02}, "takes no height"),
    ({"motion": "sine", "hs": 0.02}, "takes no hs"),
    ({"motion": "jonswap", "tp": 1.0, "period": 1.0}, "tp or period"),
    ({"motion": "jonswap", "stroke": 0.05}, "stroke"),
    ({"motion": "absorb"}, "absorption"),
    ({"motion": "commanded", "absorption": True}, "absorption"),
    ({"motion": "sine", "absorption": {"gian": 2.0}}, "gian"),
    ({"motion": "second_order", "height": 0.02, "stroke": 0.02}, "height or stroke"),
    ({"motion": "pierson_moskowitz", "gamma": 2.0}, "takes no gamma"),
    ({"motion": "jonswap", "hs": 0.5}, "hs"),
    ({"motion": "focused", "focus_x": 3.0, "focus_t": 1.0}, "focus_t"),
    ({"absorber": False, "far_paddle": {"motion": "jonswap", "hs": 0.02, "tpp": 1.0}}, "tpp"),
    ({"absorber": False, "far_paddle": {"motion": "wobble"}}, "far_paddle motion"),
    ({"motion": "second_order", "height": 0.2, "period": 1.0}, "breaking"),
])
def test_wave_machine_rejects_bad_wave_settings(kw, match):
    with pytest.raises(ValueError, match=match):
        scenes.wave_machine(dx=0.03, **kw)


def test_cli_runs_each_motion(tmp_path, capsys):
    for sets in (["motion=jonswap", "hs=0.02", "tp=0.9"], ["motion=second_order", "height=0.03"],
                 ["motion=jonswap", "hs=0.02", "tp=0.9", "n_components=40", "order=2"],
                 ["motion=focused", "focus_amplitude=0.02", "focus_x=1.0", "focus_t=6.0"],
                 ["motion=sine", "absorption=true"]):
        args = ["run", "wave_machine", "--dx", "0.05", "--duration", "0.3", "--no-video",
                "--no-vtk", "--set", "length=2.0"]
        for s in sets:
            args += ["--set", s]
        assert solver_main(args) == 0
        out = capsys.readouterr().out
        assert "wave_machine_piston" in out and "particles=" in out
