"""Where a paddle's wave height goes between the wall and three depths out: the wave height
along a gauge array from 0.25 d to 1.5 d + one wavelength against linear wavemaker theory
*with* its evanescent modes (``theory.wavemaker_near_field``), the paddle's mean power against
the energy flux E c_g of Biesel's wave, the wave's height from its kinetic energy over one
wavelength (a measure independent of the gauges), and the measured wavenumber -- one run per
case, the controlled runs changing one thing each.

    python benchmarks/near_field.py [--cases base flap d20 ...] [--out benchmarks/results]

Cases (the fast preset unless said): ``base`` (piston, T = 1 s, H = 0.1 d, d/10), ``flap``,
``d20`` (dx = d/20), ``small`` (H = 0.03 d), ``late`` (the window 4 s later), ``alpha002``
(alpha 0.002), ``wall0`` (no floor under the walls' artificial viscosity: the fluid's alpha
there too), ``c10`` (c0 = 10 sqrt(g d)), ``c7`` / ``flap_c7`` / ``T15_c7`` / ``flap_T15_c7`` (c0 = 7 sqrt(g d): the four paddle cases), ``hat1`` (the gauges' hat 1 dx wide instead of 2: what the
gauge's own spatial average costs), ``delta003`` (delta 0.03), ``cfl02`` (cfl 0.2: the time
integration), ``support35`` / ``support28`` (kernel support 3.5 / 2.8 dx instead of 3: more / fewer
neighbours), ``still`` (H = 0.001 d: the same scene and window without a wave to speak of;
its kinetic-energy columns times (0.001 / 0.1)^2 are the still water's share of the base
case's), ``T15`` / ``flap_T15`` (T = 1.5 s, kd = 0.80: the long end of issue 11's kd range);
``waves``, ``flap_waves``, ``T15_waves``, ``flap_T15_waves``: the four paddle cases at the
"waves" preset (``shifting=1, shifting_walls="taper"``); ``base_pgrad``, ``flap_pgrad``, ``T15_pgrad``, ``flap_T15_pgrad``: those four with
``wall_pressure_gradient="renormalised"``. Each runs a flume of 3 d + 5 wavelengths with an absorbing zone over the
last (its reflection returns after the window) and measures over 4 periods from the time the
front has passed the last gauge plus 2 periods.

Columns: ``H/H_lin`` -- the gauges' first-harmonic height over the theory's at the same x
(mean over 1-3 d); ``H at 3 d (fit)`` -- a straight-line fit of H/H_B over the gauges from
1.5 to 4.5 d, at 3 d (a single gauge scatters by +-1.5 % at d/10); ``power`` -- the
paddle's mean power over E c_g of Biesel's wave, as a height sqrt(P / P_B); ``KE`` -- the
height from the mean kinetic energy in [1.5 d, 1.5 d + L] (velocities averaged in 2 dx cells
first, so particle-scale noise does not count), E_kin = rho g H^2 L / 16; ``particle-scale KE`` -- the kinetic energy the 2 dx cells' averages leave out (the
particles' motion about their cell's mean), over Biesel's wave's kinetic energy on the span;
``velocity`` --
the height from the first harmonic of the horizontal velocity averaged in fixed 2 dx cells
below the troughs over the same span, fitted to linear theory's cosh k(z + d) profile;
``gauges on the KE span`` -- the gauges' mean over the same span; ``mass gauges`` -- the same
with the column's mass over rho0 instead of its volume (a compressed column holds more mass
than its height says: under a crest by ~g tanh(kd) / (k c0^2) of eta, 2.6 % at the fast preset); ``k/k_th``. Writes near_field.md (appends).
"""
import argparse
import json
import math
import os
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
G = 9.81
CASES = {
    "base": {},
    "flap": {"paddle": "flap"},
    "d20": {"d_over_dx": 20},
    "small": {"hod": 0.03},
    "late": {"t_shift": 4.0},
    "alpha002": {"alpha": 0.002},
    "wall0": {"wall_alpha_min": 0.0},
    "c10": {"c0_factor": 10.0},
    "c7": {"c0_factor": 7.0},
    "flap_c7": {"paddle": "flap", "c0_factor": 7.0},
    "T15_c7": {"period": 1.5, "c0_factor": 7.0},
    "flap_T15_c7": {"paddle": "flap", "period": 1.5, "c0_factor": 7.0},
    "hat1": {"hat_dx": 1},
    "delta003": {"delta": 0.03},
    "cfl02": {"cfl": 0.2},
    "support35": {"support": 3.5},
    "support28": {"support": 2.8},
    "still": {"hod": 0.001},
    "T15": {"period": 1.5},
    "flap_T15": {"paddle": "flap", "period": 1.5},
}
# the four paddle cases at the "waves" preset (the fast one with particle shifting, tapered at
# the walls)
WAVES = {"shifting": 1.0, "shifting_walls": "taper"}
CASES.update({"waves": dict(WAVES), "flap_waves": dict(WAVES, paddle="flap"),
              "T15_waves": dict(WAVES, period=1.5), "flap_T15_waves": dict(WAVES, paddle="flap", period=1.5)})
# each of the four paddle cases again with the walls' renormalised pressure gradient
PGRAD = {"wall_pressure_gradient": "renormalised"}
CASES.update({f"{k}_pgrad": dict(CASES[k], **PGRAD) for k in ("base", "flap", "T15", "flap_T15")})


def run(paddle="piston", d_over_dx=10, hod=0.1, period=1.0, t_shift=0.0, wall_alpha_min=None,
        hat_dx=2, **scheme_changes):
    from sph_gym.presets import PRESETS
    from solver import scenes, theory
    from solver.diagnostics import harmonic_fit, wall_extent
    from _controls import wall_alpha_floor
    from solver.simulation import Simulation
    d, T = 0.3, period
    dx = d / d_over_dx
    lam = theory.wavelength(T, d)
    cg = theory.group_velocity(T, d)
    S = theory.stroke_for_height(paddle, hod * d, T, d)
    span = (1.5 * d, 1.5 * d + lam)                 # the kinetic energy's span
    xs = d * np.arange(0.25, span[1] / d + 1e-9, 0.25)
    scheme = dict(PRESETS["fast"]["scheme"], **scheme_changes)
    with wall_alpha_floor(wall_alpha_min):
        sc = scenes.wave_machine(dim=2, dx=dx, depth=d, length=3 * d + 5 * lam, paddle=paddle,
                                 period=T, stroke=S, absorber=True, absorber_length=lam,
                                 probes=(), scheme=scheme)
        sim = Simulation(sc)     # the floor is read when the step is built
    sim.advance(sim.stable_dt())
    t0 = time.perf_counter()
    ramp = next(p for p in sc.planes if p.name == "paddle").motion.ramp
    t_a = ramp + xs[-1] / cg + 2 * T + t_shift
    t_b = t_a + 4 * T
    ts, eta, xw, work, ke, ke_raw, ucell, mass_col = [], [], [], [], [], [], [], []
    cell = 2 * dx
    z0 = sc.tank_lo[-1]
    n_cx = int((span[1] - span[0]) / cell)
    n_cz = int((d - 0.5 * hod * d - dx) / cell)      # cells wholly below the troughs
    while sim.time < t_b + T / 40:
        sim.advance(T / 40)
        ts.append(sim.time)
        eta.append([sim.probe(x, hat_dx * dx) for x in xs])
        pt = sim.particles       # the mass gauge: the column's mass over rho0 (hat as the probe's)
        wts = np.clip(1.0 - np.abs(pt.x[None, :, 0] - xs[:, None]) / (hat_dx * dx), 0.0, None) / (hat_dx * dx)
        mass_col.append(wts @ np.full(sim.n, sim.mass) / sc.physics.rho0 / sc.width + z0)
        xw.append(wall_extent(sim)[0])
        work.append(sim.wall_work)
        if sim.time >= t_a - 1e-9:
            pt = sim.particles
            sel = (pt.x[:, 0] > span[0]) & (pt.x[:, 0] < span[1])
            key = np.floor(pt.x[sel, 0] / cell).astype(np.int64) * 100000 + \
                np.floor(pt.x[sel, 1] / cell).astype(np.int64)
            _, inv, cnt = np.unique(key, return_inverse=True, return_counts=True)
            mv = [np.bincount(inv, pt.v[sel, k]) for k in range(2)]
            ke.append(0.5 * sim.mass * float(np.sum((mv[0] ** 2 + mv[1] ** 2) / cnt)))
            ke_raw.append(0.5 * sim.mass * float(np.sum(pt.v[sel] ** 2)))
            # the horizontal velocity averaged in fixed cells below the troughs
            ix = np.floor((pt.x[sel, 0] - span[0]) / cell).astype(np.int64)
            iz = np.floor((pt.x[sel, 1] - z0) / cell).astype(np.int64)
            ok = (ix < n_cx) & (iz < n_cz)
            flat = ix[ok] * n_cz + iz[ok]
            num = np.bincount(flat, pt.v[sel, 0][ok], minlength=n_cx * n_cz)
            den = np.bincount(flat, minlength=n_cx * n_cz)
            ucell.append(num / np.maximum(den, 1))
        else:
            ke.append(np.nan)
            ke_raw.append(np.nan)
            ucell.append(np.full(n_cx * n_cz, np.nan))
    ts, eta, xw, work, ke, ke_raw, ucell, mass_col = map(
        np.asarray, (ts, eta, xw, work, ke, ke_raw, ucell, mass_col))
    m = (ts >= t_a - 1e-9) & (ts <= t_b + 1e-9)
    w = 2 * math.pi / T
    A = np.stack([np.ones(m.sum()), np.cos(w * ts[m]), np.sin(w * ts[m])], axis=1)
    coef = np.linalg.lstsq(A, eta[m], rcond=None)[0]
    H = 2 * np.hypot(coef[1], coef[2])
    A2 = np.stack([np.ones(m.sum())] + [f(n * w * ts[m]) for n in (1, 2) for f in (np.cos, np.sin)], 1)
    c2 = np.linalg.lstsq(A2, eta[m], rcond=None)[0]
    H2 = 2 * np.hypot(c2[3], c2[4])                     # the second harmonic's height
    cm = np.linalg.lstsq(A, mass_col[m], rcond=None)[0]
    H_mass = 2 * np.hypot(cm[1], cm[2])
    phase = np.unwrap(np.arctan2(coef[2], coef[1]))
    far = xs >= 1.2 * d
    k_sph = abs(np.polyfit(xs[far], phase[far], 1)[0])
    Hb = theory.biesel_ratio(paddle, T, d) * S
    H_lin = theory.wavemaker_near_field(paddle, T, d, xs, stroke=S)
    # the paddle's mean power: W(t) = P t + its (large) periodic part, fitted together
    Aw = np.stack([np.ones(m.sum()), ts[m]] + [f(n * w * ts[m]) for n in (1, 2)
                                               for f in (np.cos, np.sin)], axis=1)
    P = np.linalg.lstsq(Aw, work[m], rcond=None)[0][1]
    rho0 = sc.physics.rho0
    P_b = rho0 * G * Hb ** 2 / 8 * cg
    e_wave = rho0 * G * Hb ** 2 / 16 * (span[1] - span[0])     # Biesel's kinetic energy there
    H_ke = math.sqrt(np.nanmean(ke[m]) / e_wave) * Hb
    noise = (np.nanmean(ke_raw[m]) - np.nanmean(ke[m])) / e_wave
    # the height from the velocity field: u = (w H / 2) cosh k(z + d) / sinh kd (linear theory)
    cu = np.linalg.lstsq(A, ucell[m], rcond=None)[0]
    u_amp = np.hypot(cu[1], cu[2])
    k_th = theory.wavenumber(T, d)
    zc = (np.arange(n_cz) + 0.5) * cell
    shape = np.tile(0.5 * w * np.cosh(k_th * zc) / math.sinh(k_th * d), n_cx)
    H_u = float(np.sum(u_amp * shape) / np.sum(shape * shape))
    fit = (xs >= 1.5 * d - 1e-9) & (xs <= 4.5 * d + 1e-9)
    line = np.polyfit(xs[fit], H[fit] / Hb, 1)
    on_span = (xs >= span[0] - 1e-9)
    return {"paddle": paddle, "d_over_dx": d_over_dx, "hod": hod, "t_shift": t_shift,
            "wall_alpha_min": wall_alpha_min, "scheme": scheme,
            "x_over_d": (xs / d).tolist(), "H_over_Hlin": (H / H_lin).tolist(),
            "H_over_Hb": (H / Hb).tolist(),
            "near_1_3d": float(np.mean((H / H_lin)[(xs >= d - 1e-9) & (xs <= 3 * d + 1e-9)])),
            "fit_3d": float(np.polyval(line, 3 * d)),
            "power": math.sqrt(P / P_b), "ke": H_ke / Hb, "velocity": H_u / Hb, "subcell_ke": noise,
            "gauges_span": float(np.mean((H / Hb)[on_span])),
            "mass_gauges_span": float(np.mean((H_mass / Hb)[on_span])),
            "second_harmonic": float(np.mean((H2 / H)[on_span])),
            "second_harmonic_max": float(np.max((H2 / H)[on_span])),
            "k_ratio": k_sph / theory.wavenumber(T, d),
            "stroke_ratio": harmonic_fit(ts[m], xw[m], T)[0] / S,
            "compressible": theory.compressible_biesel_ratio(paddle, T, d, sim.c0)[0]
            / theory.biesel_ratio(paddle, T, d),
            "mean_level_mm": 1000 * float(eta[m].mean() - d),
            "wall_s": time.perf_counter() - t0, "n": sim.n}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cases", nargs="*", default=list(CASES), choices=list(CASES))
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    rows = []
    t_all = time.perf_counter()
    for name in a.cases:
        r = run(**CASES[name])
        r["case"] = name
        rows.append(r)
        print(json.dumps({k: (round(v, 4) if isinstance(v, float) else v) for k, v in r.items()
                          if k not in ("x_over_d", "H_over_Hlin", "H_over_Hb")}), flush=True)
    os.makedirs(a.out, exist_ok=True)
    pct = lambda v: f"{100 * (v - 1):+.1f} %"
    cmd = "python benchmarks/near_field.py " + " ".join(argv if argv is not None else
                                                        __import__("sys").argv[1:])
    md = [f"\nCommand: `{cmd}` ({time.perf_counter() - t_all:.0f} s, 1 thread unless "
          "NUMBA_NUM_THREADS says otherwise). Piston unless said; T = 1 s, d = 0.3 m "
          "(kd = 1.37), H = 0.1 d; heights against Biesel's unless said.\n",
          "| case | H/H_lin, 1-3 d | H at 3 d (fit 1.5-4.5 d) | power (as a height) | KE height "
          "[1.5 d, 1.5 d + L] | particle-scale KE / Biesel's KE, same span | velocity height, same span | gauges on the KE span | mass gauges, same span | 2nd harmonic / 1st (mean, max on the span) | k / k_th | stroke | compressible "
          "theory | mean level (mm) |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['case']} | {pct(r['near_1_3d'])} | {pct(r['fit_3d'])} | "
                  f"{pct(r['power'])} | {pct(r['ke'])} | {100 * r['subcell_ke']:.1f} % | {pct(r['velocity'])} | {pct(r['gauges_span'])} | "
                  f"{pct(r['mass_gauges_span'])} | "
                  f"{r['second_harmonic']:.3f}, {r['second_harmonic_max']:.3f} | "
                  f"{r['k_ratio']:.4f} | {r['stroke_ratio']:.4f} | {pct(r['compressible'])} | "
                  f"{r['mean_level_mm']:.1f} |")
    for r in rows[:1]:
        md.append(f"\nCase {r['case']}, gauge by gauge (x/d: H/H_lin, H/H_B): " + "; ".join(
            f"{x:.2f}: {a_:.3f}, {b_:.3f}" for x, a_, b_ in
            zip(r["x_over_d"], r["H_over_Hlin"], r["H_over_Hb"])))
    with open(os.path.join(a.out, "near_field.md"), "a") as f:
        f.write("\n".join(md) + "\n")
    with open(os.path.join(a.out, "near_field.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print("\n".join(md))


if __name__ == "__main__":
    main()
