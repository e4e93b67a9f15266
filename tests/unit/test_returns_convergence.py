"""``benchmarks/returns_convergence.py`` reads the three result-CSV layouts, joins the halves of
a run by seed and gives the paired difference from the finest resolution (checked by hand)."""
import csv
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "benchmarks"))
import returns_convergence as rc  # noqa: E402


def _write(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def test_three_layouts_halves_and_paired_difference(tmp_path):
    seeds = list(range(1000, 1006))
    rng = np.random.default_rng(0)
    r30 = -30 + rng.normal(0, 2, 6)
    r10 = r30 - 1.5 + rng.normal(0, 0.3, 6)
    r20 = r30 - 0.5
    # d/10: agents.evaluate's layout, in two halves
    for half in (seeds[:3], seeds[3:]):
        _write(tmp_path / f"ev_{half[0]}.csv", ["policy", "seed", "return"],
               [["other", s, 0.0] for s in half] + [["base", s, r10[s - 1000]] for s in half])
    # d/20: stroke_limited.py's wide layout; d/30: reflect_absorb.py's long one
    _write(tmp_path / "wide.csv", ["seed", "bound", "base"], [[s, 0.0, r20[s - 1000]] for s in seeds])
    _write(tmp_path / "long.csv", ["d_over_dx", "seed", "policy", "return", "reference"],
           [[30, s, "base", r30[s - 1000], -1.0] for s in seeds])
    got = rc.read_returns(str(tmp_path / "ev_*.csv"), "base")
    assert sorted(got) == seeds and got[1004] == pytest.approx(r10[4])
    line = rc.row_table("T", "base", [str(tmp_path / "ev_*.csv"), str(tmp_path / "wide.csv"),
                                      str(tmp_path / "long.csv")], seeds)
    d = r10 - r30
    from scipy import stats
    h = stats.t.ppf(0.975, 5) * d.std(ddof=1) / np.sqrt(6)
    assert f"{d.mean():+.2f} ± {h:.2f} ({100 * d.mean() / abs(r30.mean()):+.1f} %)" in line
    assert "-0.50 ± 0.00 (" in line                              # d/20 sits 0.5 below on every seed
    assert line.endswith(f"| {r30.mean():.2f} ± {stats.t.ppf(0.975, 5) * r30.std(ddof=1) / np.sqrt(6):.2f} |")


def test_missing_policy_and_seed_say_what_is_there(tmp_path):
    _write(tmp_path / "ev.csv", ["policy", "seed", "return"], [["a", 1000, -1.0], ["a", 1001, -2.0]])
    with pytest.raises(SystemExit, match=r"no policy 'b' \(it has \['a'\]\)"):
        rc.read_returns(str(tmp_path / "ev.csv"), "b")
    with pytest.raises(SystemExit, match=r"lacks seeds \[1002\]"):
        rc.row_table("T", "a", [str(tmp_path / "ev.csv"), "-", str(tmp_path / "ev.csv")], [1000, 1001, 1002])
    with pytest.raises(SystemExit, match="no file matches"):
        rc.read_returns(str(tmp_path / "none_*.csv"), "a")
