"""Why the linear absorber's WaveAbsorb-v0 return at the fast preset's d/10 is below d/30's
(~20 % at c0 = 5 sqrt(g d), 12 % at the preset's c0 = 7 since session 20): the gap split into a
measurement floor and the fluid's parts, one controlled run each. The variants change one
setting of the *current* fast preset.

* **The still-surface floor.** The reward charges -E_s / E_0 every step, and the settled SPH
  surface is not flat: its particle-scale ripple (rms ~0.7 mm at d/10, 0.25 mm at d/20) has a
  potential energy no policy removes. Measured by the same env with no disturbance
  (``options={"amplitude": 1e-7}``) and the wall at rest: S = sum over the episode of E_s, so
  each seed's floor is S / E_0(seed) (E_0 as the env computes it for that seed).
* **The fluid.** The same baselines at d/10 with one scheme setting changed at a time (sound
  speed, the renormalised diffusion, the walls' pressure gradient, no artificial viscosity,
  a wider kernel), against the fast preset's scheme at ``--reference`` (default d/30).

    python benchmarks/absorber_gap.py [--episodes 10] [--seed 1000] [--reference 30]
                                      [--env sph_gym/WaveAbsorb-v0] [--variants NAME ...]
                                      [--out benchmarks/results]

Writes absorber_gap.md (a table: each variant's return, its floor, the return less the floor,
each against the reference's). Episodes are deterministic for a seed. About 12 minutes on one
core (the d/30 reference: ~7).
"""
import argparse
import json
import os
import shlex
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
ENV = "sph_gym/WaveAbsorb-v0"
BASELINES = ("linear_absorber", "zero")
# name: (d/dx, scheme settings over the fast preset's)
VARIANTS = {
    "fast preset": (10, {}),
    "c0 = 5 sqrt(g d)": (10, {"c0_factor": 5.0}),
    "c0 = 7 sqrt(g d)": (10, {"c0_factor": 7.0}),
    "c0 = 10 sqrt(g d)": (10, {"c0_factor": 10.0}),
    "renormalised diffusion": (10, {"diffusion_correction": "renormalised"}),
    "c0 = 7, renormalised diffusion": (10, {"c0_factor": 7.0,
                                            "diffusion_correction": "renormalised"}),
    "c0 = 10, renormalised diffusion": (10, {"c0_factor": 10.0,
                                             "diffusion_correction": "renormalised"}),
    "renormalised diffusion, delta 0.1": (10, {"diffusion_correction": "renormalised",
                                               "delta": 0.1}),
    "renormalised diffusion, delta 0.2": (10, {"diffusion_correction": "renormalised",
                                               "delta": 0.2}),
    "walls' renormalised pressure gradient": (10, {"wall_pressure_gradient": "renormalised"}),
    "alpha = 0": (10, {"alpha": 0.0}),
    "support 3.5 dx": (10, {"support": 3.5}),
    "d/20": (20, {}),
}


def floors(env, seeds):
    """Each seed's still-surface floor: the undisturbed tank's summed surface energy over the
    episode, over that seed's E_0."""
    env.reset(seed=seeds[0], options={"amplitude": 1e-7})
    s_still, done = 0.0, False
    while not done:
        _, _, term, trunc, info = env.step(np.zeros(1, dtype=np.float32))
        s_still += info["surface_energy"]
        done = term or trunc
    e0 = np.array([env.reset(seed=s)[1]["initial_energy"] for s in seeds])
    return s_still / e0


def measure(d_over_dx, scheme, seeds, env_id=ENV):
    from agents.baselines import make_baseline, rollout
    from baseline_returns import make_env
    env = make_env(env_id, dx_over_depth=d_over_dx, scheme=scheme)
    out = {"floor": floors(env, seeds)}
    for base in BASELINES:
        pol = make_baseline(base, env.unwrapped)
        out[base] = np.array([rollout(env, pol, seed=s)[0] for s in seeds])
    env.close()
    return out


def main(argv=None):
    from baseline_returns import ci
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument("--seed", type=int, default=1000)
    p.add_argument("--reference", type=float, default=30.0, help="d/dx of the reference")
    p.add_argument("--env", default=ENV, help="a WaveAbsorb-type env id")
    p.add_argument("--variants", nargs="*", default=list(VARIANTS), choices=list(VARIANTS))
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    if a.episodes < 2:
        p.error("--episodes must be >= 2 (a confidence interval)")
    seeds = list(range(a.seed, a.seed + a.episodes))
    t_all = time.perf_counter()
    runs = {}
    for name in [f"reference d/{a.reference:g}"] + a.variants:
        t0 = time.perf_counter()
        dod, scheme = (a.reference, {}) if name.startswith("reference") else VARIANTS[name]
        runs[name] = measure(dod, scheme, seeds, a.env)
        r = runs[name]
        print(json.dumps({"variant": name, "floor": round(float(r["floor"].mean()), 3),
                          **{b: round(float(r[b].mean()), 3) for b in BASELINES},
                          "s": round(time.perf_counter() - t0)}), flush=True)
    ref = runs[f"reference d/{a.reference:g}"]
    lines = []
    for name, r in runs.items():
        cells = [f"{r['floor'].mean():.2f}"]
        for b in BASELINES:
            m, h = ci(r[b])
            net = r[b] + r["floor"]          # the return less the floor (the floor is negative)
            rel = 100 * (m - ref[b].mean()) / abs(ref[b].mean())
            rel_net = 100 * (net.mean() - (ref[b] + ref["floor"]).mean()) / abs(
                (ref[b] + ref["floor"]).mean())
            cells.append(f"{m:.2f} ± {h:.2f} ({rel:+.1f} %)")
            cells.append(f"{net.mean():.2f} ({rel_net:+.1f} %)")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    os.makedirs(a.out, exist_ok=True)
    cmd = "python benchmarks/absorber_gap.py " + shlex.join(argv if argv is not None else sys.argv[1:])
    with open(os.path.join(a.out, "absorber_gap.md"), "a") as f:
        f.write(f"\nCommand: `{cmd}` ({time.perf_counter() - t_all:.0f} s, one thread); "
                f"{a.env}, seeds {seeds[0]}-{seeds[-1]}, mean ± 95 % interval; (%) against the "
                f"reference; 'less floor': the return with each seed's still-surface floor "
                f"added back.\n\n| variant | floor | linear absorber | less floor | zero | "
                f"less floor |\n|---|---|---|---|---|---|\n" + "\n".join(lines) + "\n")
    print(f"wrote {a.out}/absorber_gap.md")


if __name__ == "__main__":
    main()
