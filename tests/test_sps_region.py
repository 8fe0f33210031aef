"""The SPS stress limited to a region (physics.sps_region, SolverParams.sps_region).

Inside the region a particle must see exactly the model with SPS everywhere (its velocity
gradient and stress are the same sums in the same order); far from it, exactly the model
without SPS; and the pair terms of the rest must not be computed at all (that is the saving).
"""
import math

import numpy as np
import pytest

from sphflume.sph.solver import sps_cells
from sphflume.validation.tanks import still_tank

EVERYWHERE = (-math.inf, math.inf, -math.inf, math.inf)


def _shaken(**params):
    """A still tank with random velocities (every SPS term non-zero), rates evaluated twice
    (the stress of the first evaluation enters the second's momentum sums)."""
    solver = still_tank(width=0.8, depth=0.3, dx=0.02, **params)
    rng = np.random.default_rng(11)
    n = solver.n_active
    solver.u[:n] = 0.05 * rng.standard_normal(n)
    solver.w[:n] = 0.05 * rng.standard_normal(n)
    solver._rates()
    solver._rates()
    return solver


@pytest.fixture(scope="module")
def three_models():
    region = (0.45, math.inf, -math.inf, math.inf)  # x > 0.45 m of a 0.8 m tank
    return (_shaken(), _shaken(sps_region=region), _shaken(sps=False), region)


def test_inside_the_region_the_stress_is_that_of_sps_everywhere(three_models):
    full, limited, _, (x_lo, *_rest) = three_models
    n = full.n_active
    np.testing.assert_array_equal(full.particle_id[:n], limited.particle_id[:n])
    inside = full.x[:n] >= x_lo
    assert 0.3 * n < inside.sum() < 0.6 * n
    for name in ("dudx", "dudz", "dwdx", "dwdz", "tau_xx", "tau_xz", "tau_zz"):
        a, b = getattr(full, name)[:n], getattr(limited, name)[:n]
        np.testing.assert_array_equal(a[inside], b[inside], err_msg=name)
        assert np.max(np.abs(a[inside])) > 0, name
    for name in ("tau_xx", "tau_xz", "tau_zz"):
        assert not np.any(getattr(limited, name)[:n][~inside]), name
        assert np.any(getattr(full, name)[:n][~inside]), name


def test_far_from_the_region_the_rates_are_those_without_sps(three_models):
    full, limited, off, (x_lo, *_rest) = three_models
    n = full.n_active
    h = full.params.smoothing_length
    far = full.x[:n] < x_lo - 2.0 * h - 1e-9   # no neighbour inside the region
    near = (full.x[:n] >= x_lo) & (full.x[:n] < x_lo + 2.0 * h)
    assert far.sum() > 100
    for name in ("ax", "az", "drho_dt"):
        np.testing.assert_array_equal(getattr(limited, name)[:n][far],
                                      getattr(off, name)[:n][far], err_msg=name)
    # the stress does act at the region's edge: the accelerations there differ from no SPS
    assert np.max(np.abs(limited.ax[:n][near] - off.ax[:n][near])) > 1e-6


def test_an_unbounded_region_is_the_model_with_sps_everywhere(three_models):
    full = three_models[0]
    everywhere = _shaken(sps_region=EVERYWHERE)
    n = full.n_active
    for name in ("ax", "az", "drho_dt", "tau_xx", "tau_xz", "tau_zz", "dudx"):
        np.testing.assert_array_equal(getattr(full, name)[:n], getattr(everywhere, name)[:n],
                                      err_msg=name)


def test_every_neighbour_of_a_particle_in_the_region_lies_in_a_flagged_cell():
    solver = still_tank(width=0.8, depth=0.3, dx=0.02)
    g = solver.grid
    rng = np.random.default_rng(3)
    for region in [(0.3, 0.5, -math.inf, math.inf), (-math.inf, 0.2, 0.1, 0.15),
                   (0.41, 0.43, 0.05, 0.06)]:
        flags = sps_cells(g, region).reshape(g.nz, g.nx)
        # points inside the region and points within 2h of them
        x = rng.uniform(max(region[0], -0.02), min(region[1], 0.82), 400)
        z = rng.uniform(max(region[2], -0.02), min(region[3], 0.4), 400)
        angle, radius = rng.uniform(0, 2 * np.pi, 400), rng.uniform(0, g.size, 400)
        xn, zn = x + radius * np.cos(angle), z + radius * np.sin(angle)
        cx = np.floor((xn - g.x_min) / g.size).astype(int)
        cz = np.floor((zn - g.z_min) / g.size).astype(int)
        assert flags[cz, cx].all(), region
        assert not flags.all(), f"{region}: a bounded region should leave cells unflagged"


def test_a_reversed_region_is_refused():
    solver = still_tank(width=0.4, depth=0.2, dx=0.02)
    with pytest.raises(ValueError, match="sps_region"):
        sps_cells(solver.grid, (0.5, 0.2, -math.inf, math.inf))


def test_the_scene_field_reaches_the_solver_and_round_trips():
    import warnings

    from sphflume.flume.build import solver_params
    from sphflume.scene import SceneError, dump_scene, scene_from_dict, scene_to_dict
    from sphflume.scene.breakwater import composite_breakwater

    scene = composite_breakwater(d=0.326, H=0.08, T=1.3, dx=0.04, end_time=1.0, warn=False,
                                 physics={"sps_region": {"x_min": 3.4}})
    assert solver_params(scene).sps_region == (3.4, math.inf, -math.inf, math.inf)
    again = scene_from_dict(scene_to_dict(scene), warn=False)
    assert again.physics.sps_region == scene.physics.sps_region
    assert dump_scene(again) == dump_scene(scene)
    default = composite_breakwater(d=0.326, H=0.08, T=1.3, dx=0.04, end_time=1.0, warn=False)
    assert solver_params(default).sps_region == EVERYWHERE
    data = scene_to_dict(scene)
    data["physics"]["sps_region"] = {"x_min": 4.0, "x_max": 3.0}
    with pytest.raises(SceneError, match=r"physics.sps_region: x_min = 4 is not below x_max = 3"):
        scene_from_dict(data)
    data["physics"].update(sps=False, sps_region={"x_min": 3.4})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scene_from_dict(data)
    assert any("sps_region is set but physics.sps is false" in str(w.message) for w in caught)
