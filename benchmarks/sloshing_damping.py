"""Sloshing damping in the WaveAbsorb-v0 tank (1.2 m x 0.3 m) against the laminar boundary
layers of water: the presets' modes 1-3, and controlled runs on mode 1 around the old fast
preset (d/10, c0 = 5 sqrt(g d), alpha = 0.05, delta = 0.1) that split the damping into its
causes (artificial viscosity, density diffusion, sound speed, resolution, amplitude,
settling time); and controlled runs on modes 2-3 around the fast preset (``fast: ...``).
The fast preset with the limited Riemann dissipation instead of the pairs' artificial
viscosity is a row set of its own ("fast preset, Riemann dissipation"), and so is the fast
preset with particle shifting ("fast preset, shifting 0.1"; shifting 0.05-1: "shift scan";
with the walls' bands unshifted: "walls unshifted"; the "waves" preset: "waves preset";
shifting 1, the bands unshifted, alpha 0: "walls none, alpha 0").

    python benchmarks/sloshing_damping.py [--out benchmarks/results]

Prints one line per run and writes sloshing_damping.md (half an hour or more on one core, most of
it the accurate preset's d/30 rows, three modes each of three variants; `--only` runs a subset).
"""
import argparse
import os
import time

HERE = os.path.dirname(os.path.abspath(__file__))
OLD_FAST = {"c0_factor": 5.0, "cfl": 0.4, "alpha": 0.05, "delta": 0.1}


def runs():
    from sph_gym.presets import PRESETS
    # the accurate preset, pinned so that its rows keep their recorded meaning
    old_accurate = {"dx_over_depth": 1 / 30, "scheme": {"c0_factor": 10.0, "cfl": 0.4,
                                                        "alpha": 0.02}}
    out = []
    for name, pre in (("fast preset", PRESETS["fast"]), ("old fast preset",
                                                         {"dx_over_depth": 0.1, "scheme": OLD_FAST}),
                      ("fast preset, Riemann dissipation",
                       dict(PRESETS["fast"], scheme=dict(PRESETS["fast"]["scheme"],
                                                         dissipation="riemann"))),
                      ("fast preset, shifting 0.1",
                       dict(PRESETS["fast"], scheme=dict(PRESETS["fast"]["scheme"],
                                                         shifting=0.1))),
                      ("accurate preset", old_accurate),
                      ("shifting 0.1 with Riemann (fast preset)",
                       dict(PRESETS["fast"], scheme=dict(PRESETS["fast"]["scheme"],
                                                         dissipation="riemann", shifting=0.1))),
                      ("accurate preset, shifting 0.1",
                       dict(old_accurate, scheme=dict(old_accurate["scheme"], shifting=0.1))),
                      ("accurate preset + wall gradient",
                       dict(old_accurate, scheme=dict(old_accurate["scheme"],
                                                      wall_pressure_gradient="renormalised")))):
        for mode in (1, 2, 3):
            out.append((name, mode, pre["scheme"], {"dx": 0.3 * pre["dx_over_depth"]}))
    # the shifting scan on the fast preset (docs/results.md, "Particle shifting")
    for sh in (0.05, 0.2, 0.5, 1.0):
        for mode in (1, 2, 3):
            out.append((f"shift scan: fast preset, shifting {sh:g}", mode,
                        dict(PRESETS["fast"]["scheme"], shifting=sh), {"dx": 0.03}))
    # and with no shift within H of a wall (WCSPH.shifting_walls="none")
    for sh, dx in ((0.5, 0.03), (1.0, 0.03), (1.0, 0.015)):
        for mode in (1, 2, 3):
            out.append((f"walls unshifted: s {sh:g}, d/{0.3 / dx:.0f}", mode,
                        dict(PRESETS["fast"]["scheme"], shifting=sh, shifting_walls="none"),
                        {"dx": dx}))
    # the "waves" preset (shifting 1 tapered in the walls' bands) and shifting 1 with the bands
    # unshifted and no pairs' artificial viscosity, at d/10 and d/20
    waves = PRESETS["waves"]["scheme"]
    for name, sch in (("waves preset", waves),
                      ("walls none, alpha 0", dict(waves, alpha=0.0, shifting_walls="none"))):
        for dx in (0.03, 0.015):
            for mode in (1, 2, 3):
                out.append((f"{name}{'' if dx == 0.03 else ', d/20'}", mode, sch, {"dx": dx}))
    for mode in (1, 2, 3):
        out.append(("d/30 accurate, s 1, no wall shift", mode,
                    dict(old_accurate["scheme"], shifting=1.0, shifting_walls="none"),
                    {"dx": 0.3 * old_accurate["dx_over_depth"]}))
    ctl = [("old fast preset, 16 periods", {}, {}),
           ("settled 3 s", {}, {"settle": 3.0}),
           ("a = 6 mm", {}, {"amplitude": 0.006}),
           ("alpha = 0.02", {"alpha": 0.02}, {}),
           ("alpha = 0", {"alpha": 0.0}, {}),
           ("Riemann dissipation", {"dissipation": "riemann"}, {}),
           ("delta = 0.02", {"delta": 0.02}, {}),
           ("c0 = 10 sqrt(g d), alpha = 0.02", {"c0_factor": 10.0, "alpha": 0.02}, {}),
           ("d/20", {}, {"dx": 0.015})]
    for name, sch, extra in ctl:
        kw = {"dx": 0.03, "n_periods": 16.0}
        kw.update(extra)
        out.append((name, 1, dict(OLD_FAST, **sch), kw))
    # controlled runs on modes 2-3 around the fast preset (12 periods, as its rows): one change
    # each, then every dissipation term off together (wall_alpha_min: the floor under the
    # walls' artificial viscosity, solver.schemes.wcsph.WALL_ALPHA_MIN, patched for the run)
    fast = PRESETS["fast"]["scheme"]
    ctl2 = [("fast: alpha = 0", {"alpha": 0.0}, {}),
            ("fast: delta = 0.02", {"delta": 0.02}, {}),
            ("fast: no wall viscosity floor", {}, {"wall_alpha_min": 0.0}),
            ("fast: alpha 0, delta 0.02, no floor", {"alpha": 0.0, "delta": 0.02},
             {"wall_alpha_min": 0.0}),
            ("fast: a = 0.025 d", {}, {"amplitude": 0.0075}),
            ("fast: cfl = 0.4", {"cfl": 0.4}, {}),
            ("fast: support = 3.5 dx", {"support": 3.5}, {}),
            ("fast: d/20", {}, {"dx": 0.015}),
            ("fast: d/20, alpha 0, delta 0.02, no floor", {"alpha": 0.0, "delta": 0.02},
             {"dx": 0.015, "wall_alpha_min": 0.0}),
            ("fast: d/30", {}, {"dx": 0.01})]
    for mode in (2, 3):
        for name, sch, extra in ctl2:
            kw = {"dx": 0.03}
            kw.update(extra)
            out.append((name, mode, dict(fast, **sch), kw))
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    p.add_argument("--only", nargs="*", default=None, help="run names to run (substring match)")
    p.add_argument("--name", default="sloshing_damping", help="output file stem")
    a = p.parse_args(argv)
    from solver.validation import sloshing_damping
    lines = []
    t_all = time.perf_counter()
    from _controls import wall_alpha_floor
    for name, mode, sch, kw in runs():
        if a.only and not any(o in name for o in a.only):
            continue
        kw = dict({"n_periods": 12.0}, **kw)
        with wall_alpha_floor(kw.pop("wall_alpha_min", None)):
            r = sloshing_damping(mode=mode, scheme=sch, **kw)
        print(f"{name:34s} mode {mode} d/{0.3 / kw['dx']:.0f}: zeta {r['zeta']:.4f} = "
              f"{r['ratio']:.0f}x laminar ({r['reference']:.1e}), period {r['period']:.3f} s vs "
              f"{r['period_reference']:.3f} s; first / second half of the record zeta "
              f"{r['zeta_halves'][0]:.4f} / {r['zeta_halves'][1]:.4f} ({r['wall_s']:.0f} s)",
              flush=True)
        lines.append(f"| {name} | {mode} | {0.3 / kw['dx']:.0f} | {kw['n_periods']:g} | "
                     f"{r['zeta']:.4f} | {r['zeta_halves'][0]:.4f} / {r['zeta_halves'][1]:.4f} | "
                     f"{r['ratio']:.0f}x | "
                     f"{100 * (r['period'] / r['period_reference'] - 1):+.1f} % |")
    os.makedirs(a.out, exist_ok=True)
    args = ((" --only " + " ".join(f'"{o}"' for o in a.only)) if a.only else "") + (
        f" --name {a.name}" if a.name != "sloshing_damping" else "")
    with open(os.path.join(a.out, f"{a.name}.md"), "w") as f:
        f.write(f"Command: `python benchmarks/sloshing_damping.py{args}` ({time.perf_counter() - t_all:.0f}"
                f" s). 1.2 m x 0.3 m tank, settled 1 s, a = 0.05 d, laminar reference "
                f"`theory.sloshing_damping_ratio` (nu = 1e-6 m^2/s).\n\n")
        f.write("| run | mode | d/dx | periods | zeta | first / second half | over laminar | period vs theory |\n")
        f.write("|---|---|---|---|---|---|---|---|\n")
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
