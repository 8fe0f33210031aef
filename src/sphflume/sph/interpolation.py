"""Kernel interpolation of fluid fields at arbitrary points (probes, gauges).

Shepard-normalised SPH interpolation (e.g. Monaghan 2005, eq. 3.19 family):

    f(x) = sum_b V_b f_b W(x - x_b) / sum_b V_b W(x - x_b),   V_b = m_b / rho_b

The denominator (the kernel "volume fraction" at x) is returned too: it is 1 inside the fluid,
about 0.5 on a flat free surface or wall and 0 where no fluid is near; callers flag points whose
volume fraction is below a threshold instead of returning NaN.
"""
from __future__ import annotations

import math

from numba import njit, prange

from sphflume.sph.kernel import kernel_value
from sphflume.sph.neighbours import row_span


@njit(cache=True, inline="always")
def shepard_sums(xk, zk, x, z, rho, mass, field, cell_start, x_min, z_min, cell_size, nx, nz, h):
    """(sum_b V_b f_b W, sum_b V_b W) at the point (xk, zk), V_b = m_b / rho_b, over the cell
    list's 3 x 3 cells around it; (0, 0) outside the grid."""
    support2 = 4.0 * h * h
    inv_cell = 1.0 / cell_size
    cx = int(math.floor((xk - x_min) * inv_cell))
    cz = int(math.floor((zk - z_min) * inv_cell))
    num = 0.0
    den = 0.0
    if cx >= 0 and cz >= 0 and cx < nx and cz < nz:
        for jz in range(max(cz - 1, 0), min(cz + 2, nz)):
            start, end = row_span(cell_start, jz * nx, cx, nx)
            for b in range(start, end):
                rx = xk - x[b]
                rz = zk - z[b]
                r2 = rx * rx + rz * rz
                if r2 >= support2:
                    continue
                wv = mass[b] / rho[b] * kernel_value(math.sqrt(r2), h)
                num += wv * field[b]
                den += wv
    return num, den


@njit(cache=True, parallel=True)
def shepard_interpolate(px, pz, x, z, rho, mass, field, cell_start, x_min, z_min, cell_size,
                        nx, nz, h, out_value, out_fraction):
    """Shepard-normalised interpolation of ``field`` at points (px, pz); 0 where no fluid."""
    for k in prange(px.size):
        num, den = shepard_sums(px[k], pz[k], x, z, rho, mass, field, cell_start, x_min, z_min,
                                cell_size, nx, nz, h)
        out_fraction[k] = den
        out_value[k] = num / den if den > 0.0 else 0.0
