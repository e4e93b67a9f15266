"""Closed-form linear wave theory (physics.md sections 2-4): the references the solver is
validated against and the environments draw their targets from."""
import math

G = 9.81  # m/s^2


def wavenumber(period, depth, g=G):
    """k (1/m) from the dispersion relation w^2 = g k tanh(k d), by Newton iteration."""
    if not (period > 0 and depth > 0):
        raise ValueError(f"period and depth must be > 0, got {period!r}, {depth!r}")
    w2 = (2 * math.pi / period) ** 2
    k = max(w2 / g, math.sqrt(w2 / (g * depth)))
    for _ in range(100):
        th = math.tanh(k * depth)
        f = g * k * th - w2
        df = g * th + g * k * depth * (1 - th * th)
        dk = f / df
        k -= dk
        if abs(dk) < 1e-14 * k:
            break
    return k


def period_from_k(k, depth, g=G):
    return 2 * math.pi / math.sqrt(g * k * math.tanh(k * depth))


def wavelength(period, depth, g=G):
    return 2 * math.pi / wavenumber(period, depth, g)


def group_velocity(period, depth, g=G):
    k = wavenumber(period, depth, g)
    c = 2 * math.pi / period / k
    kd = k * depth
    return 0.5 * c * (1 + 2 * kd / math.sinh(2 * kd))


def biesel_piston(kd):
    """H/S of a piston wavemaker (physics.md section 4)."""
    return 2 * (math.cosh(2 * kd) - 1) / (math.sinh(2 * kd) + 2 * kd)


def biesel_flap(kd):
    """H/S of a flap hinged at the floor, S the stroke at the still-water level."""
    return 4 * (math.sinh(kd) / kd) * (kd * math.sinh(kd) - math.cosh(kd) + 1) / (math.sinh(2 * kd) + 2 * kd)


def biesel_ratio(paddle, period, depth, g=G):
    kd = wavenumber(period, depth, g) * depth
    if paddle == "piston":
        return biesel_piston(kd)
    if paddle == "flap":
        return biesel_flap(kd)
    raise ValueError(f"paddle must be 'piston' or 'flap', got {paddle!r}")


def stroke_for_height(paddle, height, period, depth, g=G):
    """Stroke S (m, peak to peak) that makes a wave of height ``height`` (Biesel)."""
    return height / biesel_ratio(paddle, period, depth, g)


def standing_wave_period(tank_length, depth, mode=1, g=G):
    return period_from_k(mode * math.pi / tank_length, depth, g)


def breaking_height(period, depth, g=G):
    """Largest regular-wave height before breaking: the Miche limit
    H/L = 0.142 tanh(kd), which tends to McCowan's H/d = 0.78 in shallow water."""
    k = wavenumber(period, depth, g)
    return min(0.142 * math.tanh(k * depth) * 2 * math.pi / k, 0.78 * depth)
