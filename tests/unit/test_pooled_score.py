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
