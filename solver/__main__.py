"""``python -m solver run SCENE [--dim 2|3] [--dx DX] [--duration S] [--out DIR]``

Runs a scene and prints one summary line: particles, steps, simulated s, wall s (compile time
separate), particle-steps/s, max density error (a particle leaving the tank stops the run with
an error instead: no particle is ever lost silently). ``--out DIR`` writes probe CSVs,
a picture and a video of the run, and VTK files (with a .pvd collection) that ParaView opens.
"""
import argparse
import json
import math
import os
import sys
import time


def _parser():
    from solver.scenes import SCENES
    p = argparse.ArgumentParser(prog="python -m solver", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a scene")
    r.add_argument("scene", choices=sorted(SCENES))
    r.add_argument("--dim", type=int, default=2, choices=(2, 3))
    r.add_argument("--dx", type=float, default=None, help="particle spacing (m); default: the scene's")
    r.add_argument("--duration", type=float, default=None,
                   help="simulated seconds (default: 6 s for the paper's scenes, 1 s for a dam break in 2-D)")
    r.add_argument("--out", default=None, help="output folder (CSV, PNG, MP4, VTK)")
    r.add_argument("--threads", type=int, default=None, help="Numba threads (default: all cores)")
    r.add_argument("--fps", type=float, default=25.0, help="frames per second of the outputs")
    r.add_argument("--no-video", action="store_true", help="skip the MP4 (faster)")
    r.add_argument("--no-vtk", action="store_true", help="skip the VTK files")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="scene builder argument, e.g. --set period=1.2 --set paddle=flap")
    return p


def _value(text):
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def main(argv=None):
    args = _parser().parse_args(argv)
    from solver import Simulation, SimulationError, scenes
    from solver.diagnostics import front_position
    kw = {"dim": args.dim}
    if args.dx is not None:
        kw["dx"] = args.dx
    for item in args.set:
        if "=" not in item:
            raise SystemExit(f"--set expects KEY=VALUE, got {item!r}")
        k, v = item.split("=", 1)
        kw[k] = _value(v)
    try:
        scene = scenes.SCENES[args.scene](**kw)
    except (TypeError, ValueError) as e:
        raise SystemExit(f"error: {e}")
    duration = args.duration
    if duration is None:
        duration = 1.0 if (args.scene == "dam_break" and args.dim == 2) else 6.0
    if not (math.isfinite(duration) and duration > 0):
        raise SystemExit(f"error: --duration must be > 0 s, got {duration}")
    if args.fps <= 0:
        raise SystemExit(f"error: --fps must be > 0, got {args.fps}")
    t0 = time.perf_counter()
    sim = Simulation(scene, threads=args.threads)
    sim.advance(min(sim.stable_dt(), duration * 1e-3))     # compile the step kernels
    compile_s = time.perf_counter() - t0
    n_steps0 = sim.n_steps
    frames, vtks, probes_t, probes = [], [], [], {f"x={p:g}m": [] for p in scene.probes}
    out = args.out
    if out:
        os.makedirs(out, exist_ok=True)
    from solver.render import render_simulation
    frame_dt = 1.0 / args.fps
    n_frames = max(1, int(round(duration / frame_dt)))
    try:
        from tqdm import tqdm
        bar = tqdm(total=n_frames, unit="frame", disable=not sys.stderr.isatty() or n_frames < 20,
                   desc=f"{scene.name} {scene.dim}-D")
    except ImportError:   # pragma: no cover
        bar = None
    t_run = time.perf_counter()
    try:
        for k in range(n_frames):
            sim.advance(duration / n_frames)
            probes_t.append(sim.time)
            for p in scene.probes:
                probes[f"x={p:g}m"].append(sim.probe(p) - (scene.depth or 0.0))
            if out:
                if not args.no_video or k == n_frames - 1:
                    frames.append(render_simulation(sim))
                if not args.no_vtk:
                    vtks.append((sim_vtk(sim, out, k), sim.time))
            if bar is not None:
                bar.update(1)
    except SimulationError as e:
        raise SystemExit(f"error: simulation diverged: {e}")
    finally:
        if bar is not None:
            bar.close()
    run_s = time.perf_counter() - t_run
    steps = sim.n_steps - n_steps0
    summary = (f"{scene.name} dim={scene.dim} particles={sim.n} steps={sim.n_steps} "
               f"simulated_s={sim.time:.3f} wall_s={run_s:.2f} compile_s={compile_s:.2f} "
               f"particle_steps_per_s={sim.n * steps / max(run_s, 1e-9):.3g} "
               f"max_density_error={sim.density_error():.4f} scheme={scene.scheme.name} "
               f"dt_limit={sim.dt_limit}")
    if scene.name == "dam_break":
        summary += f" front_x={front_position(sim):.4f}m"
    print(summary)
    if out:
        from solver.io import write_png, write_probe_csv, write_pvd, write_video
        if scene.probes:
            write_probe_csv(os.path.join(out, "probes.csv"), probes_t, probes)
        write_png(os.path.join(out, "final.png"), frames[-1])
        if not args.no_video:
            write_video(os.path.join(out, "run.mp4"), frames, fps=args.fps)
        if vtks:
            write_pvd(os.path.join(out, "particles.pvd"), vtks)
        print(f"wrote {out}/: " + ", ".join(sorted(os.listdir(out))[:6]) + (" ..." if len(os.listdir(out)) > 6 else ""))
    return 0


def sim_vtk(sim, out, k):
    from solver.io import write_vtk
    return write_vtk(os.path.join(out, f"particles_{k:05d}"), sim)


if __name__ == "__main__":
    sys.exit(main())
