"""Wave propagation down a long flume: how much height regular waves lose per wavelength, and
which part of the scheme takes it (issue 11's first step: the causes before a remedy).

    python benchmarks/wave_decay.py [--quick] [--only NAME ...] [--out benchmarks/results]

Runs ``solver.validation.wave_decay`` (probes every half wavelength from 3 depths out to 8
wavelengths beyond; d = 0.3 m, H = 0.1 d) for the environments' presets (and the old fast
preset, alpha = 0.05 and delta = 0.1, as the reference), piston and flap at T = 1.0 s
(kd 1.37) and 1.5 s (kd 0.80), and a set of *controlled runs* around the old fast preset
(d/10, c0 = 5 sqrt(g d), alpha = 0.05), each changing one thing: the artificial viscosity, the
density diffusion, the sound speed, the Courant number, the kernel support (neighbours), the
resolution, and the probe's width (the measurement itself); and controlled runs around the
fast preset at kd 0.8 (``kd 0.8 control: ...``: alpha 0, delta 0.02, H 0.03 d, cfl 0.4,
c0 = 10 sqrt(g d), no floor under the walls' artificial viscosity, d/20, second-order
generation at H 0.1 d and 0.03 d) and at kd 1.37 (``kd 1.37 control: ...``: second-order
generation, H 0.03 d) and around the accurate preset (``accurate control: ...``: the fast
preset's alpha and delta, the Riemann dissipation, H 0.03 d, shifting 0.1); particle shifting on the fast
preset (``shifting 0.1 at d/10``, with the Riemann dissipation ``Riemann dissipation with shifting
(d/10)``, ``shift scan: ...``, and at d/20 against ``no shifting at d/20``; with the walls'
bands unshifted, ``walls unshifted: ...``, and at the accurate preset ``d/30 accurate, s 1,
walls unshifted``; the "waves" preset, ``waves preset``, and shifting 1 with the walls' bands
unshifted and alpha 0, ``walls none, alpha 0``); candidates for an accurate preset with
shifting at d/20 (``accurate candidate ...``, session 27); the irregular sea's short components
as small regular waves from 1 d out (``short waves d/10: ...``, ``short waves d/20: ...``,
session 36). Prints one line per run and writes
wave_decay.{csv,md}.
"""
import argparse
import csv
import os
import time

HERE = os.path.dirname(os.path.abspath(__file__))

FAST = {"c0_factor": 5.0, "cfl": 0.4, "alpha": 0.05}     # the old fast preset (the reference)


def runs(quick):
    from sph_gym.presets import PRESETS
    new_fast = PRESETS["fast"]["scheme"]
    # the accurate preset's scheme, pinned so that the rows below keep their recorded meaning
    accurate = {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.02}
    d = 0.3
    out = [("fast preset", "piston", 1.0, d / 10, new_fast, {}),
           ("fast preset", "flap", 1.0, d / 10, new_fast, {}),
           ("old fast preset", "piston", 1.0, d / 10, FAST, {}),
           ("old fast preset", "flap", 1.0, d / 10, FAST, {})]
    if not quick:
        # the limited Riemann dissipation in place of the pairs' artificial viscosity (the
        # walls keep alpha), the fast preset otherwise
        riemann = dict(new_fast, dissipation="riemann")
        out += [("Riemann dissipation at d/10", paddle, T, d / 10, riemann, {})
                for T in (1.0, 1.5) for paddle in ("piston", "flap")]
        # particle shifting on the fast preset (tests/test_shifting.py), its scan on the
        # piston at kd 1.37, and at d/20
        out += [("shifting 0.1 at d/10", paddle, T, d / 10, dict(new_fast, shifting=0.1), {})
                for T in (1.0, 1.5) for paddle in ("piston", "flap")]
        out += [("Riemann dissipation with shifting (d/10)", paddle, T, d / 10,
                 dict(riemann, shifting=0.1), {}) for T in (1.0, 1.5)
                for paddle in ("piston", "flap")]
        out += [(f"shift scan: shifting {sh:g}", "piston", 1.0, d / 10,
                 dict(new_fast, shifting=sh), {}) for sh in (0.05, 0.2, 0.5, 1.0)]
        out += [("shifting 0.1 at d/20", "piston", 1.0, d / 20, dict(new_fast, shifting=0.1),
                 {}), ("no shifting at d/20", "piston", 1.0, d / 20, new_fast, {})]
        # shifting with no shift within H of a wall (WCSPH.shifting_walls="none")
        out += [(f"walls unshifted: s {sh:g}", paddle, T, d / 10,
                 dict(new_fast, shifting=sh, shifting_walls="none"), {})
                for sh in (0.5, 1.0) for T in (1.0, 1.5) for paddle in ("piston", "flap")]
        out += [("walls unshifted: s 1 at d/20", "piston", 1.0, d / 20,
                 dict(new_fast, shifting=1.0, shifting_walls="none"), {})]
        # the "waves" preset (the fast one with shifting 1 tapered in the walls' bands), and
        # shifting 1 with the bands unshifted and no pairs' artificial viscosity (a controlled
        # run; its d/20 loss is twice its d/10 one)
        waves = PRESETS["waves"]["scheme"]
        for name, sch in (("waves preset", waves),
                          ("walls none, alpha 0", dict(waves, alpha=0.0, shifting_walls="none"))):
            out += [(name, paddle, T, d / 10, sch, {}) for T in (1.0, 1.5)
                    for paddle in ("piston", "flap")]
            out += [(f"{name} at d/20", "piston", 1.0, d / 20, sch, {})]
        out += [("d/30 accurate, s 1, walls unshifted", "piston", 1.0, d / 30,
                 dict(accurate, shifting=1.0, shifting_walls="none"), {})]
        # session 27: candidates for an accurate preset that keeps its waves -- the waves
        # preset's dissipation and shifting at the accurate preset's sound speed and Courant
        # number, at d/20; and with the density diffusion (0.1) and alpha 0.01 that two of the
        # impact hard cases needed (docs/results.md, "An accurate preset with shifting, tried")
        cand = {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.005, "delta": 0.05, "shifting": 1.0,
                "shifting_walls": "taper"}
        out += [("accurate candidate at d/20", paddle, T, d / 20, cand, {}) for T in (1.0, 1.5)
                for paddle in ("piston", "flap")]
        out += [("accurate candidate, delta 0.1, alpha 0.01 at d/20", paddle, 1.0, d / 20,
                 dict(cand, alpha=0.01, delta=0.1), {}) for paddle in ("piston", "flap")]
        out += [("fast preset", "piston", 1.5, d / 10, new_fast, {}),
                ("fast preset", "flap", 1.5, d / 10, new_fast, {}),
                ("old fast preset", "piston", 1.5, d / 10, FAST, {}),
                ("old fast preset", "flap", 1.5, d / 10, FAST, {})]
    # controlled runs around the old fast preset, piston, T = 1 s: one change each
    ctl = [("alpha=0.02", dict(FAST, alpha=0.02)), ("alpha=0.005", dict(FAST, alpha=0.005)),
           ("delta=0.02", dict(FAST, delta=0.02)),
           ("c0=10 sqrt(gd)", dict(FAST, c0_factor=10.0)), ("cfl=0.2", dict(FAST, cfl=0.2)),
           ("support=4 dx", dict(FAST, support=4.0))]
    if quick:
        ctl = ctl[:2]
    for name, sch in ctl:
        out.append((name, "piston", 1.0, d / 10, sch, {}))
    out.append(("probe half-width 1 dx", "piston", 1.0, d / 10, FAST, {"probe_half_width": d / 10}))
    if not quick:
        out += [("d/20, old fast settings", "piston", 1.0, d / 20, FAST, {}),
                ("accurate preset (d/30)", "piston", 1.0, d / 30, accurate, {}),
                ("accurate preset + wall gradient (d/30)", "piston", 1.0, d / 30,
                 dict(accurate, wall_pressure_gradient="renormalised"), {})]
        # controlled runs around the accurate preset (d/30, piston, kd 1.37): one change each
        for name, sch, extra in (
                ("alpha 0.005, delta 0.05", dict(accurate, alpha=0.005, delta=0.05), {}),
                ("Riemann dissipation", dict(accurate, dissipation="riemann"), {}),
                ("Riemann, alpha 0.005 (walls), delta 0.05",
                 dict(accurate, dissipation="riemann", alpha=0.005, delta=0.05), {}),
                ("H=0.03 d", accurate, {"height_over_depth": 0.03}),
                ("shifting 0.1", dict(accurate, shifting=0.1), {})):
            out.append((f"accurate control: {name}", "piston", 1.0, d / 30, sch, extra))
        # controlled runs around the fast preset at kd 0.8 (T = 1.5 s), piston: one change each
        for name, sch, extra, dxr in (
                ("alpha=0", dict(new_fast, alpha=0.0), {}, d / 10),
                ("delta=0.02", dict(new_fast, delta=0.02), {}, d / 10),
                ("H=0.03 d", new_fast, {"height_over_depth": 0.03}, d / 10),
                ("cfl=0.4", dict(new_fast, cfl=0.4), {}, d / 10),
                ("c0=10 sqrt(gd)", dict(new_fast, c0_factor=10.0), {}, d / 10),
                ("no wall viscosity floor", new_fast, {"wall_alpha_min": 0.0}, d / 10),
                ("d/20", new_fast, {}, d / 20)):
            out.append((f"kd 0.8 control: {name}", "piston", 1.5, dxr, sch, extra))
        # second-order generation (named apart from the controls above, whose command
        # reproduces wave_decay_kd08_accurate.md)
        out += [("kd 0.8, second-order generation", "piston", 1.5, d / 10, new_fast,
                 {"motion": "second_order"}),
                ("kd 0.8, second order, H=0.03 d", "piston", 1.5, d / 10, new_fast,
                 {"motion": "second_order", "height_over_depth": 0.03})]
        # the same two at kd 1.37, where the target is met with first-order generation
        out += [("kd 1.37 control: second-order generation", "piston", 1.0, d / 10, new_fast,
                 {"motion": "second_order"}),
                ("kd 1.37 control: H=0.03 d", "piston", 1.0, d / 10, new_fast,
                 {"height_over_depth": 0.03})]
        # session 36: the irregular sea's short components as regular waves (the JONSWAP
        # sea of validation.irregular_generation has fp 1 Hz: 0.87 s is the peak band's
        # centre, 0.65 / 0.55 / 0.45 s are 1.5 / 1.8 / 2.2 fp), small (H 0.02 d) and from
        # 1 d out over 4 wavelengths, at the waves preset (the Hm0 row's) at d/10 and d/20,
        # with a narrower probe (the 2 dx hat reads a 10 dx wave 11 % low) and a larger wave
        short = {"x0_depths": 1.0, "n_wavelengths": 4.0, "height_over_depth": 0.02}
        for n in (10, 20):
            out += [(f"short waves d/{n}: T {T}", "piston", T, d / n, waves, short)
                    for T in (0.87, 0.65, 0.55, 0.45)]
            out += [(f"short waves d/{n}: T 0.55, probe half-width 1 dx", "piston", 0.55, d / n,
                     waves, dict(short, probe_half_width=d / n)),
                    (f"short waves d/{n}: T 0.55, H 0.05 d", "piston", 0.55, d / n, waves,
                     dict(short, height_over_depth=0.05))]
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--only", nargs="*", default=None, help="run names to run (substring match)")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    p.add_argument("--name", default=None, help="output file stem (default wave_decay[_quick])")
    a = p.parse_args(argv)
    from solver.validation import wave_decay
    from _controls import wall_alpha_floor
    rows = []
    t_all = time.perf_counter()
    for name, paddle, T, dx, scheme, extra in runs(a.quick):
        if a.only and not any(o in name for o in a.only):
            continue
        extra = dict(extra)
        with wall_alpha_floor(extra.pop("wall_alpha_min", None)):
            r = wave_decay(paddle=paddle, period=T, dx=dx, scheme=scheme, **extra)
        row = {"run": name, "paddle": paddle, "period_s": T, "kd": round(r["kd"], 3),
               "d_over_dx": round(0.3 / dx), "decay_per_wavelength": r["decay_per_wavelength"],
               "loss_over_8_wavelengths": r["loss_over"], "first_vs_biesel": r["first_vs_biesel"],
               "n": r["n"], "wall_s": r["wall_s"], "wall_per_sim_s": r["wall_per_sim_s"],
               "motion": extra.get("motion", "sine"),
               "height_over_depth": extra.get("height_over_depth", 0.1),
               "x0_depths": extra.get("x0_depths", 3.0),
               "n_wavelengths": extra.get("n_wavelengths", 8.0),
               "H_mm": " ".join(f"{1e3 * h:.2f}" for h in r["H"])}
        rows.append(row)
        print(f"{name:28s} {paddle:6s} T={T:.1f} s d/{row['d_over_dx']}: "
              f"{100 * r['decay_per_wavelength']:5.2f} % per wavelength, "
              f"{100 * r['loss_over']:5.1f} % over {row['n_wavelengths']:g}, at {row['x0_depths']:g} d "
              f"{100 * r['first_vs_biesel']:+5.1f} % vs Biesel "
              f"({r['n']} particles, {r['wall_per_sim_s']:.2f} wall s per sim s)", flush=True)
    if not rows:
        return
    os.makedirs(a.out, exist_ok=True)
    tag = a.name or ("wave_decay_quick" if a.quick else "wave_decay")
    with open(os.path.join(a.out, f"{tag}.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(a.out, f"{tag}.md"), "w") as f:
        only = ((" --only " + " ".join(f'"{o}"' for o in a.only)) if a.only else "") + (
            f" --name {a.name}" if a.name else "")
        f.write(f"Command: `python benchmarks/wave_decay.py{' --quick' if a.quick else ''}{only}` "
                f"({time.perf_counter() - t_all:.0f} s). d = 0.3 m, probes every half "
                f"wavelength from x0 out to the span beyond (H = 0.1 d, x0 = 3 d, 8 wavelengths "
                f"unless the columns say otherwise).\n\n")
        f.write("| run | paddle | T (s) | kd | d/dx | H / d | x0 (d) | height lost per wavelength | over the span (wavelengths) | H at x0 vs Biesel | particles | wall s / sim s |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['run']} | {r['paddle']} | {r['period_s']} | {r['kd']} | {r['d_over_dx']} | "
                    f"{r['height_over_depth']:g} | {r['x0_depths']:g} | "
                    f"{100 * r['decay_per_wavelength']:.2f} % | {100 * r['loss_over_8_wavelengths']:.1f} % ({r['n_wavelengths']:g}) | "
                    f"{100 * r['first_vs_biesel']:+.1f} % | {r['n']} | {r['wall_per_sim_s']:.2f} |\n")


if __name__ == "__main__":
    main()
