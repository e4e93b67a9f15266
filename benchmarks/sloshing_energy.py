"""Where a sloshing mode's energy goes: the mode's own energy against the fluid's mechanical
energy above an undisturbed twin, and the other surface modes (issue 11's sloshing target).

    python benchmarks/sloshing_energy.py [--cases 20:2 20:3 10:3] [--periods 12]
                                         [--name sloshing_energy] [--out benchmarks/results]

Each case ``D:n`` is the WaveAbsorb-v0 tank (1.2 m x 0.3 m) at dx = d / D and the fast preset,
settled 1 s, then run twice from the same snapshot for ``--periods`` periods of mode n: once
undisturbed (the twin: the settled lattice's own drift of energy) and once given mode n's
linear velocity field (a = 0.05 d, as ``validation.sloshing_damping``). From 64 surface bins it
projects the surface on cos(m pi x / L), m = 1..16, and reports, over the first and the last
two periods: mode n's energy rho g L <a_n^2> / 2 per metre of span, the largest other mode's,
and the fluid's mechanical energy (``Simulation.energy``) above the twin's, each over linear
theory's E_lin = rho g L a^2 / 4; and zeta from mode n's amplitude and from that total, so a
mode that loses amplitude to dissipation (both fall) is told apart from one whose energy moves
into motion the surface modes do not show (only the first falls). Prints one line per case
and writes <name>.md.
"""
import argparse
import math
import os
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
L, D = 1.2, 0.3


def run_case(d_over_dx, mode, periods, scheme):
    from solver import Simulation, scenes, theory
    g = 9.81
    sim = Simulation(scenes.hydrostatic_tank(dim=2, dx=D / d_over_dx, depth=D, length=L,
                                             scheme=scheme))
    sim.advance(1.0)
    e_still = sim.energy()["total"]
    snap = sim.snapshot()
    T = theory.standing_wave_period(L, D, mode, g)
    a = 0.05 * D
    edges = np.linspace(0.0, L, 65)
    xc = 0.5 * (edges[1:] + edges[:-1])
    C = np.cos(np.outer(np.arange(17), np.pi * xc / L))

    def record(disturb):
        sim.restore(snap)
        if disturb:
            x = sim.state.x
            u, w = theory.standing_mode_velocity(x[:, 0], x[:, -1], mode, a, L, D, g)
            v = np.zeros_like(x)
            v[:, 0], v[:, -1] = u, w
            sim.set_velocity(v)
        t0, amps, energy = sim.time, [], []
        while sim.time < t0 + periods * T - 1e-9:
            sim.advance(T / 24)
            amps.append(2.0 * (C @ (sim.surface_heights(edges) - D)) / len(xc))
            energy.append(sim.energy()["total"] - e_still)
        return np.array(amps), np.array(energy)

    A, E = record(True)
    At, Et = record(False)
    E_lin = 1000.0 * g * L * a * a / 4
    win = 48                                     # two periods of T / 24 samples
    out = {"d_over_dx": d_over_dx, "mode": mode, "twin_drift": float(Et[-1] / E_lin)}
    for tag, sl in (("first", slice(0, win)), ("last", slice(len(A) - win, None))):
        modal = 1000.0 * g * L * (np.mean(A[sl] ** 2, axis=0) - np.mean(At[sl] ** 2, axis=0)) / 2 / E_lin
        others = [m for m in range(1, 17) if m != mode]
        out[f"{tag}_mode"] = float(modal[mode])
        out[f"{tag}_other_max"] = float(max(modal[others]))
        out[f"{tag}_other_sum"] = float(sum(modal[others]))
        out[f"{tag}_total"] = float(np.mean(E[sl] - Et[sl]) / E_lin)
    # zeta from the mode's energy and from the total over the record's two-period windows
    t = np.arange(1, len(A) + 1) * T / 24
    k0 = range(0, len(A) - win + 1, win // 2)
    tw = np.array([t[k:k + win].mean() for k in k0])
    em = np.array([np.mean(A[k:k + win, mode] ** 2) for k in k0])
    et = np.array([np.mean(E[k:k + win] - Et[k:k + win]) for k in k0])
    w = 2 * math.pi / T
    out["zeta_mode"] = float(-np.polyfit(tw, np.log(em), 1)[0] / (2 * w))
    out["zeta_total"] = float(-np.polyfit(tw, np.log(et), 1)[0] / (2 * w))
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cases", nargs="+", default=["20:2", "20:3", "10:2", "10:3"],
                   help="D:n -- dx = d / D, mode n")
    p.add_argument("--periods", type=float, default=12.0)
    p.add_argument("--name", default="sloshing_energy")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    from sph_gym.presets import PRESETS
    scheme = PRESETS["fast"]["scheme"]
    rows, t_all = [], time.perf_counter()
    for case in a.cases:
        dd, n = case.split(":")
        r = run_case(int(dd), int(n), a.periods, scheme)
        rows.append(r)
        print(f"d/{r['d_over_dx']} mode {r['mode']}: zeta from the mode's energy {r['zeta_mode']:.4f}, "
              f"from the total {r['zeta_total']:+.4f}; first / last two periods over E_lin: mode "
              f"{r['first_mode']:.3f} / {r['last_mode']:.3f}, other surface modes (sum) "
              f"{r['first_other_sum']:+.3f} / {r['last_other_sum']:+.3f}, total "
              f"{r['first_total']:.3f} / {r['last_total']:.3f} (twin's own drift {r['twin_drift']:+.3f})",
              flush=True)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, f"{a.name}.md"), "w") as f:
        f.write(f"Command: `python benchmarks/sloshing_energy.py --cases {' '.join(a.cases)} --periods "
                f"{a.periods:g}` ({time.perf_counter() - t_all:.0f} s, fast preset {scheme}). Energies over "
                f"E_lin = rho g L a^2 / 4 (a = 0.05 d), the disturbed run less its undisturbed twin.\n\n")
        f.write("| d/dx | mode | zeta from the mode's energy | zeta from the total | mode n, first / last 2 periods "
                "| other surface modes 1-16 (sum), first / last | largest other | total mechanical, first / last | twin's drift |\n")
        f.write("|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['d_over_dx']} | {r['mode']} | {r['zeta_mode']:.4f} | {r['zeta_total']:+.4f} | "
                    f"{r['first_mode']:.3f} / {r['last_mode']:.3f} | {r['first_other_sum']:+.3f} / "
                    f"{r['last_other_sum']:+.3f} | {r['last_other_max']:+.3f} | {r['first_total']:.3f} / "
                    f"{r['last_total']:.3f} | {r['twin_drift']:+.3f} |\n")


if __name__ == "__main__":
    main()
