"""Solver throughput: particle-steps per second for 2-D and 3-D scenes, at 1 and 2 threads and
several sizes, with compile time reported apart; the paper's 3-D wave machine (10,000
particles, 6 s) end to end; and Numba threading layers compared under load.

    python benchmarks/throughput.py [--quick] [--out benchmarks/results]

Each figure is paired with an error: the 2-D flume's wave height against Biesel at the probe,
the 3-D run's max density error. Writes throughput.csv and throughput.md.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def one_run(cfg):
    """Run in a fresh process (threads and threading layer are per-process settings)."""
    code = f"""
import json, time, math, os
t0 = time.perf_counter()
import numba
numba.set_num_threads({cfg['threads']})
from solver import Simulation, scenes, theory
from solver.diagnostics import wave_height
cfg = json.loads({json.dumps(json.dumps(cfg))})
kw = dict(cfg['kw'])
sc = getattr(scenes, cfg['scene'])(**kw)
sim = Simulation(sc)
sim.advance(sim.stable_dt())            # compile (or load from cache) every kernel
compile_s = time.perf_counter() - t0
n0 = sim.n_steps
t1 = time.perf_counter()
err = float('nan')
if cfg.get('biesel'):
    T = sc.meta['period']; xp = sc.probes[0]; ts, eta = [], []
    d = sc.depth
    while sim.time < cfg['duration']:
        sim.advance(T / 20); ts.append(sim.time); eta.append(sim.probe(xp) - d)
    t0w = xp / theory.group_velocity(T, d) + 2 * T
    H = wave_height(ts, eta, T, t0w, min(t0w + 3 * T, ts[-1]))
    err = H / sc.meta['biesel_height'] - 1
else:
    sim.advance(cfg['duration'])
wall = time.perf_counter() - t1
steps = sim.n_steps - n0
print(json.dumps(dict(n=sim.n, steps=steps, wall_s=wall, compile_s=compile_s,
                      psteps=sim.n * steps / wall, sim_s=sim.time, wall_per_sim_s=wall / sim.time,
                      density_error=sim.density_error(), biesel_error=err,
                      layer=numba.threading_layer())))
"""
    env = dict(os.environ, PYTHONPATH=ROOT)
    if cfg.get("layer"):
        env["NUMBA_THREADING_LAYER"] = cfg["layer"]
    if cfg.get("wait_policy"):
        env["OMP_WAIT_POLICY"] = cfg["wait_policy"]
    load = None
    if cfg.get("load"):
        load = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                           timeout=3600)
    finally:
        if load is not None:
            load.kill()
    if r.returncode != 0:
        raise RuntimeError(r.stderr[-3000:])
    return json.loads(r.stdout.strip().splitlines()[-1])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true", help="fewer sizes, shorter runs")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    d = 0.3
    rows = []
    # 2-D wave flume at several sizes: length 3 m, depth 0.3 m (kd = 1.37 at T = 1 s)
    sizes = [(d / 20, "5k"), (d / 40, "20k")] if a.quick else [(d / 20, "5k"), (d / 28, "10k"), (d / 40, "20k")]
    dur = 2.0 if a.quick else 6.0
    for dx, label in sizes:
        for th in (1, 2):
            cfg = dict(scene="wave_machine", kw=dict(dim=2, dx=dx, length=4.0, depth=d,
                                                     probes=[0.9]),
                       threads=th, duration=dur if label == "5k" else 2.0,
                       biesel=(label == "5k" and not a.quick), case=f"2-D flume {label}")
            rows.append({**cfg, **one_run(cfg)})
            print(rows[-1]["case"], th, "threads:", f"{rows[-1]['psteps'] / 1e6:.2f} M particle-steps/s", flush=True)
    # the paper's 3-D wave machine: 10,000 particles, 6 s
    for th in (2,) if a.quick else (1, 2):
        cfg = dict(scene="wave_machine", kw=dict(dim=3), threads=th,
                   duration=1.0 if a.quick else 6.0, case="3-D paper wave machine")
        rows.append({**cfg, **one_run(cfg)})
        print(rows[-1]["case"], th, "threads:", f"{rows[-1]['wall_s']:.1f} s wall for {rows[-1]['sim_s']:.1f} s", flush=True)
    # threading layers at 2 threads with another busy process on the machine
    if not a.quick:
        for layer, wp in (("workqueue", None), ("omp", "PASSIVE"), ("omp", "ACTIVE")):
            cfg = dict(scene="wave_machine", kw=dict(dim=2, dx=d / 20, length=4.0, depth=d),
                       threads=2, duration=1.0, layer=layer, wait_policy=wp, load=True,
                       case=f"2-D 5k, 2 threads + 1 busy process, {layer}" + (f" {wp}" if wp else ""))
            try:
                rows.append({**cfg, **one_run(cfg)})
                print(rows[-1]["case"], f"{rows[-1]['psteps'] / 1e6:.2f} M", flush=True)
            except RuntimeError as e:
                print(cfg["case"], "failed:", str(e).splitlines()[-1], flush=True)
    import csv
    keys = ["case", "threads", "n", "steps", "sim_s", "wall_s", "compile_s", "psteps",
            "wall_per_sim_s", "density_error", "biesel_error", "layer"]
    with open(os.path.join(a.out, "throughput.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    md = [f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
          f"python {platform.python_version()}; command: `python benchmarks/throughput.py"
          f"{' --quick' if a.quick else ''}`\n",
          "| case | threads | particles | steps | simulated s | wall s | compile s | particle-steps/s | wall s per simulated s | max density error | H vs Biesel |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        be = "" if r["biesel_error"] != r["biesel_error"] else f"{100 * r['biesel_error']:+.1f} %"
        md.append(f"| {r['case']} | {r['threads']} | {r['n']} | {r['steps']} | {r['sim_s']:.2f} | "
                  f"{r['wall_s']:.1f} | {r['compile_s']:.1f} | {r['psteps'] / 1e6:.2f} M | "
                  f"{r['wall_per_sim_s']:.2f} | {100 * r['density_error']:.2f} % | {be} |")
    with open(os.path.join(a.out, "throughput.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
