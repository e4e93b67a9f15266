"""Neighbour search on a cell grid over the scene's bounded domain.

Cells are cubes (squares) of side >= H/2 (H the kernel support), so all neighbours of a
particle lie within REACH = 2 cells of its own: a 5 x 5 (x 5) block of cells covers (2.5 H)^dim
instead of the (3 H)^dim of H-sized cells, ~30 % (2-D) and ~40 % (3-D) fewer candidates. Every step the particles are counting-sorted by cell and the
state arrays are *physically reordered* (``order``), so the neighbour loop reads contiguous
memory. The 2-D grid is stored as a 3-D grid with one cell across (ny = 1), so one code path
serves both dimensions. Positions outside the domain are clamped to the border cells, which
keeps the search correct (only slower) for a particle flung out of the usual domain.

The grid builds *half* Verlet lists of radius H + skin -- particle i lists only the j > i
within reach, and the pair loops add each pair's terms to both particles -- rebuilt (with
the reorder) only when some particle has moved more than skin/2 since the last build. Cells
are ordered with x slowest, so the index range of a slab of ``SLAB_COLUMNS`` cell columns
across x is contiguous, and a pair (i, j > i) lies in i's slab or the next one: the pair
loops run the even slabs in parallel, then the odd ones, with no two threads writing the
same particle and the same summation order for any thread count (``slab_starts``).

The source paper's spatial hash (its eq. 22) serves unbounded domains; our tanks are bounded,
where a dense grid is faster and needs no hash collisions handling.
"""
from collections import namedtuple

import numpy as np
from numba import njit, prange

# what the pair passes get: half Verlet lists (nbr[i, :nnbr[i]] are the j > i near i) and the
# slabs' first particle indices (``slab_starts``)
Neighbours = namedtuple("Neighbours", "nbr nnbr slab")

REACH = 2       # neighbour cells on each side
CELL_FRACTION = 0.5   # cell side over the list radius H + skin (at least)
SLAB_COLUMNS = REACH  # cell columns per slab: a pair reaches at most into the next slab


@njit(cache=True, inline="always")
def cell_coords(xi, lo, inv_cell, ncell, dim):
    # clamp in floating point first: int() of a NaN or huge value is undefined
    fx = min(max((xi[0] - lo[0]) * inv_cell[0], 0.0), ncell[0] - 0.5)
    fz = min(max((xi[dim - 1] - lo[dim - 1]) * inv_cell[2], 0.0), ncell[2] - 0.5)
    ix = int(fx) if fx == fx else 0
    iz = int(fz) if fz == fz else 0
    iy = 0
    if dim == 3:
        fy = min(max((xi[1] - lo[1]) * inv_cell[1], 0.0), ncell[1] - 0.5)
        iy = int(fy) if fy == fy else 0
    ix = min(max(ix, 0), ncell[0] - 1)
    iy = min(max(iy, 0), ncell[1] - 1)
    iz = min(max(iz, 0), ncell[2] - 1)
    return ix, iy, iz


@njit(cache=True)
def sort_by_cell(x, lo, inv_cell, ncell, dim, cell_of, cell_start, order):
    """Counting sort of particles by linear cell id. Fills ``cell_start`` (ncells + 1 offsets)
    and ``order`` (new position k holds old particle order[k])."""
    n = x.shape[0]
    nc = ncell[0] * ncell[1] * ncell[2]
    cell_start[:] = 0
    for i in range(n):
        ix, iy, iz = cell_coords(x[i], lo, inv_cell, ncell, dim)
        c = iz + ncell[2] * (iy + ncell[1] * ix)      # x slowest: slabs are contiguous
        cell_of[i] = c
        cell_start[c + 1] += 1
    for c in range(nc):
        cell_start[c + 1] += cell_start[c]
    # stable scatter, with a copy of the cell offsets as running cursors
    cursor = cell_start[:-1].copy()
    for i in range(n):
        c = cell_of[i]
        order[cursor[c]] = i
        cursor[c] += 1


@njit(cache=True)
def permute_rows(a, order, buf):
    """a[:] = a[order] for a 2-D array, through buffer ``buf`` of the same shape."""
    nd = a.shape[1]
    for k in range(order.shape[0]):
        for d in range(nd):
            buf[k, d] = a[order[k], d]
    a[:, :] = buf


@njit(cache=True)
def permute(a, order, buf):
    """a[:] = a[order] for a 1-D array, through buffer ``buf``."""
    for k in range(order.shape[0]):
        buf[k] = a[order[k]]
    a[:] = buf


def grid_shape(lo, hi, r_list, dim):
    """Cells per axis ``(nx, ny, nz)`` and inverse cell sizes for a domain [lo, hi] and Verlet
    list radius r_list (H + skin).

    Cell sides are ``extent / n >= CELL_FRACTION * r_list``, so REACH cells hold every
    particle within r_list; in 2-D ``ny = 1``."""
    ext = np.asarray(hi, float) - np.asarray(lo, float)
    n = np.maximum(1, np.floor(ext / (CELL_FRACTION * r_list)).astype(np.int64))
    inv = n / ext
    if dim == 2:
        return np.array([n[0], 1, n[1]], dtype=np.int64), np.array([inv[0], 1.0, inv[1]])
    return n.astype(np.int64), inv.astype(np.float64)


@njit(cache=True)
def slab_starts(cell_start, ncell, slab):
    """slab[k] = first particle index of slab k (cell columns [k, k+1) x SLAB_COLUMNS along x);
    slab[-1] = N. Call after ``sort_by_cell``."""
    col = ncell[1] * ncell[2]
    ns = slab.shape[0] - 1
    for k in range(ns + 1):
        slab[k] = cell_start[min(k * SLAB_COLUMNS, ncell[0]) * col]


def n_slabs(ncell):
    return (int(ncell[0]) + SLAB_COLUMNS - 1) // SLAB_COLUMNS


@njit(cache=True, inline="always")
def colour_slabs(slab, colour):
    """How many slabs have colour 0 (even) or 1 (odd). A pair pass runs::

        for colour in range(2):
            for k in prange(colour_slabs(slab, colour)):
                lo, hi = slab_range(slab, colour, k)
                for i in range(lo, hi): ...   # add i's pairs (j > i) to i and j

    Slabs of one colour are two slabs apart, and a pair reaches at most into the next slab,
    so no two threads write the same particle; the order of the sums is the same for any
    thread count."""
    return (slab.shape[0] - colour) // 2


@njit(cache=True, inline="always")
def slab_range(slab, colour, k):
    """Particle index range [lo, hi) of the k-th slab of ``colour``."""
    sl = colour + 2 * k
    return slab[sl], slab[sl + 1]


@njit(cache=True, parallel=True)
def build_verlet(x, cell_start, lo, inv_cell, ncell, dim, r_list, nbr, nnbr):
    """Half Verlet lists: for each particle i, the particles j > i within ``r_list``
    (= H + skin), from the cell grid. Returns the largest count; when it exceeds
    ``nbr.shape[1]`` the lists are incomplete and the caller must enlarge ``nbr`` and rebuild."""
    n = x.shape[0]
    cap = nbr.shape[1]
    r2max = r_list * r_list
    dy_lo = -REACH if dim == 3 else 0
    dy_hi = REACH if dim == 3 else 0
    for i in prange(n):
        cnt = 0
        cx, cy, cz = cell_coords(x[i], lo, inv_cell, ncell, dim)
        for ddx in range(0, REACH + 1):          # j > i lies in this column or later ones
            kx = cx + ddx
            if kx >= ncell[0]:
                continue
            for ddy in range(dy_lo, dy_hi + 1):
                ky = cy + ddy
                if ky < 0 or ky >= ncell[1]:
                    continue
                row = ncell[2] * (ky + ncell[1] * kx)
                c_lo = max(cz - REACH, 0)
                c_hi = min(cz + REACH, ncell[2] - 1)
                for j in range(max(cell_start[row + c_lo], i + 1), cell_start[row + c_hi + 1]):
                    rr = 0.0
                    for d in range(dim):
                        t = x[i, d] - x[j, d]
                        rr += t * t
                    if rr < r2max:
                        if cnt < cap:
                            nbr[i, cnt] = j
                        cnt += 1
        nnbr[i] = cnt
    return nnbr.max()
