"""Quadratic smoothing kernel of Johnson, Stryk & Beissel (1996), 2D.

    W(r, h) = 3 / (2 pi h^2) * (q^2/4 - q + 1),   0 <= q = r/h <= 2

The paper's eq. 7 prints "- 1" for the last term: a typo, the normalised kernel has "+ 1"
(its integral over the plane is then 1, see tests/test_sph_kernel.py).
Its gradient with respect to the position of particle a, for r_ab = x_a - x_b:

    grad_a W = 3 / (2 pi h^3) * (q/2 - 1) * r_ab / r

which does not vanish at r -> 0 (no pairing instability from a flat kernel top).
"""
from __future__ import annotations

import functools
import math

import numpy as np
from numba import njit

#: support radius in units of h
SUPPORT = 2.0
#: SPHysics 2D / the paper: h = 0.92 * sqrt(2) * dx
DEFAULT_H_FACTOR = 0.92 * math.sqrt(2.0)


def _memoised_copies(table_builder):
    """Memoise a table builder whose arguments are plain numbers, and hand out copies (the
    solver may keep and pass them on as its own): each table takes about 0.07 s and 45 MB of
    temporaries to build, and every Solver (each test tank, each split) needs the same ones."""
    cached = functools.lru_cache(maxsize=16)(table_builder)

    @functools.wraps(table_builder)
    def copy_of_table(*args, **kwargs):
        return cached(*args, **kwargs).copy()

    copy_of_table.cache_clear = cached.cache_clear
    return copy_of_table


def smoothing_length(dx: float, h_factor: float = DEFAULT_H_FACTOR) -> float:
    """Smoothing length h = h_factor * dx (paper and SPHysics 2D: h_factor = 0.92 sqrt 2)."""
    return h_factor * dx


@njit(cache=True, inline="always")
def kernel_value(r, h):
    """W(r, h) of the quadratic kernel (Johnson et al. 1996), 1/m^2; zero for r >= 2h."""
    q = r / h
    if q >= 2.0:
        return 0.0
    return 3.0 / (2.0 * math.pi * h * h) * (0.25 * q * q - q + 1.0)


@njit(cache=True, inline="always")
def kernel_gradient_factor(r, h):
    """F(r, h) such that grad_a W = F * (x_a - x_b), 1/m^4 (quadratic kernel, Johnson et al. 1996).

    F = 3/(2 pi h^3) (q/2 - 1) / r; for r -> 0 the limit direction is undefined and F is set to 0
    (coincident particles exert no kernel-gradient force on each other).
    """
    q = r / h
    if q >= 2.0 or r <= 0.0:
        return 0.0
    return 3.0 / (2.0 * math.pi * h * h * h) * (0.5 * q - 1.0) / r


@njit(cache=True)
def kernel_values(r, h):
    """Vectorised W for tests and plots."""
    out = np.empty_like(r)
    for i in range(r.size):
        out.flat[i] = kernel_value(r.flat[i], h)
    return out


def kernel_share_within(distance: float, h: float, n: int = 64) -> float:
    """Share of the kernel's integral on the near side of a straight line at ``distance`` (m)
    from its centre, int_{x < distance} W dA: 1/2 on the line, 1 at 2h or more; the volume
    fraction sum_b V_b W that a point ``distance`` in front of a straight wall sees in full water
    (continuum limit; the lattice's sum is within about 1 % of it). Gauss-Legendre quadrature
    of the tail int_distance^2h int W dy dx (n points in each direction)."""
    support = SUPPORT * h
    s = min(abs(float(distance)), support)
    nodes, weights = np.polynomial.legendre.leggauss(n)
    x = s + 0.5 * (support - s) * (nodes + 1.0)
    wx = 0.5 * (support - s) * weights
    chord = np.sqrt(np.maximum(support * support - x * x, 0.0))
    y = 0.5 * chord[:, None] * (nodes[None, :] + 1.0)
    wy = 0.5 * chord[:, None] * weights[None, :]
    q = np.hypot(x[:, None], y) / h
    w = 3.0 / (2.0 * math.pi * h * h) * np.where(q < SUPPORT, 0.25 * q * q - q + 1.0, 0.0)
    tail = 2.0 * float(np.sum(wx[:, None] * wy * w))
    return 1.0 - tail if distance >= 0 else tail


@_memoised_copies
def wall_line_integral_table(h_over_dx: float | None = None, n: int = 401,
                             row_sum: bool = False) -> np.ndarray:
    """Table of lambda(t) = h Lambda(t h), t = psi/h in [0, 2], for the ghost wall terms.

    Lambda(psi) is the magnitude of sum_g V_g grad_a W_ag over ghost particles beyond a straight
    wall at distance psi from particle a (it points along the wall normal). With ``h_over_dx``
    the ghosts form the mirror image of a lattice of spacing dx whose first row is dx/2 from the
    wall (rows at psi + dx/2 + k dx from the particle), each row spread uniformly along the
    wall (its integral) or, with ``row_sum``, its columns at j dx along the wall from the
    particle (the mirror image of a lattice around it), so that a fluid lattice at rest is
    balanced exactly: the row integral is 1.3 % smaller at dx/2 from the wall (2.3 % at 3 dx/2;
    quadratic kernel, h = 1.3 dx), which leaves the rows next to a wall at rest pulled into it
    by 1.3 % of the ghost term (3.9 m/s^2 on the bottom row of the still tank at dx = 0.02 m,
    depth 0.4 m; SolverParams.ghost_row_sum). Without ``h_over_dx`` the ghost region is a
    continuum (then lambda(0) = 2/pi).
    """
    t = np.linspace(0.0, SUPPORT, n)
    sigma = np.linspace(-SUPPORT, SUPPORT, 4001)

    def dw_dz(sig, dist):  # |dW/dz| * h^3 at tangential sig h and normal dist h
        q = np.sqrt(sig**2 + dist**2)
        with np.errstate(divide="ignore", invalid="ignore"):
            g = np.where((q < SUPPORT) & (q > 0), 3.0 / (2.0 * math.pi) * (1.0 - 0.5 * q) * dist / q, 0.0)
        return g

    if h_over_dx is None:
        # continuum: integral over the half plane of dW/dz = line integral of W at the wall
        q = np.sqrt(sigma[None, :] ** 2 + t[:, None] ** 2)
        w = np.where(q < SUPPORT, 3.0 / (2.0 * math.pi) * (0.25 * q * q - q + 1.0), 0.0)
        return np.trapezoid(w, sigma, axis=1)
    spacing = 1.0 / h_over_dx  # dx / h
    reach = int(SUPPORT / spacing) + 1
    columns = np.arange(-reach, reach + 1) * spacing
    out = np.zeros(n)
    k = 0
    while True:
        dist = t + 0.5 * spacing + k * spacing
        if dist.min() >= SUPPORT:
            break
        if row_sum:
            out += spacing * spacing * dw_dz(columns[None, :], dist[:, None]).sum(axis=1)
        else:
            out += spacing * np.trapezoid(dw_dz(sigma[None, :], dist[:, None]), sigma, axis=1)
        k += 1
    return out


@njit(cache=True, inline="always")
def wall_line_integral(psi, h, table):
    """Lambda(psi) = lambda(psi/h)/h by linear interpolation in ``table`` (1/m)."""
    t = psi / h
    n = table.size
    if t >= SUPPORT:
        return 0.0
    if t <= 0.0:
        return table[0] / h
    pos = t / SUPPORT * (n - 1)
    i = int(pos)
    frac = pos - i
    return ((1.0 - frac) * table[i] + frac * table[i + 1]) / h


#: points of the tangential axis (xi/h in [-2, 2]) of wall_end_integral_table
END_TABLE_XI_POINTS = 201


@_memoised_copies
def wall_end_integral_table(h_over_dx: float, n: int = 801) -> np.ndarray:
    """Table f[i, k] = h F(t_i h, s_k h) of the ghost term of a wall segment that ends (at a
    convex corner V), for the corner-aware ghost terms; t = psi/h in [-2, 2] (n points, the
    resolution of wall_line_integral_table), s = xi/h in [-2, 2] (END_TABLE_XI_POINTS points).

    psi is the particle's signed distance from the segment's line (along the segment's normal,
    into the fluid), xi its offset along the segment beyond its end (xi < 0: in front of the
    segment). The missing neighbours of the segment are ghosts on the lattice anchored at V,
    (i + 1/2) dx back along the segment and dx/2 + m dx beyond its line (for a 90-degree corner
    of a block whose faces lie half a spacing off a fluid lattice, the exact mirror of the
    lattice in the block's quadrant), and F is the normal part of their kernel gradient sum:

        F(psi, xi) = sum_(i, m >= 0) dx^2 |dW/dn|(xi + (i + 1/2) dx, psi + dx/2 + m dx)

    (dW/dn taken with its sign: negative for ghosts between the particle and the line, psi <
    0), the discrete form of the boundary integral of the kernel renormalisation gradient,
    grad gamma_a = -sum_segments int_segment W n dl (Kulasegaram et al. 2004; Ferrand et al.
    2013): for psi > 0 and xi -> -inf it tends to the straight wall's Lambda(psi) (rows spread
    along the wall, wall_line_integral_table) up to the aliasing of a row sum (< 1e-4), and
    it vanishes where V is 2h or more away (for psi >= -dx/2; below, the rows on both sides of
    a lattice-aligned particle cancel).
    """
    t = np.linspace(-SUPPORT, SUPPORT, n)
    s = np.linspace(-SUPPORT, SUPPORT, END_TABLE_XI_POINTS)
    spacing = 1.0 / h_over_dx
    out = np.zeros((n, s.size))
    n_nodes = int(math.ceil(2.0 * SUPPORT / spacing)) + 2
    for m in range(n_nodes):
        dist = t + (m + 0.5) * spacing
        for i in range(n_nodes):
            along = s + (i + 0.5) * spacing
            q = np.sqrt(along[None, :] ** 2 + dist[:, None] ** 2)
            with np.errstate(divide="ignore", invalid="ignore"):
                g = np.where((q < SUPPORT) & (q > 0),
                             3.0 / (2.0 * math.pi) * (1.0 - 0.5 * q) * dist[:, None] / q, 0.0)
            out += spacing * spacing * g
    return out


@njit(cache=True, inline="always")
def wall_end_integral(psi, xi, h, table):
    """F(psi, xi) (1/m) of wall_end_integral_table by bilinear interpolation; 0 for |psi| >= 2h
    or xi >= 2h; xi is clamped at -2h from below."""
    t = psi / h
    s = xi / h
    n_t = table.shape[0]
    n_s = table.shape[1]
    if t >= SUPPORT or t <= -SUPPORT or s >= SUPPORT:
        return 0.0
    if s < -SUPPORT:
        s = -SUPPORT
    pos_t = (t + SUPPORT) / (2.0 * SUPPORT) * (n_t - 1)
    i = min(int(pos_t), n_t - 2)
    ft = pos_t - i
    pos_s = (s + SUPPORT) / (2.0 * SUPPORT) * (n_s - 1)
    k = min(int(pos_s), n_s - 2)
    fs = pos_s - k
    low = (1.0 - fs) * table[i, k] + fs * table[i, k + 1]
    high = (1.0 - fs) * table[i + 1, k] + fs * table[i + 1, k + 1]
    return ((1.0 - ft) * low + ft * high) / h
