"""physics.barrier_range: the walls' repulsive barrier range (in dx) from the scene to the
solver; the still-water check of the shorter barrier is in test_sph_core."""
import pytest

from sphflume.flume.build import solver_params
from sphflume.scene import SceneError, dump_scene, scene_from_dict, scene_to_dict
from sphflume.scene.breakwater import composite_breakwater
from sphflume.sph.kernel import SUPPORT


def scene(**physics):
    return composite_breakwater(d=0.326, H=0.08, T=1.3, dx=0.04, end_time=1.0, warn=False,
                                physics=physics or None)


def test_the_wall_models_default_ranges_and_an_explicit_one():
    assert scene().physics.barrier_range is None
    assert solver_params(scene()).barrier_range_dx == 0.5
    classic = scene(wall_model="monaghan_kos")
    assert solver_params(classic).barrier_range_dx == pytest.approx(
        SUPPORT * classic.numerics.h_factor)  # 2h, SPHysics
    assert solver_params(scene(barrier_range=0.3)).barrier_range_dx == 0.3
    assert solver_params(scene(wall_model="monaghan_kos", barrier_range=0.7)
                         ).barrier_range_dx == 0.7


def test_the_field_round_trips_and_bad_values_name_the_field():
    shorter = scene(barrier_range=0.3)
    again = scene_from_dict(scene_to_dict(shorter), warn=False)
    assert again.physics.barrier_range == 0.3
    assert dump_scene(again) == dump_scene(shorter)
    data = scene_to_dict(shorter)
    for bad, allowed in ((0.0, "> 0"), (-0.1, "> 0"), (5.0, "<= 4")):
        data["physics"]["barrier_range"] = bad
        with pytest.raises(SceneError, match=rf"physics.barrier_range: .*allowed: {allowed}"):
            scene_from_dict(data, warn=False)
