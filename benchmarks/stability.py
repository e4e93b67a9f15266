"""The long hard-case stability suite: every case of ``solver.validation.HARD_CASES`` for its
long duration (a minute of bang-bang wall, a minute of still tank, 30 s of a flap at
+-27 degrees and of waves at 0.8x breaking, 5 s of dam breaks into the far wall, 3 s of a 3-D
dam break, 8 s of one into a corner, ...). tests/test_stability.py runs the same cases briefly
in CI.

    python benchmarks/stability.py [--cases NAME ...] [--short] [--threads K] [--scheme JSON]
                                   [--name STEM] [--out benchmarks/results]

``--scheme`` overrides each case's scheme settings (e.g. the fast preset's dict with another
cfl: '{"c0_factor": 5, "cfl": 0.8, "alpha": 0.005, "delta": 0.05}'); the density bound then
scales as (10 / c0_factor)^2 like tests/test_stability.py's (a weakly compressible fluid's
compression goes as (v / c0)^2), and ``--name`` keeps the files apart.

Prints one line per case and writes stability.csv and stability.md: the invariants (finite,
particles outside the tank, max density error against its bound, energy gained beyond the
walls' work as a fraction of m N g H_tank, max speed) and the cost (wall s per simulated s).
A case that diverges is reported with the SimulationError's time, step and particle.
"""
import argparse
import csv
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
FIELDS = ("case", "status", "sim_s", "n", "steps", "finite", "outside", "bulk_density_error",
          "max_density_error", "rho_bound", "spray_fraction", "energy_gain", "max_speed", "speed_bound", "wall_s", "wall_per_sim_s")


def main(argv=None):
    from solver import SimulationError, validation
    p = argparse.ArgumentParser(prog="python benchmarks/stability.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cases", nargs="+", default=sorted(validation.HARD_CASES),
                   choices=sorted(validation.HARD_CASES))
    p.add_argument("--short", action="store_true", help="the short (CI) durations")
    p.add_argument("--threads", type=int, default=None, help="Numba threads (default: Numba's)")
    p.add_argument("--scheme", type=json.loads, default=None,
                   help="JSON dict of scheme settings over each case's own")
    p.add_argument("--name", default="stability", help="output file stem")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    scale = (10.0 / (a.scheme or {}).get("c0_factor", 10.0)) ** 2
    if a.threads is not None:
        if a.threads < 1:
            p.error("--threads must be >= 1")
        import numba
        numba.set_num_threads(a.threads)
    rows, failed = [], 0
    for name in a.cases:
        t0 = time.perf_counter()
        try:
            r = validation.hard_case(name, long=not a.short, scheme=a.scheme)
            r["rho_bound"] *= scale
            ok = (r["finite"] and r["outside"] == 0 and r["energy_gain"] <= 0.01
                  and r["bulk_density_error"] < r["rho_bound"] and r["spray_fraction"] < 0.05
                  and (r["speed_bound"] is None or r["max_speed"] < r["speed_bound"]))
            r["status"] = "pass" if ok else "FAIL"
        except SimulationError as e:
            r = {"status": f"diverged: {e}"}
        r["case"] = name
        r.setdefault("wall_s", time.perf_counter() - t0)
        if "sim_s" in r:
            r["wall_per_sim_s"] = r["wall_s"] / r["sim_s"]
        failed += r["status"] != "pass"
        rows.append(r)
        print(_line(r), flush=True)
    os.makedirs(a.out, exist_ok=True)
    suffix = "_short" if a.short else ""
    stem = a.name + suffix
    with open(os.path.join(a.out, f"{stem}.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(a.out, f"{stem}.md"), "w") as f:
        f.write(_markdown(rows, a))
    print(f"wrote {a.out}/{stem}.csv and .md; {failed} of {len(rows)} cases failed")
    return 1 if failed else 0


def _fmt(v, spec):
    return "-" if v is None else format(v, spec)


def _line(r):
    if "n" not in r:
        return f"{r['case']:28s} {r['status']}"
    return (f"{r['case']:28s} {r['status']:4s} {r['sim_s']:5.1f} s sim, N={r['n']:5d}, "
            f"outside {r['outside']}, bulk density err {100 * r['bulk_density_error']:.2f} % "
            f"(< {100 * r['rho_bound']:.0f} %; all {100 * r['max_density_error']:.1f} %), spray {100 * r['spray_fraction']:.2f} %, energy gain {100 * r['energy_gain']:+.3f} %, "
            f"vmax {r['max_speed']:.3f} m/s, {r['wall_per_sim_s']:.2f} wall s/sim s")


def _markdown(rows, a):
    import platform
    out = ["# Hard-case stability suite" + (" (short)" if a.short else ""), "",
           f"`python benchmarks/stability.py{' --short' if a.short else ''}"
           f"{' --scheme ' + repr(json.dumps(a.scheme)) if a.scheme else ''}` on "
           f"{platform.machine()} with {os.cpu_count()} cores. Energy gain: the largest "
           "E(t) - E(0) - W_walls(t) over the run, as a fraction of m N g H_tank (bound 1 %). "
           "Bulk density error: max |rho/rho0 - 1| over the particles that are not spray (bound per "
           "case; in brackets, over all particles); spray: most particles at once more than 5 % "
           "below rho0, detached from the bulk (bound 5 % of N). Speed bound (still tank): "
           "1 % of sqrt(g d).", "",
           "| case | status | simulated s | N | outside | bulk density error (bound; all) | spray | "
           "energy gain | max speed m/s (bound) | wall s / sim s |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "n" not in r:
            out.append(f"| {r['case']} | {r['status']} | | | | | | | | |")
            continue
        out.append(f"| {r['case']} | {r['status']} | {r['sim_s']:g} | {r['n']} | {r['outside']} | "
                   f"{100 * r['bulk_density_error']:.2f} % ({100 * r['rho_bound']:.0f} %; "
                   f"{100 * r['max_density_error']:.1f} %) | "
                   f"{100 * r['spray_fraction']:.2f} % | "
                   f"{100 * r['energy_gain']:+.3f} % | {r['max_speed']:.3f} "
                   f"({_fmt(r['speed_bound'], '.4f')}) | {r['wall_per_sim_s']:.2f} |")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(HERE))
    sys.exit(main())
