"""Wall (boundary) particles for the repulsive boundary of Monaghan & Kos (1999) on polylines.

A wall is a polyline (vertices in order) with the fluid on its left or right side. Particles are
placed along each segment at a spacing close to the requested one (segment ends included), each
with the segment's unit normal pointing into the fluid. Corners, seen from the fluid:

- concave (the wall turns towards the fluid, e.g. bottom meeting a vertical wall): the vertex
  particle gets the bisector normal; both segments' particles act near the corner. At a right
  angle the vertex particle carries the barrier only (``ghost_weight`` 0) and, as
  ``end_x``, ``end_z``, the first segment's normal with ``end_spacing`` = -spacing (a negative
  spacing marks the concave vertex): the ghost terms of both segments at the vertex, see
  equations.fluid_wall_forces;
- convex (the fluid wraps round the corner, e.g. the crest of a wall or the slope-berm edge):
  a fan of particles at the vertex with normals turning from one segment's normal to the
  next in steps of at most ``fan_step_deg`` (default 10 degrees), so that a fluid particle
  approaching the vertex from any direction in between is pushed back; without it a particle
  could slip through the gap where neither segment's tangential window reaches.

  The first and the last particle of a fan (normals of the two segments) also carry the
  segment end for the corner-aware ghost terms (``end_x``, ``end_z``: the unit vector along the
  segment pointing beyond its end, away from the segment; ``end_spacing``: the segment's particle
  spacing, that of its tangential windows), see equations.fluid_wall_forces. All other particles have ``end_spacing`` = 0 (no end term).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


#: |sin(turn)| within this of 1: a concave vertex is a right angle (its ghost terms: see
#: polyline_wall)
RIGHT_ANGLE_TOLERANCE = 1e-9


@dataclass
class WallParticles:
    """Arrays of wall particles (all float64 but ``group``, int64)."""

    x: np.ndarray
    z: np.ndarray
    normal_x: np.ndarray
    normal_z: np.ndarray
    spacing: np.ndarray
    group: np.ndarray
    #: 1 for particles that stand for a piece of straight wall, 0 for convex-corner fan particles
    ghost_weight: np.ndarray
    #: convex-corner segment ends (first and last fan particle): unit vector along the segment
    #: pointing beyond its end and the segment's particle spacing (m; 0: no end term); zeros
    #: elsewhere
    end_x: np.ndarray | None = None
    end_z: np.ndarray | None = None
    end_spacing: np.ndarray | None = None

    FIELDS = ("x", "z", "normal_x", "normal_z", "spacing", "group", "ghost_weight", "end_x",
              "end_z", "end_spacing")

    def __post_init__(self):
        for name in ("end_x", "end_z", "end_spacing"):
            if getattr(self, name) is None:
                setattr(self, name, np.zeros(self.x.size))

    @property
    def size(self) -> int:
        return int(self.x.size)

    @classmethod
    def concatenate(cls, parts: list["WallParticles"]) -> "WallParticles":
        if not parts:
            empty = np.zeros(0)
            return cls(empty, empty.copy(), empty.copy(), empty.copy(), empty.copy(),
                       np.zeros(0, dtype=np.int64), empty.copy())
        return cls(*(np.concatenate([getattr(p, f) for p in parts]) for f in cls.FIELDS))

    def take(self, index) -> "WallParticles":
        """The particles selected by ``index`` (a slice, mask or index array)."""
        return WallParticles(*(getattr(self, f)[index] for f in self.FIELDS))


def _unit(vx: float, vz: float) -> tuple[float, float]:
    norm = math.hypot(vx, vz)
    return vx / norm, vz / norm


def polyline_wall(vertices, spacing: float, fluid_side: str = "left", group: int = 0,
                  fan_step_deg: float = 10.0) -> WallParticles:
    """Wall particles along a polyline; ``fluid_side`` is 'left' or 'right' of the travel direction.

    Raises ValueError for fewer than two vertices, a zero-length segment or a bad side.
    """
    verts = np.asarray(vertices, dtype=float)
    if verts.ndim != 2 or verts.shape[1] != 2 or len(verts) < 2:
        raise ValueError("wall polyline needs at least two [x, z] vertices")
    if fluid_side not in ("left", "right"):
        raise ValueError(f"fluid_side must be 'left' or 'right', got {fluid_side!r}")
    if spacing <= 0:
        raise ValueError(f"wall particle spacing must be > 0, got {spacing}")
    sign = 1.0 if fluid_side == "left" else -1.0
    tangents, normals, lengths = [], [], []
    for (x0, z0), (x1, z1) in zip(verts[:-1], verts[1:]):
        length = math.hypot(x1 - x0, z1 - z0)
        if length <= 0:
            raise ValueError(f"wall polyline has a zero-length segment at ({x0}, {z0})")
        tx, tz = (x1 - x0) / length, (z1 - z0) / length
        tangents.append((tx, tz))
        normals.append((-sign * tz, sign * tx))
        lengths.append(length)

    xs, zs, nxs, nzs, sps, ghosts = [], [], [], [], [], []
    ends = []  # (end_x, end_z, end_spacing) per particle

    def add(x, z, nx, nz, sp, ghost=1.0, end=(0.0, 0.0, 0.0)):
        xs.append(x); zs.append(z); nxs.append(nx); nzs.append(nz); sps.append(sp)
        ghosts.append(ghost)
        ends.append(end)

    n_seg = len(lengths)
    for k in range(n_seg):
        (x0, z0), (x1, z1) = verts[k], verts[k + 1]
        n_int = max(1, int(round(lengths[k] / spacing)))
        sp = lengths[k] / n_int
        nx, nz = normals[k]
        # interior points of the segment; vertices handled below
        for i in range(1, n_int):
            s = i / n_int
            add(x0 + s * (x1 - x0), z0 + s * (z1 - z0), nx, nz, sp)
        # start vertex only for the first segment (others come from the corner logic)
        if k == 0:
            add(x0, z0, nx, nz, sp)
        if k == n_seg - 1:
            add(x1, z1, nx, nz, sp)
            continue
        # corner between segment k and k+1
        (t1x, t1z), (t2x, t2z) = tangents[k], tangents[k + 1]
        cross = t1x * t2z - t1z * t2x
        n2x, n2z = normals[k + 1]
        sp2 = lengths[k + 1] / max(1, int(round(lengths[k + 1] / spacing)))
        corner_sp = min(sp, sp2)
        turns_to_fluid = sign * cross > 1e-12
        if abs(cross) <= 1e-12 or turns_to_fluid:
            bx, bz = _unit(nx + n2x, nz + n2z) if abs(nx + n2x) + abs(nz + n2z) > 1e-12 else (nx, nz)
            if turns_to_fluid and abs(abs(cross) - 1.0) < RIGHT_ANGLE_TOLERANCE:
                # right-angle concave vertex: barrier along the bisector; the ghost terms of
                # both segments (their share of the vertex's window and the corner's quadrant,
                # counted by both half-planes, taken off once) in equations.fluid_wall_forces
                add(x1, z1, bx, bz, corner_sp, ghost=0.0, end=(nx, nz, -corner_sp))
            else:
                add(x1, z1, bx, bz, corner_sp)
        else:
            a1 = math.atan2(nz, nx)
            a2 = math.atan2(n2z, n2x)
            turn = (a2 - a1 + math.pi) % (2 * math.pi) - math.pi
            n_fan = max(2, int(math.ceil(abs(turn) / math.radians(fan_step_deg))) + 1)
            for i in range(n_fan):
                ang = a1 + turn * i / (n_fan - 1)
                end = (0.0, 0.0, 0.0)
                if i == 0:  # end of segment k (normal n_k): beyond it lies +t_k
                    end = (t1x, t1z, sp)
                elif i == n_fan - 1:  # start of segment k + 1 (normal n_(k+1)): beyond, -t_(k+1)
                    end = (-t2x, -t2z, sp2)
                add(x1, z1, math.cos(ang), math.sin(ang), corner_sp, ghost=0.0, end=end)
    n = len(xs)
    ends_arr = np.array(ends, dtype=float).reshape(n, 3)
    return WallParticles(np.array(xs), np.array(zs), np.array(nxs), np.array(nzs),
                         np.array(sps), np.full(n, group, dtype=np.int64), np.array(ghosts),
                         *(np.ascontiguousarray(ends_arr[:, i]) for i in range(3)))


def closed_wall(vertices, spacing: float, fluid_side: str = "right", group: int = 0,
                fan_step_deg: float = 10.0) -> WallParticles:
    """Wall particles round a closed polyline (first vertex == last vertex).

    The first and last vertices must be the same point in the middle of a straight side
    (a block's outline starts at the middle of its bottom face), so that every corner is an
    interior vertex of the polyline and gets its corner treatment (a fan where convex); the
    particle :func:`polyline_wall` puts at the end, a copy of the first one, is dropped.
    """
    verts = np.asarray(vertices, dtype=float)
    if verts.ndim != 2 or len(verts) < 4 or not np.array_equal(verts[0], verts[-1]):
        raise ValueError("a closed wall needs at least three sides and its first vertex "
                         "repeated at the end")
    part = polyline_wall(verts, spacing, fluid_side, group, fan_step_deg)
    return part.take(slice(0, part.size - 1))
