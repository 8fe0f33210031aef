"""Cell-linked-list neighbour search on a uniform grid of square cells of side >= 2h.

Every step the fluid particles are counting-sorted by cell and their arrays permuted into that
order (a cell-sorted memory layout: a cell's particles are contiguous), so that neighbours of a
particle are found by scanning the 3 x 3 block of cells around it: O(N) build and search.
Wall particles keep their order; they get an index list sorted by cell instead.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

#: cell id given to inactive (escaped) particles; sorted after every real cell.
INACTIVE = -1


@dataclass(frozen=True)
class CellGrid:
    """Uniform grid covering [x_min, x_min + nx*size] x [z_min, z_min + nz*size]."""

    x_min: float
    z_min: float
    size: float
    nx: int
    nz: int

    @classmethod
    def covering(cls, x_min, x_max, z_min, z_max, support_radius, margin=None):
        """Grid of cells of side ``support_radius`` (2h) covering the box plus a margin of one cell."""
        margin = support_radius if margin is None else margin
        x0, z0 = x_min - margin, z_min - margin
        nx = max(1, int(math.ceil((x_max + margin - x0) / support_radius)))
        nz = max(1, int(math.ceil((z_max + margin - z0) / support_radius)))
        return cls(float(x0), float(z0), float(support_radius), nx, nz)

    @property
    def n_cells(self) -> int:
        return self.nx * self.nz

    @property
    def x_max(self) -> float:
        return self.x_min + self.nx * self.size

    @property
    def z_max(self) -> float:
        return self.z_min + self.nz * self.size


@njit(cache=True, parallel=True)
def cell_ids(x, z, active, x_min, z_min, size, nx, nz, out, open_top):
    """Cell id (row-major, z slow) of each particle; INACTIVE for inactive ones or outside the
    grid. With ``open_top`` a particle above the grid is put in the top row of cells instead:
    the neighbour search tests true distances, so it still meets exactly the particles within
    2h of it (none, for a splash in free flight, or the others of its jet)."""
    inv = 1.0 / size
    for i in prange(x.size):
        if not active[i]:
            out[i] = INACTIVE
            continue
        cx = int(math.floor((x[i] - x_min) * inv))
        cz = int(math.floor((z[i] - z_min) * inv))
        if open_top and cz >= nz:
            cz = nz - 1
        if cx < 0 or cz < 0 or cx >= nx or cz >= nz:
            out[i] = INACTIVE
        else:
            out[i] = cz * nx + cx


@njit(cache=True, parallel=True)
def counting_sort(cell, n_cells, order, cell_start, counts):
    """Stable counting sort by cell id, threads over contiguous chunks of the particles.

    Fills ``order`` (sorted position -> particle index; inactive particles last, in index
    order) and ``cell_start`` (size n_cells + 1: particles of cell c are
    order[cell_start[c]:cell_start[c+1]]). ``counts``: scratch of shape (n_cells + 1, chunks),
    row n_cells for the inactive; chunk k's particles of a cell follow chunk k-1's, so the
    result does not depend on the number of chunks. A chunk's cells are mostly its own (the
    particles come in last step's cell order), so the threads rarely write the same cache
    line. Returns the number of active particles."""
    n = cell.size
    chunks = counts.shape[1]
    for k in prange(chunks):
        for c in range(n_cells + 1):
            counts[c, k] = 0
        for i in range(k * n // chunks, (k + 1) * n // chunks):
            c = cell[i]
            counts[c if c >= 0 else n_cells, k] += 1
    # each (cell, chunk) count becomes that chunk's first position in the cell
    position = 0
    for c in range(n_cells + 1):
        cell_start[c] = position
        for k in range(chunks):
            m = counts[c, k]
            counts[c, k] = position
            position += m
    n_active = cell_start[n_cells]
    for k in prange(chunks):
        for i in range(k * n // chunks, (k + 1) * n // chunks):
            c = cell[i]
            slot = c if c >= 0 else n_cells
            order[counts[slot, k]] = i
            counts[slot, k] += 1
    return n_active


@njit(cache=True, parallel=True)
def permute_rows(order, rows, scratch):
    """Each row of ``rows`` (k x n) permuted in place, row[:] = row[order], through a scratch
    array of the same shape: one call for all per-particle arrays stored as rows of one array,
    threads over rows."""
    n = order.size
    for k in prange(rows.shape[0]):
        for i in range(n):
            scratch[k, i] = rows[k, order[i]]
        for i in range(n):
            rows[k, i] = scratch[k, i]


@njit(cache=True, inline="always")
def row_span(cell_start, row, cx, nx):
    """Sorted-index range [start, end) of the (up to) three cells cx-1..cx+1 of one cell row.

    Cells of a row are consecutive ids, so their particles are one contiguous range of the
    cell-sorted arrays; ``row`` is the id of the row's first cell (jz * nx).
    """
    return cell_start[row + max(cx - 1, 0)], cell_start[row + min(cx + 1, nx - 1) + 1]


def brute_force_pairs(x, z, radius):
    """All ordered pairs (a, b), a != b, closer than ``radius`` (reference for tests)."""
    dxm = x[:, None] - x[None, :]
    dzm = z[:, None] - z[None, :]
    close = dxm**2 + dzm**2 < radius**2
    np.fill_diagonal(close, False)
    a, b = np.nonzero(close)
    return set(zip(a.tolist(), b.tolist()))
