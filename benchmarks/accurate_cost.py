"""The wave-decay flume's cost (wall s per simulated second, one thread) at the accurate preset's
scheme with and without the walls' pressure gradient option, at the shifting candidate of
session 27 (d/20) and at the fast preset (d/10), each in the same process (docs/results.md, "A
film particle's density ... an accurate preset with shifting, tried"). The machine's speed
drifts, so only ratios from one run compare.

    python benchmarks/accurate_cost.py

The error paired with these costs is in benchmarks/wave_decay.py's rows of the same schemes
(the flume is its kd 1.37 piston case, H = 0.1 d). Each case compiles and runs 0.3 s first,
then the best of two 0.5 s spans is kept.
"""
import time

import numpy as np

CASES = {
    "fast preset, d/10": (10, {"c0_factor": 7.0, "cfl": 0.8, "alpha": 0.005, "delta": 0.05}),
    "accurate preset, d/30": (30, {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.02}),
    "accurate + walls' gradient, d/30": (30, {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.02,
                                              "wall_pressure_gradient": "renormalised"}),
    "shifting candidate, d/20": (20, {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.005,
                                      "delta": 0.05, "shifting": 1.0,
                                      "shifting_walls": "taper"}),
}


def main():
    import numba
    numba.set_num_threads(1)
    from solver import scenes, theory
    from solver.simulation import Simulation
    d, T = 0.3, 1.0
    lam = theory.wavelength(T, d)
    xs = 3 * d + 0.5 * lam * np.arange(17)
    S = theory.stroke_for_height("piston", 0.1 * d, T, d)
    for name, (n, scheme) in CASES.items():
        sc = scenes.wave_machine(dim=2, dx=d / n, depth=d, length=xs[-1] + 1.5 * lam,
                                 paddle="piston", period=T, stroke=S, absorber=True,
                                 absorber_length=lam, probes=tuple(xs), scheme=scheme)
        sim = Simulation(sc)
        sim.advance(0.3)
        best = float("inf")
        for _ in range(2):
            t0, s0 = time.perf_counter(), sim.time
            sim.advance(0.5)
            best = min(best, (time.perf_counter() - t0) / (sim.time - s0))
        print(f"{name}: {sim.n} particles, {best:.2f} wall s per simulated s", flush=True)


if __name__ == "__main__":
    main()
