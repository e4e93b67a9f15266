"""Gauge arrays and wave analysis (solver.diagnostics): spectra and spectral statistics,
harmonic amplitudes, bound / free second harmonics, and incident / reflected wave separation
by two gauges (Goda & Suzuki 1976) and three gauges (Mansard & Funke 1980), each checked
against synthetic records with a known answer; and a GaugeArray on a still tank."""
import math

import numpy as np
import pytest

from solver.diagnostics import (GaugeArray, band_energy_ratios, free_second_harmonic, harmonic_amplitudes,
                                reflection_three_gauge, reflection_two_gauge,
                                regular_wave_separation, spectral_stats, spectrum)
from solver.theory import wavenumber

DEPTH = 0.5          # m
PERIOD = 1.6         # s: k d = 1.02
K = wavenumber(PERIOD, DEPTH)
W = 2 * math.pi / PERIOD
DT = 0.02            # s
T_REG = np.arange(int(round(32 * PERIOD / DT))) * DT   # 32 whole periods: no FFT leakage
XS = np.array([1.0, 1.6, 2.3])                          # m: k spacing 1.22 and 2.65


def regular_sea(kr, a=0.05, noise=5e-4, seed=1):
    """Incident a cos(w t - k x + 0.4) plus reflected kr a cos(w t + k x + 1.3) at XS, plus
    white noise of rms ``noise`` m: records of shape (n, 3)."""
    etas = np.stack([a * np.cos(W * T_REG - K * x + 0.4) + kr * a * np.cos(W * T_REG + K * x + 1.3)
                     for x in XS], axis=1)
    return etas + np.random.default_rng(seed).normal(0.0, noise, etas.shape)


@pytest.mark.parametrize("kr", [0.0, 0.3, 1.0])
def test_reflection_recovers_kr_and_incident_height(kr):
    """Both methods: kr within 0.02, the incident height within 2 % of 2 sqrt(2) a, and the
    incident complex amplitude at x1 within 2 % of a exp(i (0.4 - k x1))."""
    a = 0.05
    etas = regular_sea(kr, a)
    band = (0.5 / PERIOD, 1.5 / PERIOD)
    two = reflection_two_gauge(T_REG, etas[:, 0], etas[:, 1], XS[1] - XS[0], DEPTH, f_range=band)
    three = reflection_three_gauge(T_REG, etas, XS, DEPTH, f_range=band)
    a_true = a * np.exp(1j * (0.4 - K * XS[0]))
    for r in (two, three):
        assert abs(r["kr"] - kr) < 0.02
        assert r["hm0_incident"] == pytest.approx(2 * math.sqrt(2) * a, rel=0.02)
        assert r["hm0_reflected"] == pytest.approx(2 * math.sqrt(2) * a * kr, abs=0.02 * a * 2.83)
        peak = np.argmax(np.abs(r["a_incident"]))
        assert r["f"][peak] == pytest.approx(1 / PERIOD, rel=1e-9)
        assert abs(r["a_incident"][peak] - a_true) < 0.02 * a


def test_reflection_drops_singular_frequencies():
    """Two gauges half a wavelength apart: the wave's own frequency (sin k s = 0) is dropped
    and nothing is left in a narrow band around it."""
    etas = regular_sea(0.3)
    s = math.pi / K
    r = reflection_two_gauge(T_REG, etas[:, 0], etas[:, 1], s, DEPTH)
    assert np.all(np.abs(np.sin(np.array([wavenumber(1 / f, DEPTH) for f in r["f"]]) * s)) >= 0.1)
    with pytest.raises(ValueError, match="no frequency"):
        reflection_two_gauge(T_REG, etas[:, 0], etas[:, 1], s, DEPTH,
                             f_range=(0.99 / PERIOD, 1.01 / PERIOD))


@pytest.mark.parametrize("toward", ["+x", "-x"])
def test_regular_wave_separation_short_window(toward):
    """One period sampled at 20 points (not a whole number of samples per period), three
    gauges, the first three harmonics with known incident and reflected amplitudes and a mean
    offset per gauge: recovered to round-off; with the noise of regular_sea, kr within 0.02
    from a single period; and it agrees with the FFT-based three-gauge method on a long
    record."""
    sgn = -1.0 if toward == "+x" else 1.0
    t = 3.0 + np.arange(20) * (PERIOD / 19.3)
    amps = {1: (0.05 * np.exp(0.4j), 0.02 * np.exp(-1.1j)), 2: (0.004 * np.exp(1j), 0.003),
            3: (0.0, 0.001j)}
    etas = np.zeros((len(t), len(XS))) + np.array([0.002, -0.001, 0.0])
    for n, (ai, ar) in amps.items():
        E = np.exp(1j * sgn * wavenumber(PERIOD / n, DEPTH) * (XS - XS[0]))
        etas += np.real((ai * E + ar * np.conj(E))[None, :] * np.exp(1j * n * W * t)[:, None])
    r = regular_wave_separation(t, etas, XS, PERIOD, DEPTH, toward=toward, harmonics=3)
    for n, (ai, ar) in amps.items():
        assert abs(r["incident_harmonics"][n - 1] - ai) < 1e-12
        assert abs(r["reflected_harmonics"][n - 1] - ar) < 1e-12
    assert r["kr"] == pytest.approx(0.4, rel=1e-10)
    if toward == "+x":
        etas = regular_sea(0.3)
        one = (T_REG >= 5.0) & (T_REG <= 5.0 + PERIOD)
        r = regular_wave_separation(T_REG[one], etas[one], XS, PERIOD, DEPTH)
        assert abs(r["kr"] - 0.3) < 0.02
        r3 = reflection_three_gauge(T_REG, etas, XS, DEPTH, f_range=(0.5 / PERIOD, 1.5 / PERIOD))
        assert regular_wave_separation(T_REG, etas, XS, PERIOD, DEPTH)["kr"] == pytest.approx(
            r3["kr"], abs=0.01)
    with pytest.raises(ValueError, match="cannot separate"):
        regular_wave_separation(t, etas[:, :2] if toward == "-x" else etas[:len(t), :2],
                                [0.0, math.pi / wavenumber(PERIOD, DEPTH)], PERIOD, DEPTH)


def test_band_energy_ratios_find_a_band_that_lost_energy():
    """A sea whose components between 1.0 and 1.4 Hz arrive at half their amplitude against
    its target: band_energy_ratios reads 0.25 there and 1 elsewhere (within 5 %: the Welch
    window leaks a little across the band edges), NaN in a band that holds no frequency, and
    rejects edges that do not increase."""
    rng = np.random.default_rng(7)
    fi = np.linspace(0.4, 2.0, 160)
    a = np.full(fi.shape, 0.002)
    phase = rng.uniform(0, 2 * math.pi, fi.shape)
    t = np.arange(0, 600, 0.05)
    lost = np.where((fi > 1.02) & (fi < 1.38), 0.5, 1.0)
    eta_t = (a * np.cos(2 * math.pi * np.outer(t, fi) + phase)).sum(axis=1)
    eta = (lost * a * np.cos(2 * math.pi * np.outer(t, fi) + phase)).sum(axis=1)
    f, S = spectrum(t, eta, nperseg=2048)
    _, S_t = spectrum(t, eta_t, nperseg=2048)
    r = band_energy_ratios(f, S, S_t, [0.5, 0.95, 1.05, 1.35, 1.45, 1.9, 3.0, 10.5, 12.0])
    assert r[0] == pytest.approx(1.0, rel=0.05)
    assert r[2] == pytest.approx(0.25, rel=0.05)
    assert r[4] == pytest.approx(1.0, rel=0.05)
    assert 0.25 < r[1] < 1.0 and 0.25 < r[3] < 1.0     # bands across an edge of the loss
    assert np.isnan(r[7])                                # above Nyquist (10 Hz)
    with pytest.raises(ValueError, match="edges must be increasing"):
        band_energy_ratios(f, S, S_t, [1.0, 0.5])
    with pytest.raises(ValueError, match="S_ref must be"):
        band_energy_ratios(f, S, S_t[:-1], [0.5, 1.0])


def test_irregular_sea_spectral_stats():
    """100 components, random phases (seeded), amplitudes a_i = sqrt(2 S(f_i) df) from a
    Gaussian spectrum peaked at 0.7 Hz: hm0 within 3 % of 4 sqrt(sum a_i^2 / 2),
    tp_weighted within 5 % of 1 / 0.7 s, tm01 and tm02 within 3 % of the components' moments."""
    rng = np.random.default_rng(2024)
    fp, sigma = 0.7, 0.1                                   # Hz
    fi = np.linspace(0.3, 1.5, 100)
    dfi = fi[1] - fi[0]
    fi = fi + rng.uniform(-0.3, 0.3, fi.shape) * dfi
    a = np.sqrt(2 * 0.01 * np.exp(-0.5 * ((fi - fp) / sigma) ** 2) * dfi)
    phase = rng.uniform(0, 2 * math.pi, fi.shape)
    t = np.arange(0, 1200, 0.05)
    eta = (a * np.cos(2 * math.pi * np.outer(t, fi) + phase)).sum(axis=1)
    f, S = spectrum(t, eta)
    st = spectral_stats(f, S)
    var = np.sum(a ** 2) / 2
    assert st["hm0"] == pytest.approx(4 * math.sqrt(var), rel=0.03)
    assert st["m0"] == pytest.approx(var, rel=0.06)
    assert st["tp_weighted"] == pytest.approx(1 / fp, rel=0.05)
    assert st["tm01"] == pytest.approx(np.sum(a ** 2) / np.sum(a ** 2 * fi), rel=0.03)
    tm02 = math.sqrt(np.sum(a ** 2) / np.sum(a ** 2 * fi ** 2))
    assert st["tm02"] == pytest.approx(tm02, rel=0.03)
    # one spectrum per gauge column
    f2, S2 = spectrum(t, np.column_stack([eta, 2 * eta]))
    assert S2.shape == (len(f), 2)
    assert np.allclose(S2[:, 1], 4 * S)


def test_harmonic_amplitudes_clean_signal():
    """eta = 0.01 + 0.03 cos(w t + 0.7) + 0.004 cos(2 w t - 2.1): A = (0.03 e^{0.7i},
    0.004 e^{-2.1i}) to 1e-6 m, from a record starting at t = 3.3 s; per column for 2-D eta."""
    t = 3.3 + np.arange(400) * 0.013
    eta = 0.01 + 0.03 * np.cos(W * t + 0.7) + 0.004 * np.cos(2 * W * t - 2.1)
    A = harmonic_amplitudes(t, eta, PERIOD)
    assert A.shape == (2,)
    assert abs(A[0] - 0.03 * np.exp(0.7j)) < 1e-6
    assert abs(A[1] - 0.004 * np.exp(-2.1j)) < 1e-6
    A2 = harmonic_amplitudes(t, np.column_stack([eta, -eta]), PERIOD, n_harmonics=3)
    assert A2.shape == (3, 2)
    assert np.allclose(A2[:2, 0], A, atol=1e-9) and np.allclose(A2[:, 1], -A2[:, 0], atol=1e-12)
    assert abs(A2[2, 0]) < 1e-9


def test_free_second_harmonic_end_to_end():
    """Gauge records of a first harmonic plus a bound (2k) and a free (k2 at 2w) second
    harmonic with noise: harmonic_amplitudes then free_second_harmonic recover B and F within
    5 %."""
    k_bound, k_free = 2 * K, wavenumber(PERIOD / 2, DEPTH)
    B, F = 0.004 * np.exp(0.7j), 0.002 * np.exp(-1.1j)
    xs = np.linspace(0.5, 4.0, 12)
    t = T_REG[:800]
    rng = np.random.default_rng(7)
    etas = np.stack([0.05 * np.cos(W * t - K * x)
                     + np.real((B * np.exp(-1j * k_bound * x) + F * np.exp(-1j * k_free * x))
                               * np.exp(2j * W * t)) for x in xs], axis=1)
    etas += rng.normal(0.0, 1e-3, etas.shape)
    A2 = harmonic_amplitudes(t, etas, PERIOD)[1]
    B_fit, F_fit, rms = free_second_harmonic(xs, A2, k_bound, k_free)
    assert abs(B_fit - B) < 0.05 * abs(B)
    assert abs(F_fit - F) < 0.05 * abs(F)
    assert rms < 0.05 * abs(F)


T_BAD = np.concatenate([np.arange(100) * 0.02, [2.5]])
ETA = np.sin(np.arange(400) * 0.1)
T_OK = np.arange(400) * 0.02


@pytest.mark.parametrize("call,name", [
    (lambda: spectrum(T_BAD, np.zeros(101)), "uniformly sampled"),
    (lambda: reflection_two_gauge(T_BAD, np.zeros(101), np.zeros(101), 0.5, DEPTH),
     "uniformly sampled"),
    (lambda: spectrum(T_OK, ETA, nperseg=1), "nperseg"),
    (lambda: spectrum(T_OK, ETA, nperseg=401), "nperseg"),
    (lambda: spectrum(T_OK, ETA, nperseg=64.0), "nperseg"),
    (lambda: spectrum(T_OK, ETA[:-1]), "eta"),
    (lambda: spectral_stats(*spectrum(T_OK, ETA), f_range=(2.0, 1.0)), "f_range"),
    (lambda: spectral_stats(*spectrum(T_OK, ETA), f_range=(-1.0, 1.0)), "f_range"),
    (lambda: spectral_stats(*spectrum(T_OK, ETA), f_range=(0.0, float("nan"))), "f_range"),
    (lambda: spectral_stats(*spectrum(T_OK, ETA), f_range=(100.0, 200.0)), "f_range"),
    (lambda: reflection_two_gauge(T_OK, ETA, ETA, 0.5, DEPTH, f_range=(3.0, 1.0)), "f_range"),
    (lambda: reflection_two_gauge(T_OK, ETA, ETA, 0.0, DEPTH), "spacing"),
    (lambda: reflection_two_gauge(T_OK, ETA, ETA, 0.5, -1.0), "depth"),
    (lambda: reflection_three_gauge(T_OK, np.column_stack([ETA, ETA]), [0, 0.5], DEPTH),
     "at least 3"),
    (lambda: reflection_three_gauge(T_OK, np.column_stack([ETA, ETA]), [0, 0.5, 1.0], DEPTH),
     "etas"),
    (lambda: free_second_harmonic([0.0, 1.0], [1, 1], 4.0, 6.0), "at least 3"),
    (lambda: free_second_harmonic([0.0, 0.1, 0.2], [1, 1, 1], 4.0, 6.0), "quarter of the beat"),
    (lambda: free_second_harmonic([0.0, 1.0, 2.0], [1, 1, 1], 4.0, 4.0), "k_free"),
    (lambda: free_second_harmonic([0.0, 1.0, 2.0], [1, 1, 1], -4.0, 6.0), "k_bound"),
    (lambda: harmonic_amplitudes(T_OK, ETA, 0.0), "period"),
    (lambda: harmonic_amplitudes(T_OK, ETA, 1.0, n_harmonics=0), "n_harmonics"),
    (lambda: harmonic_amplitudes(T_OK, ETA, 100.0), "span at least one period"),
    (lambda: regular_wave_separation(T_OK, np.column_stack([ETA, ETA]), [0, 0.5], 0.0,
                                     DEPTH), "period"),
    (lambda: regular_wave_separation(T_OK, np.column_stack([ETA, ETA]), [0, 0.5], 1.0,
                                     DEPTH, toward="up"), "toward"),
    (lambda: regular_wave_separation(T_OK, np.column_stack([ETA, ETA]), [0, 0.5], 1.0,
                                     DEPTH, harmonics=0), "harmonics"),
    (lambda: regular_wave_separation(T_OK, ETA[:, None], [0, 0.5], 1.0, DEPTH), "etas"),
    (lambda: regular_wave_separation(T_OK[:6], np.column_stack([ETA, ETA])[:6], [0, 0.5], 1.0,
                                     DEPTH, harmonics=3), "samples"),
    (lambda: GaugeArray([]), "xs"),
    (lambda: GaugeArray([0.1, float("inf")]), "xs"),
    (lambda: GaugeArray([0.1], half_width=-0.01), "half_width"),
    (lambda: GaugeArray([0.1], level=float("nan")), "level"),
])
def test_bad_arguments(call, name):
    with pytest.raises(ValueError, match=name):
        call()


@pytest.fixture(scope="module")
def still_tank():
    from solver import Simulation, scenes
    return Simulation(scenes.hydrostatic_tank(dx=0.03), threads=1)


def test_gauge_array_on_still_tank(still_tank, tmp_path):
    """Two records of a still 0.3 m tank 0.6 m long: eta of shape (2, 4), |eta| < 0.01 m
    about the first record and about the given level 0.3 m; a gauge at x = 0.7 m, beyond the
    end wall, is refused at the first record."""
    sim = still_tank
    xs = [0.06, 0.2, 0.4, 0.54]
    ga, ga_level = GaugeArray(xs), GaugeArray(xs, level=0.3)
    for _ in range(2):
        sim.advance(0.05)
        ga.record(sim)
        ga_level.record(sim)
    assert ga.t.shape == (2,) and np.all(np.diff(ga.t) > 0)
    for g in (ga, ga_level):
        assert g.eta.shape == (2, len(xs))
        assert np.all(np.abs(g.eta) < 0.01)
    assert np.all(ga.eta[0] == 0.0)
    with pytest.raises(ValueError, match="sim.time"):
        ga.record(sim)                     # no time has passed since the last record
    with pytest.raises(ValueError, match="xs=0.7"):
        GaugeArray([0.3, 0.7]).record(sim)
    path = tmp_path / "gauges.csv"
    ga.to_csv(path)
    lines = path.read_text().splitlines()
    assert lines[0] == "t,x=0.06m,x=0.2m,x=0.4m,x=0.54m"
    assert np.allclose(np.loadtxt(path, delimiter=",", skiprows=1), np.column_stack([ga.t, ga.eta]))
