"""The paper's 3-D wave machine (9,880 particles, 6 s; ``scenes.wave_machine(dim=3)``) end to
end at several scheme settings: its scene's own (c0 = 10 sqrt(g d), cfl 0.8 -- the piston
wave machine's since session 22, ``scenes.WAVE_MACHINE_CFL`` --, alpha 0.02, delta 0.1), the
same at the scheme's cfl 0.4 (the scene's before), and the environments' fast preset
(c0 = 7 sqrt(g d), cfl 0.8, alpha 0.005, delta 0.05) -- issue 11's target is 30 wall s on 2 threads. Each run is a
fresh process (threads are per process), compile excluded, best of ``--repeats``; each figure
is paired with the run's errors: the largest density error at the end (``density_error``),
the free surface's mean level against the still water's (volume kept) and the wall's first
harmonic wave height at mid-tank (H at the gauge, so a cheaper setting that damps the wave
shows it).

    python benchmarks/wave_machine_3d.py [--threads 1 2] [--repeats 2] [--only "fast preset"]
                                         [--name wave_machine_3d]

(``--only``: the cases whose names contain one of the given strings.)

Writes ``benchmarks/results/<name>.md``.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

CASES = {
    "scene's own (c0 10, cfl 0.8, alpha 0.02, delta 0.1)": None,
    "cfl 0.4 (the scene's before session 22)": {"cfl": 0.4},
    "fast preset (c0 7, cfl 0.8, alpha 0.005, delta 0.05)": "fast",
}

CODE = """
import json, math, time
import numpy as np
import numba
numba.set_num_threads({threads})
from solver import Simulation, scenes
from solver.diagnostics import harmonic_fit
from sph_gym.presets import PRESETS
spec = json.loads({spec!r})
scheme = PRESETS["fast"]["scheme"] if spec == "fast" else spec
sc = scenes.wave_machine(dim=3, scheme=scheme)
sim = Simulation(sc)
sim.advance(sim.stable_dt())
n0, t1 = sim.n_steps, time.perf_counter()
T = sc.meta["period"]
xg = 0.5 * (sc.tank_lo[0] + sc.tank_hi[0])
ts, eta = [], []
while sim.time < {duration} - 1e-9:
    sim.advance(T / 20)
    ts.append(sim.time)
    eta.append(sim.probe(xg) - sc.depth)
wall = time.perf_counter() - t1
ts, eta = np.array(ts), np.array(eta)
late = ts >= {duration} - 3 * T
H = harmonic_fit(ts[late], eta[late], T)[0]
print(json.dumps(dict(n=sim.n, steps=sim.n_steps - n0, wall_s=wall, density_error=sim.density_error(),
                      mean_level_mm=1e3 * float(eta.mean()), H_mm=1e3 * H, c0=sim.c0)))
"""


def one_run(spec, threads, duration=6.0):
    env = dict(os.environ, PYTHONPATH=ROOT, NUMBA_NUM_THREADS=str(max(threads, 1)))
    r = subprocess.run([sys.executable, "-c", CODE.format(threads=threads, spec=json.dumps(spec), duration=duration)],
                       capture_output=True, text=True, env=env, timeout=3600)
    if r.returncode != 0:
        raise RuntimeError(r.stderr[-3000:])
    return json.loads(r.stdout.strip().splitlines()[-1])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--name", default="wave_machine_3d")
    p.add_argument("--only", nargs="+", default=None,
                   help="run only the cases whose names contain one of these strings")
    a = p.parse_args(argv)
    cases = {k: v for k, v in CASES.items() if a.only is None or any(o in k for o in a.only)}
    if not cases:
        raise SystemExit(f"--only {a.only} matches none of {list(CASES)}")
    only = " --only " + " ".join(repr(o) for o in a.only) if a.only else ""
    lines = [f"`python benchmarks/wave_machine_3d.py --threads {' '.join(map(str, a.threads))} "
             f"--repeats {a.repeats}{only}`; best of {a.repeats} fresh processes, compile excluded.", "",
             "| scheme | threads | particles | steps | wall s (6 s simulated) | density error | "
             "mean level (mm) | H at mid-tank, last 3 periods (mm) |",
             "|---|---|---|---|---|---|---|---|"]
    for name, spec in cases.items():
        for th in a.threads:
            runs = [one_run(spec, th) for _ in range(a.repeats)]
            best = min(runs, key=lambda r: r["wall_s"])
            walls = ", ".join(f"{r['wall_s']:.1f}" for r in runs)
            line = (f"| {name} | {th} | {best['n']} | {best['steps']} | {best['wall_s']:.1f} "
                    f"(runs: {walls}) | "
                    f"{100 * best['density_error']:.2f} % | {best['mean_level_mm']:+.2f} | "
                    f"{best['H_mm']:.1f} |")
            print(line, flush=True)
            lines.append(line)
    os.makedirs(os.path.join(HERE, "results"), exist_ok=True)
    with open(os.path.join(HERE, "results", f"{a.name}.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
