"""Plane geometry on polylines: point-segment distance, side of travel, fluid normals.

A wall is an open polyline of vertices (x, z) travelled in the order given; its fluid lies on
the ``left`` or ``right`` of the direction of travel. "Left" of a segment a->b is where the 2D
cross product (b - a) x (p - a) is positive (the usual counter-clockwise convention with x to
the right and z up): travelling +x along a bed, the left is above it.

A point is on the fluid side of a set of walls when it is on the fluid side of its *nearest*
segment. Where the nearest point is a shared vertex of two consistently oriented segments, both
segments' infinite lines give the same answer (on the fluid side of both at a corner that points
into the fluid, on the solid side of both at a corner that points into the solid), so ties need
no special treatment. All functions are vectorised over points with NumPy and processed in
chunks to bound memory.
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "segments_of",
    "point_segment_distance",
    "nearest_segment",
    "side_of_segments",
    "fluid_normals",
    "fluid_side_and_distance",
    "at_least",
    "on_fluid_side",
    "push_to_distance",
]

_CHUNK = 65536


def segments_of(vertices) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points (each (m, 2) float64) of the m segments of a polyline."""
    v = np.asarray(vertices, dtype=float).reshape(-1, 2)
    return v[:-1].copy(), v[1:].copy()


def point_segment_distance(px, pz, a, b) -> np.ndarray:
    """Euclidean distance (n, m) from n points to m segments a[j] -> b[j].

    The closest point on segment j is a + s (b - a) with s = clamp(((p - a).(b - a))/|b - a|^2,
    0, 1); zero-length segments reduce to the distance to a.
    """
    px = np.asarray(px, dtype=float).reshape(-1, 1)
    pz = np.asarray(pz, dtype=float).reshape(-1, 1)
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    dx = b[:, 0] - a[:, 0]
    dz = b[:, 1] - a[:, 1]
    rx = px - a[:, 0]
    rz = pz - a[:, 1]
    s = _closest_parameter(rx, rz, dx, dz)
    return np.hypot(rx - s * dx, rz - s * dz)


def _closest_parameter(rx, rz, dx, dz):
    """s = clamp((r.d)/|d|^2, 0, 1) of the closest point a + s d of a segment a -> a + d to a
    point a + r (0 for zero-length segments); broadcasts."""
    length2 = dx * dx + dz * dz
    s = np.clip((rx * dx + rz * dz) / np.where(length2 > 0.0, length2, 1.0), 0.0, 1.0)
    return np.where(length2 > 0.0, s, 0.0)


def side_of_segments(px, pz, a, b) -> np.ndarray:
    """Cross product (b - a) x (p - a) (n, m): > 0 left of travel, < 0 right, 0 on the line."""
    px = np.asarray(px, dtype=float).reshape(-1, 1)
    pz = np.asarray(pz, dtype=float).reshape(-1, 1)
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    return (b[:, 0] - a[:, 0]) * (pz - a[:, 1]) - (b[:, 1] - a[:, 1]) * (px - a[:, 0])


def nearest_segment(px, pz, a, b) -> tuple[np.ndarray, np.ndarray]:
    """Index of the nearest segment and the distance to it, for each of n points."""
    px = np.asarray(px, dtype=float).ravel()
    pz = np.asarray(pz, dtype=float).ravel()
    index = np.empty(px.size, dtype=np.int64)
    dist = np.empty(px.size, dtype=float)
    for start in range(0, px.size, _CHUNK):
        stop = min(start + _CHUNK, px.size)
        d = point_segment_distance(px[start:stop], pz[start:stop], a, b)
        j = np.argmin(d, axis=1)
        index[start:stop] = j
        dist[start:stop] = d[np.arange(stop - start), j]
    return index, dist


def push_to_distance(px, pz, a, b, distance) -> tuple[np.ndarray, np.ndarray]:
    """Points moved away from their nearest segment until they are ``distance`` from it.

    Each point p goes to c + distance (p - c)/|p - c|, with c its closest point on the nearest
    segment (an end point near a vertex: the point moves radially from the vertex). Points on a
    segment (|p - c| = 0) have no direction and are returned unchanged.
    """
    px = np.asarray(px, dtype=float).ravel()
    pz = np.asarray(pz, dtype=float).ravel()
    if px.size == 0 or len(a) == 0:
        return px.copy(), pz.copy()
    j, dist = nearest_segment(px, pz, a, b)
    a = np.asarray(a, dtype=float)[j]
    d = np.asarray(b, dtype=float)[j] - a
    s = _closest_parameter(px - a[:, 0], pz - a[:, 1], d[:, 0], d[:, 1])
    cx = a[:, 0] + s * d[:, 0]
    cz = a[:, 1] + s * d[:, 1]
    scale = np.where(dist > 0.0, distance / np.where(dist > 0.0, dist, 1.0), 1.0)
    return cx + (px - cx) * scale, cz + (pz - cz) * scale


def fluid_normals(vertices, fluid_side: str) -> np.ndarray:
    """Unit normals (m, 2) of a polyline's segments, pointing into the fluid.

    The left normal of a direction (dx, dz) is (-dz, dx); the right normal is its opposite.
    """
    a, b = segments_of(vertices)
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    if np.any(length <= 0.0):
        raise ValueError("polyline has a zero-length segment")
    left = np.column_stack([-d[:, 1], d[:, 0]]) / length[:, None]
    if fluid_side == "left":
        return left
    if fluid_side == "right":
        return -left
    raise ValueError(f"fluid_side must be 'left' or 'right', got {fluid_side!r}")


def fluid_side_and_distance(px, pz, a, b, side_sign) -> tuple[np.ndarray, np.ndarray]:
    """(inside, distance) of each point: on the fluid side of its nearest segment (strictly:
    not on its line), and the distance to that segment (inf without segments).

    ``a``, ``b``: (m, 2) segments of all walls together; ``side_sign``: (m,) +1 where the
    segment's fluid is on its left, -1 where on its right.
    """
    px = np.asarray(px, dtype=float).ravel()
    pz = np.asarray(pz, dtype=float).ravel()
    side_sign = np.asarray(side_sign, dtype=float).ravel()
    if len(a) == 0:
        return np.ones(px.size, dtype=bool), np.full(px.size, np.inf)
    j, dist = nearest_segment(px, pz, a, b)
    aj = np.asarray(a, dtype=float)[j]
    bj = np.asarray(b, dtype=float)[j]
    cross = (bj[:, 0] - aj[:, 0]) * (pz - aj[:, 1]) - (bj[:, 1] - aj[:, 1]) * (px - aj[:, 0])
    return cross * side_sign[j] > 0.0, dist


def at_least(dist, min_distance: float) -> np.ndarray:
    """dist >= min_distance, with a relative tolerance of 1e-9 (lattice points exactly at the
    clearance, e.g. a bed on a lattice line, count as at it)."""
    return dist >= min_distance - 1e-9 * max(min_distance, 1e-12)


def on_fluid_side(px, pz, a, b, side_sign, min_distance: float = 0.0) -> np.ndarray:
    """Boolean mask of the points on the fluid side of their nearest segment.

    Points closer than ``min_distance`` to any segment, or exactly on the line of their
    nearest segment, are excluded (see :func:`fluid_side_and_distance`).
    """
    inside, dist = fluid_side_and_distance(px, pz, a, b, side_sign)
    return inside & at_least(dist, min_distance)
