"""Neighbour search against brute force: the half Verlet lists hold exactly the pairs within
the list radius, and every pair stays within its slab or the next (the colouring's claim)."""
import numpy as np
import pytest

from solver.neighbors import (build_verlet, grid_shape, n_slabs, permute_rows, slab_starts,
                              sort_by_cell)


@pytest.mark.parametrize("dim,n", [(2, 700), (3, 500)])
def test_half_lists_match_brute_force(dim, n):
    rng = np.random.default_rng(dim)
    lo, hi = np.zeros(dim), np.array([1.0, 0.4, 0.6][:dim])
    x = rng.uniform(lo, hi, (n, dim))
    x[:5] = hi + 0.3             # a few flung outside the grid: clamped to the border cells
    r = 0.09
    lo_g, hi_g = lo - r, hi + r
    ncell, inv = grid_shape(lo_g, hi_g, r, dim)
    cell_of = np.zeros(n, np.int64)
    start = np.zeros(int(np.prod(ncell)) + 1, np.int64)
    order = np.zeros(n, np.int64)
    sort_by_cell(x, lo_g, inv, ncell, dim, cell_of, start, order)
    permute_rows(x, order, np.zeros_like(x))
    slab = np.zeros(n_slabs(ncell) + 1, np.int64)
    slab_starts(start, ncell, slab)
    nbr = np.zeros((n, 64), np.int32)
    nnbr = np.zeros(n, np.int32)
    assert build_verlet(x, start, lo_g, inv, ncell, dim, r, nbr, nnbr) <= 64
    got = {(i, int(j)) for i in range(n) for j in nbr[i, :nnbr[i]]}
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    want = {(i, j) for i, j in zip(*np.nonzero(d < r)) if j > i}
    assert got == want and len(want) > n
    # each pair (i, j > i) lies in i's slab or the next: two threads of one colour, two
    # slabs apart, never write the same particle
    slab_of = np.searchsorted(slab, np.arange(n), side="right") - 1
    assert all(slab_of[j] - slab_of[i] in (0, 1) for i, j in got)


def test_overflow_is_reported():
    """A list too small for the densest particle returns the count it needed (the caller grows
    the list and rebuilds; Simulation does)."""
    x = np.random.default_rng(1).uniform(0, 0.1, (200, 2))
    ncell, inv = grid_shape(np.full(2, -0.1), np.full(2, 0.2), 0.1, 2)
    start = np.zeros(int(np.prod(ncell)) + 1, np.int64)
    order = np.zeros(200, np.int64)
    sort_by_cell(x, np.full(2, -0.1), inv, ncell, 2, np.zeros(200, np.int64), start, order)
    permute_rows(x, order, np.zeros_like(x))
    nbr = np.zeros((200, 4), np.int32)
    nnbr = np.zeros(200, np.int32)
    need = build_verlet(x, start, np.full(2, -0.1), inv, ncell, 2, 0.1, nbr, nnbr)
    assert need == nnbr.max() > 4
