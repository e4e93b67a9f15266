"""The normalised score of the means with its paired bootstrap interval
(``benchmarks/stroke_limited.py``'s ``pooled_s``), against values computed by hand."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "benchmarks"))
from stroke_limited import pooled_s  # noqa: E402


def test_pooled_score_is_the_score_of_the_means():
    rng = np.random.default_rng(3)
    rt = -20 + rng.normal(0, 2, 30)             # the baseline's returns
    rb = rt + rng.uniform(0.01, 4.0, 30)        # bounds, some within 0.01 of the baseline
    r = rt + 0.4 * (rb - rt) + rng.normal(0, 0.2, 30)
    v, lo, hi = pooled_s(r, rt, rb)
    assert v == (r.mean() - rt.mean()) / (rb.mean() - rt.mean())
    assert lo < v < hi and hi - lo < 0.3
    per_seed = (r - rt) / (rb - rt)
    assert per_seed.std() > 3 * (hi - lo)        # what the pooled score is for
    # a policy equal to the baseline scores 0 exactly, one equal to the bound 1
    assert pooled_s(rt, rt, rb) == (0.0, 0.0, 0.0)
    assert pooled_s(rb, rt, rb) == (1.0, 1.0, 1.0)


def test_summary_joins_the_halves_of_a_run(tmp_path, capsys):
    """``summary --join`` reads parts of one run as one table, sorted by seed, writes it with
    ``--write``, and refuses a seed in two parts or parts with other columns."""
    import csv

    import pytest
    from stroke_limited import main
    head = ["seed", "bound", "tuned_absorber", "agent"]
    parts = {"b.csv": [[1002, -20, -24, -21], [1003, -19, -23, -20.5]],
             "a.csv": [[1000, -21, -25, -22], [1001, -22, -26, -23]]}
    for name, rows in parts.items():
        with open(tmp_path / name, "w", newline="") as f:
            csv.writer(f).writerows([head] + rows)
    out = tmp_path / "joined.csv"
    main(["summary", "--join", str(tmp_path / "b.csv"), str(tmp_path / "a.csv"), "--write", str(out)])
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert [int(r["seed"]) for r in rows] == [1000, 1001, 1002, 1003]
    # the agent is 3, 3, 3 and 2.5 above the absorber, the bound 4 above it on every seed:
    # +2.875, s of the means 2.875 / 4
    text = capsys.readouterr().out
    assert "| agent | -21.625 | +2.875" in text and "| 4 of 4 | 0.719 [" in text
    with pytest.raises(SystemExit, match="seed 1000 is in more than one"):
        main(["summary", "--join", str(tmp_path / "a.csv"), str(tmp_path / "a.csv")])
    with open(tmp_path / "c.csv", "w", newline="") as f:
        csv.writer(f).writerows([["seed", "bound", "tuned_absorber"], [1004, -20, -24]])
    with pytest.raises(SystemExit, match="has columns"):
        main(["summary", "--join", str(tmp_path / "a.csv"), str(tmp_path / "c.csv")])
