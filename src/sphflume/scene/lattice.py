"""Initial fluid particles: a cell-centred square lattice clipped by walls, hydrostatic density.

All regions of a scene share one lattice, nodes at origin + ((i + 1/2) dx, (j + 1/2) dx), so
adjacent regions never put two particles on top of each other; overlapping regions are merged
(a node is taken once, with the surface of the first region that contains it). A node belongs
to a region when it lies inside the region's box (for a fill: below the level, between x_min
and x_max, above the lowest wall vertex), on the fluid side of its nearest wall segment
(the paddle face counts as a wall), outside every block, and at least ``wall_clearance * dx``
from every wall and block.
A cell is filled when its centre is below the level, so the water volume per column is within
dx/2 of the exact one.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from sphflume.scene import geometry

__all__ = [
    "lattice_indices",
    "lattice_positions",
    "region_indices",
    "hydrostatic_density",
    "FluidParticles",
    "scene_fluid_particles",
]


def lattice_indices(x_min, x_max, z_min, z_max, dx, origin=(0.0, 0.0)):
    """Integer indices (i, j) of the lattice nodes with centres inside [x_min, x_max) x [z_min, z_max).

    Node (i, j) is at (origin_x + (i + 1/2) dx, origin_z + (j + 1/2) dx). Returns two int64
    arrays (flattened, z fastest).
    """
    if not dx > 0.0:
        raise ValueError(f"dx must be > 0, got {dx!r}")
    ox, oz = origin
    i0 = math.ceil((x_min - ox) / dx - 0.5 - 1e-9)
    i1 = math.ceil((x_max - ox) / dx - 0.5 - 1e-9)  # exclusive
    j0 = math.ceil((z_min - oz) / dx - 0.5 - 1e-9)
    j1 = math.ceil((z_max - oz) / dx - 0.5 - 1e-9)
    if i1 <= i0 or j1 <= j0:
        empty = np.empty(0, dtype=np.int64)
        return empty, empty.copy()
    ii, jj = np.meshgrid(np.arange(i0, i1, dtype=np.int64), np.arange(j0, j1, dtype=np.int64),
                         indexing="ij")
    return ii.ravel(), jj.ravel()


def lattice_positions(i, j, dx, origin=(0.0, 0.0)):
    """Positions x, z (float64) of lattice nodes (i, j)."""
    x = origin[0] + (np.asarray(i, dtype=float) + 0.5) * dx
    z = origin[1] + (np.asarray(j, dtype=float) + 0.5) * dx
    return x, z


def region_indices(box, dx, origin, segments=None, clearance=0.0):
    """Lattice indices inside ``box`` = (x_min, x_max, z_min, z_max) on the fluid side of walls.

    ``segments`` = (a, b, side_sign) of all walls (see :meth:`Scene.wall_segments`) or None;
    nodes closer than ``clearance`` (m) to any segment are dropped.
    """
    i, j = lattice_indices(*box, dx=dx, origin=origin)
    if segments is None or i.size == 0:
        return i, j
    x, z = lattice_positions(i, j, dx, origin)
    a, b, side = segments
    keep = geometry.on_fluid_side(x, z, a, b, side, min_distance=clearance)
    return i[keep], j[keep]


def hydrostatic_density(z, water_level, rest_density, sound_speed, gravity):
    """Initial density for hydrostatic pressure under the Tait EOS (kg/m^3).

    rho = rho0 (1 + rho0 g (z_swl - z) / B)^(1/7), B = c0^2 rho0 / 7: the inverse of
    P = B((rho/rho0)^7 - 1) at P = rho0 g (z_swl - z) (Monaghan 1994; SPHysics 2D v2.2,
    Gomez-Gesteira et al. 2012). Above the still-water level it gives rho < rho0.
    """
    b = sound_speed**2 * rest_density / 7.0
    depth = water_level - np.asarray(z, dtype=float)
    return rest_density * (1.0 + rest_density * gravity * depth / b) ** (1.0 / 7.0)


class FluidParticles(NamedTuple):
    """Initial fluid particles (float64 arrays of equal length)."""

    x: np.ndarray
    z: np.ndarray
    density: np.ndarray
    region: np.ndarray  # int index into scene.fluid


def scene_fluid_particles(scene) -> FluidParticles:
    """Fluid particles of every region of a resolved scene, hydrostatic density per region.

    Each region's own surface (fill level or rectangle top) is its still-water level for the
    hydrostatic density; c0 comes from ``scene.numerics.sound_speed``.
    """
    num = scene.numerics
    dx = num.dx
    origin = tuple(num.lattice_origin)
    segments = scene.wall_segments(include_paddle=True)
    clearance = num.wall_clearance * dx
    z_floor = float(np.min(segments[0][:, 1].tolist() + segments[1][:, 1].tolist()))
    seen: set[tuple[int, int]] = set()
    all_i, all_j, all_r, all_surface = [], [], [], []
    for index, region in enumerate(scene.fluid):
        if region.type == "rectangle":
            box = (region.x_min, region.x_max, region.z_min, region.z_max)
        else:
            box = (region.x_min, region.x_max, min(z_floor, scene.domain.z_min), region.level)
        i, j = region_indices(box, dx, origin, segments, clearance)
        if scene.blocks:  # blocks are solids: no water inside or within the clearance
            keep = ~scene.in_blocks(*lattice_positions(i, j, dx, origin), clearance)
            i, j = i[keep], j[keep]
        if seen:
            fresh = np.array([(a, b) not in seen for a, b in zip(i.tolist(), j.tolist())],
                             dtype=bool)
            i, j = i[fresh], j[fresh]
        if index < len(scene.fluid) - 1:
            seen.update(zip(i.tolist(), j.tolist()))
        all_i.append(i)
        all_j.append(j)
        all_r.append(np.full(i.size, index, dtype=np.int64))
        all_surface.append(np.full(i.size, region.surface, dtype=float))
    i = np.concatenate(all_i)
    j = np.concatenate(all_j)
    x, z = lattice_positions(i, j, dx, origin)
    surface = np.concatenate(all_surface)
    density = hydrostatic_density(z, surface, num.rest_density, num.sound_speed, num.gravity)
    return FluidParticles(x=x, z=z, density=density, region=np.concatenate(all_r))
