"""Solver throughput of two revisions in one run: the working tree against a git revision
(default ``89119c9``, before the scheme seam), each case in fresh processes, alternating the
two, best of ``--repeats`` runs. Prints particle-steps per second and the ratio, and the
largest position difference between the two after the run (the same physics, to round-off).

    python benchmarks/compare_revisions.py [--base REV] [--repeats 3] [--quick]

The base revision is checked out with ``git worktree`` into a temporary folder (removed
afterwards) and gets its own Numba cache, so neither run reuses the other's compiled code.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# uses only the API both revisions share
CHILD = r"""
import json, sys, time
cfg = json.loads(sys.argv[1])
import numba
numba.set_num_threads(cfg["threads"])
import numpy as np
from solver import Simulation, scenes
sc = getattr(scenes, cfg["scene"])(**cfg["kw"])
sim = Simulation(sc)
sim.advance(sim.h / sim.c0)                 # compile, or load from the cache
n0 = sim.n_steps
t0 = time.perf_counter()
sim.advance(cfg["duration"])
wall = time.perf_counter() - t0
steps = sim.n_steps - n0
np.save(cfg["out"], sim.state.x)
print(json.dumps({"n": sim.n, "steps": steps, "wall_s": wall, "psteps": sim.n * steps / wall}))
"""

CASES = [
    # name, scene, kwargs, duration (s), threads
    ("2-D flume d/20, 1 thread", "wave_machine", {"dim": 2, "dx": 0.015, "length": 4.0}, 1.5, 1),
    ("2-D flume d/20, 2 threads", "wave_machine", {"dim": 2, "dx": 0.015, "length": 4.0}, 1.5, 2),
    ("2-D flume d/40, 2 threads", "wave_machine", {"dim": 2, "dx": 0.0075, "length": 4.0}, 0.4, 2),
    ("3-D paper wave machine, 2 threads", "wave_machine", {"dim": 3}, 1.0, 2),
    ("2-D WaveAbsorb tank d/10, 1 thread", "wave_machine",
     {"dim": 2, "dx": 0.03, "length": 1.2, "absorber": False}, 4.0, 1),
]


def run(tree, cache, cfg):
    env = dict(os.environ, PYTHONPATH=tree, NUMBA_CACHE_DIR=cache)
    r = subprocess.run([sys.executable, "-c", CHILD, json.dumps(cfg)], capture_output=True,
                       text=True, env=env, cwd=tree, timeout=3600)
    if r.returncode != 0:
        raise RuntimeError(r.stderr[-3000:])
    return json.loads(r.stdout.strip().splitlines()[-1])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--base", default="89119c9")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--quick", action="store_true", help="the first two cases only")
    a = p.parse_args(argv)
    if a.repeats < 1:
        p.error("--repeats must be >= 1")
    import numpy as np
    tmp = tempfile.mkdtemp(prefix="sph_cmp_")
    base_tree = os.path.join(tmp, "base")
    subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", base_tree, a.base],
                   check=True, capture_output=True)
    trees = {"base": (base_tree, os.path.join(tmp, "cache_base")),
             "work": (ROOT, os.path.join(tmp, "cache_work"))}
    rows = []
    try:
        for name, scene, kw, dur, threads in (CASES[:2] if a.quick else CASES):
            best = {}
            for k in range(a.repeats):
                for tag in (("base", "work") if k % 2 == 0 else ("work", "base")):
                    tree, cache = trees[tag]
                    cfg = {"scene": scene, "kw": kw, "duration": dur, "threads": threads,
                           "out": os.path.join(tmp, f"x_{tag}.npy")}
                    r = run(tree, cache, cfg)
                    if tag not in best or r["psteps"] > best[tag]["psteps"]:
                        best[tag] = r
            dx = float(np.max(np.abs(np.load(os.path.join(tmp, "x_base.npy"))
                                     - np.load(os.path.join(tmp, "x_work.npy")))))
            ratio = best["work"]["psteps"] / best["base"]["psteps"]
            rows.append((name, best["base"]["n"], best["base"]["psteps"], best["work"]["psteps"],
                         ratio, dx))
            print(f"{name}: {best['base']['n']} particles, {a.base} {best['base']['psteps'] / 1e6:.3f} M "
                  f"-> working tree {best['work']['psteps'] / 1e6:.3f} M particle-steps/s "
                  f"(x{ratio:.3f}); positions differ by {dx:.1e} m", flush=True)
    finally:
        subprocess.run(["git", "-C", ROOT, "worktree", "remove", "--force", base_tree],
                       capture_output=True)
        shutil.rmtree(tmp, ignore_errors=True)
    print("\n| case | particles | base M psteps/s | working tree | ratio | max |dx| (m) |")
    print("|---|---|---|---|---|---|")
    for name, n, b, w, ratio, dx in rows:
        print(f"| {name} | {n} | {b / 1e6:.3f} | {w / 1e6:.3f} | {ratio:.3f} | {dx:.1e} |")


if __name__ == "__main__":
    main()
