"""ReflectAbsorb-v0 (issue 12's reflected-wave task): tune its baseline, and its table.

    python benchmarks/reflect_absorb.py tune [--seeds 0-9] [--gains ...] [--taus ...]
    python benchmarks/reflect_absorb.py tune-schedule [--knots 1.0 1.2 1.4] [--seeds 0-5]
    python benchmarks/reflect_absorb.py table [--episodes 30] [--seed 1000] [--d-over-dx 10]
        [--policies tuned_absorber awas linear_absorber zero] [--model run/model.zip ...]
        [--out benchmarks/results/reflect_absorb]
    python benchmarks/reflect_absorb.py summary CSV... [--baseline tuned_absorber]
    python benchmarks/reflect_absorb.py resonance [--period 1.2] [--height 0.018]

``tune``: in SPH at d/10 (the env has no linear backend: the modal model has no far paddle),
on seeds apart from the evaluation's, the absorber U = -g_f sqrt(g/d) eta_wall - X / tau over
a grid of g_f and tau (``agents.baselines.TunedAbsorber``'s family; tau 0 = no re-centring)
and ``Awas`` with its gain tuned to the episode's period times a factor (``--awas-factors``,
drift over 10 periods or ``--taus``); prints the mean return per cell and the best.
``tune-schedule``: the same absorber (tau 0) with the incident period fixed at each knot (the
height still drawn; the task's 3.24 m tank), a gain grid per knot: the knots of ``ScheduledAbsorber``'s schedule.
``table``: per policy and resolution, each seed's return and the steady reference
(``sph_gym.bound.reflection_reference``: the least steady reflected energy within the wall's
limits in linear theory, times the counted steps), written to reflect_absorb_d<N>.csv;
``summary`` prints each policy's paired gain over the baseline (95 % t interval), the seeds
above it, and s = (R - R_base) / (R_ref - R_base) of the means with a paired bootstrap
interval (``stroke_limited.pooled_s``).
``resonance``: behind a still wall, the incident amplitude and Kr at mid-tank over 20 s with
the far paddle generating with and without active absorption (the same 3.24 m tank, a fixed
period and height): without it the tank between the walls resonates.
"""
import argparse
import csv
import json
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))
from stroke_limited import ci, pooled_s, seeds_arg  # noqa: E402

ENV_ID = "sph_gym/ReflectAbsorb-v0"


def make(d_over_dx=10, threads=1, **kw):
    import gymnasium as gym

    import sph_gym  # noqa: F401
    return gym.make(ENV_ID, dx=0.3 / d_over_dx, threads=threads, **kw)


def tune(args):
    from agents.baselines import Awas, rollout
    env = make(10, args.threads)
    sq = math.sqrt(9.81 / 0.3)
    cells = [(f"g_f {g:g}, tau {tau:g}", dict(gain=g * sq, drift_time=tau), None)
             for g in args.gains for tau in args.taus]
    cells += [(f"awas x{f:g}, tau {'10 T' if tau is None else f'{tau:g}'}", dict(drift_time=tau), f)
              for f in args.awas_factors for tau in [None] + args.taus]
    t0 = time.perf_counter()
    rows = []
    for name, kw, factor in cells:
        R = []
        for s in args.seeds:
            pol = Awas(env, **kw)
            if factor is not None:          # the period-tuned gain times a factor
                base_reset = pol.reset

                def reset(obs=None, info=None, pol=pol, base_reset=base_reset, factor=factor):
                    base_reset(obs, info)
                    pol.gain *= factor
                pol.reset = reset
            R.append(rollout(env, pol, seed=s)[0])
        m, h = ci(R)
        rows.append((m, name, h))
        print(f"{name:>26}: {m:8.3f} +- {h:.3f}   ({time.perf_counter() - t0:.0f} s)", flush=True)
    best = max(rows)
    print(f"best: {best[1]} ({best[0]:.3f}) over seeds {args.seeds[0]}-{args.seeds[-1]}, SPH d/10")


def tune_schedule(args):
    from agents.baselines import Awas, rollout
    sq = math.sqrt(9.81 / 0.3)
    t0 = time.perf_counter()
    best = []
    for T in args.knots:
        # the task's own tank (3.24 m: what its longest period sets), one period
        env = make(10, args.threads, incident_period=T, length=3.24)
        rows = []
        for g in args.gains:
            R = [rollout(env, Awas(env, gain=g * sq, drift_time=0.0), seed=s)[0] for s in args.seeds]
            m, h = ci(R)
            rows.append((m, g))
            print(f"T {T:g} s, g_f {g:g}: {m:8.3f} +- {h:.3f}   ({time.perf_counter() - t0:.0f} s)",
                  flush=True)
        m, g = max(rows)
        best.append((T, g))
        print(f"  best at T {T:g} s: g_f {g:g} ({m:.3f})")
    print(f"gain_schedule: {best} (seeds {args.seeds[0]}-{args.seeds[-1]}, SPH d/10)")


def table(args):
    from agents.baselines import make_baseline, rollout
    from sph_gym.bound import reflection_reference
    os.makedirs(args.out, exist_ok=True)
    seeds = list(range(args.seed, args.seed + args.episodes))
    for dd in args.d_over_dx:
        env = make(dd, args.threads)
        pols = {name: (make_baseline(name, env), env) for name in args.policies}
        for mp in args.model:
            from agents.evaluate import load_agent, wrap_for
            agent, cfg, _ = load_agent(mp)
            if cfg["env"] != ENV_ID:
                raise SystemExit(f"{mp} was trained on {cfg['env']}, not {ENV_ID}")
            pols[os.path.basename(os.path.dirname(os.path.abspath(mp)))] = (agent, wrap_for(cfg, make(dd, args.threads)))
        path = os.path.join(args.out, f"reflect_absorb_d{dd}.csv")
        new = not os.path.exists(path)
        t0 = time.perf_counter()
        with open(path, "a", newline="") as f:
            w = csv.writer(f)
            if new:
                w.writerow(["d_over_dx", "seed", "policy", "return", "reference", "period",
                            "height", "kr_last"])
            for s in seeds:
                env.reset(seed=s)
                ref = reflection_reference(env)
                for name, (pol, penv) in pols.items():
                    R, _, info = rollout(penv, pol, seed=s)
                    w.writerow([dd, s, name, f"{R:.6f}", f"{ref.value:.6f}",
                                f"{info['incident_period']:.6f}", f"{info['incident_height']:.6f}",
                                f"{info['reflection_coefficient']:.6f}"])
                    f.flush()
                print(f"d/{dd} seed {s} done ({time.perf_counter() - t0:.0f} s)", flush=True)
        print(f"wrote {path}")
    summary(argparse.Namespace(csv=[os.path.join(args.out, f"reflect_absorb_d{dd}.csv")
                                    for dd in args.d_over_dx], baseline=args.baseline))


def summary(args):
    for path in args.csv:
        with open(path) as f:
            rows = list(csv.DictReader(f))
        by = {}
        ref = {}
        for r in rows:
            by.setdefault(r["policy"], {})[int(r["seed"])] = float(r["return"])
            ref[int(r["seed"])] = float(r["reference"])
        if args.baseline not in by:
            raise SystemExit(f"{path} has no {args.baseline!r} rows (policies: {sorted(by)})")
        base = by[args.baseline]
        print(f"\n{path} (baseline {args.baseline})")
        print(f"{'policy':>28} {'seeds':>5} {'mean R':>9} {'gain %':>14} {'above':>6} {'s [95 %]':>24}")
        seeds = sorted(base)
        rr = np.array([ref[s] for s in seeds])
        print(f"{'steady reference':>28} {len(seeds):5d} {rr.mean():9.3f}")
        for name, d in by.items():
            ss = [s for s in seeds if s in d]
            r = np.array([d[s] for s in ss])
            rb = np.array([base[s] for s in ss])
            g, h = ci(100 * (r - rb) / np.abs(rb))
            above = int(np.sum(r > rb))
            sv = pooled_s(r, rb, np.array([ref[s] for s in ss])) if name != args.baseline else None
            st = "" if sv is None else f"{sv[0]:.3f} [{sv[1]:.3f}, {sv[2]:.3f}]"
            print(f"{name:>28} {len(ss):5d} {r.mean():9.3f} {g:+7.1f} +- {h:4.1f} {above:3d}/{len(ss):<2d} {st:>24}")


def resonance(args):
    from agents.baselines import Zero, rollout
    import gymnasium as gym

    import sph_gym  # noqa: F401
    for absorb in (False, True):
        # ReflectAbsorb-v0's tank and reward on WaveAbsorb-v1 (ReflectAbsorb fixes the far
        # paddle's absorption)
        env = gym.make("sph_gym/WaveAbsorb-v1", disturbance="paddle", reward="reflected",
                       reflection_window="two_periods", incident_absorption=absorb,
                       incident_period=args.period, incident_height=args.height, length=3.24,
                       max_stroke=0.005, episode_seconds=20.0, dx=0.03, threads=args.threads)
        infos = []
        rollout(env, Zero(), seed=0, record=lambda e, o, i: infos.append(i))
        print(f"far paddle {'with' if absorb else 'without'} active absorption "
              f"(T {args.period} s, H {args.height} m, nominal a_i {0.5 * args.height:.4f} m):")
        for t in (9.0, 12.0, 15.0, 18.0, 20.0):
            i = min(infos, key=lambda i: abs(i["sim_time"] - t))
            print(f"  t {i['sim_time']:5.2f} s: incident amplitude {i['incident_amplitude']:.4f} m, "
                  f"Kr {i['reflection_coefficient']:.3f}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("tune")
    t.add_argument("--seeds", type=seeds_arg, default=list(range(10)))
    t.add_argument("--gains", type=float, nargs="+", default=[0.4, 0.55, 0.7, 0.85, 1.0, 1.2])
    t.add_argument("--taus", type=float, nargs="+", default=[0.0, 1.0, 2.0, 4.0])
    t.add_argument("--awas-factors", type=float, nargs="*", default=[0.7, 0.85, 1.0])
    t.add_argument("--threads", type=int, default=1)
    ts = sub.add_parser("tune-schedule")
    ts.add_argument("--knots", type=float, nargs="+", default=[1.0, 1.2, 1.4])
    ts.add_argument("--gains", type=float, nargs="+", default=[0.4, 0.5, 0.6, 0.8, 1.0])
    ts.add_argument("--seeds", type=seeds_arg, default=list(range(6)))
    ts.add_argument("--threads", type=int, default=1)
    b = sub.add_parser("table")
    b.add_argument("--episodes", type=int, default=30)
    b.add_argument("--seed", type=int, default=1000)
    b.add_argument("--d-over-dx", type=int, nargs="+", default=[10])
    b.add_argument("--policies", nargs="*", default=["tuned_absorber", "awas", "linear_absorber", "zero"])
    b.add_argument("--model", nargs="*", default=[])
    b.add_argument("--baseline", default="tuned_absorber")
    b.add_argument("--threads", type=int, default=1)
    b.add_argument("--out", default=os.path.join(HERE, "results", "reflect_absorb"))
    sm = sub.add_parser("summary")
    sm.add_argument("csv", nargs="+")
    sm.add_argument("--baseline", default="tuned_absorber")
    r = sub.add_parser("resonance")
    r.add_argument("--period", type=float, default=1.2)
    r.add_argument("--height", type=float, default=0.018)
    r.add_argument("--threads", type=int, default=1)
    args = p.parse_args()
    {"tune": tune, "tune-schedule": tune_schedule, "table": table, "summary": summary,
     "resonance": resonance}[args.cmd](args)


if __name__ == "__main__":
    main()
