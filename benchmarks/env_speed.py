"""Environment speed: env steps per second and simulated seconds per wall second for each
environment's default configuration, with WaveMachine-v0's wave-height error against Biesel
(the Biesel sine's measured height at the probe) beside it.

    python benchmarks/env_speed.py [--steps N] [--threads 1 2] [--repeats 3] [--preset fast]
                                   [--out benchmarks/results] [--envs ID ... --tag NAME]

``--envs``: other env ids (a WaveAbsorb-type one runs its mode-1 start, as WaveAbsorb-v0
does), written as ``env_speed_NAME.*`` (``--tag``, needed with ``--envs``).

Each configuration runs ``--repeats`` times in fresh processes and the fastest is kept (a
shared two-core machine is noisy; the table gives the slowest beside it).
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

CODE = """
import json, time, math
import numba
numba.set_num_threads({threads})
import gymnasium as gym, numpy as np
import sph_gym
from agents.baselines import BieselSine, LinearAbsorber, rollout
from solver import theory
out = {{}}
t0 = time.perf_counter()
env = gym.make({env_id!r}, preset={preset!r})
env.reset(seed=0)
env.step(np.zeros(1, np.float32))
out['make_s'] = time.perf_counter() - t0
u = env.unwrapped
pol = BieselSine(env) if 'Machine' in {env_id!r} else LinearAbsorber(env)
obs, info = env.reset(seed=1, options={options})
pol.reset(obs, info)
n, sub = 0, 0
t1 = time.perf_counter()
hs = []
while n < {steps}:
    obs, r, term, trunc, info = env.step(pol(obs, info))
    n += 1; sub += info['substeps']
    if 'wave_height' in info and info['sim_time'] > 6.0:
        hs.append(info['wave_height'])
    if term or trunc:
        obs, info = env.reset(seed=1 + n, options={options}); pol.reset(obs, info)
wall = time.perf_counter() - t1
out.update(steps=n, wall_s=wall, steps_per_s=n / wall, sim_s_per_wall_s=n * u.dt / wall,
           substeps_per_step=sub / n, particles=u.sim.n, dx=u.sim.scene.dx)
if hs:
    Hb = theory.biesel_ratio(u.paddle, u.target_period, u.depth) * pol.stroke
    out['wave_height'] = float(np.mean(hs)); out['biesel_height'] = Hb
    out['height_error'] = float(np.mean(hs)) / Hb - 1
print(json.dumps(out))
"""


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=400)
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--preset", default="fast", help="the environments' solver preset "
                   "(sph_gym.presets.PRESETS; default fast); not fast: writes env_speed_PRESET.*")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    p.add_argument("--envs", nargs="+", default=None, help="env ids instead of the default two")
    p.add_argument("--tag", default=None, help="with --envs: outputs env_speed_TAG.*")
    a = p.parse_args(argv)
    if (a.envs is None) != (a.tag is None):
        raise SystemExit("--envs and --tag go together (the default two write env_speed.*)")
    from sph_gym.presets import PRESETS
    if a.preset not in PRESETS:
        raise SystemExit(f"--preset must be one of {sorted(PRESETS)}, got {a.preset!r}")
    stem = "env_speed" if a.preset == "fast" else f"env_speed_{a.preset}"
    if a.tag:
        stem += f"_{a.tag}"
    cases = (("sph_gym/WaveMachine-v0", {"height": 0.025, "period": 1.0}),
             ("sph_gym/WaveAbsorb-v0", {"mode": 1, "amplitude": 0.015}))
    if a.envs:
        cases = tuple((i, dict(cases)[i] if i in dict(cases) else {"mode": 1, "amplitude": 0.015})
                      for i in a.envs)
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for env_id, options in cases:
        for th in a.threads:
            code = CODE.format(threads=th, env_id=env_id, steps=a.steps, options=repr(options),
                               preset=a.preset)
            runs = []
            for _ in range(a.repeats):
                r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                   env=dict(os.environ, PYTHONPATH=ROOT), timeout=3600)
                if r.returncode != 0:
                    raise SystemExit(r.stderr[-3000:])
                runs.append(json.loads(r.stdout.strip().splitlines()[-1]))
            best = max(runs, key=lambda q: q["steps_per_s"])
            row = {"env": env_id, "threads": th, **best,
                   "slowest_steps_per_s": min(q["steps_per_s"] for q in runs)}
            rows.append(row)
            print(json.dumps(row), flush=True)
    pre = "" if a.preset == "fast" else f" --preset {a.preset}"
    if a.envs:
        pre += " --envs " + " ".join(a.envs) + f" --tag {a.tag}"
    if a.threads != [1, 2]:
        pre += " --threads " + " ".join(str(t) for t in a.threads)
    md = [f"Command: `python benchmarks/env_speed.py --steps {a.steps} --repeats {a.repeats}{pre}` on "
          f"{os.cpu_count()} cores; best of {a.repeats} runs (slowest in brackets).\n",
          "| env | threads | particles | dx (m) | env steps/s | simulated s per wall s | solver sub-steps per step | wave height vs Biesel |",
          "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        he = f"{100 * r['height_error']:+.1f} % ({1000 * r['wave_height']:.1f} vs {1000 * r['biesel_height']:.1f} mm)" if "height_error" in r else "n/a"
        md.append(f"| {r['env']} | {r['threads']} | {r['particles']} | {r['dx']:.3f} | "
                  f"{r['steps_per_s']:.0f} ({r['slowest_steps_per_s']:.0f}) | {r['sim_s_per_wall_s']:.2f} | {r['substeps_per_step']:.1f} | {he} |")
    with open(os.path.join(a.out, f"{stem}.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    with open(os.path.join(a.out, f"{stem}.json"), "w") as f:
        json.dump(rows, f, indent=2)
    print("\n".join(md))


if __name__ == "__main__":
    main()
