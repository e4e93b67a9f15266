"""Scripted sine-wall rollouts on an sph-gym environment.

    python -m agents.sine [--env ID] [--period T --stroke S | --biesel] [--episodes N] [--out DIR]

Writes, per episode, the probe time series (CSV), a plot of the measured against the target
elevation and of the measured wave height against Biesel theory (PNG), and a video (MP4), and
prints the episode return and the measured against the theoretical wave height.
Defaults: WaveMachine-v0, the Biesel sine for each episode's target, one episode, ``runs/sine``.
"""
import argparse
import math
import os
import sys
import time


def parse(argv=None):
    p = argparse.ArgumentParser(prog="python -m agents.sine", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--env", default="sph_gym/WaveMachine-v0")
    p.add_argument("--period", type=float, default=None, help="sine period (s)")
    p.add_argument("--stroke", type=float, default=None, help="stroke, peak to peak (m)")
    p.add_argument("--biesel", action="store_true",
                   help="derive stroke and period from the episode's target (the default)")
    p.add_argument("--episodes", type=int, default=1)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--height", type=float, default=None, help="target wave height H* (m), else drawn")
    p.add_argument("--target-period", type=float, default=None, help="target period T* (s), else drawn")
    p.add_argument("--seconds", type=float, default=10.0, help="episode length (simulated s)")
    p.add_argument("--out", default="runs/sine")
    p.add_argument("--no-video", action="store_true")
    a = p.parse_args(argv)
    if (a.period is None) != (a.stroke is None):
        p.error("--period and --stroke go together (or use --biesel)")
    if a.biesel and a.period is not None:
        p.error("--biesel derives period and stroke; do not give them too")
    if a.period is not None and not (a.period > 0 and a.stroke > 0):
        p.error("--period and --stroke must be > 0")
    if a.episodes < 1:
        p.error("--episodes must be >= 1")
    if not a.seconds > 0:
        p.error("--seconds must be > 0")
    return a


def main(argv=None):
    args = parse(argv)
    import gymnasium as gym
    import numpy as np

    import sph_gym  # noqa: F401
    from agents.baselines import BieselSine, SineWall
    from solver import theory
    from solver.io import write_probe_csv, write_video

    render = None if args.no_video else "rgb_array"
    env = gym.make(args.env, render_mode=render, episode_seconds=args.seconds)
    u = env.unwrapped
    os.makedirs(args.out, exist_ok=True)
    options = {}
    if args.height is not None:
        options["height"] = args.height
    if args.target_period is not None:
        options["period"] = args.target_period
    from agents.registry import baseline_names
    is_machine = "biesel_sine" in baseline_names(args.env)      # a task with a target wave
    for ep in range(args.episodes):
        if args.period is not None:
            policy = SineWall(env, args.stroke, args.period)
        elif is_machine:
            policy = BieselSine(env)
        else:
            raise SystemExit(f"{args.env} has no target wave: give --period and --stroke")
        t0 = time.perf_counter()
        obs, info = env.reset(seed=args.seed + ep, options=options or None)
        policy.reset(obs, info)
        ts, eta, wall, frames, ret = [info["sim_time"]], [], [info["wall_position"]], [], 0.0
        probe_x = u.probe_x if is_machine else 3 * u.depth
        eta.append(u.elevation(probe_x))
        if render:
            frames.append(env.render())
        done = False
        while not done:
            obs, r, term, trunc, info = env.step(policy(obs, info))
            ret += r
            ts.append(info["sim_time"])
            eta.append(u.elevation(probe_x))
            wall.append(info["wall_position"])
            if render:
                frames.append(env.render())
            done = term or trunc
        wall_s = time.perf_counter() - t0
        ts, eta = np.array(ts), np.array(eta)
        tag = f"ep{ep:02d}"
        series = {"eta_probe_m": eta, "wall_position_m": np.array(wall)}
        T = policy.period
        S = policy.stroke
        H_theory = theory.biesel_ratio(u.paddle, T, u.depth) * S
        k = theory.wavenumber(T, u.depth)
        H_target = getattr(u, "target_height", None)
        if is_machine:
            w = 2 * math.pi / u.target_period
            series["eta_target_m"] = 0.5 * H_target * np.cos(k * probe_x - w * ts)
        write_probe_csv(os.path.join(args.out, f"{tag}_probe.csv"), ts, series)
        # measured height: first harmonic over the last three periods that fit the episode
        from solver.diagnostics import wave_height
        t_meas = max(ts[-1] - 3 * T, ts[0])
        H_meas = wave_height(ts, eta, T, t_meas) if ts[-1] - t_meas >= T else float("nan")
        _plot(os.path.join(args.out, f"{tag}_elevation.png"), ts, eta, series.get("eta_target_m"),
              T, H_meas, H_theory, u, probe_x)
        if render:
            write_video(os.path.join(args.out, f"{tag}.mp4"), frames, fps=env.metadata["render_fps"])
        tgt = f" target H*={H_target:.4f} m T*={u.target_period:.3f} s" if is_machine else ""
        print(f"episode {ep}: return={ret:.2f} steps={len(ts) - 1} measured H={H_meas:.4f} m "
              f"Biesel H={H_theory:.4f} m (error {100 * (H_meas / H_theory - 1):+.1f} %) "
              f"stroke={S:.4f} m period={T:.3f} s{tgt} wall_s={wall_s:.1f}")
    print(f"wrote {args.out}/")
    env.close()
    return 0


def _plot(path, t, eta, eta_target, T, H_meas, H_theory, u, probe_x):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from solver.diagnostics import wave_height
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), constrained_layout=True)
    ax[0].plot(t, 1000 * eta, label=f"measured at x = {probe_x:.2f} m")
    if eta_target is not None:
        ax[0].plot(t, 1000 * eta_target, "--", label="target regular wave")
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("elevation (mm)")
    ax[0].legend(loc="upper left")
    ax[0].set_title(f"{u.spec.id if u.spec else type(u).__name__}: {u.paddle}, d = {u.depth} m, "
                    f"dx = {u.sim.scene.dx:.3g} m")
    # wave height in successive one-period windows against Biesel
    tw, Hw = [], []
    for t0 in np.arange(t[0], t[-1] - T, T / 2):
        tw.append(t0 + T)
        Hw.append(wave_height(t, eta, T, t0, t0 + T))
    ax[1].plot(tw, 1000 * np.array(Hw), "o-", label="measured H (one-period windows)")
    ax[1].axhline(1000 * H_theory, color="k", ls="--", label="Biesel (linear wavemaker theory)")
    ax[1].set_xlabel("t (s)")
    ax[1].set_ylabel("wave height (mm)")
    ax[1].legend(loc="lower right")
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
