"""The fast preset's time step: accuracy and cost at Courant numbers 0.4 (the preset before
session 19), 0.6 and 0.8 (the preset since; issue 11's speed target; the acoustic step dt = cfl h / (c0 + v_max) is ~83 % of
an env step's cost).

For each cfl, at the fast preset otherwise (d/10, c0 = 5 sqrt(g d), alpha 0.005, delta 0.05):

* regular waves down the long flume (``validation.wave_decay``, piston and flap, T = 1 s):
  height lost per wavelength and the first probe's height against Biesel;
* sloshing modes 1-3 in the WaveAbsorb-v0 tank (12 periods): damping ratio and period;
* a still tank (the WaveAbsorb-v0 tank at rest, 20 s): the particles' rms speed at the end;
* the linear absorber's WaveAbsorb-v0 return (``--seeds``, default 1000-1004);
* env steps per second of WaveMachine-v0 and WaveAbsorb-v0 (one thread, 200 steps after 20,
  best of ``--repeats`` fresh processes).

    python benchmarks/time_step.py [--cfl 0.4 0.6 0.8] [--seeds 1000-1004] [--repeats 3]
                                   [--out benchmarks/results]

Writes time_step.md. About 10 minutes on one core for the three values (machine otherwise
idle for the speed rows).
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

SPEED = r"""
import json, sys, time, numba
numba.set_num_threads(1)
import gymnasium as gym
import sph_gym
from sph_gym import presets
presets.PRESETS["fast"]["scheme"]["cfl"] = float(sys.argv[1])
env = gym.make(sys.argv[2])
env.reset(seed=0)
a = env.action_space.sample() * 0
for _ in range(20):
    env.step(a)
t0 = time.perf_counter()
for k in range(200):
    _, _, term, trunc, _ = env.step(env.action_space.sample() * 0.5)
    if term or trunc:
        env.reset(seed=k)
print(json.dumps({"sps": 200 / (time.perf_counter() - t0)}))
"""

RETURN = r"""
import json, sys, numba
numba.set_num_threads(1)
import gymnasium as gym
import sph_gym
from sph_gym import presets
from agents.baselines import make_baseline, rollout
presets.PRESETS["fast"]["scheme"]["cfl"] = float(sys.argv[1])
out = []
for seed in json.loads(sys.argv[2]):
    env = gym.make("sph_gym/WaveAbsorb-v0")
    out.append(rollout(env, make_baseline("linear_absorber", env), seed=seed)[0])
print(json.dumps(out))
"""


def _fast(cfl):
    from sph_gym.presets import PRESETS
    return dict(PRESETS["fast"]["scheme"], cfl=cfl)


def physics(cfl):
    import numpy as np

    from solver import Simulation, scenes, validation
    out = {}
    for paddle in ("piston", "flap"):
        r = validation.wave_decay(paddle=paddle, dx=0.03, scheme=_fast(cfl))
        out[paddle] = (r["decay_per_wavelength"], r["first_vs_biesel"])
    out["sloshing"] = []
    for m in (1, 2, 3):
        r = validation.sloshing_damping(mode=m, dx=0.03, scheme=_fast(cfl), n_periods=12)
        out["sloshing"].append((r["zeta"], r["period"] / r["period_reference"] - 1))
    sim = Simulation(scenes.hydrostatic_tank(dim=2, dx=0.03, depth=0.3, length=1.2,
                                             scheme=_fast(cfl)))
    sim.advance(20.0)
    out["still_rms"] = float(np.sqrt((sim.state.v ** 2).sum(axis=1).mean()))
    return out


def _run(code, *args):
    r = subprocess.run([sys.executable, "-c", code, *map(str, args)], capture_output=True,
                       text=True, cwd=ROOT, env=dict(os.environ, NUMBA_NUM_THREADS="1"))
    if r.returncode != 0:
        raise RuntimeError(r.stderr[-2000:])
    return json.loads(r.stdout.strip().splitlines()[-1])


def _seeds(text):
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cfl", type=float, nargs="+", default=[0.4, 0.6, 0.8])
    p.add_argument("--seeds", default="1000-1004")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    import numba
    numba.set_num_threads(1)
    t_all = time.perf_counter()
    seeds = _seeds(a.seeds)
    cols = {}
    for cfl in a.cfl:
        ph = physics(cfl)
        ret = _run(RETURN, cfl, json.dumps(seeds))
        ph["return"] = sum(ret) / len(ret)
        for env_id in ("sph_gym/WaveMachine-v0", "sph_gym/WaveAbsorb-v0"):
            ph[env_id] = max(_run(SPEED, cfl, env_id)["sps"] for _ in range(a.repeats))
        cols[cfl] = ph
        print(cfl, json.dumps(ph), flush=True)
    rows = [("piston flume: lost per wavelength; first probe vs Biesel",
             lambda o: f"{100 * o['piston'][0]:.2f} %; {100 * o['piston'][1]:+.2f} %"),
            ("flap flume: the same",
             lambda o: f"{100 * o['flap'][0]:.2f} %; {100 * o['flap'][1]:+.2f} %")]
    for m in range(3):
        rows.append((f"sloshing mode {m + 1}: zeta; period error",
                     lambda o, m=m: f"{o['sloshing'][m][0]:.4f}; {100 * o['sloshing'][m][1]:+.2f} %"))
    rows += [("still tank, rms speed after 20 s (mm/s)", lambda o: f"{1e3 * o['still_rms']:.1f}"),
             (f"WaveAbsorb-v0 linear absorber return (seeds {a.seeds})",
              lambda o: f"{o['return']:.2f}"),
             ("WaveMachine-v0 env steps/s (1 thread)",
              lambda o: f"{o['sph_gym/WaveMachine-v0']:.0f}"),
             ("WaveAbsorb-v0 env steps/s (1 thread)",
              lambda o: f"{o['sph_gym/WaveAbsorb-v0']:.0f}")]
    lines = ["| figure | " + " | ".join(f"cfl {c:g}" for c in a.cfl) + " |",
             "|---|" + "---|" * len(a.cfl)]
    lines += [f"| {name} | " + " | ".join(f(cols[c]) for c in a.cfl) + " |" for name, f in rows]
    lines += ["", f"({time.perf_counter() - t_all:.0f} s; `python benchmarks/time_step.py`)"]
    print("\n".join(lines))
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "time_step.md"), "w") as f:
        f.write("# The fast preset's time step\n\n" + "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
