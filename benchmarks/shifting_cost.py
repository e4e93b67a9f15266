"""What particle shifting costs: particle-steps per second of a 2-D piston wave machine at
d/10 (the fast preset; 4 m flume with its absorbing zone, 1,330 particles) without and with
``shifting=0.1`` and at the "waves" preset (shifting 1, tapered in the walls' bands), on 1
and 2 threads, best of ``--repeats`` alternating runs of 6 simulated seconds after 0.2 s
(compile time excluded); the error it buys is in docs/results.md ("Particle shifting",
"Shifting without the walls' bands": the waves' decay per wavelength, sloshing damping).

    python benchmarks/shifting_cost.py [--repeats 5] [--threads 1 2]

Prints one line per thread count. Time it on a quiet machine: on a shared 2-core machine two
threads can run slower than one.
"""
import argparse
import time


def _fast(**kw):
    from sph_gym.presets import PRESETS
    return dict(PRESETS["fast"]["scheme"], **kw)


def _waves():
    from sph_gym.presets import PRESETS
    return dict(PRESETS["waves"]["scheme"])


VARIANTS = {"without shifting": _fast, "shifting 0.1": lambda: _fast(shifting=0.1),
            "waves preset": _waves}


def rate(threads, variant):
    import numba

    from solver import Simulation, scenes
    from sph_gym.presets import PRESETS
    numba.set_num_threads(threads)
    sch = VARIANTS[variant]()
    sim = Simulation(scenes.wave_machine(dim=2, dx=0.03, depth=0.3, length=4.0, paddle="piston",
                                         period=1.0, stroke=0.05, absorber=True, scheme=sch))
    sim.advance(0.2)
    n0, t0 = sim.n_steps, time.perf_counter()
    sim.advance(6.0)
    return sim.n * (sim.n_steps - n0) / (time.perf_counter() - t0), sim.n


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    a = p.parse_args(argv)
    for th in a.threads:
        best = dict.fromkeys(VARIANTS, 0.0)
        for _ in range(a.repeats):
            for v in best:
                r, n = rate(th, v)
                best[v] = max(best[v], r)
        b0 = best["without shifting"]
        print(f"{th} thread(s), N = {n}: without shifting {b0 / 1e6:.3f} M particle-steps/s, "
              + ", ".join(f"{v} {best[v] / 1e6:.3f} M ({best[v] / b0:.2f}x)"
                          for v in VARIANTS if v != "without shifting")
              + f", best of {a.repeats}", flush=True)


if __name__ == "__main__":
    main()
