"""The WCSPH passes timed one by one: WaveMachine-v0's tank (1,370 particles at d/10) after 40
env steps of the Biesel sine, each compiled pass called alone in blocks of ``--calls``, the
fastest of ``--blocks`` blocks kept (a shared machine is noisy), for the fast path and the
general passes on the same state (``WCSPHStep.fast_path``; docs/results.md "The fast path's pairs
within H ..." and "The 2-D fast path").
The passes are called with dt = 0, so the state does not move; the pair counts are printed
beside them. The fast path's continuity pass also leaves the pairs within H for its force pass
(``wcsph.Pairs``), and its kick-drift packs the neighbour rows both read (``Fluid.q``), so the
kick-drift row is the fast path's. The error paired with these figures: the two paths'
trajectories agree to round-off (tests/unit/test_forces.py), and WaveMachine-v0's wave height
at its probe is in ``benchmarks/env_speed.py``.

    python benchmarks/pass_timing.py [--preset fast] [--threads 1] [--blocks 15] [--calls 200]

Compile time is excluded (each pass is called once before timing).
"""
import argparse
import time


def best_us(f, args, blocks, calls):
    """The fastest block's mean time per call (us)."""
    f(*args)
    best = float("inf")
    for _ in range(blocks):
        t0 = time.perf_counter()
        for _ in range(calls):
            f(*args)
        best = min(best, (time.perf_counter() - t0) / calls * 1e6)
    return best


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--preset", default="fast", help="sph_gym.presets.PRESETS key (default fast)")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--blocks", type=int, default=15)
    p.add_argument("--calls", type=int, default=200)
    a = p.parse_args(argv)
    import numba
    import numpy as np
    from sph_gym.presets import PRESETS
    if a.preset not in PRESETS:
        raise SystemExit(f"--preset must be one of {sorted(PRESETS)}, got {a.preset!r}")
    for name in ("threads", "blocks", "calls"):
        if getattr(a, name) < 1:
            raise SystemExit(f"--{name} must be >= 1, got {getattr(a, name)}")
    numba.set_num_threads(a.threads)
    import gymnasium as gym
    import sph_gym  # noqa: F401  (registers the environments)
    from agents.baselines import BieselSine
    from solver.schemes import wcsph as W

    env = gym.make("sph_gym/WaveMachine-v0", preset=a.preset)
    obs, info = env.reset(seed=1)
    pol = BieselSine(env)
    pol.reset(obs, info)
    for _ in range(40):
        obs, _, _, _, info = env.step(pol(obs, info))
    s = env.unwrapped.sim
    st = s.scheme
    if not st.fast_path:
        raise SystemExit(f"preset {a.preset!r} does not take the fast path")
    fl, prm, nb, kern, walls, dim = st.fluid(), st.params, s.neighbours, s.kernel, s.walls, s.dim
    pairs = st._fast_pairs()
    on = st._dim_on
    W.pack_rows(fl, st.hyd, dim)    # the rows as the kick-drift leaves them for the continuity pass
    listed = int(nb.nnbr.sum())
    within = 0
    for i in range(s.n):
        js = nb.nbr[i, :nb.nnbr[i]]
        within += int((((fl.x[i] - fl.x[js]) ** 2).sum(axis=1) < kern.H ** 2).sum())
    b, c = a.blocks, a.calls
    rows = [
        ("continuity pass", best_us(W.continuity_pass_fast, (fl, nb, kern, walls, prm, pairs, on),
                                    b, c),
         best_us(W.continuity_pass, (fl, nb, kern, walls, prm, dim), b, c)),
        ("force pass",
         best_us(W.force_pass_fast, (fl, nb, kern, walls, prm, st._shift_on, st._pg_on, pairs, on), b, c),
         best_us(W.force_pass, (fl, nb, kern, walls, prm, dim), b, c)),
        ("the step after the kick-drift",
         best_us(W.continuity_step_fast, (fl, nb, kern, walls, prm, s.domain, 0.0, st._shift_on, st._pg_on,
                                          on, pairs, st.stats), b, c),
         best_us(W.continuity_step, (fl, nb, kern, walls, prm, s.domain, 0.0, dim, st.stats),
                 b, c)),
        ("kick-drift (the fast path's: packs the rows)",
         best_us(W.kick_drift, (fl, st._x_ref, walls.planes, prm, 0.0, dim, st.stats), b, c),
         float("nan")),
    ]
    print(f"Command: `python benchmarks/pass_timing.py --preset {a.preset} --threads {a.threads} "
          f"--blocks {b} --calls {c}`; {s.n} particles, {within} pairs within H of {listed} "
          f"listed; best block of {b} x {c} calls.\n")
    print("| pass | fast path (us) | general passes (us) | general / fast |")
    print("|---|---|---|---|")
    for name, fast, gen in rows:
        ratio = gen / fast if np.isfinite(gen) else float("nan")
        gen_s = f"{gen:.0f}" if np.isfinite(gen) else "-"
        rat_s = f"{ratio:.2f}" if np.isfinite(ratio) else "-"
        print(f"| {name} | {fast:.0f} | {gen_s} | {rat_s} |")


if __name__ == "__main__":
    main()
