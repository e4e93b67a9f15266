"""How well the wave-energy reward (``reward="wave_energy"``, ``solver.modal.SurfaceWaveEnergy``)
reads the tank's wave energy, in three checks (docs/results.md, "The wave energy reward"):

    python benchmarks/wave_energy.py [--threads 1] [--d-over-dx 10 20]

* **parked**: SPH, the wall parked, seeds 1000-1002 of StrokeLimitedAbsorb-v2 and
  WaveAbsorb-v3: the estimate over 0.5-3 s, its scatter about a quadratic trend (the
  numerical damping) and its first value, beside the potential energy's swing;
* **exact**: the linear backend, random commands up to half the wall's speed (seed 3, reset
  seed 4, 60 steps) with 32, 64 and 128 model modes: the largest gap between the estimate
  and the model's exact energy, over E_0 (beyond 32 modes the bins alias the short ones);
* **spectrum**: SPH, WaveAbsorb-v3 at d/10, seed 1000 (mode 3), the wall parked: the bins'
  cosine transform at every solver step over 4 s, split at 3 Hz (FFT of the record): each
  mode's amplitude rms below and above 3 Hz, the strongest frequency above 3 Hz against the
  acoustic mode of that shape, c0 sqrt((pi / 2d)^2 + k_n^2) / 2 pi, and the kinetic energy the
  part above 3 Hz adds, over E_0;
* **moving wall**: SPH, the piston at full speed (two steps of action 1): the bins' rates from
  the particles (fold lines drifting with the wall, and held still as before session 32)
  against the heights' one-sided difference over 2 ms.
"""
import argparse
import math
import time

import numpy as np


def parked(env_id, dx_over_d, threads):
    import gymnasium as gym
    env = gym.make(env_id, reward="wave_energy", dx=0.3 / dx_over_d, threads=threads)
    e = env.unwrapped
    out = []
    for seed in (1000, 1001, 1002):
        env.reset(seed=seed)
        E, P = [], []
        for _ in range(60):
            _, r, _, _, info = env.step(np.zeros(1, np.float32))
            E.append(-r)
            P.append(e._surface_energy(remove_mean=True) / e.e0)
        E, P = np.array(E[10:]), np.array(P[10:])
        t = np.arange(len(E))
        sc = float(np.std(E - np.polyval(np.polyfit(t, E, 2), t)))
        out.append((seed, e._disturbance_info["mode"], sc, E[0], E[-1], float(np.ptp(P))))
    return out


def exact(env_id, modes):
    import gymnasium as gym
    env = gym.make(env_id, backend="linear", linear_modes=modes)
    e = env.unwrapped
    rng = np.random.default_rng(3)
    env.reset(seed=4)
    worst = worst_pe = top = 0.0
    for _ in range(60):
        _, r, _, _, _ = env.step(rng.uniform(-0.5, 0.5, 1).astype(np.float32))
        ex = e.tank.wave_energy() * e.scene.width
        top = max(top, ex / e.e0)
        worst = max(worst, abs(-r * e.e0 - ex) / e.e0)
        worst_pe = max(worst_pe, abs(e._surface_energy(remove_mean=True) - ex) / e.e0)
    return worst, worst_pe, top


def spectrum(threads, seconds=4.0):
    import gymnasium as gym
    env = gym.make("sph_gym/WaveAbsorb-v3", threads=threads)
    e = env.unwrapped
    env.reset(seed=1000)
    we = e._wave_energy
    sim = e.sim
    ts, A = [], []
    sim.command_wall(0.0, e.dt)
    t_end = sim.time + seconds
    while sim.time < t_end:
        sim.step()
        ts.append(sim.time)
        A.append(we.dct @ e.heights())
    ts, A = np.array(ts) - ts[0], np.array(A)
    h = float(np.median(np.diff(ts)))
    tu = np.arange(0.0, ts[-1], h)
    rows = []
    for n in range(1, 7):
        a = np.interp(tu, ts, A[:, n - 1])
        a = a - a.mean()
        f = np.fft.rfftfreq(len(a), h)
        F = np.fft.rfft(a)
        high = np.fft.irfft(np.where(f >= 3.0, F, 0), len(a))
        low = a - high
        P = np.abs(np.fft.rfft(a * np.hanning(len(a))))
        m = f >= 3.0
        f_peak = float(f[m][np.argmax(P[m])])
        f_ac = sim.c0 * math.sqrt((math.pi / (2 * e.depth)) ** 2 + we.k[n - 1] ** 2) / (2 * math.pi)
        ke_high = we.scale * float(np.mean((np.gradient(high, h) / we.omega[n - 1]) ** 2)) / e.e0
        rows.append((n, low.std(), high.std(), f_peak, f_ac, ke_high))
    return e._disturbance_info["mode"], rows


def moving_wall(threads):
    import gymnasium as gym
    from solver import diagnostics as dg
    env = gym.make("sph_gym/WaveAbsorb-v3", threads=threads)
    e = env.unwrapped
    env.reset(seed=1003)
    for _ in range(2):
        env.step(np.ones(1, np.float32))
    sim, d = e.sim, 0.002
    U = e.wall()[1]
    snap = sim.snapshot()
    h0 = e.heights()
    new = sim.surface_rates(e.x_edges, eps=d)
    keep = dg._wall_cuts       # the fold lines held still: their rates set to 0
    dg._wall_cuts = lambda s, z=None: (keep(s, z)[0], (np.zeros_like(z), np.zeros_like(z)))
    try:
        held = sim.surface_rates(e.x_edges, eps=d)
    finally:
        dg._wall_cuts = keep
    sim.command_wall(U / e._lever, 1e-6)
    sim.advance(d)
    h1 = e.heights()
    sim.advance(d)
    h2 = e.heights()
    sim.restore(snap)
    fd = (4 * h1 - h2 - 3 * h0) / (2 * d)
    return U, fd, new, held


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--d-over-dx", type=int, nargs="+", default=[10, 20])
    a = p.parse_args()
    import sph_gym  # noqa: F401
    t0 = time.perf_counter()
    print("## Parked wall (SPH): E/E_0 over 0.5-3 s\n")
    print("| env | d/dx | seed | mode | scatter about a quadratic trend | E/E_0 at 0.5 s | at 3 s | potential energy's swing |")
    print("|---|---|---|---|---|---|---|---|")
    for env_id in ("sph_gym/StrokeLimitedAbsorb-v2", "sph_gym/WaveAbsorb-v3"):
        for q in a.d_over_dx:
            for seed, mode, sc, e0, e1, swing in parked(env_id, q, a.threads):
                print(f"| {env_id.split('/')[1]} | {q} | {seed} | {mode} | {sc:.3f} | {e0:.3f} | {e1:.3f} | {swing:.2f} |")
    print("\n## Against the linear model's exact energy (random commands, 60 steps)\n")
    print("| env | model modes | max abs(estimate - exact) / E_0 | potential energy's max gap / E_0 | max exact E/E_0 |")
    print("|---|---|---|---|---|")
    for env_id in ("sph_gym/StrokeLimitedAbsorb-v2", "sph_gym/WaveAbsorb-v3"):
        for m in (32, 64, 128):
            w, wp, top = exact(env_id, m)
            print(f"| {env_id.split('/')[1]} | {m} | {w:.4f} | {wp:.3f} | {top:.2f} |")
    mode, rows = spectrum(a.threads)
    print(f"\n## The parked tank's modes above 3 Hz (SPH, WaveAbsorb-v3 d/10, seed 1000: mode {mode}, 4 s at every step)\n")
    print("| mode | amplitude rms below 3 Hz (m) | above 3 Hz (m) | strongest above 3 Hz (Hz) | acoustic mode of that shape (Hz) | kinetic energy of the part above 3 Hz / E_0 |")
    print("|---|---|---|---|---|---|")
    for n, lo, hi, fp, fa, ke in rows:
        print(f"| {n} | {lo:.2e} | {hi:.2e} | {fp:.2f} | {fa:.1f} | {ke:.1e} |")
    U, fd, new, held = moving_wall(a.threads)
    print(f"\n## The bins' rates at a moving piston (U = {U:.3f} m/s, WaveAbsorb-v3 d/10)\n")
    print("| bin | heights' difference (m/s) | particles' rate, fold lines drifting | fold lines held |")
    print("|---|---|---|---|")
    for j in range(4):
        print(f"| {j} | {fd[j]:+.4f} | {new[j]:+.4f} | {held[j]:+.4f} |")
    print(f"\nmax abs error over all bins / max rate: drifting {np.max(np.abs(new - fd)) / np.max(np.abs(fd)):.3f}, "
          f"held {np.max(np.abs(held - fd)) / np.max(np.abs(fd)):.3f}")
    print(f"\n({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
