"""How much of WaveMachine-v0's steady-state reward is the surface's noise, against the target
height: issue 12's "small targets (0.4 dx) are mostly surface noise under a 1/H*^2 weight".

    python benchmarks/wave_machine_noise.py [--d-over-dx 10] [--heights 0.04 0.08 0.12]
        [--periods 0.9 1.15 1.4] [--out benchmarks/results]

For each target (H* as a fraction of the depth, T* in s) two episodes on the env's own reward:
the paddle at rest (``zero``: the probe then reads the settled tank's noise alone) and the
tuned Biesel sine (``tuned_biesel``, the strongest baseline). Over the steady-state steps
(``info["steady_state"]``) it prints each one's mean reward, the fitted height H and the
residual rms e, and the *noise term*, (H_0^2 + 8 e_0^2) / H*^2 from the still run's H_0 and
e_0: about what the surface's noise alone costs a perfect wave per step (an estimate, not a
bound: the noise's part at the target period would add to H, the rest to e). Its share of the tuned sine's
steady-state reward says how much of the score at that target is noise. Writes
wave_machine_noise.md.
"""
import argparse
import os
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def steady_terms(env, policy, seed, height, period):
    """(mean steady reward, mean H, rms e) of one episode with the target fixed."""
    e = env.unwrapped
    obs, info = env.reset(seed=seed, options={"height": height, "period": period})
    policy.reset(obs, info)
    rs, hs, es = [], [], []
    done = False
    while not done:
        obs, r, term, trunc, info = env.step(policy(obs, info))
        done = term or trunc
        if info["steady_state"]:
            H, res = e.measured_wave()
            rs.append(r)
            hs.append(H)
            es.append(res)
    if not rs:
        raise RuntimeError(f"no steady-state step for H* {height} m, T* {period} s: lengthen "
                           f"the episode")
    return float(np.mean(rs)), float(np.mean(hs)), float(np.sqrt(np.mean(np.square(es))))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--d-over-dx", type=int, default=10)
    p.add_argument("--heights", type=float, nargs="+", default=[0.04, 0.08, 0.12],
                   help="target heights, fractions of the depth (the env's range is 0.04-0.12)")
    p.add_argument("--periods", type=float, nargs="+", default=[0.9, 1.15, 1.4])
    p.add_argument("--seed", type=int, default=1000)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    args = p.parse_args(argv)
    if args.d_over_dx < 5:
        raise SystemExit("--d-over-dx must be >= 5")
    import gymnasium as gym

    import sph_gym  # noqa: F401
    from agents.baselines import make_baseline
    depth = 0.3
    env = gym.make("sph_gym/WaveMachine-v0", dx=depth / args.d_over_dx, threads=args.threads)
    lines = [f"WaveMachine-v0 at d/{args.d_over_dx}, seed {args.seed}: steady-state means",
             "",
             "| H*/d | H* (mm) | T* (s) | still: H_0, e_0 (mm) | noise term | tuned sine: reward; H (mm); e (mm) | noise share of its reward |",
             "|---|---|---|---|---|---|---|"]
    t0 = time.perf_counter()
    for hf in args.heights:
        for T in args.periods:
            Hs = hf * depth
            _, h0, e0 = steady_terms(env, make_baseline("zero", env), args.seed, Hs, T)
            rt, ht, et = steady_terms(env, make_baseline("tuned_biesel", env), args.seed, Hs, T)
            noise = (h0 * h0 + 8 * e0 * e0) / (Hs * Hs)
            lines.append(f"| {hf:.2f} | {1e3 * Hs:.1f} | {T:.2f} | {1e3 * h0:.2f}, {1e3 * e0:.2f} | "
                         f"{noise:.4f} | {rt:.4f}; {1e3 * ht:.2f}; {1e3 * et:.2f} | "
                         f"{noise / max(-rt, 1e-12):.0%} |")
            print(lines[-1], flush=True)
    lines.append("")
    lines.append(f"({time.perf_counter() - t0:.0f} s; the noise term is what a perfect paddle "
                 f"would still lose per step to the still tank's noise)")
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "wave_machine_noise.md" if args.d_over_dx == 10
                        else f"wave_machine_noise_d{args.d_over_dx}.md")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines[:4]))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
