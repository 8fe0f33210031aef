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

With ``numerics.lattice_jitter`` > 0 every node is then moved by a uniform random offset of
at most that fraction of dx in x and in z (:func:`jitter_positions`, seeded by
``numerics.lattice_seed``), before the hydrostatic density is set from the new heights.

Nodes on the fluid side but nearer than the clearance to a wall (by less than dx/2: all of
them at the default clearance dx/2) are not dropped: they are pushed out to the clearance, away from their closest wall point (:func:`push_to_wall_clearance`),
and kept where they then lie in their region, at the clearance from every wall and at least
``PUSHED_MIN_SPACING * dx`` from every other particle. A wall on a lattice line (a flat bed, the
paddle face) has no such nodes; a wall off the lattice lines (a slope, a berm between two
lattice rows) would otherwise lose a strip of water up to the clearance wide, which the fluid
fills in when it settles: 27 particles (0.011 m^2) at dx = 0.02 m in the paper's breakwater,
and a still-water surface 2-5 mm low over the mound after settling, which then sloshed.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from sphflume.scene import geometry

__all__ = [
    "PUSHED_MIN_SPACING",
    "lattice_indices",
    "lattice_positions",
    "region_nodes",
    "push_to_wall_clearance",
    "hydrostatic_density",
    "jitter_positions",
    "FluidParticles",
    "scene_fluid_particles",
]


#: smallest distance, in dx, from a node pushed out to the wall clearance to any other particle
PUSHED_MIN_SPACING = 0.5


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


def region_nodes(box, dx, origin, segments=None, clearance=0.0):
    """Lattice nodes inside ``box`` = (x_min, x_max, z_min, z_max) on the fluid side of walls.

    ``segments`` = (a, b, side_sign) of all walls (see :meth:`Scene.wall_segments`) or None.
    Returns (i, j, x, z): the node indices and the particle positions, which are the node
    positions except for nodes between ``clearance`` - dx/2 and ``clearance`` (m) from a wall:
    those are pushed out to it or dropped (:func:`push_to_wall_clearance`); nearer ones are
    dropped.
    """
    i, j = lattice_indices(*box, dx=dx, origin=origin)
    x, z = lattice_positions(i, j, dx, origin)
    if segments is None or i.size == 0:
        return i, j, x, z
    a, b, side = segments
    inside, dist = geometry.fluid_side_and_distance(x, z, a, b, side)
    keep = inside & geometry.at_least(dist, clearance)
    # within half a spacing of the clearance (all of it at the default dx/2): a larger
    # clearance still drops the rows it was set to drop
    band = max(clearance - 0.5 * dx, 0.0)
    near = inside & ~keep
    if band > 0.0:
        near &= dist > band * (1 + 1e-9)
    if clearance <= 0.0 or not np.any(near):
        return i[keep], j[keep], x[keep], z[keep]
    xn, zn, ok = push_to_wall_clearance(x[near], z[near], x[keep], z[keep], box, segments,
                                        clearance, PUSHED_MIN_SPACING * dx)
    i = np.concatenate([i[keep], i[near][ok]])
    j = np.concatenate([j[keep], j[near][ok]])
    return i, j, np.concatenate([x[keep], xn[ok]]), np.concatenate([z[keep], zn[ok]])


def push_to_wall_clearance(x, z, x_fixed, z_fixed, box, segments, clearance, min_spacing):
    """Move points nearer than ``clearance`` to a wall out to it; which of them to keep.

    Each point moves away from its closest wall point until it is ``clearance`` from it
    (:func:`sphflume.scene.geometry.push_to_distance`). A moved point is kept when it is
    inside ``box`` (x_min <= x < x_max, z_min <= z < z_max), at least ``clearance`` (to
    1e-6) from every wall, and at least ``min_spacing`` from the fixed points and from the
    moved points kept before it. Returns (x_moved, z_moved, keep).
    """
    from scipy.spatial import cKDTree  # nearest-neighbour queries on a few thousand points

    a, b, side = segments
    xn, zn = geometry.push_to_distance(x, z, a, b, clearance)
    x_min, x_max, z_min, z_max = box
    ok = ((xn >= x_min) & (xn < x_max) & (zn >= z_min) & (zn < z_max)
          & geometry.on_fluid_side(xn, zn, a, b, side, min_distance=clearance * (1 - 1e-6)))
    if x_fixed.size and np.any(ok):
        gap, _ = cKDTree(np.column_stack([x_fixed, z_fixed])).query(
            np.column_stack([xn, zn]), k=1)
        ok &= gap >= min_spacing * (1 - 1e-9)
    ok[ok] = _greedy_spaced(xn[ok], zn[ok], min_spacing * (1 - 1e-9))
    return xn, zn, ok


def _greedy_spaced(x, z, spacing):
    """Which points to keep, in order, so that each kept one is >= spacing from those before.

    The points kept so far are binned in square cells of side ``spacing``, so each point is
    compared with the kept points of its 3 x 3 cells only: O(n), where comparing with every
    kept point was O(n^2) (minutes for a few 10^4 points pushed off a wall).
    """
    keep = np.zeros(x.size, dtype=bool)
    if spacing <= 0.0:
        keep[:] = True
        return keep
    cells: dict[tuple[int, int], list[int]] = {}
    xs, zs = x.tolist(), z.tolist()
    for k in range(len(xs)):
        ci, cj = math.floor(xs[k] / spacing), math.floor(zs[k] / spacing)
        near = (m for di in (-1, 0, 1) for dj in (-1, 0, 1)
                for m in cells.get((ci + di, cj + dj), ()))
        if any(math.hypot(xs[k] - xs[m], zs[k] - zs[m]) < spacing for m in near):
            continue
        keep[k] = True
        cells.setdefault((ci, cj), []).append(k)
    return keep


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


def jitter_positions(x, z, dx, jitter, seed=0):
    """Positions moved by independent uniform offsets in [-jitter dx, +jitter dx] in x and z.

    A square lattice is in equilibrium under the SPH pressure force but not stable: perturbed,
    it rearranges into a disordered packing. Left unperturbed the rearrangement starts only
    where a wall breaks the lattice's symmetry and runs into the fluid as a front (about
    0.7 m/s at dx = 25 mm in a 0.326 m deep flume), whose packing change moves the level behind
    it and radiates surface waves from every wall: 2-3 mm high in a still flume at dx = 25 mm.
    A jitter of a few per cent of dx seeds the rearrangement everywhere at once
    (validation/README.md, "The lattice's rearrangement fronts"). ``jitter`` = 0 returns the
    positions unchanged (the same arrays); ``seed`` makes the offsets reproducible.
    """
    if jitter <= 0.0:
        return x, z
    rng = np.random.default_rng(seed)
    offsets = rng.uniform(-jitter * dx, jitter * dx, size=(2, x.size))
    return x + offsets[0], z + offsets[1]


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
    all_x, all_z, all_r, all_surface = [], [], [], []
    for index, region in enumerate(scene.fluid):
        if region.type == "rectangle":
            box = (region.x_min, region.x_max, region.z_min, region.z_max)
        else:
            box = (region.x_min, region.x_max, min(z_floor, scene.domain.z_min), region.level)
        i, j, x, z = region_nodes(box, dx, origin, segments, clearance)
        if scene.blocks:  # blocks are solids: no water inside or within the clearance
            keep = ~scene.in_blocks(x, z, clearance)
            i, j, x, z = i[keep], j[keep], x[keep], z[keep]
        if seen:
            fresh = np.array([(a, b) not in seen for a, b in zip(i.tolist(), j.tolist())],
                             dtype=bool)
            i, j, x, z = i[fresh], j[fresh], x[fresh], z[fresh]
        if index < len(scene.fluid) - 1:
            seen.update(zip(i.tolist(), j.tolist()))
        all_x.append(x)
        all_z.append(z)
        all_r.append(np.full(i.size, index, dtype=np.int64))
        all_surface.append(np.full(i.size, region.surface, dtype=float))
    x = np.concatenate(all_x)
    z = np.concatenate(all_z)
    x, z = jitter_positions(x, z, dx, num.lattice_jitter, num.lattice_seed)
    surface = np.concatenate(all_surface)
    density = hydrostatic_density(z, surface, num.rest_density, num.sound_speed, num.gravity)
    return FluidParticles(x=x, z=z, density=density, region=np.concatenate(all_r))
