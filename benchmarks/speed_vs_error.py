"""Speed against error for the validation cases, sweeping one setting at a time around a
base configuration: resolution (3 levels of dx), sound speed (c0 / v_ref = 5, 10, 20), kernel
(Wendland vs the paper's Mueller set), equation of state (Tait vs the paper's linear form),
density diffusion (delta-SPH on/off), laminar viscosity (off; water's 1e-6 m^2/s), the absorbing zone (on; off; off with a tank long
enough that the reflection misses the measurement), 2-D vs 3-D where it applies, the fast
preset with and without the walls' renormalised horizontal pressure gradient, the "waves"
preset (the fast one with particle shifting), and the
IISPH scheme (the large step) at the base and the coarse spacing.

    python benchmarks/speed_vs_error.py [--quick] [--only SETTING ...] [--reference CSV]
                                        [--replot] [--out benchmarks/results]

Writes speed_vs_error.csv, speed_vs_error.png (error against wall seconds per simulated
second, one panel per case, Pareto front marked) and speed_vs_error.md. ``--quick`` runs a
CI-sized subset (coarse resolutions, three cases) in a few minutes.

The plot draws an earlier run's points and front in grey beside this one's (``--reference``,
default the front before issue 11's presets, ``results/speed_vs_error_b7cc45f.csv``; "none"
for no reference). ``--only`` runs the settings whose label contains one of the given strings
and merges them into the existing CSV (their rows replaced, the others kept, each row tagged
with the date it was run: costs are comparable only between rows run together);
``--replot`` redraws the plot and the table from the CSV without running anything.

The piston case's sweep runs on the wave machine scene's defaults, whose Courant number is 0.8
for a piston since session 22 (``scenes.WAVE_MACHINE_CFL``); the piston rows of runs before
that (a4624bc and earlier) were at 0.4.
"""
import argparse
import csv
import math
import os
import time

HERE = os.path.dirname(os.path.abspath(__file__))

from sph_gym.presets import PRESETS  # noqa: E402

FAST_SCHEME = PRESETS["fast"]["scheme"]


def configs(quick):
    """(case, label, kwargs) one-at-a-time sweeps around each case's base."""
    out = []
    base_dx = {"piston": 0.3 / 20, "flap": 0.3 / 20, "standing_wave": 0.5 / 20,
               "dam_break": 0.05715 / 20, "hydrostatic": 0.3 / 20}
    dx_levels = {"piston": [0.3 / 10, 0.3 / 20, 0.3 / 30], "flap": [0.3 / 10, 0.3 / 20, 0.3 / 30],
                 "standing_wave": [0.5 / 10, 0.5 / 20, 0.5 / 40],
                 "dam_break": [0.05715 / 10, 0.05715 / 20, 0.05715 / 40],
                 "hydrostatic": [0.3 / 10, 0.3 / 20, 0.3 / 30]}
    cases = ["standing_wave", "dam_break", "hydrostatic"] if quick else list(base_dx)
    for case in cases:
        b = base_dx[case]
        levels = dx_levels[case][:2] if quick else dx_levels[case]
        for dx in levels:
            out.append((case, f"dx={dx:.4g}", {"dx": dx}))
        for cf in ((5.0, 20.0) if not quick else (5.0,)):
            out.append((case, f"c0={cf:g} v_ref", {"dx": b, "scheme": {"c0_factor": cf}}))
        out.append((case, "kernel=muller", {"dx": b, "scheme": {"kernel": "muller"}}))
        out.append((case, "eos=linear", {"dx": b, "scheme": {"eos": "linear"}}))
        if not quick:
            out.append((case, "delta=0", {"dx": b, "scheme": {"delta": 0.0}}))
            # water's laminar viscosity on top of the artificial one: what the term costs
            out.append((case, "laminar nu=1e-6", {"dx": b, "physics": {"nu": 1.0e-6}}))
            out.append((case, "fast preset", {"dx": dx_levels[case][0],
                                              "scheme": dict(FAST_SCHEME)}))
            # the walls' renormalised horizontal pressure gradient on the fast preset
            # (benchmarks/wall_pressure_gradient.py compares it case by case)
            out.append((case, "fast preset, wall gradient",
                        {"dx": dx_levels[case][0],
                         "scheme": dict(FAST_SCHEME, wall_pressure_gradient="renormalised")}))
            # the low-dissipation option on the fast preset (tests/test_riemann.py)
            out.append((case, "fast preset, Riemann",
                        {"dx": dx_levels[case][0],
                         "scheme": dict(FAST_SCHEME, dissipation="riemann")}))
            # particle shifting on the fast preset (tests/test_shifting.py)
            out.append((case, "fast preset, shifting 0.1",
                        {"dx": dx_levels[case][0],
                         "scheme": dict(FAST_SCHEME, shifting=0.1)}))
            # the "waves" preset: shifting 1, tapered in the walls' bands
            out.append((case, "waves preset", {"dx": dx_levels[case][0],
                                               "scheme": dict(PRESETS["waves"]["scheme"])}))
            out.append((case, "old fast preset", {"dx": dx_levels[case][0],
                                                  "scheme": {"c0_factor": 5.0, "cfl": 0.4, "alpha": 0.05}}))
            if case in ("piston", "flap"):     # an absorbing zone instead of a long tank
                out.append((case, "no absorber", {"dx": b, "absorber": False}))
                out.append((case, "no absorber, long tank", {"dx": b, "absorber": False,
                                                              "long_tank": True}))
            if case in ("dam_break", "hydrostatic", "standing_wave"):
                out.append((case, "3-D", {"dx": dx_levels[case][0], "dim": 3}))
            # the large-time-step scheme at the base and the coarse spacing (solver.schemes.iisph;
            # benchmarks/iisph_front.py compares it case by case)
            iisph = {"name": "iisph"}
            if case in ("piston", "flap"):     # the fast preset's dissipation
                iisph = {"name": "iisph", "alpha": FAST_SCHEME["alpha"],
                         "visc_speed_factor": FAST_SCHEME["c0_factor"]}
            for dx in (b, dx_levels[case][0]):
                out.append((case, f"IISPH dx={dx:.4g}", {"dx": dx, "scheme": iisph}))
    return out


KEYS = ["case", "setting", "status", "error", "value", "reference", "n", "steps", "sim_s",
        "wall_s", "psteps", "wall_per_sim_s", "run"]
FLOATS = ("error", "value", "reference", "sim_s", "wall_s", "psteps", "wall_per_sim_s")
REFERENCE = os.path.join(HERE, "results", "speed_vs_error_b7cc45f.csv")


def read_rows(path, run=""):
    """The rows of a speed_vs_error CSV, numbers as numbers (``run`` for rows without a tag)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in FLOATS:
            r[k] = float(r[k])
        r["n"] = int(float(r["n"]))
        r["run"] = r.get("run") or run
    return rows


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--only", nargs="+", default=None,
                   help="run only the settings whose label contains one of these, merged into the CSV")
    p.add_argument("--reference", default=REFERENCE,
                   help="an earlier run's CSV drawn in grey ('none': no reference)")
    p.add_argument("--replot", action="store_true", help="redraw from the CSV, run nothing")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    name = "speed_vs_error_quick" if a.quick else "speed_vs_error"
    csv_path = os.path.join(a.out, f"{name}.csv")
    t_all = time.perf_counter()
    today = time.strftime("%Y-%m-%d %H:%M")
    rows = read_rows(csv_path, "untagged") if (a.replot or a.only) else []
    if not a.replot:
        from solver import SimulationError
        from solver.validation import CASES
        for case, label, kw in configs(a.quick):
            if a.only and not any(o in label for o in a.only):
                continue
            t0 = time.perf_counter()
            try:
                r = CASES[case](**kw)
                status = "ok"
            except SimulationError as e:
                r = {"error": float("nan"), "value": float("nan"), "reference": float("nan"), "n": 0,
                     "steps": e.step, "sim_s": e.time, "wall_s": time.perf_counter() - t0,
                     "psteps": float("nan"), "wall_per_sim_s": float("nan")}
                status = f"diverged at t={e.time:.3g} s"
            row = {"case": case, "setting": label, "status": status, **r, "run": today}
            rows = [x for x in rows if (x["case"], x["setting"]) != (case, label)]
            rows.append(row)
            print(f"{case:>14} {label:>16}: error {100 * row['error']:6.2f} %  "
                  f"{row['wall_per_sim_s']:7.2f} wall s/sim s  {row['psteps'] / 1e6:5.2f} M p-steps/s  "
                  f"N={row['n']} {status}", flush=True)
        order = {c: i for i, c in enumerate(dict.fromkeys(c for c, _, _ in configs(a.quick)))}
        rows.sort(key=lambda r: order.get(r["case"], len(order)))
        with open(csv_path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=KEYS, extrasaction="ignore")
            w.writeheader()
            w.writerows(rows)
    ref = None
    if a.reference != "none" and os.path.exists(a.reference) and not a.quick:
        ref = (os.path.basename(a.reference), read_rows(a.reference))
    _plot(os.path.join(a.out, f"{name}.png"), rows, ref)
    runs = sorted({r["run"] for r in rows if r["run"]})
    md = [f"Command: `python benchmarks/speed_vs_error.py{' --quick' if a.quick else ''}` "
          f"({os.cpu_count()} cores). Error: relative, "
          "against docs/physics.md (Biesel height, dispersion period, Martin & Moyce front RMS with "
          "T shifted +0.175, rho0 g d). Cost: wall seconds per simulated second, comparable only "
          f"between rows of the same run ({', '.join(runs)}; rows merged with `--only`)."
          + (f" The plot draws {ref[0]} in grey." if ref else "") + "\n",
          "| case | setting | error | wall s / sim s | particle-steps/s | particles | status | run |",
          "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['case']} | {r['setting']} | {100 * r['error']:.2f} % | "
                  f"{r['wall_per_sim_s']:.2f} | {r['psteps'] / 1e6:.2f} M | {r['n']} | {r['status']} | "
                  f"{r['run']} |")
    with open(os.path.join(a.out, f"{name}.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"wrote {a.out}/{name}.csv, .png, .md ({time.perf_counter() - t_all:.0f} s)")


def _front(xs, ys):
    """The Pareto front (no other point both cheaper and more accurate) of the points."""
    px, py, best = [], [], math.inf
    for x, y in sorted(zip(xs, ys)):
        if y < best:
            best = y
            px.append(x)
            py.append(y)
    return px, py


def _plot(path, rows, ref=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cases = list(dict.fromkeys(r["case"] for r in rows))
    fig, axes = plt.subplots(1, len(cases), figsize=(4.2 * len(cases), 3.8), constrained_layout=True,
                             squeeze=False)

    def points(rs, case):
        rs = [r for r in rs if r["case"] == case and r["status"] == "ok"
              and math.isfinite(r["wall_per_sim_s"])]
        return rs, [r["wall_per_sim_s"] for r in rs], [100 * max(r["error"], 1e-4) for r in rs]

    for ax, case in zip(axes[0], cases):
        if ref is not None:
            _, rx, ry = points(ref[1], case)
            if rx:
                ax.scatter(rx, ry, color="0.7", s=14, label=f"reference ({ref[0]})")
                ax.plot(*_front(rx, ry), "--", color="0.6", lw=1)
        rs, xs, ys = points(rows, case)
        ax.scatter(xs, ys)
        for r, x, y in zip(rs, xs, ys):
            ax.annotate(r["setting"], (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.plot(*_front(xs, ys), "r--", lw=1, label="Pareto front")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall s per simulated s (2 cores)")
        ax.set_ylabel("error (%)")
        ax.set_title(case)
        ax.legend(fontsize=7)
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
