"""Particle splitting: every fluid particle becomes 2, 3 or 4 daughters (resolution refinement).

The refinement of Neves et al. (2013) (Didier et al., section 2.3): run the transient at a coarse
spacing dx, then split every fluid particle in the whole domain and go on at the fine spacing
dx_f = dx / sqrt(k) for k daughters (the area a particle stands for, dx^2, is shared out
equally, so the fine lattice has k times the particles per unit area).

Daughter a of a mother at (x, z) sits at (x, z) + dx * offset_a, with the offsets below, and
takes the mother's velocity and density and a mass m / k; so the total mass, the momentum
sum m u and the particle volume sum m / rho are kept exactly by construction:

- k = 4: the square (+-1/4, +-1/4): the four cell centres of the mother's dx cell cut into
  quarters, a square lattice of spacing dx/2 where the mothers were a lattice of spacing dx;
- k = 2: +-(1/4, 1/4): a square lattice of spacing dx/sqrt(2) turned by 45 degrees;
- k = 3: an equilateral triangle of side dx/sqrt(3) (circumradius dx/3) with a vertex up.

Every pattern stays within the mother's dx cell (|offset| <= dx/3 < dx/2 per axis), so two
mothers' daughters never swap places. Near a wall a daughter can still land closer to it than
the fine lattice's clearance (or behind it, if the mother was within dx/4 of the wall):
:func:`sphflume.flume.refine.push_off_walls` moves such a family along the wall normal.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["DAUGHTER_OFFSETS", "fine_spacing", "split_particles"]

#: offsets of the daughters in units of the mother's spacing dx, by number of daughters
DAUGHTER_OFFSETS: dict[int, np.ndarray] = {
    2: np.array([[0.25, 0.25], [-0.25, -0.25]]),
    3: np.array([[0.0, 1.0 / 3.0],
                 [-math.sqrt(3.0) / 6.0, -1.0 / 6.0],
                 [math.sqrt(3.0) / 6.0, -1.0 / 6.0]]),
    4: np.array([[-0.25, -0.25], [0.25, -0.25], [-0.25, 0.25], [0.25, 0.25]]),
}


def fine_spacing(dx: float, daughters: int) -> float:
    """Particle spacing after splitting into ``daughters``: dx_f = dx / sqrt(k) (m).

    dx_f^2 = dx^2 / k: each daughter stands for 1/k of the mother's area (Neves et al. 2013).
    For k = 4 this is exactly dx / 2.
    """
    if daughters not in DAUGHTER_OFFSETS:
        raise ValueError(f"daughters must be one of {sorted(DAUGHTER_OFFSETS)}, got {daughters!r}")
    return dx / 2.0 if daughters == 4 else dx / math.sqrt(daughters)


def split_particles(x, z, u, w, rho, mass, dx: float, daughters: int = 4):
    """Split each mother into ``daughters`` (Neves et al. 2013; module docstring).

    Arguments are the mothers' arrays (positions m, velocities m/s, density kg/m^3, mass kg/m)
    and their spacing dx (m). Returns a dict with the daughters' ``x, z, u, w, rho, mass`` and
    ``mother`` (index of each daughter's mother); daughter a of mother i is entry i k + a.
    Masses: m/k (exact in floating point for k = 2, 4); for k = 3 the last daughter gets
    m - 2 (m/3), so that the family's mass adds up to m to the last bit.
    """
    offsets = DAUGHTER_OFFSETS.get(daughters)
    if offsets is None:
        raise ValueError(f"daughters must be one of {sorted(DAUGHTER_OFFSETS)}, got {daughters!r}")
    k = daughters
    x, z, u, w, rho, mass = (np.asarray(a, dtype=np.float64) for a in (x, z, u, w, rho, mass))
    n = x.size
    mother = np.repeat(np.arange(n, dtype=np.int64), k)
    out = {
        "x": (x[:, None] + dx * offsets[None, :, 0]).ravel(),
        "z": (z[:, None] + dx * offsets[None, :, 1]).ravel(),
        "u": np.repeat(u, k),
        "w": np.repeat(w, k),
        "rho": np.repeat(rho, k),
    }
    share = mass / k
    m = np.repeat(share, k).reshape(n, k)
    if k == 3:
        m[:, -1] = mass - 2.0 * share
    out["mass"] = m.ravel()
    out["mother"] = mother
    return out
