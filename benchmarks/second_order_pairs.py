"""Second-order generation of many components (docs/results.md, "Second-order irregular
generation"; issue 14): the pairs' transfer (``theory.second_order_transfer``, Schaffer 1996)
measured in SPH.

    python benchmarks/second_order_pairs.py [--d-over-dx 10 20] [--paddles piston flap]
        [--irregular] [--name second_order_pairs] [--plots]

* **bichromatic** (``validation.second_order_bichromatic``, depth 0.3 m, a gauge array from
  3 d; ``--kinds``): at the sum frequency of 0.6 and 0.75 Hz, 15 mm each, over one beat
  length, and at the difference frequency of 0.8 and 1.2 Hz, 20 and 15 mm, over half its
  5.1 m beat: the free wave with first-order generation against the pair theory's (scaled
  by the components' measured amplitudes), the bound wave against its theory (scaled so
  too), and the fraction the second-order paddle motion removes (superharmonics for the
  sum, both for the difference), per paddle and resolution (the fast preset's scheme).
* **irregular** (``--irregular``): ``validation.irregular_generation``'s JONSWAP sea (Hs
  0.04 m, Tp 1 s, 100 Tp, gauge at 3 d; the "waves" preset, as issue 14's Hm0 row)
  generated to first order and to second order
  (superharmonics and subharmonics): Hm0, Tp and the energy per band against the linear
  target, and the energy below 0.5 fp (where the spurious free long waves and the bound
  set-down live) and in 2-6 fp (the sum frequencies' range) at the gauge.

One Numba thread unless NUMBA_NUM_THREADS says otherwise; the bichromatic runs take ~0.5 min
each at d/10 and ~1.5 min at d/20 (after the settled state is cached), the irregular pair ~6
min at d/20. ``--plots`` draws the sum-frequency amplitude along the array (the finest
resolution's piston) into docs/wavegen_second_order_pairs.png.
"""
import argparse
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from solver import validation  # noqa: E402
from sph_gym.presets import PRESETS  # noqa: E402

HERE = os.path.dirname(__file__)
DEPTH = 0.3


# the difference-frequency pair: 0.8 and 1.2 Hz (20 and 15 mm), half its 5.1 m beat
DIFFERENCE = dict(f1=0.8, f2=1.2, amplitude=0.02, amplitude2=0.015, kind="difference",
                  span_beats=0.5, n_groups=4)


def bichromatic(paddle, n, kind="sum"):
    sch, dx = PRESETS["fast"]["scheme"], DEPTH / n
    kw = DIFFERENCE if kind == "difference" else {}
    t0 = time.perf_counter()
    first = validation.second_order_bichromatic(paddle=paddle, second_order=False, dx=dx,
                                                scheme=sch, **kw)
    second = validation.second_order_bichromatic(paddle=paddle, second_order=True, dx=dx,
                                                 scheme=sch, **kw)
    return first, second, time.perf_counter() - t0


def bichromatic_table(rows):
    lines = ["| pair | paddle | d/dx | first-order free (mm) | theory, scaled (mm) | SPH / theory "
             "| phase SPH vs theory (deg) | bound SPH / theory (mm) | second order: free left "
             "(mm) | removed | wall s |", "|" + "---|" * 11]
    for (kind, paddle, n), (f, s, wall) in rows.items():
        scale = f["first"][0] * f["first"][1] / (f["amplitude"] * f["amplitude2"])
        pair = ("f1 + f2: 0.6 + 0.75 Hz, 15 + 15 mm" if kind == "sum"
                else "f2 - f1: 1.2 - 0.8 Hz, 15 and 20 mm")
        F = scale * f["free_theory_complex"]
        lines.append(f"| {pair} | {paddle} | {n} | {1e3 * f['free']:.3f} | {1e3 * abs(F):.3f} | "
                     f"{f['free'] / abs(F):.2f} | "
                     f"{math.degrees(np.angle(f['free_complex'] / F)):+.0f} | "
                     f"{1e3 * f['bound']:.2f} / {1e3 * f['bound_theory'] * scale:.2f} | "
                     f"{1e3 * s['free']:.3f} | **{100 * (1 - s['free'] / f['free']):.1f} %** | "
                     f"{wall:.0f} |")
    return lines


def irregular(n):
    """The JONSWAP sea to first and second order under the "waves" preset (issue 14's Hm0
    row's scheme)."""
    from solver.diagnostics import spectrum as welch
    sch, dx = PRESETS["waves"]["scheme"], DEPTH / n
    out = {}
    for order in (1, 2):
        t0 = time.perf_counter()
        r = validation.irregular_generation(dx=dx, scheme=sch, order=order)
        f, S = welch(r["t"], r["eta"])
        fp = 1.0 / r["tp_target"]
        df = f[1] - f[0]
        low = float(np.sum(S[(f > 0) & (f < 0.5 * fp)]) * df)
        high = float(np.sum(S[(f >= 2 * fp) & (f < 6 * fp)]) * df)
        out[order] = (r, low, high, time.perf_counter() - t0)
    return out


def irregular_table(res, n):
    lines = ["| d/dx | order | Hm0 error | Tp error | energy per band over the target's "
             "(0.5-0.7 / 0.7-1 / 1-1.3 / 1.3-1.6 / 1.6-2 / 2-3 fp) | energy below 0.5 fp "
             "(mm^2) | energy 2-6 fp (mm^2) | wall s |", "|" + "---|" * 8]
    for order, (r, low, high, wall) in res.items():
        lines.append(f"| {n} | {order} | {100 * r['hm0_error']:+.2f} % | "
                     f"{100 * r['tp_error']:+.2f} % | "
                     + " / ".join(f"{b:.3f}" for b in r["band_ratios"])
                     + f" | {1e6 * low:.3f} | {1e6 * high:.3f} | {wall:.0f} |")
    return lines


def plot(f, s, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.plot(f["x"], np.abs(f["A_sum"]) * 1e3, "o-", ms=3, label="first-order generation")
    ax.plot(s["x"], np.abs(s["A_sum"]) * 1e3, "^-", ms=3,
            label=f"second order, pairs ({100 * (1 - s['free'] / f['free']):.0f} % of the free "
                  "wave removed)")
    ax.axhline(f["bound_theory"] * 1e3, color="k", lw=1, ls=":", label="bound wave, theory")
    ax.set_xlabel("x from the paddle (m)")
    ax.set_ylabel("amplitude at f1 + f2 (mm)")
    ax.set_title("0.6 + 0.75 Hz, 15 mm each, piston: the free sum-frequency wave")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--d-over-dx", nargs="*", type=int, default=[10, 20])
    p.add_argument("--paddles", nargs="*", default=["piston", "flap"], choices=["piston", "flap"])
    p.add_argument("--kinds", nargs="*", default=["sum", "difference"],
                   choices=["sum", "difference"], help="which bichromatic pairs")
    p.add_argument("--irregular", action="store_true")
    p.add_argument("--name", default="second_order_pairs")
    p.add_argument("--plots", action="store_true")
    a = p.parse_args(argv)
    lines = [f"# {a.name}", "", "`python benchmarks/second_order_pairs.py --d-over-dx "
             + " ".join(map(str, a.d_over_dx)) + " --paddles " + " ".join(a.paddles)
             + " --kinds " + " ".join(a.kinds) + (" --irregular" if a.irregular else "")
             + (f" --name {a.name}" if a.name != "second_order_pairs" else "") + "`", ""]
    if a.kinds:
        lines += ["## Bichromatic: the free wave at the sum or difference frequency", ""]
    rows = {}
    for kind in a.kinds:
        for n in a.d_over_dx:
            for paddle in a.paddles:
                key = (kind, paddle, n)
                rows[key] = bichromatic(paddle, n, kind)
                print("\n".join(bichromatic_table({key: rows[key]})[2:]), flush=True)
    if a.kinds:
        lines += bichromatic_table(rows)
    if a.irregular:
        lines += ["", "## JONSWAP, first and second order", ""]
        for n in a.d_over_dx:
            t = irregular_table(irregular(n), n)
            print("\n".join(t[2:]), flush=True)
            lines += t if n == a.d_over_dx[0] else t[2:]
    out = os.path.join(HERE, "results", f"{a.name}.md")
    with open(out, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("wrote", out)
    if a.plots:
        key = ("sum", "piston", max(a.d_over_dx))
        if key in rows:
            plot(rows[key][0], rows[key][1], os.path.join(HERE, "..", "docs",
                                                          "wavegen_second_order_pairs.png"))


if __name__ == "__main__":
    main()
