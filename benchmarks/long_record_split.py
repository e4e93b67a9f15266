"""Where a regular wave's long-record deficit comes from (issue 14's Hm0 row; docs/results.md,
"The peak band's long-record loss, split").

    python benchmarks/long_record_split.py [--d-over-dx 20] [--scheme '{...}'] [--name NAME]

The irregular sea's peak band arrives at 3 d with ~0.92 of its energy at d/20 and d/30 alike;
a regular wave at the band's centre (T 0.87 s, H 0.02 m, depth 0.3 m, piston) in the same
tank as ``validation.irregular_generation`` (3 d to the gauge, then one peak wavelength of
open flume and one of absorbing zone) read 0.974 of Biesel's height in its first window and
~0.955 later in session 33's ad hoc runs (here: an incident height of 0.978 and 0.960 late). These runs split it, one suspect per measurement:

* **plain** (100 s): gauges every 0.075 m from 1 d; per window of 9 periods the height at 1 d
  and 3 d against Biesel, the loss per wavelength between them, and the waves reflected from
  the absorbing zone (``diagnostics.reflection_three_gauge`` over the gauges at 2-4 d); the
  particles' Lagrangian mean drift (pid-tracked over 8 periods, in the paddle's band within
  3 dx, the rest of the near field to 1 d and at 2-4 d, by height) against Stokes' drift; the
  mean level at the gauges; the particle arrangement in the same regions by distance below
  the local surface (nearest-neighbour distance, and the share of the four nearest neighbours
  within 5 % of dx: 1 in the settled lattice).
* **gated**: the same wave until 28 s, a 20 s pause (the wall ramps down over 2 periods and
  the absorbing zone clears the tank), then a second train from 48 s. If the second train's
  first windows read like the first train's, what builds up is in the wave field; if they read
  like its late windows, it is in the medium the waves leave behind.
* **the arrangement alone** (36 s each): the settled tank with one layer displaced at random
  by up to 0.15 dx before the wave starts -- the top 2.5 dx (downwards only), the interior
  below 6 dx, everything within 1 d of the paddle, or the paddle face's band (within
  3 dx): which layer's disorder gives the first
  windows the late deficit, and where (at 1 d or between 1 d and 3 d).

* **reset** (``--parts reset``, not in the default): the gated run to the end of its pause,
  then from that one state the second train with a region put back to the settled start
  arrangement (positions and pressures of the start's particles in it; velocities zeroed):
  nothing (the gated run's own), the paddle's band (within 3 dx), the near field to 1 d, the
  flume to 4 d, the whole tank. If resetting a region brings back the first train's heights,
  the medium's memory is there. **reset_rows** (``--parts reset_rows``): the same with the
  surface rows (the top 2.5 dx) to 4 d, the rows below them to 4 d, 1 d to 4 d, and the
  whole tank again.

* **irregular** (``--parts irregular``, not in the default): the JONSWAP sea of
  ``validation.irregular_generation`` under the same scheme, its Hm0 and band ratios.

Default scheme: the "waves" preset's (``--scheme`` settings replace its own). One Numba thread
is enough; ~9 min at d/20 (the irregular part ~3 min more). Writes ``benchmarks/results/<name>.md`` (default
``long_record_split_d<n>``).
"""
import argparse
import dataclasses
import json
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from solver import scenes, theory, validation  # noqa: E402
from solver.diagnostics import (GaugeArray, harmonic_amplitudes,  # noqa: E402
                                reflection_three_gauge)
from solver.motion import Prescribed, smooth_ramp  # noqa: E402
from sph_gym.presets import PRESETS  # noqa: E402

T, H, DEPTH, XG = 0.87, 0.02, 0.3, 0.9
OFF, ON = 28.0, 48.0                     # the gated run: first train until OFF, second from ON
LAYERS = ((0, 2.5), (2.5, 6), (6, 100))   # distance below the local surface (dx)


def regions(dx):
    """Where the arrangement and the drift are measured: (label, x_lo, x_hi) in m from the
    paddle's rest position -- its band (within H = 3 dx), the rest of the near field to 1 d,
    and 2-4 d around the gauge."""
    return (("0-3 dx", 0.0, 3 * dx), ("3 dx-1 d", 3 * dx, DEPTH), ("2-4 d", 2 * DEPTH, 4 * DEPTH))


PERTURB_DX = 0.15                        # the arrangement-alone runs' displacement (dx)


def tank(n, scheme, gated=False):
    lam_p = theory.wavelength(1.0, DEPTH)            # the irregular sea's tank (Tp 1 s)
    sc = scenes.wave_machine(dim=2, dx=DEPTH / n, depth=DEPTH, length=XG + 2 * lam_p,
                             paddle="piston", period=T, height=H, absorber_length=lam_p,
                             probes=(), scheme=scheme, motion="sine")
    if gated:
        pad = next(p for p in sc.planes if p.name == "paddle")
        amp, om = pad.motion.amplitude, 2 * math.pi / T

        def gate(t):
            if t < OFF:
                return smooth_ramp(t, T)[0]
            if t < ON:
                return 1.0 - smooth_ramp(t - OFF, 2 * T)[0]
            return smooth_ramp(t - ON, T)[0]
        mot = Prescribed(lambda t: amp * gate(t) * math.sin(om * t),
                         speed_bound=pad.motion.max_speed(), offset_bound=amp)
        sc = dataclasses.replace(sc, planes=tuple(dataclasses.replace(p, motion=mot)
                                                  if p.name == "paddle" else p
                                                  for p in sc.planes))
    return sc


def arrangement(sim, dx):
    """Per region of ``regions`` and layer below the local surface: mean nearest-neighbour
    distance / dx and the share of the four nearest within 5 % of dx."""
    from scipy.spatial import cKDTree
    x = sim.particles.x
    col = np.floor(x[:, 0] / (2 * dx)).astype(int)
    top = np.full(col.max() + 1, -np.inf)
    np.maximum.at(top, col, x[:, 1])
    below = (top[col] - x[:, 1]) / dx
    dd, _ = cKDTree(x).query(x, k=5)
    out = []
    for _, x_lo, x_hi in regions(dx):
        reg = (x[:, 0] > x_lo) & (x[:, 0] < x_hi)
        for lo, hi in LAYERS:
            m = reg & (below >= lo) & (below < hi)
            out.append((float(np.mean(dd[m, 1]) / dx),
                        float(np.mean(np.abs(dd[m, 1:5] / dx - 1) < 0.05))))
    return out


def drift(x0, pid0, sim, span, dx):
    """Lagrangian mean drift (m/s) over ``span`` s of the particles that were in each region
    of ``regions``, by their height at the start: (region, z_lo, z_hi, measured, Stokes at
    the layer's centre)."""
    o0, o1 = np.argsort(pid0), np.argsort(sim.particles.pid)
    xa, xb = x0[o0], sim.particles.x[o1]
    u = (xb[:, 0] - xa[:, 0]) / span
    k = 2 * math.pi / theory.wavelength(T, DEPTH)
    om, a = 2 * math.pi / T, H / 2
    out = []
    for label, x_lo, x_hi in regions(dx):
        sel = (xa[:, 0] > x_lo) & (xa[:, 0] < x_hi)
        for z_lo, z_hi in ((0, 0.1), (0.1, 0.2), (0.2, 0.25), (0.25, 0.27), (0.27, 0.29),
                           (0.29, 0.35)):
            m = sel & (xa[:, 1] >= z_lo) & (xa[:, 1] < z_hi)
            zc = 0.5 * (z_lo + min(z_hi, DEPTH))
            stokes = a * a * om * k * math.cosh(2 * k * zc) / (2 * math.sinh(k * DEPTH) ** 2)
            if m.any():
                out.append((label, z_lo, z_hi, float(u[m].mean()), stokes))
    return out


def perturb(sim, dx, layer, amp, seed=0):
    """Displace the settled particles of ``layer`` ("surface": within 2.5 dx of the top;
    "interior": deeper than 6 dx, off the bed by 1.5 dx; "near paddle": within 1 d of the
    paddle, every depth off the bed by 1.5 dx; these off the end walls by 1.5 dx; "paddle
    band": within H = 3 dx of the paddle, off the bed by 1.5 dx, kept 0.3 dx off the paddle's
    face) by uniform random
    offsets of up to ``amp`` dx (a surface particle only downwards, so the surface stays
    where it was), with the hydrostatic pressure of the new depth (``set_fluid``)."""
    st = sim.state
    x, p = st.x.copy(), st.p.copy()
    top = x[:, 1].max()
    surface = x[:, 1] > top - 2.5 * dx
    sel = {"surface": surface,
           "interior": (x[:, 1] < top - 6 * dx) & (x[:, 1] > 1.5 * dx),
           "near paddle": (x[:, 0] < DEPTH) & (x[:, 1] > 1.5 * dx),
           "paddle band": (x[:, 0] < 3 * dx) & (x[:, 1] > 1.5 * dx)}[layer]
    if layer != "paddle band":
        sel &= (x[:, 0] > 1.5 * dx) & (x[:, 0] < sim.scene.meta["length"] - 1.5 * dx)
    off = np.random.default_rng(seed).uniform(-amp * dx, amp * dx, size=(int(sel.sum()), 2))
    off[surface[sel], 1] = np.minimum(off[surface[sel], 1], 0.0)
    xn = x.copy()
    xn[sel] += off
    xn[sel, 0] = np.maximum(xn[sel, 0], 0.3 * dx)       # (the paddle's face is at x = 0)
    ph = sim.scene.physics
    sim.set_fluid(xn, p + ph.rho0 * ph.g * (x[:, 1] - xn[:, 1]))


def run(n, scheme, gated, t_end, snap_times, drift_starts, disorder=None):
    sc = tank(n, scheme, gated)
    xs = np.arange(DEPTH, XG + 1.3 + 1e-9, 0.075)
    sim, _, _ = validation._start(sc)
    if disorder is not None:
        perturb(sim, sc.dx, *disorder)
    t_wall = time.time()
    g = GaugeArray(xs)
    g.record(sim)
    snaps, drifts, pending = {}, [], {}
    if 0.0 in snap_times:
        snaps[0.0] = arrangement(sim, sc.dx)
    dt_s = T / 40
    steps = int(round(t_end / dt_s))
    for s in range(1, steps + 1):
        sim.advance(s * dt_s - sim.time)
        g.record(sim)
        t = s * dt_s
        for ts in snap_times:
            if abs(t - ts) < dt_s / 2:
                snaps[ts] = arrangement(sim, sc.dx)
        for t0 in drift_starts:
            if abs(t - t0) < dt_s / 2:
                pending[t0] = (sim.particles.x.copy(), sim.particles.pid.copy())
            if t0 in pending and abs(t - (t0 + 8 * T)) < dt_s / 2:
                drifts.append((t0, drift(*pending.pop(t0), sim, 8 * T, sc.dx)))
    return sc, xs, g.t, g.eta, snaps, drifts, time.time() - t_wall


def windows(sc, xs, t, eta, starts):
    """Per window of 9 periods from each start: H(1 d), H(3 d) over Biesel, the loss per
    wavelength between them, the incident height at 2 d over Biesel, Kr, the mean level (mm)
    at 1 d and 3 d."""
    hb = sc.meta["biesel_height"]
    lam = theory.wavelength(T, DEPTH)
    i1, i3 = int(np.argmin(abs(xs - DEPTH))), int(np.argmin(abs(xs - XG)))
    arr = (xs >= 2 * DEPTH - 1e-9) & (xs <= 4 * DEPTH + 1e-9)
    rows = []
    for w0 in starts:
        m = (t >= w0 - 1e-9) & (t < w0 + 9 * T - 1e-9)
        h1 = 2 * abs(harmonic_amplitudes(t[m], eta[m, i1], T, 1)[0]) / hb
        h3 = 2 * abs(harmonic_amplitudes(t[m], eta[m, i3], T, 1)[0]) / hb
        loss = 1 - (h3 / h1) ** (lam / (xs[i3] - xs[i1]))
        r = reflection_three_gauge(t[m], eta[m][:, arr], xs[arr], DEPTH,
                                   f_range=(0.9 / T, 1.1 / T))
        j = int(np.argmax(np.abs(r["a_incident"])))
        rows.append((w0, h1, h3, loss, 2 * abs(r["a_incident"][j]) / hb,
                     abs(r["a_reflected"][j]) / abs(r["a_incident"][j]),
                     1e3 * eta[m, i1].mean(), 1e3 * eta[m, i3].mean()))
    return rows


# (label, x_lo, x_hi in m or "band" = 3 dx, rows: "all", "surface" = the top 2.5 dx, "below" =
# deeper than 2.5 dx)
RESETS = {"regions": (("nothing", 0.0, 0.0, "all"), ("paddle band (3 dx)", 0.0, "band", "all"),
                      ("to 1 d", 0.0, DEPTH, "all"), ("to 4 d", 0.0, 4 * DEPTH, "all"),
                      ("whole tank", 0.0, math.inf, "all")),
          "rows": (("surface rows to 4 d", 0.0, 4 * DEPTH, "surface"),
                   ("below the surface rows to 4 d", 0.0, 4 * DEPTH, "below"),
                   ("1 d to 4 d", DEPTH, 4 * DEPTH, "all"),
                   ("whole tank (again)", 0.0, math.inf, "all"))}
RESET_ROWS = 2.5                         # the surface rows' depth (dx), as LAYERS' first


def reset_region(sim, x_start, p_start, x_lo, x_hi, rows, dx):
    """Put the particles now in a region (x_lo <= x < x_hi; ``rows`` "all", "surface" = within
    RESET_ROWS dx of the top, or "below" it) back on the settled start's positions (and
    pressures) of the start's particles in the same region, velocities zeroed. Where the
    counts differ (a few, across the boundaries) the ones nearest x_hi are left as they are."""
    st = sim.state

    def sel(x):
        m = (x[:, 0] >= x_lo) & (x[:, 0] < x_hi)
        if rows != "all":
            surf = x[:, 1] > x[:, 1].max() - RESET_ROWS * dx
            m &= surf if rows == "surface" else ~surf
        return np.nonzero(m)[0]
    now, then = sel(st.x), sel(x_start)
    diff = len(now) - len(then)
    m = min(len(now), len(then))
    now = now[np.argsort(st.x[now, 0], kind="stable")][:m]
    then = then[np.argsort(x_start[then, 0], kind="stable")][:m]
    x, p, v = st.x.copy(), st.p.copy(), st.v.copy()
    x[now], p[now], v[now] = x_start[then], p_start[then], 0.0
    sim.set_velocity(v)
    sim.set_fluid(x, p)
    return diff


PARTS = ("plain", "gated", "arrangement", "reset", "reset_rows", "irregular")
HDR = ("| window from (s) | H(1 d) / Biesel | H(3 d) / Biesel | loss per wavelength, 1-3 d "
       "| incident H (2-4 d) / Biesel | Kr | mean level at 1 d / 3 d (mm) |")
FMT = "| %.1f | %.3f | %.3f | %.2f %% | %.3f | %.3f | %.2f / %.2f |"
W = 9 * T                                   # the analysis window (s): whole periods


def _row(r):
    return FMT % (r[0], r[1], r[2], 100 * r[3], r[4], r[5], r[6], r[7])


def _arrangement_table(snaps, times):
    cols = [f"{r[0]}, {lo:g}-{hi:g} dx below" for r in regions(1.0) for lo, hi in LAYERS]
    return (["| t (s) | " + " | ".join(cols) + " |", "|---|" + "---|" * len(cols)]
            + [f"| {ts:g} | " + " | ".join(f"{nn:.3f}, {lat:.2f}" for nn, lat in snaps[ts]) + " |"
               for ts in times])


def part_plain(n, scheme):
    snaps_t = (0.0, 4.0, 8.0, 12.0, 20.0, 40.0, 90.0)
    sc, xs, t, eta, snaps, drifts, wall = run(n, scheme, False, 100.0, snaps_t, (4.0, 20.0, 60.0))
    lines = [f"## Plain run, 100 s ({wall:.0f} s wall)", "", HDR, "|---|---|---|---|---|---|---|"]
    lines += [_row(r) for r in windows(sc, xs, t, eta, np.arange(4.0, 100.0 - W, W))]
    lines += ["", "Lagrangian mean drift over 8 periods (mm/s; Stokes' in brackets), by where the "
              "particles were (d from the paddle) and their height above the bed (m):", ""]
    for t0, rows in drifts:
        lines.append(f"* from {t0:g} s: " + "; ".join(
            f"{reg} {lo:g}-{hi:g}: {1e3 * u:.2f} ({1e3 * us:.2f})" for reg, lo, hi, u, us in rows))
    lines += ["", "Particle arrangement by region and distance below the local surface (dx): mean "
              "nearest-neighbour distance / dx, and the share of the four nearest within 5 % "
              "of dx (1 in the settled lattice):", ""]
    return lines + _arrangement_table(snaps, snaps_t)


def part_gated(n, scheme):
    snaps_g = (27.0, 47.0, 52.0, 60.0)
    sc, xs, t, eta, snaps, _, wall = run(n, scheme, True, 80.0, snaps_g, ())
    starts = list(np.arange(4.0, OFF - W, W)) + list(np.arange(ON + 4.0, 80.0 - W, W))
    lines = [f"## Gated run: a first train until {OFF:g} s, a pause, a second from {ON:g} s "
             f"({wall:.0f} s wall)", "", HDR, "|---|---|---|---|---|---|---|"]
    lines += [_row(r) for r in windows(sc, xs, t, eta, starts)]
    return lines + [""] + _arrangement_table(snaps, snaps_g)


def part_arrangement(n, scheme):
    """A settled tank disordered in one layer before the waves start."""
    lines = [f"## The arrangement alone: one layer of the settled tank displaced by up to "
             f"{PERTURB_DX:g} dx at random before the wave starts (36 s each)", "",
             "| layer displaced " + HDR, "|---|---|---|---|---|---|---|---|"]
    arr = ["", "The arrangement after the displacement (0 s) and at 20 s, as in the plain run:", "",
           _arrangement_table({}, ())[0].replace("| t (s) |", "| layer displaced: 0 s / 20 s |"),
           _arrangement_table({}, ())[1]]
    for layer in ("surface", "interior", "near paddle", "paddle band"):
        sc, xs, t, eta, snaps, _, wall = run(n, scheme, False, 36.0, (0.0, 20.0), (),
                                             disorder=(layer, PERTURB_DX))
        lines += [f"| {layer} " + _row(r) for r in windows(sc, xs, t, eta,
                                                            np.arange(4.0, 36.0 - W, W))]
        arr.append(f"| {layer} | " + " | ".join(
            f"{nn0:.3f}, {l0:.2f} / {nn1:.3f}, {l1:.2f}"
            for (nn0, l0), (nn1, l1) in zip(snaps[0.0], snaps[20.0])) + " |")
    return lines + arr


def part_reset(n, scheme, which="regions"):
    """The gated run's second train from one state at the pause's end, with a region reset."""
    sc = tank(n, scheme, gated=True)
    xs = np.arange(DEPTH, XG + 1.3 + 1e-9, 0.075)
    sim, _, _ = validation._start(sc)
    st0 = sim.state
    x_start, p_start = st0.x.copy(), st0.p.copy()
    t_wall = time.time()
    sim.advance(ON - 0.5 - sim.time)             # the paddle is at rest from OFF + 2 T
    snap = sim.snapshot()
    wall0 = time.time() - t_wall
    dt_s = T / 40
    lines = [f"## The second train with a region reset to the settled start at {ON - 0.5:g} s "
             f"(first train and pause {wall0:.0f} s wall)", "",
             "| region reset (count difference) " + HDR, "|---|---|---|---|---|---|---|---|"]
    for label, x_lo, x_hi, rows in RESETS[which]:
        sim.restore(snap)
        x_hi = 3 * sc.dx if x_hi == "band" else x_hi
        diff = reset_region(sim, x_start, p_start, x_lo, x_hi, rows, sc.dx) if x_hi > x_lo else 0
        g = GaugeArray(xs)
        g.record(sim)
        t_first = sim.time
        steps = int(round((80.0 - t_first) / dt_s))
        for s in range(1, steps + 1):
            sim.advance(t_first + s * dt_s - sim.time)
            g.record(sim)
        lines += [f"| {label} ({diff:+d}) " + _row(r) for r in
                  windows(sc, xs, g.t, g.eta, np.arange(ON + 4.0, 80.0 - W, W))]
    return lines


def part_irregular(n, scheme):
    """The irregular sea of ``validation.irregular_generation`` with the same scheme."""
    from solver.validation import IRREGULAR_BANDS
    t0 = time.time()
    r = validation.irregular_generation(dx=DEPTH / n, scheme=scheme)
    edges = IRREGULAR_BANDS
    return [f"## The JONSWAP sea (Hs 0.04 m, Tp 1 s, 100 Tp, gauge at 3 d; {time.time() - t0:.0f} s "
            "wall)", "", f"Hm0 {100 * r['hm0_error']:+.2f} %, Tp {100 * r['tp_error']:+.2f} %; "
            "energy over the target's per band (fp): " + ", ".join(
                f"{lo:g}-{hi:g}: {b:.3f}" for lo, hi, b in zip(edges[:-1], edges[1:],
                                                              r["band_ratios"]))]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--d-over-dx", type=int, default=20)
    p.add_argument("--scheme", default="{}", help="JSON settings over the waves preset's")
    p.add_argument("--parts", nargs="+", choices=PARTS, default=list(PARTS[:3]),
                   help="which runs (default: plain gated arrangement)")
    p.add_argument("--name", default=None)
    a = p.parse_args(argv)
    scheme = dict(PRESETS["waves"]["scheme"])
    scheme.update(json.loads(a.scheme))
    name = a.name or f"long_record_split_d{a.d_over_dx}"
    lines = [f"# {name}", "", f"`python benchmarks/long_record_split.py --d-over-dx "
             f"{a.d_over_dx} --scheme '{a.scheme}' --parts {' '.join(a.parts)}`; scheme "
             f"{scheme}"]
    parts = {"plain": part_plain, "gated": part_gated, "arrangement": part_arrangement,
             "reset": part_reset, "reset_rows": lambda n, s: part_reset(n, s, "rows"),
             "irregular": part_irregular}
    for part in a.parts:
        new = [""] + parts[part](a.d_over_dx, scheme)
        print("\n".join(new), flush=True)
        lines += new
    out = os.path.join(os.path.dirname(__file__), "results", f"{name}.md")
    with open(out, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("wrote", out)


if __name__ == "__main__":
    main()
