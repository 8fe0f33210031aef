"""The water level a flume keeps under waves, and what the particles' packing says of it
(``validation/level_drift.py``; docs/scene.md, ``physics.density_diffusion``).

The run records the fluid volume Σ m/ρ (``fluid_volume``), which the density diffusion keeps
constant. It does not see the particles pack closer than their volumes say: that shows as a
falling water level and as a summation density Σ_b m_b W_ab above the particle's own
(continuity) density. Two measures from particle snapshots:

- :func:`flume_mean_level`: the mean over the flume of the highest particle in each column
  (``bin_width`` wide), in m. Waves move water along the flume but carry no net area, so its
  change from t = 0 is a change of the fluid's area (per metre of flume: the paddle's
  displacement adds S d / L, a few mm for the paper's strokes).
- :func:`summation_density`: Σ_b m_b W_ab (self included; quadratic kernel, Johnson et al.
  1996), kg/m^3. Where the kernel support is full its time derivative is exactly the
  continuity rate Σ_b m_b v_ab · ∇_a W_ab (paper eq. 10): what changes ρ − Σ m W is only what
  the continuity equation does not contain (density diffusion, the Shepard filter, walls).
- :func:`bed_row_fill`: how many particles sit in the bed row (less than one spacing above a
  flat bed) per spacing of bed, 1 on the initial lattice. Under waves the bed row collects
  particles from the row above (docs/refinement.md): one way the fluid packs closer at
  constant Σ m/ρ.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from sphflume.probes.measure import mean_column_top
from sphflume.sph.kernel import SUPPORT, kernel_values

__all__ = ["flume_mean_level", "summation_density", "interior", "bed_row_fill"]


def flume_mean_level(x, z, x_lo: float, x_hi: float, bin_width: float) -> float:
    """Mean over [x_lo, x_hi) of the highest particle z in each column of ``bin_width`` (m),
    from particle arrays such as a snapshot's (the run's ``flume_level`` series does the same
    on the solver, plus dx/2 and less the still-water level: probes.measure.flume_level).

    Columns without a particle are left out of the mean (NaN when all are empty). Inactive
    particles (NaN positions) are ignored.
    """
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    if not bin_width > 0.0 or not x_hi > x_lo:
        raise ValueError(f"need bin_width > 0 and x_hi > x_lo, got bin_width={bin_width!r}, "
                         f"x_lo={x_lo!r}, x_hi={x_hi!r}")
    ok = np.isfinite(x) & np.isfinite(z)
    return mean_column_top(int(ok.sum()), np.ascontiguousarray(x[ok]),
                           np.ascontiguousarray(z[ok]), float(x_lo), float(x_hi),
                           float(bin_width))


def summation_density(x, z, mass, smoothing_length: float, which=None) -> np.ndarray:
    """Σ_b m_b W(|x_a − x_b|, h) over every particle b, self included, for the particles a in
    ``which`` (indices; default all), kg/m^3. NaN positions are ignored as neighbours."""
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    mass = np.broadcast_to(np.asarray(mass, dtype=float), x.shape)
    ok = np.isfinite(x) & np.isfinite(z)
    points = np.c_[x[ok], z[ok]]
    m_ok = mass[ok]
    which = np.flatnonzero(ok) if which is None else np.asarray(which, dtype=np.int64)
    tree = cKDTree(points)
    out = np.empty(which.size)
    for k, a in enumerate(which):
        near = tree.query_ball_point((x[a], z[a]), SUPPORT * smoothing_length)
        r = np.hypot(points[near, 0] - x[a], points[near, 1] - z[a])
        out[k] = float(np.sum(m_ok[near] * kernel_values(r, smoothing_length)))
    return out


def interior(x, z, x_lo: float, x_hi: float, z_lo: float, z_hi: float) -> np.ndarray:
    """Indices of the particles inside the box (finite positions only)."""
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    return np.flatnonzero(np.isfinite(x) & np.isfinite(z) & (x > x_lo) & (x < x_hi)
                          & (z > z_lo) & (z < z_hi))


def bed_row_fill(x, z, x_lo: float, x_hi: float, bed_z: float, spacing: float) -> float:
    """Particles with bed_z <= z < bed_z + ``spacing`` and x_lo <= x < x_hi, per ``spacing``
    of bed: (count x spacing) / (x_hi - x_lo). On a lattice of that spacing whose bottom row
    lies half a spacing above the bed it is 1 (to within one particle over the length);
    inactive (NaN) particles are ignored."""
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    if not spacing > 0.0 or not x_hi > x_lo:
        raise ValueError(f"need spacing > 0 and x_hi > x_lo, got spacing={spacing!r}, "
                         f"x_lo={x_lo!r}, x_hi={x_hi!r}")
    row = (x >= x_lo) & (x < x_hi) & (z >= bed_z) & (z < bed_z + spacing)
    return float(np.count_nonzero(row)) * spacing / (x_hi - x_lo)
