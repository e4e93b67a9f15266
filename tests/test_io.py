"""Save/load round trip, determinism across thread counts, CLI outputs."""
import os
import subprocess
import sys

import numba
import numpy as np

from solver import Simulation, scenes


def test_save_load_exact(tmp_path):
    sc = scenes.wave_machine(dim=2, dx=0.03, length=1.5)
    a = Simulation(sc)
    a.advance(0.1)
    p = tmp_path / "state.npz"
    a.save(p)
    a.advance(0.1)
    b = Simulation.load(p)
    b.advance(0.1)
    assert a.time == b.time and a.n_steps == b.n_steps
    np.testing.assert_array_equal(a.state.x, b.state.x)
    np.testing.assert_array_equal(a.state.v, b.state.v)
    np.testing.assert_array_equal(a.state.rho, b.state.rho)


def test_deterministic_across_threads():
    n0 = numba.get_num_threads()
    out = []
    for nt in (1, min(2, numba.config.NUMBA_NUM_THREADS)):
        numba.set_num_threads(nt)
        sim = Simulation(scenes.dam_break(dim=2, dx=0.006))
        sim.advance(0.05)
        out.append(sim.state.x)
    numba.set_num_threads(n0)
    np.testing.assert_array_equal(out[0], out[1])


def test_cli_run_writes_outputs(tmp_path):
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "solver", "run", "wave_machine", "--dx", "0.03",
                        "--duration", "0.2", "--fps", "20", "--out", str(out),
                        "--set", "length=1.5"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    line = [l for l in r.stdout.splitlines() if "particles=" in l][0]
    for key in ("particles=", "steps=", "simulated_s=", "wall_s=", "compile_s=",
                "particle_steps_per_s=", "max_density_error="):
        assert key in line
    files = os.listdir(out)
    assert "probes.csv" in files and "final.png" in files and "run.mp4" in files
    assert "particles.pvd" in files and any(f.endswith(".vtu") for f in files)


def test_cli_bad_input():
    r = subprocess.run([sys.executable, "-m", "solver", "run", "wave_machine", "--dx", "-1"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode != 0 and "dx" in r.stderr
