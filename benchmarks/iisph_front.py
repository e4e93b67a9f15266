"""The large-time-step scheme against WCSPH: speed and error of IISPH (solver.schemes.iisph)
and of the WCSPH settings each scene uses, case by case, on one thread.

    python benchmarks/iisph_front.py [--quick] [--out benchmarks/results]

Cases (each a figure against theory or experiment beside its cost in wall seconds per
simulated second, the compile excluded -- every case runs once to compile first):
* the 2-D flume at d/10 (T 1 s, kd 1.37, H 0.1 d): height lost per wavelength and H 3 d out
  against Biesel (``validation.wave_decay``), piston and flap; WCSPH at the fast preset,
  IISPH with the same dissipation (alpha 0.005 on 5 sqrt(g d)), with and without its
  splash reset;
* the 2-D dam break against Martin & Moyce at a/20 and a/40 (WCSPH at the scene's c0 =
  10 v_ref);
* the still tank at d/10 (max speed after a 2 s settle, bound 1 % of sqrt(g d));
* the paper's 3-D wave machine (10,000 particles, 6 s; ``--quick``: 1 s) and the 3-D
  channel dam break at a/10 against Martin & Moyce.
Writes iisph_front.{csv,md}. Prints one line per run.
"""
import argparse
import csv
import math
import os
import time
import warnings

HERE = os.path.dirname(os.path.abspath(__file__))
A = 0.05715                 # Martin & Moyce's column width (m)


def _schemes():
    from sph_gym.presets import PRESETS
    fast = dict(PRESETS["fast"]["scheme"])
    waves = {"name": "iisph", "alpha": fast["alpha"], "visc_speed_factor": fast["c0_factor"]}
    return fast, waves


def cases(quick):
    fast, waves = _schemes()
    out = []
    for paddle in ("piston", "flap"):
        out.append(("flume d/10 " + paddle, "WCSPH fast preset", "wave_decay",
                    {"paddle": paddle, "scheme": fast}))
        out.append(("flume d/10 " + paddle, "IISPH", "wave_decay",
                    {"paddle": paddle, "scheme": waves}))
        if not quick:       # without the splash reset (which breaks the dam break)
            out.append(("flume d/10 " + paddle, "IISPH, splash_deficit 1", "wave_decay",
                        {"paddle": paddle, "scheme": dict(waves, splash_deficit=1.0)}))
    for f in ((20,) if quick else (20, 40)):
        out.append((f"dam break a/{f}", "WCSPH (scene: c0 10 v_ref)", "dam_break", {"dx": A / f}))
        out.append((f"dam break a/{f}", "IISPH", "dam_break", {"dx": A / f, "scheme": {"name": "iisph"}}))
    out.append(("still tank d/10", "WCSPH fast preset", "still", {"scheme": fast}))
    out.append(("still tank d/10", "IISPH", "still", {"scheme": waves}))
    out.append(("3-D dam break a/10", "WCSPH (scene)", "dam_break_3d", {}))
    out.append(("3-D dam break a/10", "IISPH", "dam_break_3d", {"scheme": {"name": "iisph"}}))
    out.append(("3-D paper wave machine", "WCSPH (scene)", "wave_machine_3d", {"quick": quick}))
    out.append(("3-D paper wave machine", "IISPH", "wave_machine_3d",
                {"quick": quick, "scheme": {"name": "iisph"}}))
    return out


def run(kind, kw):
    """(error description, error value, wall s per simulated s, extra dict)."""
    import numpy as np

    from solver import Simulation, scenes, validation
    kw = dict(kw)
    if kind == "wave_decay":
        r = validation.wave_decay(period=1.0, depth=0.3, dx=0.03, **kw)
        return ("lost per wavelength", r["decay_per_wavelength"], r["wall_per_sim_s"],
                {"H at 3 d vs Biesel": r["first_vs_biesel"], "n": r["n"], "steps": r["steps"]})
    if kind == "dam_break":
        r = validation.dam_break(dim=2, **kw)
        return "front RMS vs Martin & Moyce", r["error"], r["wall_per_sim_s"], {"n": r["n"],
                                                                               "steps": r["steps"]}
    if kind == "dam_break_3d":
        r = validation.dam_break(dim=3, dx=A / 10, **kw)
        return "front RMS vs Martin & Moyce", r["error"], r["wall_per_sim_s"], {"n": r["n"],
                                                                               "steps": r["steps"]}
    if kind == "still":
        sim = Simulation(scenes.hydrostatic_tank(dim=2, dx=0.03, depth=0.3, length=0.6, **kw))
        sim.advance(2.0)
        t0, n0, vmax = time.perf_counter(), sim.n_steps, 0.0
        for _ in range(10):
            sim.advance(0.1)
            vmax = max(vmax, float(np.sqrt((sim.state.v ** 2).sum(axis=1)).max()))
        w = time.perf_counter() - t0
        return ("max speed / sqrt(g d)", vmax / math.sqrt(9.81 * 0.3), w / 1.0,
                {"n": sim.n, "steps": sim.n_steps - n0})
    if kind == "wave_machine_3d":
        dur = 1.0 if kw.pop("quick") else 6.0
        sim = Simulation(scenes.wave_machine(dim=3, **kw))
        t0, n0 = time.perf_counter(), sim.n_steps
        sim.advance(dur)
        w = time.perf_counter() - t0
        return ("max density error", sim.density_error(), w / dur,
                {"n": sim.n, "steps": sim.n_steps - n0, "wall s": w})
    raise ValueError(kind)


def warm_up():
    """Compile (or load from Numba's cache) both schemes' passes in 2-D and 3-D, so that no
    case's cost includes a compile."""
    from solver import Simulation, scenes
    fast, waves = _schemes()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for dim in (2, 3):
            for sch in (fast, waves):
                sim = Simulation(scenes.hydrostatic_tank(dim=dim, dx=0.05, depth=0.2, length=0.3,
                                                         width=0.2, scheme=sch))
                sim.step()
                sim.step()


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true", help="fewer cases, a 1 s 3-D run")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    import numba
    numba.set_num_threads(1)
    os.makedirs(a.out, exist_ok=True)
    t0 = time.perf_counter()
    warm_up()
    print(f"compile / cache load: {time.perf_counter() - t0:.1f} s", flush=True)
    rows = []
    t_all = time.perf_counter()
    for case, label, kind, kw in cases(a.quick):
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always", RuntimeWarning)
            try:
                what, err, cost, extra = run(kind, kw)
                status = "ok"
            except Exception as e:       # a divergence is a result here, recorded as such
                what, err, cost, extra, status = "", float("nan"), float("nan"), {}, repr(e)[:160]
        if any(issubclass(x.category, RuntimeWarning) for x in w):
            status += " (unconverged solves)"
        rows.append({"case": case, "scheme": label, "error measure": what, "error": err,
                     "wall s per simulated s": cost, "status": status,
                     **{k: v for k, v in extra.items()}})
        print(case, "|", label, "|", what, f"{err:.4g}", "|", f"{cost:.3f} wall s / sim s", "|",
              extra, status, flush=True)
    keys = ["case", "scheme", "error measure", "error", "H at 3 d vs Biesel",
            "wall s per simulated s", "n", "steps", "wall s", "status"]
    with open(os.path.join(a.out, "iisph_front.csv"), "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        wr.writeheader()
        wr.writerows(rows)
    md = [f"Command: `python benchmarks/iisph_front.py{' --quick' if a.quick else ''}` "
          f"({time.perf_counter() - t_all:.0f} s, one thread; compile excluded: each case's "
          f"scheme compiled in an earlier run)\n",
          "| case | scheme | error measure | error | H at 3 d vs Biesel | wall s per simulated s | particles | steps | status |",
          "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        hb = r.get("H at 3 d vs Biesel")
        md.append(f"| {r['case']} | {r['scheme']} | {r['error measure']} | {r['error']:.4g} | "
                  f"{'' if hb is None else f'{100 * hb:+.1f} %'} | {r['wall s per simulated s']:.3f} | "
                  f"{r.get('n', '')} | {r.get('steps', '')} | {r['status']} |")
    with open(os.path.join(a.out, "iisph_front.md"), "w") as f:
        f.write("\n".join(md) + "\n")


if __name__ == "__main__":
    main()
