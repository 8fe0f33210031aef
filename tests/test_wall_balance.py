"""Still water on its initial lattice, before any step: the accelerations the walls leave on
the particles next to them (physics.ghost_row_sum, physics.concave_corner_terms; no time
stepping, so these checks are cheap)."""
import math

import numpy as np
import pytest

from sphflume.scene import SceneError, scene_from_dict, scene_to_dict
from sphflume.scene.breakwater import composite_breakwater
from sphflume.sph.boundary import polyline_wall
from sphflume.sph.kernel import wall_line_integral_table
from sphflume.validation.tanks import still_tank

DX = 0.02
WIDTH, DEPTH = 1.0, 0.4


def lattice_accelerations(**params):
    """(x, z, ax, az) of the still tank's lattice at t = 0 (hydrostatic densities)."""
    solver = still_tank(WIDTH, DEPTH, DX, **params)
    solver._sort()
    solver._rates()
    n = solver.n
    return solver.x[:n], solver.z[:n], solver.ax[:n], solver.az[:n]


def at(x, z, values, px, pz):
    return values[np.argmin((x - px) ** 2 + (z - pz) ** 2)]


def test_the_row_sum_table_is_the_row_integral_up_to_the_lattice_aliasing():
    h_over_dx = 0.92 * math.sqrt(2.0)
    integral = wall_line_integral_table(h_over_dx)
    row_sum = wall_line_integral_table(h_over_dx, row_sum=True)
    t = np.linspace(0.0, 2.0, integral.size)
    first_row = np.argmin(abs(t - 0.5 / h_over_dx))  # psi = dx/2
    # the first row's sum is 1.3 % above its integral (quadratic kernel, h = 1.3 dx)
    assert row_sum[first_row] / integral[first_row] - 1.0 == pytest.approx(0.013, abs=0.002)
    assert np.all(np.abs(row_sum - integral) <= 0.03 * integral.max())


def test_the_row_sum_balances_flat_walls_at_rest():
    # Measured (m/s^2; the interior column reads az = -0.03 from the lattice's own sums):
    # with the row integral the bottom row mid-tank az = -3.90 and the first column beside a
    # side wall ax = -3.35 at z = 0.05 m (both pulled into the wall, in proportion to the
    # pressure: 1.3 % of the ghost term); with the row sum -0.034 and 0.000
    x, z, ax, az = lattice_accelerations(ghost_row_sum=True)
    x0, z0, ax0, az0 = lattice_accelerations()
    interior = at(x, z, az, 0.49, 0.05)
    bed = at(x, z, az, 0.49, DX / 2)
    print(f"bottom row az {bed:+.3f} (row integral {at(x0, z0, az0, 0.49, DX / 2):+.3f}), "
          f"side column ax {at(x, z, ax, DX / 2, 0.05):+.4f} "
          f"(row integral {at(x0, z0, ax0, DX / 2, 0.05):+.3f}) m/s^2")
    assert abs(bed - interior) < 0.01
    for height in (0.05, 0.13, 0.21, 0.29):
        assert abs(at(x, z, ax, DX / 2, height)) < 0.01
        assert abs(at(x, z, ax, WIDTH - DX / 2, height)) < 0.01
    assert at(x0, z0, az0, 0.49, DX / 2) < -1.0  # the row integral's pull, for contrast


def test_the_concave_corner_terms_balance_the_particle_in_the_corner():
    # Measured (m/s^2) on the particle at (dx/2, dx/2): the vertex's half-plane along the
    # bisector pushes it out at (+129.6, +122.2); with both segments' ghost terms and their
    # shared quadrant taken off once (+1.2, -6.2); its neighbour along the bed (3 dx/2, dx/2)
    # (+16.0, +8.0) -> (-0.002, -0.046). What is left on the corner particle is the hydrostatic
    # gradient without the kernel correction: det M_a = 0.123 there, under CORRECTION_MIN_DET
    # (0.15); with 0.10 (a one-off build) it reads (-0.009, -0.044), the interior's residual
    params = dict(ghost_row_sum=True, wall_corner_terms=True)
    x, z, ax, az = lattice_accelerations(concave_corner_terms=True, **params)
    x0, z0, ax0, az0 = lattice_accelerations(**params)
    bed_row = at(x, z, az, 0.49, DX / 2)  # the bottom row's own residual mid-tank (-0.034)
    corner = (at(x, z, ax, DX / 2, DX / 2), at(x, z, az, DX / 2, DX / 2) - bed_row)
    before = (at(x0, z0, ax0, DX / 2, DX / 2), at(x0, z0, az0, DX / 2, DX / 2))
    beside = (at(x, z, ax, 1.5 * DX, DX / 2), at(x, z, az, 1.5 * DX, DX / 2) - bed_row)
    print(f"corner particle ({corner[0]:+.2f}, {corner[1]:+.2f}) against ({before[0]:+.1f}, "
          f"{before[1]:+.1f}); beside it ({beside[0]:+.3f}, {beside[1]:+.3f}) m/s^2")
    assert math.hypot(*before) > 100.0
    assert math.hypot(*corner) < 0.05 * math.hypot(*before)
    assert math.hypot(*beside) < 0.1
    # both corners alike (mirror images)
    right = (at(x, z, ax, WIDTH - DX / 2, DX / 2), at(x, z, az, WIDTH - DX / 2, DX / 2))
    assert right[0] == pytest.approx(-at(x, z, ax, DX / 2, DX / 2), abs=1e-6)
    assert right[1] == pytest.approx(at(x, z, az, DX / 2, DX / 2), abs=1e-6)


def test_only_right_angle_concave_vertices_are_marked():
    # box corners (right angles, concave): marked; the bed meeting a 1:3 slope (concave, not
    # a right angle) and a convex crest: not
    box = polyline_wall([(0.0, 0.6), (0.0, 0.0), (1.0, 0.0), (1.0, 0.6)], 0.01, "left")
    marked = box.end_spacing < 0
    assert marked.sum() == 2
    assert set(zip(box.x[marked], box.z[marked])) == {(0.0, 0.0), (1.0, 0.0)}
    assert np.allclose(box.ghost_weight[marked], 0.0)
    toe = polyline_wall([(0.0, 0.0), (1.0, 0.0), (1.6, 0.2), (1.8, 0.2)], 0.01, "left")
    assert not np.any(toe.end_spacing < 0)


def test_the_options_reach_the_solver_and_bad_combinations_name_the_fields():
    from sphflume.flume.build import solver_params

    scene = composite_breakwater(d=0.326, H=0.08, T=1.3, dx=0.04, end_time=1.0, warn=False,
                                 physics={"ghost_row_sum": True, "concave_corner_terms": True})
    params = solver_params(scene)
    assert params.ghost_row_sum and params.concave_corner_terms and params.wall_corner_terms
    assert not solver_params(composite_breakwater(d=0.326, H=0.08, T=1.3, dx=0.04,
                                                  end_time=1.0, warn=False)).ghost_row_sum
    data = scene_to_dict(scene)
    data["physics"]["wall_model"] = "consistent"
    with pytest.raises(SceneError, match="physics.concave_corner_terms: true needs"):
        scene_from_dict(data, warn=False)
    data["physics"].update(wall_model="monaghan_kos", concave_corner_terms=False)
    with pytest.raises(SceneError, match="physics.ghost_row_sum: true has no ghost terms"):
        scene_from_dict(data, warn=False)


def test_wall_tables_are_built_once_and_handed_out_as_copies():
    # every Solver asks for them (0.07 s and about 45 MB of temporaries each to build)
    from sphflume.sph.kernel import wall_end_integral_table
    for build, args in ((wall_line_integral_table, (1.3,)), (wall_end_integral_table, (1.3,))):
        first = build(*args)
        first[...] = -1.0  # a caller's copy: writing to it changes no later table
        second = build(*args)
        assert second is not first and np.all(second != -1.0)
        build.cache_clear()
        assert np.array_equal(build(*args), second)  # the same numbers built afresh
