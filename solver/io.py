"""Output: probe CSVs, VTK particle files for ParaView (pyevtk), pictures (matplotlib) and
videos (moviepy, what Gymnasium's RecordVideo uses). Heavy libraries are imported lazily."""
import csv
import os

import numpy as np


def write_probe_csv(path, t, series):
    """CSV with a time column and one column per probe; ``series`` maps name -> values."""
    names = list(series)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s"] + names)
        for k in range(len(t)):
            w.writerow([f"{t[k]:.6f}"] + [f"{series[n][k]:.6e}" for n in names])


def write_vtk(path_prefix, sim):
    """One .vtu file of the particles (velocity, density, pressure, speed) that ParaView opens.
    Returns the path written."""
    try:
        from pyevtk.hl import pointsToVTK
    except ImportError as e:  # pragma: no cover - dependency of the package
        raise ImportError("VTK output needs pyevtk: pip install pyevtk") from e
    st = sim.state
    x = np.ascontiguousarray(st.x[:, 0])
    if sim.dim == 2:
        y = np.zeros_like(x)
        z = np.ascontiguousarray(st.x[:, 1])
        vel = (np.ascontiguousarray(st.v[:, 0]), np.zeros_like(x), np.ascontiguousarray(st.v[:, 1]))
    else:
        y = np.ascontiguousarray(st.x[:, 1])
        z = np.ascontiguousarray(st.x[:, 2])
        vel = tuple(np.ascontiguousarray(st.v[:, d]) for d in range(3))
    data = {"velocity": vel, "rho": np.ascontiguousarray(st.rho), "p": np.ascontiguousarray(st.p),
            "speed": np.ascontiguousarray(np.sqrt((st.v ** 2).sum(axis=1)))}
    return pointsToVTK(path_prefix, x, y, z, data=data)


def write_pvd(path, files_and_times):
    """A ParaView collection (.pvd) so the .vtu series plays as an animation."""
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n')
        for fn, t in files_and_times:
            f.write(f'  <DataSet timestep="{t:.6f}" file="{os.path.basename(fn)}"/>\n')
        f.write("</Collection>\n</VTKFile>\n")


def write_video(path, frames, fps):
    """MP4 from RGB frames with moviepy (the encoder Gymnasium's RecordVideo uses)."""
    try:
        from moviepy import ImageSequenceClip
    except ImportError:
        try:
            from moviepy.editor import ImageSequenceClip   # moviepy < 2
        except ImportError as e:
            raise ImportError("video output needs moviepy: pip install moviepy") from e
    clip = ImageSequenceClip(list(frames), fps=fps)
    try:
        clip.write_videofile(path, logger=None, audio=False)
    except TypeError:  # moviepy < 2 has no logger keyword in some versions
        clip.write_videofile(path, audio=False)
    return path


def write_png(path, frame):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.imsave(path, frame)
    return path
