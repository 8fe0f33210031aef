"""Predictor-corrector time integration (Monaghan 1989) as done in SPHysics 2D.

With rates R(y) and step dt:
    predictor   y_half = y_n + dt/2 R(y_n)
    corrector   y_tilde = y_n + dt/2 R(y_half)
    final       y_{n+1} = 2 y_tilde - y_n = y_n + dt R(y_half)
Positions advance with the (XSPH-corrected) velocity of the stage.
"""
from __future__ import annotations

import math

from numba import njit, prange


@njit(cache=True, parallel=True)
def advance(n, dt, x0, z0, u0, w0, rho0, adv_u, adv_w, ax, az, drho_dt, x, z, u, w, rho):
    """y = y0 + dt * rate for the first n particles; positions with velocity (adv_u, adv_w).

    The output arrays may alias adv_u/adv_w (each element is read before it is written).
    """
    for i in prange(n):
        vx = adv_u[i]
        vz = adv_w[i]
        x[i] = x0[i] + dt * vx
        z[i] = z0[i] + dt * vz
        u[i] = u0[i] + dt * ax[i]
        w[i] = w0[i] + dt * az[i]
        rho[i] = rho0[i] + dt * drho_dt[i]


@njit(cache=True, parallel=True)
def add_arrays(n, a, b, out):
    """out = a + b for the first n elements (velocity plus XSPH correction)."""
    for i in prange(n):
        out[i] = a[i] + b[i]


@njit(cache=True)
def first_nonfinite(n, x, z, u, w, rho):
    """Index of the first particle (< n) with a non-finite state or a density <= 0, or -1."""
    for i in range(n):
        if not (math.isfinite(x[i]) and math.isfinite(z[i]) and math.isfinite(u[i])
                and math.isfinite(w[i]) and math.isfinite(rho[i]) and rho[i] > 0.0):
            return i
    return -1


@njit(cache=True)
def count_outside(n, values, lo, hi):
    """How many of the first n values lie outside [lo, hi] (density limits)."""
    count = 0
    for i in range(n):
        if values[i] < lo or values[i] > hi:
            count += 1
    return count
