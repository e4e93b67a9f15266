"""The fast preset's dissipation, chosen on a grid: for each (alpha, delta) around the old
preset (d/10, c0 = 5 sqrt(g d), alpha = 0.05, delta = 0.1) the wave decay down a long flume
(piston and flap, T = 1.0 s, kd 1.37), the damping ratios of sloshing modes 1-3 in the
WaveAbsorb-v0 tank against the laminar boundary layers, and the largest particle speed in a
still d/10 tank (the hard case ``still_tank_coarse``: bound 1 % of sqrt(g d) = 0.017 m/s).
The preset is the lowest dissipation that keeps the still tank within its bound.

    python benchmarks/preset_grid.py [--only 0.01,0.07[,7] ...] [--scheme JSON] [--name STEM]
                                     [--out benchmarks/results]

``--scheme`` adds settings to every candidate's scheme (e.g.
``'{"diffusion_correction": "renormalised"}'``).

Each candidate also runs the long record (``validation.wave_height_over_time``: H at 3 m in
22-28 s over 4-10 s in a 20 m flume), since the first wave train hides a loss that grows with
time at c0 = 5 sqrt(gd). Prints one line per candidate and writes STEM.{csv,md} (default
preset_grid). About two minutes per candidate on one core.
"""
import argparse
import csv
import json
import os
import time

HERE = os.path.dirname(os.path.abspath(__file__))

# (alpha, delta); the first is the old fast preset
GRID = [(0.05, 0.1), (0.02, 0.1), (0.01, 0.1), (0.02, 0.05), (0.015, 0.07), (0.01, 0.07),
        (0.01, 0.05), (0.02, 0.03)]


def evaluate(alpha, delta, c0_factor=5.0, extra=None):
    from solver import validation
    sch = {"c0_factor": c0_factor, "cfl": 0.4, "alpha": alpha, "delta": delta, **(extra or {})}
    row = {"alpha": alpha, "delta": delta, "c0_factor": c0_factor, "scheme_extra": json.dumps(extra or {})}
    t0 = time.perf_counter()
    for paddle in ("piston", "flap"):
        r = validation.wave_decay(paddle=paddle, period=1.0, dx=0.03, scheme=sch)
        row[f"{paddle}_decay"] = r["decay_per_wavelength"]
        row[f"{paddle}_vs_biesel"] = r["first_vs_biesel"]
    for mode in (1, 2, 3):
        r = validation.sloshing_damping(mode=mode, dx=0.03, scheme=sch, n_periods=12)
        row[f"zeta{mode}"] = r["zeta"]
        row[f"laminar{mode}"] = r["reference"]
    r = validation.hard_case("still_tank_coarse", scheme=sch)
    row["still_speed"] = r["max_speed"]
    row["still_bound"] = r["speed_bound"]
    # the long record: does the loss grow as a run goes on (it does at c0 = 5 sqrt(gd))?
    r = validation.wave_height_over_time(dx=0.03, scheme=sch)
    row["h3m_late_over_early"] = float(r["late_over_early"][-1])
    row["steps_per_sim_s"] = r["steps"] / r["sim_s"]
    row["wall_s"] = time.perf_counter() - t0
    return row


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--only", nargs="*", default=None,
                   help="alpha,delta[,c0_factor] to run (c0_factor default 5)")
    p.add_argument("--scheme", type=json.loads, default=None,
                   help="JSON dict of settings added to every candidate's scheme")
    p.add_argument("--name", default="preset_grid", help="output file stem")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    grid = GRID if not a.only else [tuple(float(v) for v in s.split(",")) for s in a.only]
    for c in grid:
        if len(c) not in (2, 3):
            p.error(f"--only takes alpha,delta[,c0_factor], got {c}")
    rows = []
    t_all = time.perf_counter()
    for cand in grid:
        row = evaluate(*cand, extra=a.scheme)
        alpha, delta = cand[:2]
        rows.append(row)
        ok = row["still_speed"] < row["still_bound"]
        print(f"alpha={alpha:<6g} delta={delta:<5g} c0={row['c0_factor']:g} piston {100 * row['piston_decay']:5.2f} %/L "
              f"({100 * row['piston_vs_biesel']:+5.1f} % at 3 d), flap {100 * row['flap_decay']:5.2f} %/L "
              f"({100 * row['flap_vs_biesel']:+5.1f} %), zeta 1-3 {row['zeta1']:.4f} {row['zeta2']:.4f} "
              f"{row['zeta3']:.4f}, still tank {row['still_speed']:.4f} m/s "
              f"{'ok' if ok else 'OVER the bound'}, H at 3 m 22-28 s / 4-10 s "
              f"{row['h3m_late_over_early']:.3f}, {row['steps_per_sim_s']:.0f} steps per "
              f"simulated s ({row['wall_s']:.0f} s)", flush=True)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, f"{a.name}.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lam = rows[0]
    cmd = "python benchmarks/preset_grid.py" + (
        f" --only {' '.join(a.only)} --name {a.name}" if a.only else "") + (
        f" --scheme '{json.dumps(a.scheme)}'" if a.scheme else "")
    with open(os.path.join(a.out, f"{a.name}.md"), "w") as f:
        f.write(f"Command: `{cmd}` ({time.perf_counter() - t_all:.0f} s). "
                f"d/10, c0 = c0_factor sqrt(g d), cfl {(a.scheme or {}).get('cfl', 0.4)}; waves: d = 0.3 m, H = 0.1 d, T = 1.0 s; "
                f"sloshing: 1.2 m tank, a = 0.05 d, 12 periods (laminar zeta "
                f"{lam['laminar1']:.1e} / {lam['laminar2']:.1e} / {lam['laminar3']:.1e}); still "
                f"tank: 0.6 m x 0.3 m, max speed over 1 s after a 2 s settle, bound "
                f"{lam['still_bound']:.3f} m/s; long record: H at 3 m in a 20 m flume (T 1 s, "
                f"H 0.024 m), 22-28 s over 4-10 s.\n\n")
        f.write("| alpha | delta | c0 / sqrt(gd) | piston: lost per wavelength | H at 3 d vs Biesel | flap: lost per wavelength | H at 3 d vs Biesel | zeta mode 1 | mode 2 | mode 3 | still tank max speed (m/s) | long record, late / early | steps per simulated s |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['alpha']:g} | {r['delta']:g} | {r['c0_factor']:g} | "
                    f"{100 * r['piston_decay']:.2f} % | "
                    f"{100 * r['piston_vs_biesel']:+.1f} % | {100 * r['flap_decay']:.2f} % | "
                    f"{100 * r['flap_vs_biesel']:+.1f} % | {r['zeta1']:.4f} | {r['zeta2']:.4f} | "
                    f"{r['zeta3']:.4f} | {r['still_speed']:.4f}"
                    f"{'' if r['still_speed'] < r['still_bound'] else ' (over)'} | "
                    f"{r['h3m_late_over_early']:.3f} | {r['steps_per_sim_s']:.0f} |\n")


if __name__ == "__main__":
    main()
