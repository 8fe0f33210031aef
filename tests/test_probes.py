"""Gauges: the surface search on each gauge's vertical line against the whole-column reading."""
import numpy as np
import pytest

from sphflume.flume.build import build_solver
from sphflume.probes.measure import FREE_SURFACE_FRACTION, Probes
from sphflume.scene.breakwater import composite_breakwater
from sphflume.sph.solver import interpolate


def whole_column_surface(solver, xs, line_z):
    """The definition, evaluated the long way: the volume fraction at every sample of every
    line (Shepard interpolation), then the highest sample at or above the threshold and the
    linear crossing between it and the sample above."""
    px = np.repeat(xs, line_z.size)
    pz = np.tile(line_z, xs.size)
    _, fraction = interpolate(solver, px, pz, field="rho")
    fraction = fraction.reshape(xs.size, -1)
    out = np.full(xs.size, line_z[0])
    for g in range(xs.size):
        wet = np.flatnonzero(fraction[g] >= FREE_SURFACE_FRACTION)
        if wet.size == 0:
            continue
        k = wet[-1]
        if k + 1 == line_z.size:
            out[g] = line_z[-1]
            continue
        f0, f1 = fraction[g, k], fraction[g, k + 1]
        s = (f0 - FREE_SURFACE_FRACTION) / (f0 - f1) if f0 != f1 else 0.0
        out[g] = line_z[k] + s * (line_z[k + 1] - line_z[k])
    return out


def test_gauges_scanned_from_the_top_read_the_whole_column_definition():
    dx = 0.04
    scene = composite_breakwater(d=0.326, H=0.12, T=1.3, dx=dx, end_time=0.1, warn=False)
    solver, _ = build_solver(scene)
    n = solver.n
    # a wavy surface and a 3 x 3 blob of water 0.1 m above it at x = 1 m (a splash: the
    # highest crossing is the blob's top, not the surface below it)
    lift = 0.03 * np.sin(2 * np.pi * solver.x[:n] / 1.1)
    solver.z[:n] += lift * (solver.z[:n] / 0.326)
    blob = np.argsort(np.abs(solver.x[:n] - 1.0) + 10 * (solver.z[:n] < 0.2))[:9]
    solver.z[blob] += 0.1
    solver._sort()
    probes = Probes(scene, solver)
    xs = np.concatenate([probes.gauge_x,
                         [1.0, 2.0, 3.0, 3.9, 4.2],  # blob, waves, mound, berm
                         [scene.domain.x_max - 0.01]])  # behind the wall: dry
    fast = probes.gauge_elevation(solver, x=xs) + scene.water_level
    reference = whole_column_surface(solver, xs, probes.gauge_z)
    assert np.array_equal(fast, reference)  # the same samples, sums and crossing: same bits
    # and they say what they should: the blob is found above the water, the dry column
    # reads the line's bottom, the wavy surface is within dx of the lifted lattice's top
    assert fast[-1] == probes.gauge_z[0]
    assert fast[probes.gauge_x.size] > solver.z[blob].max() - dx  # the surface there: 0.31 m
    surface = fast[: probes.gauge_x.size]
    assert np.all(np.abs(surface - scene.water_level) < 0.03 + dx)
    assert probes.gauge_elevation(solver, x=[]).shape == (0,)
    assert probes.gauge_elevation(solver)[0] == pytest.approx(surface[0] - scene.water_level)
