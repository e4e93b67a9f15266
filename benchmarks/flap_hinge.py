"""The flap hinge's compression, sampled finely: the long hard case ``flap_large_angle``
(``solver.validation.HARD_CASES``: a flap at +-27 degrees, d/10, 30 s) at the accurate
preset's c0, cfl and alpha, without and with the walls' renormalised pressure gradient (with
it on the fast and on the general passes, which agree to round-off), the bulk density error
(particles not more than 5 % below rho0) sampled every 0.025 s instead of the suite's 0.15 s,
and its maximum over each 1.5 s period. The suite's single maximum over 30 s is an extreme
value that round-off moves by a point; the per-period maxima show the distribution. (The
0.15 s column samples this run at the suite's interval; its trajectory is not the suite's,
whose advance steps differ.)

    python benchmarks/flap_hinge.py [--seconds 30] [--threads 1] [--out benchmarks/results]

Writes flap_hinge.md; ~3 minutes on one core (compiles included).
"""
import argparse
import os
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ACCURATE = {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.02}
CASES = (("without the walls' gradient", ACCURATE, True),
         ("with it, fast path", dict(ACCURATE, wall_pressure_gradient="renormalised"), True),
         ("with it, general passes", dict(ACCURATE, wall_pressure_gradient="renormalised"),
          False))


def run(scheme, fast, seconds, sample=0.025, period=1.5):
    from solver import validation
    sim, _ = validation._flap_large_angle(scheme)
    if not fast:
        sim.scheme.select_passes(False)
    rho0 = sim.scene.physics.rho0
    err = []
    t0 = time.perf_counter()
    while sim.time < seconds - 1e-9:
        sim.advance(sample)
        dev = sim.state.rho / rho0 - 1.0
        err.append(float(np.max(np.abs(dev[dev >= -0.05]))))
    err = np.array(err)
    per = round(period / sample)
    peaks = err[: len(err) // per * per].reshape(-1, per).max(axis=1)
    return err, peaks, time.perf_counter() - t0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=30.0)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    import numba
    numba.set_num_threads(a.threads)
    lines = ["| case | max, every 0.025 s | max, every 0.15 s of this run | per-period maxima: "
             "median / 90 % / max | periods above 5 % | wall s |", "|---|---|---|---|---|---|"]
    peaks_all = []
    for name, scheme, fast in CASES:
        err, peaks, wall = run(scheme, fast, a.seconds)
        peaks_all.append((name, peaks))
        pct = lambda v: f"{100 * v:.2f} %"    # noqa: E731
        lines.append(f"| {name} | {pct(err.max())} | {pct(err[5::6].max())} | "
                     f"{pct(np.median(peaks))} / {pct(np.quantile(peaks, 0.9))} / "
                     f"{pct(peaks.max())} | {int((peaks > 0.05).sum())} of {len(peaks)} | "
                     f"{wall:.0f} |")
        print(lines[-1], flush=True)
    lines += ["", "Per-period maxima (%):", ""]
    lines += [f"* {name}: " + ", ".join(f"{100 * v:.2f}" for v in pk) for name, pk in peaks_all]
    lines += ["", f"(`python benchmarks/flap_hinge.py --seconds {a.seconds:g} --threads "
              f"{a.threads}`; the suite's bound at this scheme: 5 %)"]
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "flap_hinge.md"), "w") as f:
        f.write("# The flap hinge's compression, sampled every 0.025 s\n\n"
                + "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
